"""Identifying a wind shaping filter from an ensemble of soundings (NASA/Hayes report,
sections II.3 and III.2-III.3, Appendix III).

The model itself, the second-order filter in altitude and its exact statistics, is in
`flightlib.wind_models`; this module goes the other way, from data to the filter:

* `ensemble_statistics`: the sample mean, variance and covariance of the soundings
  (section II.3), and `smooth_covariance`, the two-way smoothing of that covariance;
* `synthesize_from_covariance`: method 1, the time-varying coefficients from the covariance
  and its derivatives (section III.2), and `synthesize_shaping_filter`, the whole chain from
  profiles to a `~flightlib.wind_models.ShapingFilter`;
* `appendix3_functions`, `appendix3_fit`, `orthonormal_fit`: method 2, the constant-
  coefficient equation fitted by the orthonormal pair phi1, phi2 of Appendix III.

Units are the report's, as in `flightlib.wind_models`: altitude in km, winds in m/s.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.integrate import solve_ivp
from scipy.interpolate import CubicSpline
from scipy.signal import savgol_filter

from ._validation import as_array, as_flag, as_int, as_scalar, as_uniform_grid
from .wind_models import ShapingFilter, as_altitudes, filter_variance, step_transitions

__all__ = [
    "EnsembleStatistics", "ensemble_statistics", "smooth_covariance",
    "synthesize_shaping_filter", "synthesize_from_covariance", "Synthesis",
    "appendix3_functions", "appendix3_fit", "orthonormal_fit",
]


@dataclass(frozen=True, eq=False)
class EnsembleStatistics:
    """Sample statistics of an ensemble of profiles (report section II.3 and III).

    Attributes
    ----------
    altitudes : ndarray, shape (m,)  [km]
    mean : ndarray, shape (m,)  [m/s]
    variance : ndarray, shape (m,)  [(m/s)^2]
    covariance : ndarray, shape (m, m)  [(m/s)^2]
    n : int
        Number of profiles.
    """

    altitudes: np.ndarray
    mean: np.ndarray
    variance: np.ndarray
    covariance: np.ndarray
    n: int


def _as_profiles(profiles, h, *, min_profiles=3):
    y = as_array(profiles, "profiles", ndim=2)
    if y.shape[-1] != h.size:
        raise ValueError(f"profiles must have one column per altitude ({h.size}), got shape "
                         f"{y.shape}")
    if y.shape[0] < min_profiles:
        raise ValueError(f"profiles must hold at least {min_profiles} soundings (rows), got "
                         f"{y.shape[0]}")
    return y


def ensemble_statistics(profiles, altitudes) -> EnsembleStatistics:
    """Mean, variance and covariance of an ensemble over altitude (report section II.3).

    V(h_i) = (1/n) sum_j V_j(h_i);  C(h_r, h_s) = (1/n) sum_j (V_j(h_r) - V(h_r))(V_j(h_s) -
    V(h_s)); sigma^2(h_i) = C(h_i, h_i). The report divides by n, and so does this function.

    Parameters
    ----------
    profiles : array_like, shape (n, m)
        Winds [m/s], one sounding per row, n >= 3.
    altitudes : array_like, shape (m,)
        Strictly increasing altitudes [km].

    Examples
    --------
    >>> s = ensemble_statistics([[0, 1, 2], [0, 3, 2], [0, 2, 5]], [0, 1, 2])
    >>> s.mean.tolist()
    [0.0, 2.0, 3.0]
    """
    h = as_altitudes(altitudes)
    y = _as_profiles(profiles, h)
    mean = y.mean(axis=0)
    d = y - mean
    C = d.T @ d / y.shape[0]
    return EnsembleStatistics(h, mean, np.diag(C).copy(), C, int(y.shape[0]))


# --------------------------------------------------------------------------------------------
# Method 1 of the report (section III.2, Appendix III): smoothing, regression, jump, b0.
# --------------------------------------------------------------------------------------------

def _odd(n: int) -> int:
    return n if n % 2 else n + 1


@lru_cache(maxsize=1024)
def _savgol_matrix(n: int, window: int, polyorder: int) -> np.ndarray:
    """The linear map of `scipy.signal.savgol_filter` (mode "interp") on n points."""
    return savgol_filter(np.eye(n), window, polyorder, axis=0, mode="interp")


def _smooth_segments(M, window, polyorder, axis_rows: bool):
    """Savitzky-Golay smoothing of the lower triangle of M, one segment per column
    (``axis_rows=False``: along h1 for fixed h2, i >= j) or per row (along h2, j <= i)."""
    m = M.shape[0]
    out = M.copy()
    for k in range(m):
        seg = M[k:, k] if not axis_rows else M[k, : k + 1]
        n = seg.size
        w = min(window, n if n % 2 else n - 1)
        if w <= polyorder + 1:
            continue
        sm = _savgol_matrix(n, w, polyorder) @ seg
        if not axis_rows:
            out[k:, k] = sm
        else:
            out[k, : k + 1] = sm
    return out


def smooth_covariance(covariance, altitudes, *, window_km: float = 1.0,
                      polyorder: int = 3) -> np.ndarray:
    """Two-way smoothing of a sample covariance, each side of the diagonal separately.

    The report (Appendix III, "Numerical procedures") smoothed C(h1, h2) first with h2 fixed
    and then with h1 fixed, separately for h1 > h2 and h1 < h2 because the derivatives of C
    are discontinuous across h1 = h2. Here each direction is a local cubic (Savitzky-Golay)
    fit over ``window_km`` that never crosses the diagonal; the upper triangle is the mirror.

    Parameters
    ----------
    covariance : array_like, shape (m, m)  [(m/s)^2]
    altitudes : array_like, shape (m,)
        Uniformly spaced altitudes [km].
    window_km : float
        Width of the local fits [km] (> 0).
    polyorder : int
        Degree of the local polynomials (1-5).

    Examples
    --------
    >>> from flightlib.wind_models import filter_covariance, truth_filter
    >>> h = np.linspace(0, 20, 81)
    >>> C = filter_covariance(truth_filter(), h)
    >>> bool(np.allclose(smooth_covariance(C, h), C, atol=0.05 * C.max()))
    True
    """
    h = as_uniform_grid(altitudes, "altitudes", min_size=3)
    C = _as_covariance(covariance, h)
    width = as_scalar(window_km, "window_km", positive=True)
    p = as_int(polyorder, "polyorder", low=1, high=5)
    window = _odd(max(int(round(width / (h[1] - h[0]))), p + 2))
    L = np.tril(C)
    L = _smooth_segments(L, window, p, axis_rows=False)
    L = _smooth_segments(L, window, p, axis_rows=True)
    return np.tril(L) + np.tril(L, -1).T


def _as_covariance(covariance, h):
    C = as_array(covariance, "covariance", ndim=2)
    if C.shape != (h.size, h.size):
        raise ValueError(f"covariance must be square with one row per altitude ({h.size}), "
                         f"got shape {C.shape}")
    if not np.allclose(C, C.T, rtol=1e-8, atol=1e-12 * np.abs(C).max()):
        raise ValueError("covariance must be symmetric")
    return C


# five-point central differences (error O(dh^4))
_D1 = np.array([1.0, -8.0, 0.0, 8.0, -1.0]) / 12.0
_D2 = np.array([-1.0, 16.0, -30.0, 16.0, -1.0]) / 12.0


def _row_derivatives(C, dh):
    """d/dh1 and d^2/dh1^2 of C(h1, h2) along the first index (NaN where the 5-point stencil
    would leave the grid)."""
    m = C.shape[0]
    D1 = np.full_like(C, np.nan)
    D2 = np.full_like(C, np.nan)
    stack = np.stack([C[k: m - 4 + k] for k in range(5)])
    D1[2: m - 2] = np.tensordot(_D1, stack, axes=1) / dh
    D2[2: m - 2] = np.tensordot(_D2, stack, axes=1) / dh**2
    return D1, D2


def _fill(values, valid):
    """Constant extrapolation of a curve from its valid points (the report's poor end points)."""
    v = np.asarray(values, dtype=float).copy()
    idx = np.flatnonzero(valid & np.isfinite(v))
    if idx.size == 0:
        raise ValueError("covariance has too few usable points for the regression; use a "
                         "longer altitude range or a finer grid")
    v[: idx[0]] = v[idx[0]]
    v[idx[-1] + 1:] = v[idx[-1]]
    inside = np.arange(idx[0], idx[-1] + 1)
    v[inside] = np.interp(inside, idx, v[idx])
    return v


def _lstsq2(X1, X2, Y, mask, min_points=4):
    """Per-row least squares Y ~ c1 X1 + c2 X2 over the masked points; returns c1, c2, ok."""
    w = mask & np.isfinite(X1) & np.isfinite(X2) & np.isfinite(Y)
    X1, X2, Y = (np.where(w, x, 0.0) for x in (X1, X2, Y))
    s11, s12, s22 = (X1 * X1).sum(1), (X1 * X2).sum(1), (X2 * X2).sum(1)
    r1, r2 = (X1 * Y).sum(1), (X2 * Y).sum(1)
    det = s11 * s22 - s12**2
    ok = (w.sum(1) >= min_points) & (np.abs(det) > 1e-14 * (s11 * s22 + 1e-300))
    safe = np.where(ok, det, 1.0)
    return (s22 * r1 - s12 * r2) / safe, (s11 * r2 - s12 * r1) / safe, ok


@dataclass(frozen=True, eq=False)
class Synthesis:
    """Result of method 1: the filter and the intermediate curves of the report's Figs. 8-13.

    Attributes
    ----------
    filter : ShapingFilter
        The synthesized filter (knots at the analysis altitudes).
    covariance : ndarray
        The (smoothed) covariance the regressions used [(m/s)^2].
    p11, p21, q : ndarray
        Regression estimates of P11 = sigma^2, P21 = dC/dh1 at h1 = h2+ and
        Q = P22 + b1 B2 (the slope on the other side of the diagonal minus b1^2 ...).
    b1_squared : ndarray
        The slope jump across the diagonal, b1^2 (Appendix III).
    valid : ndarray of bool
        Altitudes where every regression had enough points (elsewhere: extrapolated).
    clipped : ndarray of bool
        Altitudes where a1 or a0 was raised to its floor (``stable=True``).
    """

    filter: ShapingFilter
    covariance: np.ndarray
    p11: np.ndarray
    p21: np.ndarray
    q: np.ndarray
    b1_squared: np.ndarray
    valid: np.ndarray
    clipped: np.ndarray


def _window_transitions(filt, h, w):
    """T[i, d] = Phi(h_i+d, h_i) for d = 0..w (NaN beyond the grid)."""
    Phi, _ = step_transitions(filt, h)
    m = h.size
    T = np.full((m, w + 1, 2, 2), np.nan)
    T[:, 0] = np.eye(2)
    for d in range(1, w + 1):
        rows = np.arange(m - d)
        T[rows, d] = Phi[rows + d - 1] @ T[rows, d - 1]
    return T


def _regress_denominator(C, dh, w):
    """Step 1 of method 1: a1(h), a0(h) by least squares over h1 < h of the covariance
    equation d2C/dh2 = -a1 dC/dh - a0 C (D(p, h) C(h, h1) = 0 for h > h1, Appendix II).
    Returns a1, a0, the valid mask, and the row derivatives D1, D2 that step 2 reuses."""
    m = C.shape[0]
    D1, D2 = _row_derivatives(C, dh)
    i_idx, j_idx = np.indices((m, m))
    below = (j_idx <= i_idx - 2) & (j_idx >= i_idx - w) & (j_idx >= 1)
    a1, a0, ok = _lstsq2(-D1, -C, D2, below, min_points=max(4, w // 2))
    return a1, a0, ok, D1


def _regress_diagonal(C, D1, homogeneous, h, w):
    """Step 2 of method 1: with Phi(tau, h) of the homogeneous equation of step 1, the
    regressions C(tau, h) = P11 Phi11 + P21 Phi12 and dC(h, tau)/dh = (P21 + b1^2) Phi11 +
    Q Phi12 over h < tau < h + window give the slopes of C on both sides of the diagonal;
    their jump is b1^2 (Appendix III: dC/dh1|+ - dC/dh1|- = -b1^2).
    Returns p11, p21, the slope on the far side (P21 + b1^2), q and the valid masks."""
    m = h.size
    T = _window_transitions(homogeneous, h, w)
    d = np.arange(w + 1)
    cols = np.minimum(np.arange(m)[:, None] + d, m - 1)
    inside = (np.arange(m)[:, None] + d) <= m - 1
    Cup = np.where(inside, C[cols, np.arange(m)[:, None]], np.nan)  # C(h_i+d, h_i)
    p11, p21, ok_p = _lstsq2(T[..., 0, 0], T[..., 0, 1], Cup, inside)
    # dC(h, tau)/dh at h = h_i, tau = h_i+d (d >= 2 keeps the stencil below tau)
    Dlow = np.where(inside, D1[np.arange(m)[:, None], cols], np.nan)
    far_slope, q, ok_q = _lstsq2(T[..., 0, 0], T[..., 0, 1], Dlow, inside & (d >= 2))
    return p11, p21, far_slope, q, ok_p, ok_q


def _integrate_b2(h, a0, a1, p21, q, b1):
    """Step 3 of method 1: B2 = b0 - b1' - a1 b1 from the variance dynamics,
    P22' = -2 a0 P21 - 2 a1 P22 + B2^2 with B2 = (Q - P22)/b1, P22(0) = 0, by solve_ivp.
    On sampled data B2 is kept where the equation is stable (a1 + B2/b1 >= a1/10); exact
    data never reach that limit."""
    m = h.size
    curves = CubicSpline(h, np.stack([a0, a1, p21, q, b1], axis=-1))

    def b2_of(s, p22):
        a0s, a1s, p21s, qs, b1s = curves(s).tolist()
        return a0s, a1s, p21s, max((qs - p22) / b1s, -0.9 * a1s * b1s)

    def rhs(s, z):
        a0s, a1s, p21s, B2s = b2_of(s, z[0])
        return [-2 * a0s * p21s - 2 * a1s * z[0] + B2s**2]

    sol = solve_ivp(rhs, (h[0], h[-1]), [0.0], rtol=1e-8, atol=1e-8, t_eval=h)
    if not sol.success or sol.y.shape[1] != m:
        raise ArithmeticError(f"the b0 equation could not be integrated: {sol.message}")
    return np.array([b2_of(s, z)[3] for s, z in zip(h, sol.y[0], strict=True)])


def synthesize_from_covariance(covariance, altitudes, *, window_km: float = 3.0,
                               smooth_km: float | None = None, stable: bool = False,
                               iterate: bool = False, denominator=None) -> Synthesis:
    """The report's method 1 applied to a covariance matrix (section III.2, Appendix III).

    1. a1(h), a0(h): for each h, least squares over h1 < h of the covariance equation
       d2C/dh2 = -a1 dC/dh - a0 C (D(p, h) C(h, h1) = 0 for h > h1, Appendix II).
    2. With Phi(tau, h) of the homogeneous equation so found, the regressions
       C(tau, h) = P11 Phi11 + P21 Phi12 and dC(h, tau)/dh = (P21 + b1^2) Phi11 + Q Phi12 over
       h < tau < h + window give the slopes of C on both sides of the diagonal; their jump is
       b1^2 (Appendix III: dC/dh1|+ - dC/dh1|- = -b1^2).
    3. b0 from the variance dynamics: P22' = -2 a0 P21 - 2 a1 P22 + B2^2 with B2 = (Q - P22)/b1,
       P22(0) = 0, integrated by solve_ivp; b0 = B2 + b1' + a1 b1.

    Parameters
    ----------
    covariance : array_like, shape (m, m)
        Covariance on a uniform altitude grid starting where the white noise starts.
    altitudes : array_like, shape (m,)  [km]
    window_km : float
        Length of the regression windows [km].
    smooth_km : float, optional
        If given, smooth the coefficient curves along altitude over this width (sampled data).
    stable : bool
        Keep a1 and a0 above a tenth of their medians (sampled data; the points where this
        acted are flagged in ``Synthesis.clipped``). The report kept a1 < 0 below 6 km.
    iterate : bool
        Finish with the report's iteration on b0: Gauss-Newton on b0 so that the model
        variance (by the adjoint integral of g^2) fits the regression's P11.
    denominator : pair of float, optional
        Constants (a1 [1/km], a0 [1/km^2]), both positive, that replace step 1: the report's
        method 2, whose orthonormal-function fit (`orthonormal_fit`) gives a constant a1, a0,
        followed by the regressions of steps 2-3 for b1 and b0.

    Returns
    -------
    Synthesis

    See Also
    --------
    synthesize_shaping_filter : the same method on an ensemble of soundings (smoothing first).

    Examples
    --------
    >>> from flightlib.wind_models import filter_covariance, truth_filter
    >>> h = np.linspace(0, 20, 101)
    >>> s = synthesize_from_covariance(filter_covariance(truth_filter(), h), h)
    >>> c = truth_filter().coefficients(10.0)
    >>> bool(abs(s.filter.coefficients(10.0)["a1"] / c["a1"] - 1) < 1e-3)
    True
    """
    h = as_uniform_grid(altitudes, "altitudes", min_size=12)
    C = _as_covariance(covariance, h)
    L = as_scalar(window_km, "window_km", positive=True)
    stable, iterate = as_flag(stable, "stable"), as_flag(iterate, "iterate")
    m, dh = h.size, h[1] - h[0]
    w = max(int(round(L / dh)), 6)
    smooth = None if smooth_km is None else _odd(max(
        int(round(as_scalar(smooth_km, "smooth_km", positive=True) / dh)), 5))

    def smoothed(v, ok):
        v = _fill(v, ok)
        return v if smooth is None or smooth >= m else savgol_filter(v, smooth, 2, mode="interp")

    if denominator is not None:
        pair = as_array(denominator, "denominator", ndim=1)
        if pair.size != 2 or not np.all(pair > 0):
            raise ValueError(f"denominator must be a pair (a1, a0) of positive numbers, got "
                             f"{denominator!r}")
    a1, a0, ok_a, D1 = _regress_denominator(C, dh, w)
    a1, a0 = smoothed(a1, ok_a), smoothed(a0, ok_a)
    if denominator is not None:                 # method 2: the constant a1, a0 of its fit
        a1, a0 = np.full(m, float(pair[0])), np.full(m, float(pair[1]))
    clipped = np.zeros(m, dtype=bool)
    if stable:
        floor1, floor0 = 0.1 * abs(np.median(a1)), 0.1 * abs(np.median(a0))
        clipped = (a1 < floor1) | (a0 < floor0)
        a1, a0 = np.maximum(a1, floor1), np.maximum(a0, floor0)

    homogeneous = ShapingFilter(h, a0, a1, np.zeros(m), np.zeros(m))
    p11, p21, far_slope, q, ok_p, ok_q = _regress_diagonal(C, D1, homogeneous, h, w)
    valid = ok_a & ok_p & ok_q
    p11, p21 = smoothed(p11, ok_p), smoothed(p21, ok_p)
    far_slope, q = smoothed(far_slope, ok_q), smoothed(q, ok_q)
    b1_sq = far_slope - p21
    b1 = np.sqrt(np.maximum(b1_sq, 1e-6 * np.max(np.abs(b1_sq))))
    b1 = np.maximum(b1, 0.05 * np.median(b1))

    B2 = _integrate_b2(h, a0, a1, p21, q, b1)
    if iterate:
        B2 = _iterate_b2(homogeneous, h, b1, B2, p11)
    db1 = CubicSpline(h, b1)(h, 1)
    b0 = B2 + db1 + a1 * b1
    result = ShapingFilter(h, a0, a1, b0, b1)
    return Synthesis(result, C, p11, p21, q, b1_sq, valid, clipped)


def _full_transitions(filt, h):
    """T[i, j] = Phi(h_i, h_j) for j <= i (zero above the diagonal)."""
    Phi, _ = step_transitions(filt, h)
    m = h.size
    T = np.zeros((m, m, 2, 2))
    T[0, 0] = np.eye(2)
    for i in range(1, m):
        T[i, :i] = Phi[i - 1] @ T[i - 1, :i]
        T[i, i] = np.eye(2)
    return T


def _iterate_b2(homogeneous, h, b1, B2, target, *, n_knots=21, iterations=6, ridge=1e-3):
    """The report's last step: adjust b0 (through B2) so that the model variance fits the
    data variance, the variance being sigma^2(h) = int g(h, l)^2 dl with g from the adjoint
    (transition) of the homogeneous equation. Gauss-Newton on a hat-function correction."""
    m = h.size
    T = _full_transitions(homogeneous, h)
    tri = np.tril(np.ones((m, m)))
    weights = tri * np.diff(h)[0]
    weights[np.arange(m), np.arange(m)] *= 0.5
    weights[:, 0] *= 0.5
    weights[0, 0] = 0.0

    def variance(b2):
        g = (T[..., 0, 0] * b1 + T[..., 0, 1] * b2) * tri
        return (weights * g**2).sum(1), g

    exact0 = filter_variance(ShapingFilter(h, homogeneous.a0, homogeneous.a1,
                                           B2 + CubicSpline(h, b1)(h, 1)
                                           + homogeneous.a1 * b1, b1), h)
    quad0, _ = variance(B2)
    goal = quad0 + (target - exact0)          # removes the quadrature's own error
    knots = np.linspace(h[0], h[-1], n_knots)
    S = np.stack([np.interp(h, knots, np.eye(n_knots)[k]) for k in range(n_knots)], axis=1)
    scale = np.maximum(np.abs(goal), 1e-3 * np.abs(goal).max())
    c = np.zeros(n_knots)
    for _ in range(iterations):
        var, g = variance(B2 + S @ c)
        J = (2 * weights * g * T[..., 0, 1] * tri) @ S / scale[:, None]
        r = (var - goal) / scale
        lhs = J.T @ J + ridge * np.eye(n_knots)
        c = c - np.linalg.solve(lhs, J.T @ r + ridge * c)
    return B2 + S @ c


def synthesize_shaping_filter(profiles, altitudes, *, smooth_window_km: float = 1.5,
                              window_km: float = 5.0, smooth_km: float = 3.0,
                              iterate: bool = True) -> Synthesis:
    """Method 1 of the report on an ensemble of soundings (section III).

    Sample covariance (`ensemble_statistics`), two-way smoothing (`smooth_covariance`), then
    `synthesize_from_covariance` with smoothing of the coefficient curves, a floor on a1 and
    a0 (``stable=True``) and the final iteration on b0.

    Parameters
    ----------
    profiles : array_like, shape (n, m)
        Winds [m/s], n >= 3 soundings on a uniform grid starting where the noise starts.
    altitudes : array_like, shape (m,)  [km]
    smooth_window_km, window_km, smooth_km : float
        Widths [km] of the covariance smoothing, the regression windows and the smoothing of
        the coefficient curves.
    iterate : bool
        Finish with the iteration on b0 that fits the variance (default True).

    See Also
    --------
    synthesize_from_covariance : the method on a given covariance (no smoothing).

    Examples
    --------
    >>> from flightlib.wind_models import simulate_profiles, truth_filter
    >>> h = np.linspace(0, 20, 101)
    >>> y = simulate_profiles(truth_filter(), h, 200, rng=7)
    >>> s = synthesize_shaping_filter(y, h)
    >>> s.filter.a1.shape
    (101,)
    """
    h = as_uniform_grid(altitudes, "altitudes", min_size=12)
    smooth_window_km = as_scalar(smooth_window_km, "smooth_window_km", positive=True)
    smooth_km = as_scalar(smooth_km, "smooth_km", positive=True)
    stats = ensemble_statistics(profiles, h)
    C = smooth_covariance(stats.covariance, h, window_km=smooth_window_km)
    return synthesize_from_covariance(C, h, window_km=window_km, smooth_km=smooth_km,
                                      stable=True, iterate=iterate)


# --------------------------------------------------------------------------------------------
# Appendix III as printed (method 2, the orthonormal-function fit)
# --------------------------------------------------------------------------------------------

#: Appendix III table "values for phi1, phi2 which give best fit to R(h, tau)", t in metres.
APPENDIX3_T = np.arange(1000.0, 20001.0, 1000.0)
APPENDIX3_PHI1 = np.array([.160, .310, .443, .558, .652, .724, .773, .798, .802, .783, .742,
                           .685, .611, .523, .427, .323, .214, .106, .0, -.102])
APPENDIX3_PHI2 = np.array([.95, .88, .79, .68, .56, .43, .29, .15, .01, -.11, -.24, -.35,
                           -.44, -.52, -.58, -.62, -.64, -.64, -.63, -.60])


def appendix3_functions(t, *, base: float = np.e, rate: float = 0.2, period: float = 19000.0,
                        bracket: float | None = None):
    """The report's Appendix III functions, t in metres:

    phi1 = base^(-rate t/period) sin(pi t/period),
    phi2 = base^(-rate t/period) [cos(pi t/period) - bracket sin(pi t/period)],

    with bracket = rate/pi unless given (the value that makes the pair orthogonal for base e).
    As printed, base = e and rate = 0.2. Returns (phi1, phi2). A free ``bracket`` lets the
    printed phi2 column be fitted with its two constants apart.

    See Also
    --------
    orthonormal_fit : the same pair with alpha, beta fitted to a covariance.

    Examples
    --------
    >>> p1, p2 = appendix3_functions(np.array([0.0, 9500.0]))
    >>> np.round(p2, 4).tolist()            # cos 0 = 1; at a half period -(0.2/pi) e^-0.1
    [1.0, -0.0576]
    """
    tt = as_array(t, "t", ndim=(0, 1))
    base = as_scalar(base, "base", positive=True)
    rate = as_scalar(rate, "rate")
    period = as_scalar(period, "period", positive=True)
    bracket = rate / np.pi if bracket is None else as_scalar(bracket, "bracket")
    decay = base ** (-rate * tt / period)
    x = np.pi * tt / period
    return decay * np.sin(x), decay * (np.cos(x) - bracket * np.sin(x))


def appendix3_fit() -> dict:
    """Checks on the printed Appendix III constants (chapter 6 prints and records them).

    Returns a dict with: inner product and norms of phi1, phi2 on [0, 19000 m] (base e);
    alpha, beta [1/km] of y'' + 2 alpha y' + (alpha^2 + beta^2) y = 0 that both solve, and the
    implied a1 = 2 alpha [1/km] and a0 = alpha^2 + beta^2 [1/km^2] against the printed .021
    and .00684; (pi/38)^2; the largest misfit of the table against base e and base 10; and the
    decay constant (in place of 0.2) that fits the table best (0.2 ln 10 = 0.4605 if base 10).
    """
    from scipy.integrate import quad
    from scipy.optimize import minimize_scalar

    def inner(f, g):
        return quad(lambda t: f(t) * g(t), 0.0, 19000.0, limit=200)[0]

    p1 = lambda t: appendix3_functions(t)[0]  # noqa: E731
    p2 = lambda t: appendix3_functions(t)[1]  # noqa: E731
    alpha, beta = 0.2 / 19.0, np.pi / 19.0          # per km
    misfit = {}
    for name, base in (("e", np.e), ("10", 10.0)):
        f1, f2 = appendix3_functions(APPENDIX3_T, base=base)
        misfit[name] = (float(np.max(np.abs(f1 - APPENDIX3_PHI1))),
                        float(np.max(np.abs(f2 - APPENDIX3_PHI2))))

    def cost(r):
        f1, _ = appendix3_functions(APPENDIX3_T, rate=r)
        return float(np.sum((f1 - APPENDIX3_PHI1) ** 2))

    best = minimize_scalar(cost, bounds=(0.0, 1.0), method="bounded").x
    return {"inner": inner(p1, p2), "norm1": inner(p1, p1), "norm2": inner(p2, p2),
            "alpha": alpha, "beta": beta, "a1": 2 * alpha, "a0": alpha**2 + beta**2,
            "a1_printed": 0.021, "a0_printed": 0.00684, "a0_half_frequency": (np.pi / 38) ** 2,
            "misfit_e": misfit["e"], "misfit_10": misfit["10"], "best_rate": float(best)}


def orthonormal_fit(covariance, altitudes, *, h_range=(4.0, 14.0), step_km: float = 0.5):
    """The report's method 2 (Appendix III): the constant-coefficient equation that best fits
    the covariance, by expanding C(h, tau) = psi1(tau) phi1(h) + psi2(tau) phi2(h) for h > tau
    with phi1 = exp(-alpha h) sin(beta h), phi2 = exp(-alpha h)[cos(beta h) -
    (alpha/beta) sin(beta h)] (the report's orthogonal pair) and choosing alpha, beta [1/km]
    that minimize the misfit over ``h_range``; then a1 = 2 alpha, a0 = alpha^2 + beta^2.

    Returns
    -------
    dict
        alpha, beta [1/km], a1 [1/km], a0 [1/km^2], and the misfit relative to the covariance:
        ``rms`` (root mean square over the fitted points) and ``typical`` (median |error| /
        |C| where |C| exceeds a tenth of its largest value).

    See Also
    --------
    appendix3_functions : the report's printed pair.
    """
    from scipy.optimize import minimize

    h = as_uniform_grid(altitudes, "altitudes", min_size=12)
    C = _as_covariance(covariance, h)
    bounds = as_array(h_range, "h_range", ndim=1)
    if bounds.size != 2:
        raise ValueError(f"h_range must be a pair (low, high) [km], got {h_range!r}")
    lo, hi = (float(v) for v in bounds)
    if not lo < hi:
        raise ValueError(f"h_range must be increasing, got {h_range}")
    stride = max(int(round(as_scalar(step_km, "step_km", positive=True) / (h[1] - h[0]))), 1)
    sel = np.flatnonzero((h >= lo) & (h <= hi))
    taus = sel[::stride][:-1]

    def fit(params):
        alpha, beta = params
        e = np.exp(-alpha * h)
        basis = np.stack([e * np.sin(beta * h),
                          e * (np.cos(beta * h) - alpha / beta * np.sin(beta * h))], axis=1)
        errs, vals = [], []
        for j in taus:
            rows = sel[sel > j]
            coef, *_ = np.linalg.lstsq(basis[rows], C[rows, j], rcond=None)
            errs.append(basis[rows] @ coef - C[rows, j])
            vals.append(C[rows, j])
        return np.concatenate(errs), np.concatenate(vals)

    def cost(p):
        if p[1] <= 1e-3 or p[0] < 0:
            return 1e30
        err, val = fit(p)
        return float(np.sum(err**2) / np.sum(val**2))

    best = min((minimize(cost, x0, method="Nelder-Mead",
                         options={"xatol": 1e-6, "fatol": 1e-12, "maxiter": 2000})
                for x0 in ([0.3, 0.3], [0.5, 0.8], [0.1, 0.2])), key=lambda r: r.fun)
    alpha, beta = best.x
    err, val = fit(best.x)
    big = np.abs(val) > 0.1 * np.abs(val).max()
    return {"alpha": float(alpha), "beta": float(beta), "a1": float(2 * alpha),
            "a0": float(alpha**2 + beta**2), "rms": float(np.sqrt(best.fun)),
            "typical": float(np.median(np.abs(err[big] / val[big])))}
