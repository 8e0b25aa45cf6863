r"""Linear/invariant systems in Etkin's letters: state, transfer functions, modes, random input.

Etkin, *Dynamics of Atmospheric Flight* (1972), chapter 3. The canonical form is (3.2,20)

.. math:: \dot y = A y + C x,

with y the state n-vector, x the input r-vector, A the system matrix and C the **input**
matrix (python-control and McLean call it B). The characteristic matrix is
B(s) = sI - A (3.3,3), its determinant f(s) = |sI - A| the characteristic polynomial (3.3,6),
and the matrix of transfer functions is G(s) = B^{-1} C = (sI - A)^{-1} C (3.2,23).

python-control and scipy do the state-space bookkeeping (``control.ss``, ``ss2tf``, time and
frequency responses, ``scipy.linalg.expm``, ``solve_continuous_lyapunov``). This module adds
what Etkin teaches that they do not: eigenvectors as columns of adj B(lambda) (3.3,19), the
reciprocal basis (3.3,20 ff.), the modal sum (3.3,9)-(3.3,10), the measures of a mode
(3.3,25)-(3.3,29), the "natural" second-order form (3.2,13)-(3.2,19), the chain of first- and
second-order factors (3.4,3), and the response to random input with the spectrum convention of
chapter 2 (two-sided in omega: mean square = integral of Phi over (-inf, inf)).

The Routh criteria are in :mod:`flightlib.routh`, the closed-form admittances of first- and
second-order systems in :mod:`flightlib.admittances`.

Conventions: time t [s], angular frequency omega [rad/s], s [1/s]; samples along the last axis.
"""

from __future__ import annotations

from dataclasses import dataclass
from math import log, pi

import numpy as np
import scipy.linalg

from ._validation import (
    as_array,
    as_choice,
    as_increasing,
    as_polynomial,
    as_scalar,
    as_square_matrix,
)

__all__ = [
    "state_space",
    "input_matrix",
    "transfer_matrix",
    "characteristic_polynomial",
    "adjugate",
    "characteristic_adjugate",
    "adjugate_polynomial",
    "adjugate_eigenvectors",
    "Eigensystem",
    "eigensystem",
    "reciprocal_basis",
    "modal_residues",
    "autonomous_solution",
    "ModalProperties",
    "modal_properties",
    "mode_time_history",
    "second_order_system",
    "natural_characteristic_matrix",
    "ChainFactors",
    "chain_factors",
    "output_spectrum",
    "spectral_mean_square",
    "white_noise_covariance",
]

LN2 = log(2.0)


# --------------------------------------------------------------------------------------
# State space and transfer matrix
# --------------------------------------------------------------------------------------
def input_matrix(C, A, name: str = "C") -> np.ndarray:
    """Check Etkin's input matrix C against A and return it as an (n, r) float array.

    A 1-D C of length n is taken as one input column.
    """
    if not isinstance(name, str):
        raise TypeError(f"name must be a str (the argument's name in messages), got {name!r}")
    if not name:
        raise ValueError("name must not be empty (it names the argument in messages)")
    n = as_square_matrix(A, "A").shape[0]
    Cm = as_array(C, name, ndim=(1, 2))
    if Cm.ndim == 1:
        Cm = Cm[:, None]
    if Cm.shape[0] != n:
        raise ValueError(f"{name} must have {n} rows to match A ({n}x{n}), got shape {Cm.shape}")
    return Cm


def state_space(A, C, *, output=None, feedthrough=None):
    """Etkin's system y' = A y + C x as a python-control state-space object.

    Parameters
    ----------
    A : array_like, shape (n, n)
        System matrix [1/s].
    C : array_like, shape (n, r) or (n,)
        Etkin's input matrix (python-control's ``B``).
    output : array_like, shape (p, n), optional
        Output matrix (python-control's ``C``); default the identity, so the outputs are the
        state variables.
    feedthrough : array_like, shape (p, r), optional
        Direct input-to-output matrix (python-control's ``D``); default zero.

    Returns
    -------
    control.StateSpace

    See Also
    --------
    flightlib.modes.state_space : an aircraft's longitudinal or lateral system built from a
        table of stability derivatives, with named states, inputs and outputs.

    Examples
    --------
    >>> sys = state_space([[-1.0]], [[1.0]])
    >>> float(sys(0.0).real)
    1.0
    """
    import control

    Am = as_square_matrix(A, "A")
    Cm = input_matrix(C, Am)
    n, r = Cm.shape
    H = np.eye(n) if output is None else as_array(output, "output", ndim=2)
    if H.shape[1] != n:
        raise ValueError(f"output must have {n} columns to match A, got shape {H.shape}")
    D = np.zeros((H.shape[0], r)) if feedthrough is None else as_array(feedthrough,
                                                                        "feedthrough", ndim=2)
    if D.shape != (H.shape[0], r):
        raise ValueError(f"feedthrough must have shape {(H.shape[0], r)}, got {D.shape}")
    return control.ss(Am, Cm, H, D)


def transfer_matrix(A, C, s) -> np.ndarray:
    r"""Matrix of transfer functions G(s) = (sI - A)^{-1} C, Etkin eq. (3.2,23).

    Parameters
    ----------
    A : array_like, shape (n, n)
        System matrix [1/s].
    C : array_like, shape (n, r) or (n,)
        Input matrix.
    s : complex or array_like of complex, shape (N,)
        Laplace variable(s) [1/s]; use ``1j * omega`` for the frequency response (3.2,2a).

    Returns
    -------
    ndarray of complex, shape (n, r) for scalar s, else (n, r, N)
        G_ij(s) = ybar_i / xbar_j (3.2,3d); s along the last axis.

    Raises
    ------
    ValueError
        If an s is an eigenvalue of A (a pole of G).

    Examples
    --------
    >>> G = transfer_matrix([[-2.0]], [[1.0]], 0.0)   # 1/(s + 2) at s = 0
    >>> complex(G[0, 0])
    (0.5+0j)
    """
    Am = as_square_matrix(A, "A")
    Cm = input_matrix(C, Am)
    ss = as_array(s, "s", ndim=(0, 1), complex_ok=True)
    scalar = ss.ndim == 0
    sv = np.atleast_1d(ss).astype(complex)
    n = Am.shape[0]
    B = sv[:, None, None] * np.eye(n) - Am  # characteristic matrix B(s) (3.3,3)
    try:
        G = np.linalg.solve(B, np.broadcast_to(Cm, (sv.size, *Cm.shape)).astype(complex))
    except np.linalg.LinAlgError as exc:
        raise ValueError("s must not be an eigenvalue of A (a pole of G); "
                         "sI - A is singular there") from exc
    G = np.moveaxis(G, 0, -1)
    return G[..., 0] if scalar else G


def characteristic_polynomial(A) -> np.ndarray:
    """Coefficients of f(s) = |sI - A|, highest power first (leading 1), Etkin eq. (3.3,6).

    Examples
    --------
    >>> characteristic_polynomial([[0.0, 1.0], [-2.0, -3.0]]).tolist()
    [1.0, 3.0, 2.0]
    """
    Am = as_square_matrix(A, "A")
    return np.real_if_close(np.poly(Am)).astype(float)


# --------------------------------------------------------------------------------------
# Adjugate, eigenvectors, reciprocal basis
# --------------------------------------------------------------------------------------
def adjugate(M) -> np.ndarray:
    """The adjugate (classical adjoint) adj M, with M adj M = |M| I, also for singular M.

    Computed from the singular value decomposition M = U S V^H as
    adj M = |U| |V^H| V adj(S) U^H, with adj(S) = diag(prod_{j != i} s_j); this is accurate
    at an eigenvalue, where sI - A is singular and adj B(lambda) is what Etkin needs (3.3,19).

    Parameters
    ----------
    M : array_like, shape (n, n), real or complex

    Returns
    -------
    ndarray, shape (n, n) (complex if M is complex)

    Examples
    --------
    >>> adjugate([[1.0, 2.0], [3.0, 4.0]]).round(12).tolist()
    [[4.0, -2.0], [-3.0, 1.0]]
    """
    Mm = as_array(M, "M", ndim=2, complex_ok=True)
    if Mm.shape[0] != Mm.shape[1]:
        raise ValueError(f"M must be a square matrix, got shape {Mm.shape}")
    n = Mm.shape[0]
    if n == 1:
        return np.ones((1, 1), dtype=Mm.dtype)
    U, sv, Vh = np.linalg.svd(Mm)
    # product of all singular values but the i-th, via prefix and suffix products
    prefix = np.concatenate(([1.0], np.cumprod(sv[:-1])))
    suffix = np.concatenate((np.cumprod(sv[::-1][:-1])[::-1], [1.0]))
    others = prefix * suffix
    phase = np.linalg.det(U) * np.linalg.det(Vh)
    adj = phase * (Vh.conj().T * others) @ U.conj().T
    return adj.real if not np.iscomplexobj(Mm) else adj


def characteristic_adjugate(A, s) -> np.ndarray:
    """adj B(s) = adj(sI - A) at one s (shape (n, n)) or many (shape (n, n, N)), Etkin (3.3,5).

    Examples
    --------
    >>> characteristic_adjugate([[0.0, 1.0], [-2.0, -3.0]], -1.0).real.round(12).tolist()
    [[2.0, 1.0], [-2.0, -1.0]]
    """
    Am = as_square_matrix(A, "A")
    ss = as_array(s, "s", ndim=(0, 1), complex_ok=True)
    n = Am.shape[0]
    if ss.ndim == 0:
        return adjugate(complex(ss) * np.eye(n) - Am)
    return np.stack([adjugate(si * np.eye(n) - Am) for si in ss.astype(complex)], axis=-1)


def adjugate_polynomial(A) -> np.ndarray:
    """Matrix coefficients of adj(sI - A) = sum_k P_k s^(n-1-k), highest power first.

    The Faddeev-LeVerrier recursion P_0 = I, P_k = A P_{k-1} + c_k I, with c_k the
    coefficients of f(s) (3.3,6). Used for the derivatives d/ds adj B that Etkin's rule for
    repeated roots needs (section 3.3, "Repeated roots", cases ii and iii).

    Returns
    -------
    ndarray, shape (n, n, n)
        ``P[k]`` multiplies s^(n-1-k).

    Examples
    --------
    >>> adjugate_polynomial([[0.0, 1.0], [-2.0, -3.0]]).tolist()   # adj(sI - A) = I s + P_1
    [[[1.0, 0.0], [0.0, 1.0]], [[3.0, 1.0], [-2.0, 0.0]]]
    """
    Am = as_square_matrix(A, "A")
    n = Am.shape[0]
    c = np.poly(Am).real  # [1, c_1, ..., c_n]
    P = np.empty((n, n, n))
    P[0] = np.eye(n)
    for k in range(1, n):
        P[k] = Am @ P[k - 1] + c[k] * np.eye(n)
    return P


def _leading_columns(M: np.ndarray, k: int) -> np.ndarray:
    """The k most independent columns of M (pivoted QR order), each scaled to unit length
    with its largest component real and positive."""
    _, _, piv = scipy.linalg.qr(M, pivoting=True, mode="economic")
    cols = M[:, piv[:k]].astype(complex)
    cols = cols / np.linalg.norm(cols, axis=0)
    big = np.argmax(np.abs(cols), axis=0)
    cols = cols * (np.abs(cols[big, range(k)]) / cols[big, range(k)])
    return cols


def adjugate_eigenvectors(A, eigenvalue, *, rtol: float = 1e-7) -> np.ndarray:
    """Eigenvectors belonging to ``eigenvalue`` as columns of adj B(lambda), Etkin (3.3,19).

    Every nonzero column of adj(lambda I - A) solves B(lambda) u = 0 (3.3,15b). If adj B(lambda)
    is null (a repeated root with g > 1 independent eigenvectors, i.e. B(lambda) of rank
    n - g), the first non-null derivative, d^(g-1)/ds^(g-1) adj B at lambda, supplies g
    independent columns (Etkin section 3.3, repeated roots, cases ii and iii) when adj B
    vanishes to order exactly g - 1; otherwise a ValueError is raised.

    Parameters
    ----------
    A : array_like, shape (n, n)
    eigenvalue : complex
        A root of f(s) = 0 [1/s] (e.g. from ``numpy.linalg.eigvals``).
    rtol : float
        Singular values of B(lambda) below ``rtol`` times the largest count as zero; their
        number is g, the number of eigenvectors.

    Returns
    -------
    ndarray of complex, shape (n, g)
        The g independent eigenvectors, each of unit length with its largest component real
        and positive (Etkin leaves the scale free).

    Raises
    ------
    ValueError
        If ``eigenvalue`` is not a root of f(s) (B(lambda) is not singular), or if ``A`` has
        g > 1 eigenvectors there but the (g-1)-th derivative of adj B has rank below g
        (several Jordan blocks of size > 1, e.g. blockdiag(J2, J2)): Etkin's rule fails.

    Examples
    --------
    >>> u = adjugate_eigenvectors([[0.0, 1.0], [-2.0, -3.0]], -1.0)
    >>> (u[:, 0] / u[0, 0]).real.round(12).tolist()
    [1.0, -1.0]
    """
    Am = as_square_matrix(A, "A")
    lam = complex(as_array(eigenvalue, "eigenvalue", ndim=0, complex_ok=True))
    rtol = as_scalar(rtol, "rtol", positive=True)
    n = Am.shape[0]
    B = lam * np.eye(n) - Am
    sv = np.linalg.svd(B, compute_uv=False)
    g = int(np.sum(sv <= rtol * max(sv[0], 1e-300)))
    if g == 0:
        raise ValueError(f"eigenvalue {lam} must be a root of |sI - A|: sI - A is not singular "
                         f"there (smallest singular value {sv[-1]:.3g})")
    if g == 1:
        return _leading_columns(adjugate(B), 1)
    # adj B vanishes to order g - 1 at lambda; its (g-1)-th derivative from the polynomial
    P = adjugate_polynomial(Am)
    k = g - 1
    Dk = np.zeros((n, n), dtype=complex)
    scale = 0.0
    for j in range(n - k):
        p = n - 1 - j  # P[j] multiplies s^p
        term = P[j] * (np.prod(np.arange(p - k + 1, p + 1)) * lam ** (p - k))
        Dk += term
        scale += np.linalg.norm(term, 2)
    # Etkin's rule holds when adj B vanishes to order exactly g - 1; with several Jordan
    # blocks of size > 1 (e.g. blockdiag(J2, J2)) it vanishes to higher order, so this
    # derivative has rank below g (or is null) and cannot supply the g eigenvectors
    sv_k = np.linalg.svd(Dk, compute_uv=False)
    rank_k = int(np.sum(sv_k > rtol * max(scale, 1e-300)))
    if rank_k < g:
        raise ValueError(f"A has {g} independent eigenvectors at eigenvalue {lam}, but the "
                         f"derivative of order {k} of adj(sI - A) there has rank {rank_k} < {g} "
                         "(a root with several Jordan blocks larger than 1): the adjugate rule "
                         "cannot supply them; use eigensystem or a null space of lambda I - A")
    return _leading_columns(Dk, g)


def reciprocal_basis(U) -> np.ndarray:
    """The reciprocal basis V of the eigenvectors U: V^T U = I, so V^T = U^{-1} (Etkin 3.3).

    Its columns are the eigenvectors of the adjoint system A^T, with the same eigenvalues in
    the same order.

    Examples
    --------
    >>> reciprocal_basis([[1.0, 1.0], [0.0, 1.0]]).real.tolist()
    [[1.0, 0.0], [-1.0, 1.0]]
    """
    Um = as_array(U, "U", ndim=2, complex_ok=True)
    if Um.shape[0] != Um.shape[1]:
        raise ValueError(f"U must be a square matrix of eigenvectors, got shape {Um.shape}")
    try:
        return np.linalg.inv(Um).T
    except np.linalg.LinAlgError as exc:
        raise ValueError("U must have independent columns (a complete set of "
                         "eigenvectors); it is singular") from exc


@dataclass(frozen=True)
class Eigensystem:
    """Eigenvalues, eigenmatrix and reciprocal basis of A (Etkin (3.3,14)-(3.3,20), (3.3,38)).

    Attributes
    ----------
    eigenvalues : ndarray of complex, shape (n,)
        lambda_r [1/s].
    U : ndarray of complex, shape (n, n)
        Eigenmatrix: column r is u_r, from adj B(lambda_r) (unit length).
    V : ndarray of complex, shape (n, n)
        Reciprocal basis, V^T U = I; column r is the eigenvector of A^T for lambda_r.
    """

    eigenvalues: np.ndarray
    U: np.ndarray
    V: np.ndarray

    def diagonalised(self, A) -> np.ndarray:
        """U^{-1} A U, which is diag(lambda) (Etkin (3.3,45))."""
        Am = as_array(A, "A", ndim=2, complex_ok=True)
        if Am.shape != self.U.shape:
            raise ValueError(f"A must have the shape {self.U.shape} of the eigenmatrix, "
                             f"got {Am.shape}")
        return self.V.T @ Am.astype(complex) @ self.U


def eigensystem(A, *, rtol: float = 1e-7) -> Eigensystem:
    """Eigenvalues with Etkin's adjugate eigenvectors and their reciprocal basis.

    Eigenvalues come from ``numpy.linalg.eigvals``; for each distinct one the eigenvectors
    are columns of adj B(lambda) (or of its derivative for a repeated root).

    Raises
    ------
    ValueError
        If A is defective (a repeated root with too few eigenvectors); then (3.3,31) applies.

    Examples
    --------
    >>> es = eigensystem([[0.0, 1.0], [-2.0, -3.0]])
    >>> sorted(es.eigenvalues.real.round(12).tolist())
    [-2.0, -1.0]
    """
    Am = as_square_matrix(A, "A")
    rtol = as_scalar(rtol, "rtol", positive=True)
    n = Am.shape[0]
    lam = np.linalg.eigvals(Am)
    scale = max(1.0, float(np.linalg.norm(Am, 2)))
    used = np.zeros(n, bool)
    values, columns = [], []
    for i in range(n):
        if used[i]:
            continue
        group = (~used) & (np.abs(lam - lam[i]) <= 1e-6 * scale)
        used |= group
        m = int(group.sum())
        centre = lam[group].mean()
        u = adjugate_eigenvectors(Am, centre, rtol=rtol)
        if u.shape[1] < m:
            raise ValueError(f"A must be diagonalisable: eigenvalue {centre:.6g} is repeated "
                             f"{m} times but has {u.shape[1]} eigenvector(s); use the "
                             "double-root form (3.3,31)")
        values.extend([centre] * m)
        columns.append(u[:, :m])
    U = np.hstack(columns)
    return Eigensystem(np.asarray(values, complex), U, reciprocal_basis(U))


def modal_residues(A) -> tuple[np.ndarray, np.ndarray]:
    """Eigenvalues and the matrices adj B(lambda_r) / f'(lambda_r) of Etkin's (3.3,9).

    Their sum over r is the identity (set t = 0 in (3.3,9)).

    Returns
    -------
    eigenvalues : ndarray of complex, shape (n,)
    residues : ndarray of complex, shape (n, n, n)
        ``residues[r]`` multiplies y(0) e^{lambda_r t}.

    Raises
    ------
    ValueError
        If the eigenvalues are not distinct (then f'(lambda_r) = 0).

    Examples
    --------
    >>> lam, R = modal_residues([[0.0, 1.0], [-2.0, -3.0]])
    >>> np.allclose(R.sum(axis=0), np.eye(2))
    True
    """
    Am = as_square_matrix(A, "A")
    n = Am.shape[0]
    lam = np.linalg.eigvals(Am).astype(complex)
    scale = max(1.0, float(np.linalg.norm(Am, 2)))
    res = np.empty((n, n, n), complex)
    for r in range(n):
        others = np.delete(lam, r)
        if np.any(np.abs(lam[r] - others) <= 1e-8 * scale):
            raise ValueError("A must have distinct eigenvalues for the modal sum (3.3,9); "
                             f"{lam[r]:.6g} is repeated")
        fprime = np.prod(lam[r] - others)  # f'(lambda_r) = prod_{j != r} (lambda_r - lambda_j)
        res[r] = adjugate(lam[r] * np.eye(n) - Am) / fprime
    return lam, res


def autonomous_solution(A, y0, t, *, method: str = "modes") -> np.ndarray:
    r"""Free motion y(t) of y' = A y from y(0), Etkin (3.3,1).

    Parameters
    ----------
    A : array_like, shape (n, n)
    y0 : array_like, shape (n,)
        Initial state y(0).
    t : array_like, shape (N,)
        Times [s].
    method : {"modes", "expm", "eigenbasis"}
        ``"modes"``: the sum of modes (3.3,9)-(3.3,10), y = sum_r u_r e^{lambda_r t} with
        u_r = adj B(lambda_r) y(0) / f'(lambda_r); ``"expm"``: the matrix exponential
        y = e^{At} y(0) (3.3,13) by ``scipy.linalg.expm``; ``"eigenbasis"``:
        y = U e^{Lambda t} U^{-1} y(0) (3.3,49).

    Returns
    -------
    ndarray, shape (n, N)
        Real when A and y0 are real.

    See Also
    --------
    flightlib.modes.free_response : the same motion on a uniform grid, by the modal sum with
        a transition-matrix fallback for (nearly) defective A.

    Examples
    --------
    >>> y = autonomous_solution([[-1.0]], [2.0], [0.0, 1.0])
    >>> y.round(6).tolist()
    [[2.0, 0.735759]]
    """
    Am = as_square_matrix(A, "A")
    n = Am.shape[0]
    y = as_array(y0, "y0", ndim=1, complex_ok=True)
    if y.size != n:
        raise ValueError(f"y0 must have {n} elements to match A, got {y.size}")
    tt = as_array(t, "t", ndim=1)
    method = as_choice(method, "method", ("modes", "expm", "eigenbasis"))
    if method == "expm":
        # one batched call: expm evaluates e^{A t_k} for every t_k at once
        out = (scipy.linalg.expm(Am[None] * tt[:, None, None]) @ y).T
    elif method == "modes":
        lam, res = modal_residues(Am)
        u = res @ y  # (n_modes, n): u_r of (3.3,9a)
        out = np.einsum("ri,rt->it", u, np.exp(np.outer(lam, tt)))
    else:
        es = eigensystem(Am)
        q0 = es.V.T @ y  # q(0) = U^{-1} y(0) (3.3,48)
        out = es.U @ (np.exp(np.outer(es.eigenvalues, tt)) * q0[:, None])
    if not np.iscomplexobj(y) and np.isrealobj(Am):
        out = np.real(out)
    return out


# --------------------------------------------------------------------------------------
# Modes and their measures
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ModalProperties:
    """Measures of one natural mode, Etkin (3.3,25)-(3.3,29) and Fig. 3.6.

    Attributes
    ----------
    eigenvalue : complex
        lambda = n + i omega [1/s].
    n : float
        Real part [1/s]: < 0 decays (stable), > 0 grows (divergence or divergent oscillation).
    omega : float
        |Im lambda|, circular frequency of the oscillation [rad/s]; 0 for a real root.
    oscillatory : bool
        True for a complex pair.
    grows : bool
        True when n > 0; then the times and cycles below are to double, else to half.
    time_to_half_or_double : float
        ln 2 / |n| [s] (0.693/|n|, (3.3,25) and (3.3,29a)); inf when n = 0.
    period : float
        T = 2 pi / omega [s]; nan for a real root.
    cycles_to_half_or_double : float
        N = (ln 2 / 2 pi) omega / |n| = 0.110 omega/|n| (3.3,29b); nan for a real root.
    log_decrement : float
        delta = ln(y_k / y_{k+1}) = -2 pi n / omega (3.3,29c); nan for a real root.
    omega_n : float
        Undamped natural frequency (omega^2 + n^2)^(1/2) [rad/s]; nan for a real root.
    zeta : float
        Damping ratio -n / omega_n; nan for a real root.
    """

    eigenvalue: complex
    n: float
    omega: float
    oscillatory: bool
    grows: bool
    time_to_half_or_double: float
    period: float
    cycles_to_half_or_double: float
    log_decrement: float
    omega_n: float
    zeta: float


def modal_properties(eigenvalue) -> ModalProperties:
    """The measures of the mode with eigenvalue lambda = n + i omega, Etkin (3.3,25)-(3.3,29).

    Parameters
    ----------
    eigenvalue : complex
        One root of the characteristic equation [1/s] (either member of a complex pair).

    Returns
    -------
    ModalProperties

    Examples
    --------
    >>> p = modal_properties(-0.1 + 2j)
    >>> round(p.time_to_half_or_double, 4), round(p.period, 4), round(p.zeta, 4)
    (6.9315, 3.1416, 0.0499)
    """
    lam = complex(as_array(eigenvalue, "eigenvalue", ndim=0, complex_ok=True))
    n, w = lam.real, abs(lam.imag)
    t_hd = LN2 / abs(n) if n != 0 else np.inf
    if w > 0:
        period = 2 * pi / w
        cycles = LN2 / (2 * pi) * w / abs(n) if n != 0 else np.inf
        delta = -2 * pi * n / w
        omega_n = float(np.hypot(w, n))
        zeta = -n / omega_n
    else:
        period = cycles = delta = omega_n = zeta = np.nan
    return ModalProperties(lam, n, w, w > 0, n > 0, t_hd, period, cycles, delta, omega_n, zeta)


def mode_time_history(eigenvalue, eigenvector, t) -> np.ndarray:
    """The motion in one natural mode started at its eigenvector, Etkin (3.3,14) and (3.3,27).

    For a real lambda: y = u e^{lambda t}. For a complex pair the sum of the two conjugate
    solutions, y = u e^{lambda t} + u* e^{lambda* t} = e^{nt}(a cos omega t + b sin omega t)
    with a = 2 Re u and b = -2 Im u (Etkin's sign of b depends on which member is u_1).

    Returns
    -------
    ndarray, shape (n, N)

    Examples
    --------
    >>> mode_time_history(-1.0, [1.0, -1.0], [0.0]).tolist()
    [[1.0], [-1.0]]
    """
    lam = complex(as_array(eigenvalue, "eigenvalue", ndim=0, complex_ok=True))
    u = as_array(eigenvector, "eigenvector", ndim=1, complex_ok=True).astype(complex)
    tt = as_array(t, "t", ndim=1)
    z = np.outer(u, np.exp(lam * tt))
    return 2 * z.real if lam.imag != 0 else z.real


# --------------------------------------------------------------------------------------
# Natural (second-order) form and the chain
# --------------------------------------------------------------------------------------
def second_order_system(M, D, K, F) -> tuple[np.ndarray, np.ndarray]:
    """Canonical A and C of M q'' + D q' + K q = F f, state y = (q', q), Etkin (3.2,16)-(3.2,19).

    Etkin's coupled example (3.2,10) is the case M = I; the state puts the rates first,
    (u, v, x, y) with u = x', v = y' (3.2,16).

    Parameters
    ----------
    M, D, K : array_like, shape (m, m)
        Mass [kg], damping [N s/m] and stiffness [N/m] matrices (or their analogues); M
        must be invertible.
    F : array_like, shape (m, r)
        How the r inputs enter the m equations.

    Returns
    -------
    A : ndarray, shape (2m, 2m)
    C : ndarray, shape (2m, r)

    Examples
    --------
    >>> A, C = second_order_system([[1.0]], [[0.4]], [[4.0]], [[1.0]])
    >>> A.tolist(), C.tolist()
    ([[-0.4, -4.0], [1.0, 0.0]], [[1.0], [0.0]])
    """
    Mm = as_square_matrix(M, "M")
    m = Mm.shape[0]
    mats = {}
    for name, X in (("D", D), ("K", K)):
        Xm = as_square_matrix(X, name)
        if Xm.shape != (m, m):
            raise ValueError(f"{name} must have shape {(m, m)} to match M, got {Xm.shape}")
        mats[name] = Xm
    Fm = as_array(F, "F", ndim=(1, 2))
    Fm = Fm[:, None] if Fm.ndim == 1 else Fm
    if Fm.shape[0] != m:
        raise ValueError(f"F must have {m} rows to match M, got shape {Fm.shape}")
    try:
        Minv = np.linalg.inv(Mm)
    except np.linalg.LinAlgError as exc:
        raise ValueError("M must be invertible") from exc
    A = np.block([[-Minv @ mats["D"], -Minv @ mats["K"]], [np.eye(m), np.zeros((m, m))]])
    C = np.vstack([Minv @ Fm, np.zeros_like(Fm)])
    return A, C


def natural_characteristic_matrix(M, D, K, s) -> np.ndarray:
    """B(s) = M s^2 + D s + K of the natural form, Etkin (3.2,13) (and (3.3,23) with s = lambda).

    Returns shape (m, m) for scalar s, else (m, m, N).

    Examples
    --------
    >>> natural_characteristic_matrix([[1.0]], [[0.4]], [[4.0]], 1j).tolist()
    [[(3+0.4j)]]
    """
    Mm = as_square_matrix(M, "M")
    Dm = as_square_matrix(D, "D")
    Km = as_square_matrix(K, "K")
    if not Mm.shape == Dm.shape == Km.shape:
        raise ValueError(f"M, D and K must have the same shape, got {Mm.shape}, {Dm.shape}, "
                         f"{Km.shape}")
    ss = as_array(s, "s", ndim=(0, 1), complex_ok=True).astype(complex)
    B = (Mm[..., None] * ss.ravel() ** 2 + Dm[..., None] * ss.ravel() + Km[..., None])
    return B[..., 0] if ss.ndim == 0 else B


@dataclass(frozen=True)
class ChainFactors:
    """f(s) = leading * prod (s - lambda_i) * prod (s^2 + a_j s + b_j), Etkin (3.4,3), Fig. 3.8.

    Attributes
    ----------
    leading : float
        Leading coefficient of f.
    real_roots : ndarray, shape (m,)
        The m real roots lambda_i [1/s] (first-order blocks 1/(s - lambda_i)).
    quadratics : ndarray, shape ((n - m)/2, 2)
        Rows (a_j, b_j) of the real quadratic factors (second-order blocks).
    """

    leading: float
    real_roots: np.ndarray
    quadratics: np.ndarray


def chain_factors(coefficients, *, imag_tol: float = 1e-9) -> ChainFactors:
    """Split a real polynomial into real first- and second-order factors, Etkin (3.4,3).

    Parameters
    ----------
    coefficients : array_like
        Polynomial coefficients, highest power first.
    imag_tol : float
        Roots with |Im| <= imag_tol (1 + |root|) count as real.

    Examples
    --------
    >>> cf = chain_factors([1.0, 3.0, 4.0, 2.0])       # (s + 1)(s^2 + 2 s + 2)
    >>> cf.real_roots.round(9).tolist(), cf.quadratics.round(9).tolist()
    ([-1.0], [[2.0, 2.0]])
    """
    c = as_polynomial(coefficients, "coefficients", min_degree=1)
    imag_tol = as_scalar(imag_tol, "imag_tol", nonnegative=True)
    roots = np.roots(c)
    is_real = np.abs(roots.imag) <= imag_tol * (1 + np.abs(roots))
    real_roots = np.sort(roots[is_real].real)
    upper = roots[~is_real & (roots.imag > 0)]
    upper = upper[np.argsort(upper.real)]
    quads = np.array([[-2 * z.real, abs(z) ** 2] for z in upper]).reshape(-1, 2)
    if 2 * len(upper) + len(real_roots) != len(roots):
        raise ValueError("coefficients must give conjugate pairs of complex roots")
    return ChainFactors(float(c[0]), real_roots, quads)


# --------------------------------------------------------------------------------------
# Response to random input (the spectrum conventions of chapter 2)
# --------------------------------------------------------------------------------------
def output_spectrum(G, Phi_in) -> np.ndarray:
    r"""Output spectrum of a linear system driven by a stationary random input.

    Etkin's spectrum function (chapter 2, (2.6,9)) is two-sided in omega, with
    R_jk(tau) = <x_j(t) x_k(t + tau)> and Phi_jk = (1/2pi) int R_jk e^{-i omega tau} d tau.
    For y = G x this gives

    .. math:: \Phi_{yy}(\omega) = G^*(i\omega)\, \Phi_{xx}(\omega)\, G^T(i\omega),

    which for one input and one output is |G(i omega)|^2 Phi_xx(omega).

    Parameters
    ----------
    G : array_like of complex, shape (N,) or (n, r, N)
        Frequency response G(i omega) on a grid (frequency along the last axis).
    Phi_in : array_like, shape (N,) or (r, r, N)
        Input spectrum function on the same grid [x^2 / (rad/s)], two-sided in omega.

    Returns
    -------
    ndarray, shape (N,) (real) or (n, n, N) (Hermitian at each omega)
        Output spectrum function [y^2 / (rad/s)], two-sided in omega.

    Examples
    --------
    >>> output_spectrum(np.array([1 / (1 + 1j)]), np.array([2.0])).round(12).tolist()
    [1.0]
    """
    Gm = as_array(G, "G", ndim=(1, 3), complex_ok=True)
    P = as_array(Phi_in, "Phi_in", ndim=(1, 3), complex_ok=True)
    if Gm.ndim == 1:
        if P.shape != Gm.shape:
            raise ValueError(f"Phi_in must have the shape of G {Gm.shape}, got {P.shape}")
        return np.real(np.abs(Gm) ** 2 * P) if np.isrealobj(P) else np.abs(Gm) ** 2 * P
    n, r, N = Gm.shape
    if P.ndim == 1:
        if r != 1 or P.shape != (N,):
            raise ValueError(f"Phi_in must have shape {(r, r, N)} for {r} input(s), "
                             f"got {P.shape}")
        P = P[None, None, :]
    if P.shape != (r, r, N):
        raise ValueError(f"Phi_in must have shape {(r, r, N)}, got {P.shape}")
    return np.einsum("ajw,jkw,bkw->abw", np.conj(Gm), P, Gm)


def spectral_mean_square(omega, Phi) -> np.ndarray:
    """Mean square from a spectrum function two-sided in omega: int_{-inf}^{inf} Phi d omega.

    Etkin (2.6,11). Trapezoidal rule over the grid; if the grid starts at omega >= 0 it is
    taken to cover half of an even spectrum and the result is doubled (Phi(-omega) = Phi(omega)
    for an auto-spectrum). The tails beyond the grid are not included.

    Parameters
    ----------
    omega : array_like, shape (N,)
        Increasing frequencies [rad/s] (need not be uniform).
    Phi : array_like, shape (..., N)
        Spectrum function [units^2 / (rad/s)].

    Examples
    --------
    >>> w = np.linspace(0.0, 1.0, 11)
    >>> float(spectral_mean_square(w, np.ones(11)))   # 2 * 1
    2.0
    """
    w = as_increasing(omega, "omega")
    P = as_array(Phi, "Phi", complex_ok=True)
    if P.shape[-1] != w.size:
        raise ValueError(f"Phi must have {w.size} samples along its last axis, got {P.shape}")
    total = np.trapezoid(P, w, axis=-1)
    return 2 * total if w[0] >= 0 else total


def white_noise_covariance(A, C, Phi0) -> np.ndarray:
    r"""Stationary covariance <y y^T> of y' = A y + C x for white input x, by Lyapunov.

    A white input whose spectrum function (two-sided in omega, Etkin chapter 2) is the
    constant Phi0 has correlation R(tau) = 2 pi Phi0 delta(tau), so the state covariance P
    solves

    .. math:: A P + P A^T + 2\pi\, C \Phi_0 C^T = 0,

    and P_ii is the mean square of y_i, equal to int |G_i(i omega)|^2 Phi0 d omega.

    Parameters
    ----------
    A : array_like, shape (n, n)
        A stable system matrix [1/s].
    C : array_like, shape (n, r) or (n,)
    Phi0 : float or array_like, shape (r, r)
        Input spectrum level [x^2 / (rad/s)], two-sided in omega.

    Returns
    -------
    ndarray, shape (n, n)

    Examples
    --------
    >>> float(white_noise_covariance([[-2.0]], [[1.0]], 1.0)[0, 0])   # pi * Phi0 / 2
    1.5707963267948966
    """
    Am = as_square_matrix(A, "A")
    Cm = input_matrix(C, Am)
    r = Cm.shape[1]
    W = as_array(Phi0, "Phi0", ndim=(0, 2))
    if W.ndim == 0:
        if r != 1:
            raise ValueError(f"Phi0 must be an {r}x{r} matrix for {r} inputs, got a scalar")
        W = W.reshape(1, 1)
    if W.shape != (r, r):
        raise ValueError(f"Phi0 must have shape {(r, r)}, got {W.shape}")
    as_array(np.diag(W), "the diagonal of Phi0 (auto-spectrum levels)", nonnegative=True)
    if np.max(np.linalg.eigvals(Am).real) >= 0:
        raise ValueError("A must be stable (all eigenvalues with negative real part) for a "
                         "stationary response")
    Q = 2 * pi * Cm @ W @ Cm.T
    P = scipy.linalg.solve_continuous_lyapunov(Am, -Q)
    return 0.5 * (P + P.T)
