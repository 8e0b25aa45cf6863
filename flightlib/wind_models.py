"""Nonstationary wind shaping filters in altitude (NASA/Hayes report, NAS8-20344, sections II-III).

The report models the east-west wind of an ensemble of Jimsphere soundings as the output of a
second-order linear filter in *altitude* driven by white noise that starts at h = 0
(section III.1, eq. (2) with n = 2, m = 1):

.. math:: y'' + a_1(h) y' + a_0(h) y = b_1(h) x' + b_0(h) x, \\qquad
          E\\{x(h) x(\\tau)\\} = \\delta(h - \\tau).

Units. Altitude plays the part of time, and it is measured in **kilometres** here, as in the
report (its coefficients a1 = .021, a0 = .00684 and the frequencies of Table 1 are per km);
the spatial frequency ``omega`` is in rad/km. Winds are in m/s, so b1 is in
(m/s)/sqrt(km)... per unit white noise. Profiles and covariances keep altitude on the last axis.

State form used throughout (x1 = y, x2 = y' - b1 x)::

    A(h) = [[0, 1], [-a0, -a1]],   B(h) = [b1, b0 - b1' - a1 b1]

Identifying such a filter from soundings (section III.2-III.3, Appendix III) is in
`flightlib.wind_synthesis`, the frequency domain (section IV) in `flightlib.system_functions`,
the vehicle and adjoint part (sections II.2, V) in `flightlib.adjoint`.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline, PPoly

from ._validation import (
    as_array,
    as_flag,
    as_generator,
    as_increasing,
    as_int,
    as_scalar,
)

__all__ = [
    "ShapingFilter", "truth_filter", "mean_wind_profile", "as_shaping_filter",
    "filter_covariance", "filter_variance", "step_transitions", "simulate_profiles",
]


def as_altitudes(altitudes, name: str = "altitudes", *, min_size: int = 3) -> np.ndarray:
    """A strictly increasing 1-D altitude grid [km] (not necessarily uniform)."""
    return as_increasing(altitudes, name, min_size=min_size)


def as_shaping_filter(filt, name: str = "filt") -> ShapingFilter:
    """Return ``filt`` if it is a `ShapingFilter`, else raise a ``TypeError`` naming ``name``.

    The other modules of the report's chapter (`flightlib.system_functions`,
    `flightlib.adjoint`) check their filter argument with it.

    Examples
    --------
    >>> as_shaping_filter(truth_filter()).altitudes.size
    81
    """
    if not isinstance(name, str) or not name:
        raise TypeError(f"name must be a non-empty string (the argument's name), got {name!r}")
    if not isinstance(filt, ShapingFilter):
        raise TypeError(f"{name} must be a ShapingFilter (the shaping filter), got "
                        f"{type(filt).__name__}")
    return filt


@dataclass(frozen=True, eq=False)
class ShapingFilter:
    """Second-order wind shaping filter with altitude-varying coefficients (report eq. (2)).

    y'' + a1(h) y' + a0(h) y = b1(h) x' + b0(h) x, with x unit white noise in altitude.
    The coefficients are given at knots and interpolated by cubic splines.

    Parameters
    ----------
    altitudes : ndarray
        Knots [km], strictly increasing.
    a0 : ndarray
        Stiffness coefficient at the knots [1/km^2].
    a1 : ndarray
        Damping coefficient at the knots [1/km].
    b0 : ndarray
        Input coefficient [(m/s) km^-3/2].
    b1 : ndarray
        Input-derivative coefficient [(m/s) km^-1/2]; g(h+, h) = b1(h).

    Examples
    --------
    >>> f = truth_filter()
    >>> bool(f.coefficients(10.5)["b1"] > f.coefficients(2.0)["b1"])
    True
    """

    altitudes: np.ndarray
    a0: np.ndarray
    a1: np.ndarray
    b0: np.ndarray
    b1: np.ndarray

    def __post_init__(self):
        h = as_altitudes(self.altitudes, "altitudes", min_size=4)
        object.__setattr__(self, "altitudes", h)
        for name in ("a0", "a1", "b0", "b1"):
            v = as_array(getattr(self, name), name, ndim=1)
            if v.shape != h.shape:
                raise ValueError(f"{name} must have one value per altitude knot ({h.size}), "
                                 f"got shape {v.shape}")
            object.__setattr__(self, name, v)

    @cached_property
    def _spline(self):
        """One piecewise cubic whose columns are a0, a1, b0, b1 (the cubic splines) and db1/dh
        (their derivative's b1 column, a quadratic, with a zero cubic coefficient), so that
        each call of `coefficients` is one evaluation: the integrators make some 10^5 of them
        in chapter 6. The zero term adds exactly zero, so db1 is the derivative's own value."""
        values = np.stack([self.a0, self.a1, self.b0, self.b1], axis=-1)
        spline = CubicSpline(self.altitudes, values)
        slope = spline.derivative().c[..., 3:]                    # (3, pieces, 1)
        c = np.concatenate([spline.c, np.concatenate([np.zeros_like(slope[:1]), slope])],
                           axis=-1)                               # (4, pieces, 5)
        return PPoly(c, spline.x)

    def coefficients(self, h, *, check: bool = True) -> dict:
        """a0, a1, b0, b1 and db1/dh at altitude(s) ``h`` [km] (clamped to the knot range).

        ``check=False`` skips the input check: the fast path for integrators, which call this
        at every step with altitudes they made themselves.
        """
        if as_flag(check, "check"):
            h = as_array(h, "h")
        hh = np.clip(np.asarray(h, dtype=float), self.altitudes[0], self.altitudes[-1])
        v = self._spline(hh)
        return {k: v[..., i] for i, k in enumerate(("a0", "a1", "b0", "b1", "db1"))}

    def matrices(self, h, *, check: bool = True):
        """State matrices A(h) (shape (..., 2, 2)) and B(h) (shape (..., 2)) of the realization
        x1 = y, x2 = y' - b1 x. ``check=False`` is the integrators' fast path (see
        `coefficients`)."""
        if as_flag(check, "check"):
            h = as_array(h, "h")
        c = self.coefficients(h, check=False)
        A = np.zeros(np.shape(c["a0"]) + (2, 2))
        A[..., 0, 1] = 1.0
        A[..., 1, 0] = -c["a0"]
        A[..., 1, 1] = -c["a1"]
        B = np.stack([c["b1"], c["b0"] - c["db1"] - c["a1"] * c["b1"]], axis=-1)
        return A, B


def truth_filter(n_knots: int = 81) -> ShapingFilter:
    """The documented "truth" wind model standing in for the Cape Kennedy soundings.

    The Jimsphere data of the report are not available, so this filter plays their part. It is
    built to have the features the report describes (section III): variance largest between 10
    and 11 km, correlation over several kilometres, coefficients varying with altitude:

    a1(h) = 0.9 + 0.2 tanh((h - 8)/3) [1/km],  a0(h) = 0.3 + 0.1 cos(pi h/20) [1/km^2],
    b1(h) = 3 + 6 exp(-((h - 9)/3)^2) [(m/s) km^-1/2],
    b0(h) = 1.8 + 7.2 exp(-((h - 8.6)/2.6)^2) [(m/s) km^-3/2],

    sampled at ``n_knots`` points and joined by cubic splines. Its scales are not the report's:
    a1 and a0 are 7 to 58.5 times what Appendix III (a1 = .021, a0 = .00684) and Table 1 imply, so
    its winds decorrelate over a few km rather than tens of km (chapter 6 shows what changes).

    Parameters
    ----------
    n_knots : int
        Number of spline knots on 0-20 km (default 81, every 0.25 km).

    Examples
    --------
    >>> f = truth_filter()
    >>> f.altitudes[0], f.altitudes[-1]
    (np.float64(0.0), np.float64(20.0))

    The formulas above are the code's, at the knots and between them (spline error < 1e-3):

    >>> h = np.array([0.0, 5.0, 9.0, 10.5, 17.3])
    >>> c = f.coefficients(h)
    >>> formulas = {"a1": 0.9 + 0.2 * np.tanh((h - 8) / 3),
    ...             "a0": 0.3 + 0.1 * np.cos(np.pi * h / 20),
    ...             "b1": 3 + 6 * np.exp(-(((h - 9) / 3) ** 2)),
    ...             "b0": 1.8 + 7.2 * np.exp(-(((h - 8.6) / 2.6) ** 2))}
    >>> all(bool(np.allclose(c[k], v, rtol=1e-3)) for k, v in formulas.items())
    True
    """
    n = as_int(n_knots, "n_knots", low=8)
    h = np.linspace(0.0, 20.0, n)
    a1 = 0.9 + 0.2 * np.tanh((h - 8.0) / 3.0)
    a0 = 0.3 + 0.1 * np.cos(np.pi * h / 20.0)
    b1 = 3.0 + 6.0 * np.exp(-(((h - 9.0) / 3.0) ** 2))
    b0 = 1.8 + 7.2 * np.exp(-(((h - 8.6) / 2.6) ** 2))
    return ShapingFilter(h, a0, a1, b0, b1)


def mean_wind_profile(h, *, peak: float = 25.0, h_peak: float = 11.5,
                      width: float = 4.0) -> np.ndarray:
    """A documented mean east-west wind profile [m/s] for the simulated soundings.

    The report's mean of the Cape Kennedy soundings (Figs. 4-5) is lost. This stand-in is a
    jet-stream bump, V(h) = peak exp(-((h - h_peak)/width)^2), so that the mean
    response of the vehicle (report Appendix I, Fig. 32) is exercised.

    Parameters
    ----------
    h : array_like
        Altitudes [km].
    peak : float
        Largest mean wind [m/s] (default 25).
    h_peak : float
        Altitude of the jet-stream maximum [km] (default 11.5).
    width : float
        Half-width [km] (> 0).

    See Also
    --------
    simulate_profiles : adds this mean to the filter's zero-mean winds (``mean=``).

    Examples
    --------
    >>> float(mean_wind_profile(11.5))
    25.0
    """
    hh = as_array(h, "h")
    peak = as_scalar(peak, "peak")
    h_peak = as_scalar(h_peak, "h_peak")
    width = as_scalar(width, "width", positive=True)
    return peak * np.exp(-(((hh - h_peak) / width) ** 2))


def step_transitions(filt: ShapingFilter, altitudes, *, rtol: float = 1e-10):
    """Transition matrices and noise covariances between consecutive altitudes.

    For each interval [h_k, h_k+1] returns Phi_k = Phi(h_k+1, h_k) and
    Q_k = integral Phi(h_k+1, s) B B^T Phi^T ds (the differential Lyapunov equation from zero,
    report section II.1), all intervals integrated together in one `scipy.integrate.solve_ivp` call.

    Returns
    -------
    Phi : ndarray, shape (m-1, 2, 2)
    Q : ndarray, shape (m-1, 2, 2)  [(m/s)^2 ...]

    Examples
    --------
    >>> Phi, Q = step_transitions(truth_filter(), [0.0, 1.0, 2.0])
    >>> Phi.shape
    (2, 2, 2)
    """
    as_shaping_filter(filt)
    h = as_altitudes(altitudes, min_size=2)
    rtol = as_scalar(rtol, "rtol", positive=True)
    h0, dh = h[:-1], np.diff(h)
    k = h0.size

    def rhs(s, z):
        z = z.reshape(k, 7)
        A, B = filt.matrices(h0 + s * dh, check=False)
        Phi = z[:, :4].reshape(k, 2, 2)
        P = np.stack([z[:, 4], z[:, 5], z[:, 5], z[:, 6]], axis=-1).reshape(k, 2, 2)
        dPhi = A @ Phi
        AP = A @ P
        dP = AP + np.swapaxes(AP, 1, 2) + B[:, :, None] * B[:, None, :]
        out = np.concatenate([dPhi.reshape(k, 4), dP[:, 0, 0, None], dP[:, 0, 1, None],
                              dP[:, 1, 1, None]], axis=1)
        return (out * dh[:, None]).ravel()

    z0 = np.tile(np.array([1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]), k)
    sol = solve_ivp(rhs, (0.0, 1.0), z0, method="DOP853", rtol=rtol,
                    atol=rtol * 1e-2, t_eval=[1.0])
    z = sol.y[:, -1].reshape(k, 7)
    Phi = z[:, :4].reshape(k, 2, 2)
    Q = np.stack([z[:, 4], z[:, 5], z[:, 5], z[:, 6]], axis=-1).reshape(k, 2, 2)
    return Phi, Q


def _state_covariance(filt, h, rtol=1e-10):
    """P(h) at the grid points, from P = 0 at the filter's first knot (white noise starts).

    P_k+1 = Phi_k P_k Phi_k^T + Q_k, where Phi_k and Q_k solve the differential Lyapunov
    equation over each interval (`step_transitions`): exact at the grid points.
    """
    start = filt.altitudes[0]
    if h[0] < start - 1e-12:
        raise ValueError(f"altitudes must start at or above the filter's first knot "
                         f"{start} km, got {h[0]}")
    grid = h if np.isclose(h[0], start) else np.concatenate([[start], h])
    Phi, Q = step_transitions(filt, grid, rtol=rtol)
    P = np.zeros((grid.size, 2, 2))
    for k in range(grid.size - 1):
        P[k + 1] = Phi[k] @ P[k] @ Phi[k].T + Q[k]
    return P if grid is h else P[1:]


def filter_variance(filt: ShapingFilter, altitudes, *, state: bool = False,
                    rtol: float = 1e-10):
    """Variance sigma^2(h) = P11(h) of the filter output, from the differential Lyapunov
    equation P' = A P + P A^T + B B^T, P(0) = 0 (report section II.1).

    Parameters
    ----------
    filt : ShapingFilter
    altitudes : array_like
        Strictly increasing altitudes [km] at or above the filter's first knot.
    state : bool
        Return the whole state covariance P, shape (m, 2, 2), instead of P11.
    rtol : float
        Relative tolerance of the integration over each interval (`step_transitions`).

    Returns
    -------
    ndarray
        sigma^2 [(m/s)^2], shape (m,) (or P, shape (m, 2, 2)).

    See Also
    --------
    flightlib.turbulence.filter_variance : the stationary mean square of a time-invariant
        filter (one number), not a profile over altitude.
    flightlib.system_functions.frozen_variance : the stationary variance of the frozen filter.
    filter_covariance : the whole covariance C(h1, h2).

    Examples
    --------
    >>> v = filter_variance(truth_filter(), np.linspace(0, 20, 41))
    >>> 10.0 <= float(np.linspace(0, 20, 41)[np.argmax(v)]) <= 11.0
    True
    """
    as_shaping_filter(filt)
    h = as_altitudes(altitudes, min_size=2)
    state = as_flag(state, "state")
    rtol = as_scalar(rtol, "rtol", positive=True)
    P = _state_covariance(filt, h, rtol)
    return P if state else P[:, 0, 0]


def filter_covariance(filt: ShapingFilter, altitudes) -> np.ndarray:
    """Exact covariance C(h_i, h_j) of the filter output on an altitude grid.

    C(h1, h2) = e1^T Phi(h1, h2) P(h2) e1 for h1 >= h2 (report eq. (3), Appendix III), with
    P from the differential Lyapunov equation (`filter_variance`) and Phi from
    `step_transitions`, both by `scipy.integrate.solve_ivp`.

    Returns
    -------
    ndarray, shape (m, m)
        Symmetric covariance [(m/s)^2].

    See Also
    --------
    filter_variance : its diagonal alone, cheaper.

    Examples
    --------
    >>> h = np.linspace(0, 20, 81)
    >>> C = filter_covariance(truth_filter(), h)
    >>> bool(np.allclose(C, C.T))
    True
    """
    as_shaping_filter(filt)
    h = as_altitudes(altitudes, min_size=2)
    P = _state_covariance(filt, h)
    Phi, _ = step_transitions(filt, h)  # cheap: a second call for the same grid
    m = h.size
    C = np.zeros((m, m))
    X = P[:1, :, 0]                      # rows: Phi(h_i, h_j) P_j e1 for j <= i
    C[0, 0] = X[0, 0]
    for i in range(1, m):
        X = np.vstack([X @ Phi[i - 1].T, P[i, :, 0]])
        C[i, : i + 1] = X[:, 0]
    return np.tril(C) + np.tril(C, -1).T


def simulate_profiles(filt: ShapingFilter, altitudes, n, rng=None, *,
                      mean=None) -> np.ndarray:
    """Wind profiles ("soundings") from the filter driven by white noise starting at h = 0.

    Exact discretization on the grid: x_k+1 = Phi_k x_k + L_k xi_k with L_k L_k^T = Q_k
    (`step_transitions`), so the ensemble has the filter's covariance at the grid points
    whatever the spacing. A deterministic mean profile may be added (report Appendix I: the
    mean of the output obeys the equation driven by the mean input; here it is given directly).

    Parameters
    ----------
    filt : ShapingFilter
    altitudes : array_like
        Strictly increasing altitudes [km]; the first must be the filter's first knot.
    n : int
        Number of profiles (>= 1).
    rng : int or numpy.random.Generator, optional
        Passed to `numpy.random.default_rng`.
    mean : array_like, shape (m,), optional
        Mean wind [m/s] at the altitudes (e.g. `mean_wind_profile`); zero if omitted.

    Returns
    -------
    ndarray, shape (n, m)
        Winds [m/s], altitude along the last axis.

    See Also
    --------
    filter_covariance : the covariance this ensemble has (exactly, in expectation).

    Examples
    --------
    >>> y = simulate_profiles(truth_filter(), np.linspace(0, 20, 41), 5, rng=1)
    >>> y.shape
    (5, 41)
    """
    as_shaping_filter(filt)
    h = as_altitudes(altitudes, min_size=2)
    n = as_int(n, "n", low=1)
    if not np.isclose(h[0], filt.altitudes[0]):
        raise ValueError(f"altitudes must start at the filter's first knot "
                         f"{filt.altitudes[0]} km (the white noise starts there), got {h[0]}")
    rng = as_generator(rng)
    if mean is not None:
        mean = as_array(mean, "mean", ndim=1)
        if mean.shape != h.shape:
            raise ValueError(f"mean must have one value per altitude ({h.size}), got shape "
                             f"{mean.shape}")
    Phi, Q = step_transitions(filt, h)
    # Cholesky of each 2x2 Q_k, written out so that a nearly singular Q_k stays finite.
    l11 = np.sqrt(np.maximum(Q[:, 0, 0], 0.0))
    l21 = np.divide(Q[:, 1, 0], l11, out=np.zeros_like(l11), where=l11 > 0)
    l22 = np.sqrt(np.maximum(Q[:, 1, 1] - l21**2, 0.0))
    xi = rng.standard_normal((h.size - 1, 2, n))
    x = np.zeros((2, n))
    out = np.empty((n, h.size))
    out[:, 0] = 0.0
    for k in range(h.size - 1):
        x = np.einsum("ij,jk->ik", Phi[k], x)        # small: no BLAS threads
        x[0] += l11[k] * xi[k, 0]
        x[1] += l21[k] * xi[k, 0] + l22[k] * xi[k, 1]
        out[:, k + 1] = x[0]
    return out if mean is None else out + mean
