r"""Eigenvalue sensitivity and root loci against one stability derivative (McLean 3.2.4).

McLean, *Automatic Flight Control Systems* (1990), section 3.2.4: how far, and which way, the
roots of the aircraft's state matrix move when one stability derivative changes, either as a
root locus (sweep the derivative) or by a first-order sensitivity analysis of A using its left
and right eigenvectors (the method McLean cites from Barnett & Storey, 1966). The derivative
sets and matrices are those of `flightlib.modes`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
from scipy.optimize import brentq, linear_sum_assignment

from ._validation import as_array, as_choice, as_increasing, as_scalar, as_square_matrix
from .modes import state_matrix

__all__ = [
    "EigenvalueSensitivity",
    "eigenvalue_sensitivity",
    "derivative_sensitivity",
    "RootSweep",
    "root_sweep",
    "stability_boundary",
    "root_coalescences",
]


@dataclass(frozen=True)
class EigenvalueSensitivity:
    """d lambda_i / d a_jk for every eigenvalue i and element (j, k) of A.

    Attributes
    ----------
    eigenvalues : ndarray, shape (n,)
    sensitivity : ndarray, shape (n, n, n) complex
        ``sensitivity[i, j, k]`` = d lambda_i / d A[j, k].
    """

    eigenvalues: np.ndarray
    sensitivity: np.ndarray


def _names(derivatives):
    """Names of the fields of a derivative set (state_matrix checks its type first)."""
    state_matrix(derivatives)
    return derivatives.names()


def eigenvalue_sensitivity(A) -> EigenvalueSensitivity:
    r"""First-order sensitivity of each eigenvalue to each element of A.

    With right eigenvectors v_i (A v = lambda v) and left ones w_i (w^H A = lambda w^H),

    .. math:: \frac{\partial\lambda_i}{\partial a_{jk}} = \frac{\bar w_{ij}\, v_{ik}}{w_i^H v_i}

    (the sensitivity analysis McLean cites from Barnett & Storey, 1966). Defined only for
    simple eigenvalues.

    Examples
    --------
    >>> s = eigenvalue_sensitivity(np.diag([-1.0, -2.0]))
    >>> s.sensitivity[1].real.tolist()
    [[0.0, 0.0], [0.0, 1.0]]
    """
    A = as_square_matrix(A, "A")
    lam, vl, vr = scipy.linalg.eig(A, left=True, right=True)
    denom = np.einsum("ji,ji->i", vl.conj(), vr)
    norms = np.linalg.norm(vl, axis=0) * np.linalg.norm(vr, axis=0)
    if np.any(np.abs(denom) < 1e-10 * norms):
        raise ValueError("A has a repeated (defective) eigenvalue; its sensitivity is unbounded")
    S = np.einsum("ji,ki->ijk", vl.conj(), vr) / denom[:, None, None]
    return EigenvalueSensitivity(lam, S)


def derivative_sensitivity(derivatives, name: str) -> tuple[np.ndarray, np.ndarray]:
    """d lambda / d(derivative) for one stability derivative, from `eigenvalue_sensitivity`.

    dA/dp is exact by a central difference because every element of A is affine in each
    single derivative.

    Returns
    -------
    eigenvalues : ndarray (complex)
    dlambda : ndarray (complex)
        [1/s per unit of the derivative].

    Examples
    --------
    >>> from flightlib.modes import LongitudinalDerivatives
    >>> d = LongitudinalDerivatives(-0.02, 0.05, -0.2, -0.5, 0.002, -0.01, -2.0, 100.0)
    >>> lam, dl = derivative_sensitivity(d, "M_q")
    >>> dl.shape
    (4,)
    """
    name = as_choice(name, "name", _names(derivatives))
    p = getattr(derivatives, name)
    h = 1e-3 * max(abs(p), 1e-6)
    dA = (state_matrix(derivatives.replace(**{name: p + h})) -
          state_matrix(derivatives.replace(**{name: p - h}))) / (2 * h)
    s = eigenvalue_sensitivity(state_matrix(derivatives))
    return s.eigenvalues, np.einsum("ijk,jk->i", s.sensitivity, dA)


@dataclass(frozen=True)
class RootSweep:
    """Roots of A as one derivative varies (a root locus against a stability derivative).

    Attributes
    ----------
    name : str
    values : ndarray, shape (m,)
    roots : ndarray, shape (m, n) complex
        Column j follows one root continuously (matched step to step).
    """

    name: str
    values: np.ndarray
    roots: np.ndarray


def root_sweep(derivatives, name: str, values) -> RootSweep:
    """Trace the roots as derivative ``name`` takes ``values`` (McLean 3.2.4).

    Examples
    --------
    >>> from flightlib.modes import LongitudinalDerivatives
    >>> d = LongitudinalDerivatives(-0.02, 0.05, -0.2, -0.5, 0.002, -0.01, -2.0, 100.0)
    >>> root_sweep(d, "M_w", np.linspace(-0.05, 0.0048, 20)).roots.shape
    (20, 4)
    """
    name = as_choice(name, "name", _names(derivatives))
    vals = as_array(values, "values", ndim=1)
    out = np.empty((vals.size, 4), dtype=complex)
    prev = None
    for k, v in enumerate(vals):
        lam = np.linalg.eigvals(state_matrix(derivatives.replace(**{name: float(v)})))
        if prev is not None:
            _, col = linear_sum_assignment(np.abs(prev[:, None] - lam[None, :]))
            lam = lam[col]
        out[k] = prev = lam
    return RootSweep(name, vals, out)


def stability_boundary(derivatives, name: str, low: float, high: float) -> float:
    """The value of derivative ``name`` in [low, high] where max Re(lambda) crosses zero.

    Found with Brent's method; ``low`` and ``high`` must bracket one crossing.

    See Also
    --------
    root_coalescences : where two roots meet on the real axis instead.

    Examples
    --------
    >>> from flightlib.modes import LongitudinalDerivatives
    >>> d = LongitudinalDerivatives(-0.02, 0.05, -0.2, -0.5, 0.002, 0.0048, -2.0, 100.0)
    >>> round(stability_boundary(d, "M_w", 0.0048, 0.006), 9)
    0.005
    """
    name = as_choice(name, "name", _names(derivatives))
    lo = as_scalar(low, "low")
    hi = as_scalar(high, "high")

    def growth(v):
        return float(np.max(np.linalg.eigvals(state_matrix(derivatives.replace(**{name: v}))).real))

    if np.sign(growth(lo)) == np.sign(growth(hi)):
        raise ValueError(f"low and high must bracket a change of stability in {name}; "
                         f"max Re(lambda) has the same sign at {lo} and {hi}")
    return float(brentq(growth, lo, hi, xtol=1e-15, rtol=1e-13))


def _discriminant(A) -> float:
    """prod_{i<j} (lambda_i - lambda_j)^2 of the eigenvalues of a real matrix (a real number:
    negative for a quartic with exactly one complex pair, positive with none or two)."""
    lam = np.linalg.eigvals(A)
    i, j = np.triu_indices(lam.size, 1)
    return float(np.prod((lam[i] - lam[j]) ** 2).real)


def root_coalescences(derivatives, name: str, values) -> np.ndarray:
    """Values of derivative ``name`` at which two roots meet on the real axis.

    Where a complex pair turns into two real roots (or two real roots merge into a pair) the
    discriminant of the characteristic polynomial, prod_{i<j} (lambda_i - lambda_j)^2,
    changes sign. Each sign change between neighbouring ``values`` is refined by Brent's
    method. This is how McLean's 3.2.3 events (short period or phugoid turning aperiodic, a
    third oscillatory pair forming) are located in a root locus.

    Parameters
    ----------
    derivatives : LongitudinalDerivatives or LateralDerivatives
    name : str
        The derivative to vary.
    values : array_like, shape (N,)
        Increasing grid that brackets the events; two events between neighbouring values are
        missed, so make it fine enough.

    Returns
    -------
    ndarray
        The values of ``name`` at the coalescences, increasing.

    See Also
    --------
    stability_boundary : where a root crosses the imaginary axis instead.
    root_sweep : the roots themselves along the grid.

    Examples
    --------
    >>> from flightlib.modes import LongitudinalDerivatives
    >>> d = LongitudinalDerivatives(-0.02, 0.05, -0.2, -0.5, 0.002, -0.01, -2.0, 100.0)
    >>> root_coalescences(d, "M_w", np.linspace(-0.05, 0.0055, 400)).round(6).tolist()
    [-0.005629, 0.004578, 0.004736]
    """
    name = as_choice(name, "name", _names(derivatives))
    vals = as_increasing(values, "values")

    def disc(v):
        return _discriminant(state_matrix(derivatives.replace(**{name: float(v)})))

    d = np.array([disc(v) for v in vals])
    out = []
    for k in np.flatnonzero(np.sign(d[1:]) * np.sign(d[:-1]) < 0):
        out.append(brentq(disc, vals[k], vals[k + 1], xtol=1e-15, rtol=1e-13))
    return np.array(out)
