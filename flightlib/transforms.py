r"""Fourier series, integral and transform; the Laplace transform and its inversion.

Etkin, *Dynamics of Atmospheric Flight* (1972), sections 2.3-2.5. The four transforms of
Etkin's Table 2.1 differ only in where the factor :math:`2\pi` sits:

* Fourier series (2.3,1)-(2.3,2): C_n = 1/(2T) int_{-T}^{T} x e^{-i w_n t} dt and
  x = sum_n C_n e^{i w_n t}, with w_n = n pi / T;
* Fourier integral (2.3,3)-(2.3,4): C(w) = 1/(2 pi) int x e^{-i w t} dt and
  x = int C(w) e^{i w t} dw;
* Fourier transform (2.3,5)-(2.3,6): X(w) = int x e^{-i w t} dt and
  x = 1/(2 pi) int X e^{i w t} dw;
* Laplace transform (2.3,7)-(2.3,8): xbar(s) = int_0^inf x e^{-s t} dt, inverted by the
  Bromwich integral (here by the Heaviside expansion (2.5,6));

so :math:`X(\omega) = 2\pi C(\omega)`, and :math:`X(\omega) = \bar x(i\omega)` when x vanishes
for t < 0 and the Laplace transform converges on the imaginary axis.

Conventions: time t [s], angular frequency omega [rad/s]; samples run along the last axis;
rational functions are given as coefficient arrays, highest power of s first (numpy order).
"""

from __future__ import annotations

from dataclasses import dataclass
from math import factorial

import numpy as np

from ._validation import (
    as_array,
    as_choice,
    as_increasing,
    as_int,
    as_polynomial,
    as_scalar,
    as_uniform_grid,
)

__all__ = [
    "FourierSeries",
    "fourier_series_coefficients",
    "fourier_transform",
    "inverse_fourier_transform",
    "laplace_transform",
    "PartialFraction",
    "partial_fractions",
    "heaviside_inverse",
    "final_value",
    "initial_value",
    "spring_mass_damper_step",
    "laplace_table",
    "unit_pulse",
]


# --------------------------------------------------------------------------------------
# Fourier series, integral and transform
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class FourierSeries:
    """Complex Fourier coefficients of a record on an interval of length 2T (Etkin (2.3,1)).

    Attributes
    ----------
    n : ndarray of int, shape (2 n_max + 1,)
        Harmonic numbers -n_max .. n_max.
    omega : ndarray, shape (2 n_max + 1,)
        Line frequencies omega_n = n pi / T [rad/s].
    C : ndarray of complex, shape (..., 2 n_max + 1)
        Coefficients C_n [units of x], harmonics along the last axis.
    T : float
        Half the interval [s].
    """

    n: np.ndarray
    omega: np.ndarray
    C: np.ndarray
    T: float

    def evaluate(self, t) -> np.ndarray:
        """The truncated series sum_n C_n exp(i omega_n t) (Etkin (2.3,2)); real part if the
        coefficients are conjugate-symmetric, as they are for a real record."""
        tt = as_array(t, "t")
        z = self.C @ np.exp(1j * np.multiply.outer(self.omega, tt))
        symmetric = np.allclose(self.C, np.conj(self.C[..., ::-1]), rtol=1e-12, atol=1e-14)
        return z.real if symmetric else z

    def real_coefficients(self) -> tuple[np.ndarray, np.ndarray]:
        """A_n and B_n for n = 0..n_max of the real form (2.3,12): C_n = (A_n - i B_n)/2."""
        k = self.C.shape[-1] // 2
        positive = self.C[..., k:]
        return 2.0 * positive.real, -2.0 * positive.imag


def fourier_series_coefficients(x, t, n_max: int) -> FourierSeries:
    r"""Fourier coefficients C_n, n = -n_max..n_max, of samples on an interval of length 2T.

    Etkin eq. (2.3,1): :math:`C_n = \frac{1}{2T}\int_{-T}^{T} x(t)\, e^{-i\omega_n t}\,dt`,
    :math:`\omega_n = n\pi/T`. The interval need not be centred on zero: it is
    ``[t[0], t[-1]]``, so that 2T = t[-1] - t[0].

    Parameters
    ----------
    x : array_like, shape (..., N)
        Samples of the record [any unit]; samples along the last axis. Include both ends
        of the interval: for a periodic record x[..., -1] repeats x[..., 0].
    t : array_like, shape (N,)
        Uniformly spaced sample times [s], N >= 3.
    n_max : int
        Highest harmonic; at most (N - 1) // 2 (the Nyquist limit of the sampling).

    Returns
    -------
    FourierSeries
        Harmonic numbers, line frequencies [rad/s] and coefficients.

    Notes
    -----
    The integral is the trapezoidal rule, which for a smooth periodic record sampled over
    whole periods converges faster than any power of the step. A jump costs an error first
    order in the step, unless the jump falls on a sample that holds the mean of its two sides
    (the ends of the interval count as such a sample, since the rule averages them): then,
    as at a kink, the error is second order (Euler-Maclaurin; ``sign(t)`` sampled through
    t = 0 is such a record).

    See Also
    --------
    fourier_transform
        the limit T -> inf of (T/pi) C_n, by (2.3,13), is C = X/(2 pi).

    Examples
    --------
    >>> t = np.linspace(-np.pi, np.pi, 257)
    >>> fs = fourier_series_coefficients(np.cos(3 * t), t, 4)
    >>> np.round(fs.C[fs.n == 3].real, 12)
    array([0.5])
    """
    tt = as_uniform_grid(t, "t", min_size=3)
    xx = as_array(x, "x", complex_ok=True)
    if xx.shape[-1] != tt.size:
        raise ValueError(f"x must have len(t) = {tt.size} samples along its last axis, "
                         f"got shape {xx.shape}")
    n_max = as_int(n_max, "n_max", low=0, high=(tt.size - 1) // 2)
    T = 0.5 * (tt[-1] - tt[0])
    n = np.arange(-n_max, n_max + 1)
    omega = n * np.pi / T
    C = _trapezoid_exp(xx, tt, omega, -1.0) / (2.0 * T)
    return FourierSeries(n=n, omega=omega, C=C, T=float(T))


def _quadrature_kernel(x, t, freq, sign: float, x_name: str, t_name: str, f_name: str):
    tt = as_increasing(t, t_name)
    xx = as_array(x, x_name, complex_ok=True)
    if xx.shape[-1] != tt.size:
        raise ValueError(f"{x_name} must have len({t_name}) = {tt.size} samples along its last "
                         f"axis, got shape {xx.shape}")
    ff = as_array(freq, f_name, ndim=(0, 1), min_size=1)
    out = _trapezoid_exp(xx, tt, np.atleast_1d(ff), sign)
    return out[..., 0] if ff.ndim == 0 else out


def _trapezoid_exp(xx, tt, freq, sign: float):
    """Trapezoidal integrals of xx exp(sign i freq tt) over tt, shape (..., len(freq)).

    A block of frequencies at a time, each row's sum unchanged: the whole (M, N) kernel matrix of
    chapter 1's 241 x 100001 grid took 1.6 GB in each kernel process (a class of 16 ran out).
    Blocks of about 2**18 elements (4 MB of complex temporaries, two rows of that grid) stay in
    the processor's cache between the passes (exp, product, trapezoid), which takes a third
    less time than blocks of 2**22; the numbers are the same to the last bit.
    """
    step = max(1, 2**18 // xx.size)
    return np.concatenate([np.trapezoid(
        xx[..., None, :] * np.exp(sign * 1j * np.multiply.outer(freq[k:k + step], tt)), tt,
        axis=-1) for k in range(0, freq.size, step)], axis=-1)


def fourier_transform(x, t, omega) -> np.ndarray:
    r"""Fourier transform X(omega) = integral of x(t) exp(-i omega t) dt (Etkin eq. (2.3,5)).

    Parameters
    ----------
    x : array_like, shape (..., N)
        Samples [unit of x]; x must be negligible beyond the ends of ``t``.
    t : array_like, shape (N,)
        Strictly increasing sample times [s] (uniform spacing not required).
    omega : float or array_like, shape (M,)
        Angular frequencies [rad/s].

    Returns
    -------
    ndarray of complex, shape (..., M)
        X(omega) [unit of x times s], by the trapezoidal rule. Accurate while the grid step
        resolves both the record and the period 2 pi/omega.

    See Also
    --------
    inverse_fourier_transform
        the inverse (2.3,6), with the 1/(2 pi).
    laplace_transform
        the one-sided transform (2.3,7); X(omega) = xbar(i omega) for signals that vanish for t
        < 0.

    Examples
    --------
    >>> t = np.linspace(-40, 40, 8001)
    >>> X = fourier_transform(np.exp(-np.abs(t)), t, [0.0, 1.0])   # 2/(1 + w^2)
    >>> np.round(X.real, 3)
    array([2., 1.])
    """
    return _quadrature_kernel(x, t, omega, -1.0, "x", "t", "omega")


def inverse_fourier_transform(X, omega, t) -> np.ndarray:
    r"""Inverse Fourier transform x(t) = (1/2 pi) int X(w) exp(i w t) dw (Etkin (2.3,6)).

    Parameters
    ----------
    X : array_like, shape (..., M)
        Transform samples [unit of x times s]; must be negligible beyond the ends of ``omega``.
    omega : array_like, shape (M,)
        Strictly increasing angular frequencies [rad/s].
    t : float or array_like, shape (N,)
        Times [s].

    Returns
    -------
    ndarray of complex, shape (..., N)
        x(t); take ``.real`` when X is conjugate-symmetric (a real signal).

    See Also
    --------
    fourier_transform
        the forward transform (2.3,5).

    Examples
    --------
    >>> w = np.linspace(-400, 400, 200001)
    >>> x = inverse_fourier_transform(2 / (1 + w**2), w, [0.0, 1.0])
    >>> np.round(x.real, 3)                                    # exp(-|t|)
    array([0.998, 0.368])
    """
    return _quadrature_kernel(X, omega, t, 1.0, "X", "omega", "t") / (2.0 * np.pi)


def laplace_transform(x, t, s) -> np.ndarray:
    r"""One-sided Laplace transform xbar(s) = integral_0^inf x(t) exp(-s t) dt (Etkin (2.3,7)).

    Numerical, by the trapezoidal rule over the samples with t >= 0 (values at t < 0 are
    irrelevant to the one-sided transform and are ignored). The record must have decayed
    (times exp(-Re s t)) by the end of the grid.

    Parameters
    ----------
    x : array_like, shape (..., N)
        Samples [unit of x].
    t : array_like, shape (N,)
        Strictly increasing times [s]; must include t = 0 or start after it.
    s : complex or array_like, shape (M,)
        Laplace variable [1/s].

    Returns
    -------
    ndarray of complex, shape (..., M)

    See Also
    --------
    fourier_transform
        the two-sided transform on the imaginary axis (2.3,5).

    Examples
    --------
    >>> t = np.linspace(0, 60, 60001)
    >>> round(float(laplace_transform(np.exp(-t), t, 2.0).real), 5)   # 1/(s + 1)
    0.33333
    """
    tt = as_array(t, "t", ndim=1, min_size=2)
    xx = as_array(x, "x", complex_ok=True)
    if xx.shape[-1] != tt.size:
        raise ValueError(f"x must have len(t) = {tt.size} samples along its last axis, "
                         f"got shape {xx.shape}")
    keep = tt >= 0
    if keep.sum() < 2:
        raise ValueError("t must contain at least two times t >= 0")
    ss = as_array(s, "s", ndim=(0, 1), complex_ok=True)
    sv = np.atleast_1d(ss)
    kernel = np.exp(-np.multiply.outer(sv, tt[keep]))
    out = np.trapezoid(xx[..., None, keep] * kernel, tt[keep], axis=-1)
    return out[..., 0] if ss.ndim == 0 else out


# --------------------------------------------------------------------------------------
# Partial fractions and the Heaviside expansion
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class PartialFraction:
    """Partial-fraction expansion N(s)/D(s) = sum over terms of c / (s - a)^k.

    Attributes
    ----------
    roots : ndarray of complex, shape (R,)
        Distinct roots a_r of D(s) [1/s].
    multiplicity : ndarray of int, shape (R,)
        How often each root occurs.
    residues : tuple of ndarray
        ``residues[r][k-1]`` is the coefficient of 1/(s - a_r)^k, k = 1..m_r.
    """

    roots: np.ndarray
    multiplicity: np.ndarray
    residues: tuple

    def term_responses(self, t) -> np.ndarray:
        r"""Inverse transform of each root's group of terms, shape (R, len(t)), complex.

        A root of multiplicity m contributes
        :math:`e^{a t}\sum_{k=1}^{m} c_k t^{k-1}/(k-1)!` (Etkin (2.5,7), Table 2.3 item 12).
        """
        tt = as_array(t, "t", ndim=1)
        out = np.zeros((self.roots.size, tt.size), dtype=complex)
        for r, (a, cs) in enumerate(zip(self.roots, self.residues, strict=True)):
            poly = sum(c * tt ** (k - 1) / factorial(k - 1) for k, c in enumerate(cs, start=1))
            out[r] = poly * np.exp(a * tt)
        return out

    def real_terms(self, t, *, tol: float = 1e-9) -> list[tuple[str, np.ndarray]]:
        """Real time functions of the expansion, one per real root and one per conjugate pair
        (the pair's two complex terms added), with a short label each. They sum to the
        inverse transform for t >= 0."""
        tol = as_scalar(tol, "tol", positive=True)
        responses = self.term_responses(t)
        used = np.zeros(self.roots.size, bool)
        terms = []
        for r, a in enumerate(self.roots):
            if used[r]:
                continue
            used[r] = True
            m = self.multiplicity[r]
            power = "" if m == 1 else f"$^{m}$"
            if abs(a.imag) <= tol * max(1.0, abs(a)):
                terms.append((f"root {a.real:.3g}{power}", responses[r].real))
                continue
            near = np.abs(self.roots - np.conj(a)) <= 1e-6 * max(1, abs(a))
            mate = np.flatnonzero(~used & near)
            if mate.size:
                used[mate[0]] = True
                total = responses[r] + responses[mate[0]]
                terms.append((f"pair {a.real:.3g} ± {abs(a.imag):.3g}j{power}", total.real))
            else:
                terms.append((f"root {a:.3g}{power}", responses[r]))
        return terms


def _taylor(p: np.ndarray, a: complex, order: int) -> np.ndarray:
    """Taylor coefficients of p(a + h) = sum_j c_j h^j, j = 0..order (synthetic division)."""
    coeffs = []
    q = p.astype(complex)
    for _ in range(order + 1):
        if q.size == 0:
            coeffs.append(0.0)
            continue
        quotient, remainder = np.zeros(max(q.size - 1, 0), complex), 0j
        acc = 0j
        for i, c in enumerate(q):
            acc = acc * a + c
            if i < q.size - 1:
                quotient[i] = acc
        remainder = acc
        coeffs.append(remainder)
        q = quotient
    return np.array(coeffs, dtype=complex)


def _cluster_roots(roots: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Group numerically split repeated roots.

    ``numpy.roots`` splits an m-fold root into m roots spread by about eps**(1/m) times its
    scale; a group of m roots is accepted as one m-fold root when its spread is within 30
    times that. Candidate groups come from single linkage at the loosest limit, and a group
    that fails its own limit is split again at the next stricter one. Returns the group means
    (accurate to about eps even when the members are not) and the multiplicities.
    """
    eps = np.finfo(float).eps

    def limit(size: int, centre: complex) -> float:
        return 30.0 * eps ** (1.0 / size) * max(1.0, abs(centre))

    def components(group: np.ndarray, tau: float) -> list[np.ndarray]:
        labels = -np.ones(group.size, int)
        for start in range(group.size):
            if labels[start] >= 0:
                continue
            labels[start] = start
            stack = [start]
            while stack:
                k = stack.pop()
                near = np.flatnonzero((labels < 0) & (np.abs(group - group[k]) <= tau))
                labels[near] = start
                stack.extend(near.tolist())
        return [group[labels == lab] for lab in np.unique(labels)]

    def split(group: np.ndarray, size: int) -> list[np.ndarray]:
        if group.size == 1:
            return [group]
        centre = group.mean()
        if group.size <= size and np.max(np.abs(group - centre)) <= limit(group.size, centre):
            return [group]
        parts = components(group, limit(size - 1, centre)) if size > 2 else \
            [group[i:i + 1] for i in range(group.size)]
        if len(parts) == 1:  # still one component at the stricter limit: tighten further
            return split(group, size - 1)
        return [g for part in parts for g in split(part, min(size - 1, part.size))]

    groups = split(np.asarray(roots, dtype=complex), max(len(roots), 1))
    centres = np.array([g.mean() for g in groups], dtype=complex)
    mult = np.array([g.size for g in groups], dtype=int)
    return centres, mult


def _rational(num, den, *, strictly_proper: bool = True):
    n = np.trim_zeros(as_array(num, "num", ndim=1), "f")
    d = as_polynomial(den, "den", min_degree=1)
    if n.size == 0:
        n = np.zeros(1)
    if strictly_proper and n.size >= d.size:
        raise ValueError(f"num/den must be a proper rational function (degree of num < degree "
                         f"of den); got degrees {n.size - 1} and {d.size - 1}. An equal degree "
                         f"means x(t) holds an impulse {n[0] / d[0]:.6g} delta(t): divide it "
                         f"out first.")
    return n, d


def partial_fractions(num, den) -> PartialFraction:
    r"""Partial-fraction expansion of a proper rational function N(s)/D(s), repeated roots included.

    For a root a of multiplicity m, with :math:`\phi(s) = (s-a)^m N(s)/D(s)`, the coefficient
    of :math:`1/(s-a)^k` is :math:`\phi^{(m-k)}(a)/(m-k)!` (Etkin (2.5,6)-(2.5,7)).

    Parameters
    ----------
    num, den : array_like
        Real polynomial coefficients, highest power first; degree of num < degree of den.

    Returns
    -------
    PartialFraction

    See Also
    --------
    heaviside_inverse
        the time function built from these coefficients (2.5,6)-(2.5,7).

    Examples
    --------
    >>> pf = partial_fractions([1.0], [1.0, 1.0, 0.0, 0.0])    # 1/(s^2 (s + 1))
    >>> sorted((float(a.real), int(m)) for a, m in zip(pf.roots, pf.multiplicity))
    [(-1.0, 1), (0.0, 2)]
    """
    n, d = _rational(num, den)
    roots, mult = _cluster_roots(np.roots(d))
    # Real polynomial: roots that are real within their cluster tolerance are made exactly
    # real, so that the expansion (and the inverse transform) is exactly real.
    eps = np.finfo(float).eps
    for r in range(roots.size):
        if abs(roots[r].imag) <= 30.0 * eps ** (1.0 / mult[r]) * max(1.0, abs(roots[r])):
            roots[r] = roots[r].real
    residues = []
    for r, (a, m) in enumerate(zip(roots, mult, strict=True)):
        # phi = N / Q with Q = D / (s - a)^m = lead * prod over the other roots.
        q = np.array([d[0]], dtype=complex)
        for b, mb in zip(np.delete(roots, r), np.delete(mult, r), strict=True):
            for _ in range(mb):
                q = np.convolve(q, [1.0, -b])
        tn = _taylor(n, a, m - 1)
        tq = _taylor(q, a, m - 1)
        phi = np.zeros(m, dtype=complex)  # Taylor coefficients of phi: phi^{(j)}(a)/j!
        for j in range(m):
            phi[j] = (tn[j] - np.dot(phi[:j], tq[j:0:-1])) / tq[0]
        # coefficient of 1/(s-a)^k is phi^{(m-k)}(a)/(m-k)!, i.e. phi[m - k]
        residues.append(np.array([phi[m - k] for k in range(1, m + 1)]))
    return PartialFraction(roots=roots, multiplicity=mult, residues=tuple(residues))


def heaviside_inverse(num, den, t) -> np.ndarray:
    r"""Inverse Laplace transform of a proper rational function by the Heaviside expansion.

    Etkin eq. (2.5,6) for distinct roots, :math:`x(t)=\sum_r N(a_r)/D'(a_r)\,e^{a_r t}`, and
    (2.5,7) for repeated roots. The result is for t >= 0 (the one-sided transform says nothing
    of t < 0; zero is returned there).

    Parameters
    ----------
    num, den : array_like
        Real coefficients of N(s) and D(s), highest power first, deg N < deg D.
    t : array_like, shape (N,)
        Times [s].

    Returns
    -------
    ndarray, shape (N,)
        x(t), real.

    See Also
    --------
    partial_fractions
        the expansion coefficients themselves.
    spring_mass_damper_step
        the closed form (2.5,5) for one case of it.

    Examples
    --------
    >>> np.round(heaviside_inverse([1.0], [1.0, 1.0, 0.0, 0.0], [0.0, 1.0]), 6)  # t - 1 + e^-t
    array([0.      , 0.367879])
    """
    tt = as_array(t, "t", ndim=1)
    pf = partial_fractions(num, den)
    x = pf.term_responses(tt).sum(axis=0).real
    return np.where(tt >= 0, x, 0.0)


def _pole_tolerance(d: np.ndarray) -> float:
    roots = np.roots(d)
    return 1e-9 * max(1.0, np.max(np.abs(roots)) if roots.size else 1.0)


def final_value(num, den) -> float:
    r"""lim_{t->inf} x(t) = lim_{s->0} s xbar(s), the final value theorem (Etkin (2.3,17)).

    The theorem holds only when x(t) settles: every pole of s xbar(s) in the open left half
    plane, i.e. the poles of xbar all there except for at most a simple pole at the origin.
    Otherwise the limit of s xbar(s) still exists for many functions (sin t gives 0) but is
    not the limit of x(t), so this function refuses.

    Parameters
    ----------
    num, den : array_like
        Coefficients of xbar = N/D, highest power first; deg N < deg D.

    Returns
    -------
    float

    Raises
    ------
    ValueError
        If a pole of s xbar lies on the imaginary axis or in the right half plane.

    See Also
    --------
    initial_value
        the companion theorem (2.3,18), s -> inf.

    Examples
    --------
    >>> final_value([1.0], [1.0, 2.0, 9.0, 0.0])    # 1/(s (s^2 + 2 s + 9))  ->  1/9
    0.1111111111111111
    """
    n, d = _rational(num, den)
    # cancel common factors of s
    while n.size > 1 and n[-1] == 0 and d[-1] == 0:
        n, d = n[:-1], d[:-1]
    origin = 0
    while d[-1] == 0:
        d = d[:-1]
        origin += 1
    if origin > 1:
        raise ValueError(f"den has a {origin}-fold pole at s = 0: x(t) grows without bound and "
                         f"the final value theorem does not apply")
    poles = np.roots(d)
    tol = _pole_tolerance(d) if d.size > 1 else 0.0
    bad = poles[poles.real >= -tol]
    if bad.size:
        raise ValueError(f"den has pole(s) {np.round(bad, 6).tolist()} on the imaginary axis "
                         f"or in the right half plane: x(t) does not settle, so the final value "
                         f"theorem does not apply")
    if origin == 0:
        return 0.0
    return float(np.polyval(n, 0.0) / np.polyval(d, 0.0))


def initial_value(num, den) -> float:
    r"""x(0+) = lim_{s->inf} s xbar(s), the initial value theorem (Etkin (2.3,18)).

    Parameters
    ----------
    num, den : array_like
        Coefficients of xbar = N/D, highest power first; deg N < deg D (with equal degrees
        x(t) contains an impulse at t = 0 and has no initial value).

    Returns
    -------
    float
        0 when deg D - deg N >= 2, the ratio of leading coefficients when it is 1.

    See Also
    --------
    final_value
        the companion theorem (2.3,17), s -> 0, with its precondition.

    Examples
    --------
    >>> initial_value([1.0, 2.0], [1.0, 4.0, 3.0])    # (s + 2)/((s + 1)(s + 3))
    1.0
    """
    n, d = _rational(num, den)
    if d.size - n.size >= 2:
        return 0.0
    return float(n[0] / d[0])


def spring_mass_damper_step(zeta, omega_n, t) -> np.ndarray:
    r"""Response of x'' + 2 zeta omega_n x' + omega_n^2 x = 1(t) from rest (Etkin (2.5,5)).

    The transform is :math:`\bar x = 1/[s(s^2 + 2\zeta\omega_n s + \omega_n^2)]` (2.5,1);
    its inverse is written in one form valid for every damping regime,

    .. math:: x(t) = \frac{1}{\omega_n^2}\Big[1 - e^{-\zeta\omega_n t}
              \big(c(t) + \zeta\omega_n t\, \mathrm{sc}(t)\big)\Big],

    with :math:`c = \cos\omega_d t,\ \mathrm{sc} = \sin(\omega_d t)/(\omega_d t)` for zeta < 1
    (:math:`\omega_d = \omega_n\sqrt{1-\zeta^2}`), their hyperbolic counterparts for zeta > 1
    (the book's aperiodic case, (2.5,5)), and c = sc = 1 at zeta = 1, so there is no
    cancellation near critical damping.

    Parameters
    ----------
    zeta : float
        Damping ratio [-], >= 0.
    omega_n : float
        Undamped natural frequency [rad/s], > 0.
    t : array_like
        Times [s]; the response is 0 for t < 0.

    Returns
    -------
    ndarray
        x(t) [unit force per unit mass times s^2]; the static deflection is 1/omega_n^2.

    See Also
    --------
    heaviside_inverse
        the general route, for any proper rational transform.

    Examples
    --------
    >>> np.round(spring_mass_damper_step(2.0, 3.0, [0.0, 100.0]), 6)
    array([0.      , 0.111111])
    """
    z = as_scalar(zeta, "zeta", nonnegative=True)
    wn = as_scalar(omega_n, "omega_n", positive=True)
    tt = as_array(t, "t")
    tp = np.clip(tt, 0.0, None)
    if z < 1.0:
        wd = wn * np.sqrt(1.0 - z * z)
        c = np.cos(wd * tp)
        sc = np.sinc(wd * tp / np.pi)  # numpy sinc is sin(pi x)/(pi x)
        x = 1.0 - np.exp(-z * wn * tp) * (c + z * wn * tp * sc)
    elif z == 1.0:
        x = 1.0 - np.exp(-wn * tp) * (1.0 + wn * tp)
    else:
        v = wn * np.sqrt(z * z - 1.0)
        vt = v * tp
        # e^{-z wn t} cosh(v t) and e^{-z wn t} sinh(v t)/(v t) without overflow
        small = vt < 1.0
        vs = np.where(small, vt, 1.0)
        grow = np.exp((v - z * wn) * tp)
        decay = np.exp(-(v + z * wn) * tp)
        ec = 0.5 * (grow + decay)
        sinhc = np.sinc(1j * vs / np.pi).real  # sinh(x)/x, equal to 1 at x = 0
        esc = np.where(small, np.exp(-z * wn * tp) * sinhc,
                       (grow - decay) / (2.0 * np.where(small, 1.0, vt)))
        x = 1.0 - (ec + z * wn * tp * esc)
    return np.where(tt >= 0, x / wn**2, 0.0)


def unit_pulse(t, T: float, eps: float, shape: str = "rectangle") -> np.ndarray:
    r"""A pulse of unit area on T < t < T + eps: the f(eps, t, T) whose limit is delta(t - T).

    Etkin eq. (2.3,10) defines the impulse as the limit, as eps -> 0, of any such function;
    the sifting integral of (2.3,11) then tends to x(T) whatever the shape.

    Parameters
    ----------
    t : array_like
        Times [s].
    T : float
        Start of the pulse [s].
    eps : float
        Width [s], > 0.
    shape : {"rectangle", "triangle"}
        Height 1/eps throughout, or a symmetric triangle of peak 2/eps.

    Returns
    -------
    ndarray
        The pulse [1/s], zero outside [T, T + eps].

    Examples
    --------
    >>> t = np.linspace(0.0, 1.0, 1001)
    >>> round(float(np.trapezoid(unit_pulse(t, 0.2, 0.5, "triangle"), t)), 6)
    1.0
    """
    tt = as_array(t, "t", ndim=(0, 1))
    T = as_scalar(T, "T")
    eps = as_scalar(eps, "eps", positive=True)
    shape = as_choice(shape, "shape", ("rectangle", "triangle"))
    u = (tt - T) / eps
    inside = (u >= -1e-12) & (u <= 1.0 + 1e-12)  # ends included despite rounding of (t - T)/eps
    height = np.ones_like(u) if shape == "rectangle" else 2.0 * (1.0 - np.abs(2.0 * u - 1.0))
    return np.where(inside, height / eps, 0.0)


# --------------------------------------------------------------------------------------
# The transform tables (sympy)
# --------------------------------------------------------------------------------------
def laplace_table():
    """Etkin's Table 2.3 as sympy expressions: ``[(item, x(t), xbar(s)), ...]``.

    Items 1-4 and 6-18 are legible in the source (transforms rebuilt from the surviving
    fragments, see the chapter); items 5, 19 and 20 are lost in the OCR and are left out.
    Symbols (recreate them by name and assumptions): ``t`` real (so that delta(t) is not
    evaluated away), ``s`` and ``T`` positive, ``a`` and ``b`` real, ``n`` fixed at 4
    for the general-power items 7 and 12 (the chapter checks other n).

    Returns
    -------
    list of (int, sympy.Expr, sympy.Expr)
    """
    import sympy as sp

    s, T = sp.symbols("s T", positive=True)
    t, a, b = sp.symbols("t a b", real=True)
    n = 4
    H = sp.Heaviside
    return [
        (1, sp.DiracDelta(t), sp.Integer(1)),
        (2, sp.DiracDelta(t - T), sp.exp(-s * T)),
        (3, sp.Integer(1), 1 / s),
        (4, H(t - T), sp.exp(-s * T) / s),
        (6, t, 1 / s**2),
        (7, t ** (n - 1) / sp.factorial(n - 1), 1 / s**n),
        (8, sp.exp(a * t), 1 / (s - a)),
        (9, sp.sin(a * t), a / (s**2 + a**2)),
        (10, sp.cos(a * t), s / (s**2 + a**2)),
        (11, t * sp.exp(a * t), 1 / (s - a) ** 2),
        (12, t ** (n - 1) * sp.exp(a * t) / sp.factorial(n - 1), 1 / (s - a) ** n),
        (13, sp.exp(a * t) * sp.sin(b * t), b / ((s - a) ** 2 + b**2)),
        (14, sp.exp(a * t) * sp.cos(b * t), (s - a) / ((s - a) ** 2 + b**2)),
        (15, sp.sinh(a * t), a / (s**2 - a**2)),
        (16, sp.cosh(a * t), s / (s**2 - a**2)),
        (17, sp.exp(a * t) * sp.sinh(b * t), b / ((s - a) ** 2 - b**2)),
        (18, sp.exp(a * t) * sp.cosh(b * t), (s - a) / ((s - a) ** 2 - b**2)),
    ]
