"""Frozen transfer functions and Zadeh's system function of the wind model (NASA/Hayes report
section IV).

For a filter with altitude-varying coefficients the frozen transfer function H_f(j omega; h*)
freezes the coefficients at h*; the system function H(j omega, h) is the transform of the
weighting function W(h, tau) over the age h - tau (Zadeh), and obeys a differential equation in
h (eqs. (26)-(29)). Altitude is in km and the spatial frequency ``omega`` in rad/km, as in the
report (its Table 1 uses omega = 0.1 and 0.01); the Euler example is in s and rad/s.

Also here: the Green's function from the Wronskian of two homogeneous solutions (section IV.4,
eq. (22)); and, for a state-space system with time-varying coefficients in time
(`flightlib.adjoint.TimeVaryingSystem`, e.g. the wind-vehicle system), the system functions of
its states (eq. (35)), the combined system function of a cascade by eq. (18) with the terms of
Zadeh's product rule (17), and the moment that bounds the rule's Taylor remainder.
"""

from __future__ import annotations

from dataclasses import dataclass
from math import factorial

import numpy as np
from scipy.integrate import solve_ivp

from ._validation import as_array, as_choice, as_flag, as_increasing, as_int, as_scalar
from .adjoint import TimeVaryingSystem, adjoint_weighting_function
from .wind_models import ShapingFilter, as_altitudes, as_shaping_filter

__all__ = [
    "frozen_transfer_function", "frozen_spectrum", "frozen_variance", "system_function",
    "slowly_varying_system_function",
    "euler_system_function", "euler_system_function_numeric", "table1", "table1_inverse",
    "wronskian_green_function", "WronskianGreenFunction", "state_system_function",
    "StateSystemFunction", "taylor_remainder_moment",
]


def _omega(omega):
    return np.atleast_1d(as_array(omega, "omega", ndim=(0, 1), nonnegative=True))


def frozen_transfer_function(filt: ShapingFilter, omega, h) -> np.ndarray:
    """Frozen-altitude transfer function H_f(j omega; h*) (report section IV.1, eq. (30)).

    H_f = (b1(h*) j omega + b0(h*)) / ((j omega)^2 + a1(h*) j omega + a0(h*)).

    Parameters
    ----------
    filt : ShapingFilter
    omega : array_like
        Spatial frequency [rad/km], >= 0.
    h : float or array_like
        Frozen altitude(s) h* [km].

    Returns
    -------
    ndarray, complex, shape (len(omega),) or (len(h), len(omega))
        [(m/s) km^1/2 per unit noise]; frequency along the last axis.

    See Also
    --------
    system_function : Zadeh's system function, which the frozen one approximates.

    Examples
    --------
    >>> from flightlib.wind_models import truth_filter
    >>> f = truth_filter()
    >>> c = f.coefficients(8.0)
    >>> bool(np.isclose(frozen_transfer_function(f, 0.0, 8.0)[0], c["b0"] / c["a0"]))
    True
    """
    as_shaping_filter(filt)
    w = _omega(omega)
    hh = as_array(h, "h", ndim=(0, 1))
    c = filt.coefficients(hh[..., None])
    s = 1j * w
    return (c["b1"] * s + c["b0"]) / (s**2 + c["a1"] * s + c["a0"])


def frozen_spectrum(filt: ShapingFilter, omega, h) -> np.ndarray:
    """Frozen output spectrum for unit white-noise input (report section IV.1, Fig. 15).

    The report's G_y = |H_f|^2 G_x with G_x = 1 for R_x = delta. Returned in Etkin's
    convention, two-sided in omega with mean square = int_-inf^inf Phi d omega, which for
    R_x = delta means Phi = |H_f|^2 / (2 pi) [(m/s)^2 per rad/km].
    """
    return np.abs(frozen_transfer_function(filt, omega, h)) ** 2 / (2 * np.pi)


def frozen_variance(filt: ShapingFilter, h) -> np.ndarray:
    """Stationary variance of the frozen filter, (b0^2/a0 + b1^2)/(2 a1) [(m/s)^2];
    NaN where the frozen filter is unstable (a1 <= 0 or a0 <= 0, Routh, eq. (38)).

    See Also
    --------
    flightlib.wind_models.filter_variance : the true (nonstationary) variance.
    """
    as_shaping_filter(filt)
    c = filt.coefficients(as_array(h, "h", ndim=(0, 1)))
    with np.errstate(divide="ignore", invalid="ignore"):
        v = (c["b0"] ** 2 / c["a0"] + c["b1"] ** 2) / (2 * c["a1"])
    return np.where((c["a1"] > 0) & (c["a0"] > 0), v, np.nan)


def system_function(filt: ShapingFilter, omega, altitudes, *, initial: str = "causal",
                    rtol: float = 1e-9) -> np.ndarray:
    """Zadeh's system function H(j omega, h) of the filter from its differential equation.

    Solves the report's eqs. (28)-(29), the real and imaginary parts of eq. (27)
    H'' + (a1 + 2 j omega) H' + (a0 + j omega a1 - omega^2) H = b0 + j omega b1,
    for all frequencies in one `scipy.integrate.solve_ivp` run. H is the transform (5)/(7),
    H(j omega, h) = int W(h, tau) exp(-j omega (h - tau)) d tau.

    Parameters
    ----------
    filt : ShapingFilter
    omega : array_like
        Frequencies [rad/km], >= 0.
    altitudes : array_like
        Increasing altitudes [km]; the integration starts at the first.
    initial : {"causal", "frozen"}
        "causal": the filter input starts at altitudes[0], so H = 0, H' = b1 there (the lower
        limit of (5) is the start altitude). "frozen": H = H_f, H' = 0 at altitudes[0], the
        report's choice for its analog runs (started from the frozen function at 2 km).

    Returns
    -------
    ndarray, complex, shape (len(omega), len(altitudes))
        Altitude along the last axis.

    See Also
    --------
    frozen_transfer_function : the coefficients frozen at one altitude.

    Examples
    --------
    >>> from flightlib.wind_models import truth_filter
    >>> f = truth_filter()
    >>> H = system_function(f, [0.1, 1.0], np.linspace(0, 20, 41))
    >>> H.shape
    (2, 41)
    """
    as_shaping_filter(filt)
    w = _omega(omega)
    h = as_altitudes(altitudes, min_size=2)
    initial = as_choice(initial, "initial", ("causal", "frozen"))
    rtol = as_scalar(rtol, "rtol", positive=True)
    k = w.size
    two_w, w2 = 2 * w, w**2

    def rhs(s, z):
        c = filt.coefficients(s, check=False)
        a1 = c["a1"]
        a0w, a1w = c["a0"] - w2, a1 * w
        Hr, dHr, Hi, dHi = z.reshape(4, k)
        ddHr = c["b0"] - a1 * dHr + two_w * dHi - a0w * Hr + a1w * Hi
        ddHi = w * c["b1"] - a1 * dHi - two_w * dHr - a0w * Hi - a1w * Hr
        return np.concatenate([dHr, ddHr, dHi, ddHi])

    if initial == "causal":
        z0 = np.concatenate([np.zeros(k), np.full(k, float(filt.coefficients(h[0])["b1"])),
                             np.zeros(2 * k)])
    else:
        Hf = frozen_transfer_function(filt, w, h[0])
        z0 = np.concatenate([Hf.real, np.zeros(k), Hf.imag, np.zeros(k)])
    sol = solve_ivp(rhs, (h[0], h[-1]), z0, method="DOP853", rtol=rtol,
                    atol=rtol * 1e-3, t_eval=h)
    Hr, _, Hi, _ = sol.y.reshape(4, k, h.size)
    return Hr + 1j * Hi


def slowly_varying_system_function(filt: ShapingFilter, omega, altitudes, *,
                                   n_corrections: int = 3) -> np.ndarray:
    """Zadeh's system function by the slowly-varying recurrence (report eqs. (31)-(34)).

    Written as A(j omega, h) H + (a1 + 2 j omega) H' + H'' = B(j omega, h), with
    A = (j omega)^2 + a1 j omega + a0 and B = b1 j omega + b0, eq. (27) solved for H gives
    eq. (31); starting from the frozen function H_0 = B/A (eq. (30)),

        H_(k+1) = H_f - [(a1 + 2 j omega) H_k' + H_k''] / A,

    eqs. (32)-(34). The altitude derivatives of H_k are those of a cubic spline through H_k on
    ``altitudes``. The report restricts it to slowly varying coefficients: it is an
    asymptotic series in the rate of change of the coefficients over the filter's memory and
    a wavelength, good at high frequency, where H tends to H_f.

    Parameters
    ----------
    filt : ShapingFilter
    omega : array_like
        Frequencies [rad/km], >= 0.
    altitudes : array_like
        Increasing altitudes [km], fine enough for the splines' second derivatives.
    n_corrections : int
        Number of steps of the recurrence (>= 0).

    Returns
    -------
    ndarray, complex, shape (n_corrections + 1, len(omega), len(altitudes))
        H_0 (frozen), H_1, ... [(m/s) km^1/2 per unit noise].

    See Also
    --------
    system_function : the same from its differential equation (exact for any variation).
    frozen_transfer_function : H_0.

    Examples
    --------
    With constant coefficients every step returns the frozen function:

    >>> k = np.linspace(0.0, 10.0, 5)
    >>> f = ShapingFilter(k, np.full(5, 0.5), np.full(5, 1.0), np.full(5, 2.0), np.ones(5))
    >>> H = slowly_varying_system_function(f, [0.5], np.linspace(0, 10, 21), n_corrections=2)
    >>> bool(np.allclose(H[2], H[0], rtol=1e-12))
    True
    """
    from scipy.interpolate import CubicSpline

    as_shaping_filter(filt)
    w = _omega(omega)
    h = as_altitudes(altitudes, min_size=4)
    n_corrections = as_int(n_corrections, "n_corrections", low=0)
    c = filt.coefficients(h)
    s = 1j * w[:, None]
    A = s**2 + c["a1"] * s + c["a0"]
    H = [(c["b1"] * s + c["b0"]) / A]
    for _ in range(n_corrections):
        spline = CubicSpline(h, H[-1], axis=-1)
        H.append(H[0] - ((2 * s + c["a1"]) * spline(h, 1) + spline(h, 2)) / A)
    return np.stack(H)


def euler_system_function(omega, t, a: float = 1.0, *, causal: bool = True) -> np.ndarray:
    """System function of the first-order Euler equation dY/dt + (a/t) Y = X (report IV.5).

    W(t, tau) = (tau/t)^a u(t - tau) (eq. (23)). With the input starting at tau = 0,
    H(j omega, t) = t 1F1(1; a + 2; -j omega t)/(a + 1); for a = 1 this is
    1/(j omega) - (1 - exp(-j omega t))/(t (j omega)^2). ``causal=False`` returns the report's
    eq. (24) (a = 1 only), H = 1/(j omega) - 1/(t (j omega)^2), which drops the
    exp(-j omega t) start-up term: two constant poles at omega = 0.

    Parameters
    ----------
    omega : array_like
        Frequency [rad/s], > 0.
    t : float
        Time [s], > 0.
    a : float
        Coefficient (> 0).

    See Also
    --------
    euler_system_function_numeric : the same from its differential equation.

    Examples
    --------
    >>> H = euler_system_function([2.0], 3.0)
    >>> bool(np.isclose(H[0], 1/(2j) - (1 - np.exp(-6j))/(3 * (2j)**2)))
    True
    """
    from scipy.special import hyp1f1

    w = _omega(omega)
    if np.any(w == 0):
        raise ValueError("omega must be positive for the Euler system function")
    t = as_scalar(t, "t", positive=True)
    a = as_scalar(a, "a", positive=True)
    causal = as_flag(causal, "causal")
    s = 1j * w
    if not causal:
        if a != 1.0:
            raise ValueError(f"the report's eq. (24) is for a = 1, got a = {a}")
        return 1 / s - 1 / (t * s**2)
    if a == 1.0:
        return 1 / s - (1 - np.exp(-s * t)) / (t * s**2)
    return t * hyp1f1(1.0, a + 2.0, -s * t) / (a + 1.0)


def euler_system_function_numeric(omega, t, a: float = 1.0, *, rtol: float = 1e-10):
    """The same system function from its differential equation (report eq. (26)):
    dH/dt + (j omega + a/t) H = 1, started from the series H = t/(a + 1) near t = 0.

    See Also
    --------
    euler_system_function : the closed form.
    """
    w = _omega(omega)
    t_end = as_scalar(t, "t", positive=True)
    a = as_scalar(a, "a", positive=True)
    rtol = as_scalar(rtol, "rtol", positive=True)
    t0 = 1e-6 * t_end
    k = w.size

    def rhs(s, z):
        H = z[:k] + 1j * z[k:]
        d = 1.0 - (1j * w + a / s) * H
        return np.concatenate([d.real, d.imag])

    H0 = t0 / (a + 1) - 1j * w * t0**2 / ((a + 1) * (a + 2))
    z0 = np.concatenate([np.full(k, H0.real) if np.ndim(H0) == 0 else H0.real,
                         H0.imag * np.ones(k)])
    sol = solve_ivp(rhs, (t0, t_end), z0, method="DOP853", rtol=rtol, atol=rtol * 1e-3)
    z = sol.y[:, -1]
    return z[:k] + 1j * z[k:]


def table1() -> dict:
    """Table 1 of the report, frozen system functions, computer vs calculated (OCR; row
    alignment inferred, NaN where the table has a dash). Keys: t [km], and complex arrays
    calc_0.1, comp_0.1, calc_0.01, comp_0.01 (omega in rad/km)."""
    nan = np.nan
    return {
        "t": np.array([0, 2, 3, 4, 5, 6, 7, 8, 9, 10.0]),
        "calc_0.1": np.array([0.118 - 0.3267j, 0.137 - 0.202j, 0.135 - 0.154j, 0.123 - 0.079j,
                              0.062 - 0.0023j, 0.0285 + 0.00635j, 0.0284 + 0.00565j,
                              0.0285 + 0.0066j, 0.0115 + 0.01j, -0.185 + 0.0147j]),
        "comp_0.1": np.array([nan, 0.168 - 0.214j, 0.122 - 0.172j, nan, 0.058 - 0.0015j,
                              0.029 + 0.0063j, 0.0265 + 0.0055j, nan, 0.0126 + 0.0112j, nan]),
        "calc_0.01": np.array([1.63 - 1.105j, 0.127 - 0.00319j, 0.103 - 0.0019j,
                               0.072 - 0.00057j, 0.036 + 0.00055j, 0.019 - 0.0008j,
                               0.0205 + 0.00052j, 0.022 + 0.00055j, 0.0076 + 0.0007j,
                               0.0125 + 0.001j]),
        "comp_0.01": np.array([nan, 0.127 - 0.001j, nan, 0.071 + 0.0j, 0.036 + 0.0005j,
                               0.021 + 0.0j, nan, 0.022 + 0.0008j, nan, nan]),
    }


def table1_inverse(H1, H2, omega1: float = 0.1, omega2: float = 0.01) -> dict:
    """Coefficients (a0, a1, b0, b1) of a frozen filter through two frozen values.

    H (s^2 + a1 s + a0) = b1 s + b0 at s = j omega1 and j omega2 gives four real linear
    equations: a0 H + a1 s H - b0 - b1 s = -s^2 H.

    Examples
    --------
    >>> H = lambda s: (s + 2) / (s**2 + 0.5 * s + 3)
    >>> c = table1_inverse(H(0.1j), H(0.01j))
    >>> [round(float(c[k]), 6) for k in ("a0", "a1", "b0", "b1")]
    [3.0, 0.5, 2.0, 1.0]
    """
    H1, H2 = (np.asarray(as_array(x, n, ndim=(0, 1), complex_ok=True), dtype=complex)
              for x, n in ((H1, "H1"), (H2, "H2")))
    if H1.shape != H2.shape:
        raise ValueError(f"H1 and H2 must have the same shape, got {H1.shape} and {H2.shape}")
    w1 = as_scalar(omega1, "omega1", positive=True)
    w2 = as_scalar(omega2, "omega2", positive=True)
    if w1 == w2:
        raise ValueError(f"omega1 and omega2 must differ (two frequencies fix four "
                         f"coefficients), got {w1} twice")
    out = np.empty(H1.shape + (4,))
    for idx in np.ndindex(H1.shape):
        rows, rhs = [], []
        for H, w in ((H1[idx], w1), (H2[idx], w2)):
            s = 1j * w
            eq = np.array([H, s * H, -1.0, -s])
            r = -(s**2) * H
            rows += [eq.real, eq.imag]
            rhs += [r.real, r.imag]
        out[idx] = np.linalg.solve(np.array(rows), np.array(rhs))
    return {k: out[..., i] for i, k in enumerate(("a0", "a1", "b0", "b1"))}


# --------------------------------------------------------------------------------------
# Green's function from the Wronskian (report section IV.4)
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class WronskianGreenFunction:
    """Result of `wronskian_green_function`.

    Attributes
    ----------
    green : ndarray
        G(h, tau) at the requested altitudes h [km]: y per unit step of y' (y per km) at tau;
        zero for h < tau (one-sided).
    wronskian : float
        W(tau) = phi1 phi2' - phi2 phi1' [-] (phi1 is dimensionless, phi2 in km), 1 at the
        first knot.
    n_steps : int
        Steps the integrator took for phi1, phi2 (its local error is bounded by rtol per step).
    """

    green: np.ndarray
    wronskian: float
    n_steps: int


def wronskian_green_function(filt: ShapingFilter, tau, h, *, rtol: float = 1e-11,
                             atol: float = 1e-14) -> WronskianGreenFunction:
    """The one-sided Green's function of y'' + a1(h) y' + a0(h) y from two homogeneous solutions
    and their Wronskian (report section IV.4, eqs. (19)-(22)).

    phi1 (phi1 = 1, phi1' = 0 at the filter's first knot) and phi2 (0, 1) are integrated once
    over the filter's altitude range by `scipy.integrate.solve_ivp` (DOP853); then
    W(tau) = phi1(tau) phi2'(tau) - phi2(tau) phi1'(tau) and, eq. (22),
    G(h, tau) = [phi1(tau) phi2(h) - phi2(tau) phi1(h)] / W(tau) for h >= tau, 0 below: the
    response of y to a unit step of y' at tau. (The weighting function of the full filter,
    with its input operator b1 p + b0, follows from the state form's input column.)

    Parameters
    ----------
    filt : ShapingFilter
        Its a0, a1 define the homogeneous equation (b0, b1 are not used).
    tau : float
        Altitude of the unit impulse [km], inside the filter's range.
    h : array_like
        Altitudes [km] inside the filter's range.
    rtol, atol : float
        The integrator's tolerances.

    Returns
    -------
    WronskianGreenFunction

    See Also
    --------
    flightlib.wind_models.step_transitions : the transition matrix, whose element Phi12(h, tau)
        is the same Green's function by another route.

    Examples
    --------
    >>> k = np.linspace(0.0, 10.0, 5)
    >>> f = ShapingFilter(k, np.full(5, 1.0), np.zeros(5), np.zeros(5), np.ones(5))
    >>> r = wronskian_green_function(f, 1.0, [1.0, 1.0 + np.pi / 2])   # y'' + y: sin(h - tau)
    >>> np.round(r.green, 9).tolist(), round(r.wronskian, 9)
    ([0.0, 1.0], 1.0)
    """
    as_shaping_filter(filt)
    lo, hi = float(filt.altitudes[0]), float(filt.altitudes[-1])
    tau = as_scalar(tau, "tau", low=lo, high=hi)
    hh = np.atleast_1d(as_array(h, "h", ndim=(0, 1)))
    if np.any(hh < lo) or np.any(hh > hi):
        raise ValueError(f"h must lie in the filter's altitude range [{lo}, {hi}] km, got "
                         f"{hh.min()} to {hh.max()}")
    rtol = as_scalar(rtol, "rtol", positive=True)
    atol = as_scalar(atol, "atol", positive=True)

    def homogeneous(s, z):                      # phi1 and phi2 with their slopes
        c = filt.coefficients(s, check=False)
        return [z[1], -c["a1"] * z[1] - c["a0"] * z[0], z[3], -c["a1"] * z[3] - c["a0"] * z[2]]

    sol = solve_ivp(homogeneous, (lo, hi), [1.0, 0.0, 0.0, 1.0], method="DOP853", rtol=rtol,
                    atol=atol, dense_output=True)
    p1, dp1, p2, dp2 = sol.sol(tau)
    wronskian = p1 * dp2 - p2 * dp1
    phi = sol.sol(hh)
    green = np.where(hh >= tau, (p1 * phi[2] - p2 * phi[0]) / wronskian, 0.0)
    return WronskianGreenFunction(green, float(wronskian), int(sol.t.size))


# --------------------------------------------------------------------------------------
# System functions of a state-space system with time-varying coefficients (section IV.3, IV.8)
# --------------------------------------------------------------------------------------
def _as_system(system):
    if not isinstance(system, TimeVaryingSystem):
        raise TypeError(f"system must be a flightlib.adjoint.TimeVaryingSystem, got "
                        f"{type(system).__name__}")
    return system


def _cascade_parts(system, split: int, t) -> tuple:
    """A, B, c at t and the driven system's A_s, input column b_s and output parts."""
    A, B, c = (np.asarray(f(t), dtype=float) for f in (system.A, system.B, system.c))
    return A, B, c, A[split:, split:], A[split:, 0], c[split:], c[0]


def _resolvent_powers(M, b, s, count: int) -> np.ndarray:
    """(s I - M)^-(n+1) b for n = 0 .. count-1 and every s: shape (count, len(b), len(s))."""
    n = M.shape[0]
    out = np.empty((count, n, s.size), dtype=complex)
    for j, sj in enumerate(s):
        R = sj * np.eye(n) - M
        v = b.astype(complex)
        for q in range(count):
            v = np.linalg.solve(R, v)
            out[q, :, j] = v
    return out


@dataclass(frozen=True, eq=False)
class StateSystemFunction:
    """Result of `state_system_function`: H_x(j omega, t) and the rest at any t in [t0, t_end].

    Attributes
    ----------
    system : flightlib.adjoint.TimeVaryingSystem
    omega : ndarray
        Frequencies [rad/s] (the units of the system's time).
    t_end : float
        End of the integration [s].
    split : int or None
        Number of filter states of a cascade (None: none).
    n_derivatives : int
        Highest s-derivative of the driven system's system function carried.
    n_steps : int
        Steps the integrator took (its local error is bounded by rtol per step).
    solution : OdeSolution or ndarray
        The dense solution, or (``dense=False``) the state at t_end only.
    """

    system: TimeVaryingSystem
    omega: np.ndarray
    t_end: float
    split: int | None
    n_derivatives: int
    n_steps: int
    solution: object

    def _time(self, t) -> float:
        return as_scalar(t, "t", low=self.system.t0, high=self.t_end)

    def _rows(self, t) -> np.ndarray:
        if callable(self.solution):
            z = self.solution(t)
        elif t == self.t_end:
            z = self.solution
        else:
            raise ValueError(f"t must be t_end = {self.t_end} s: this solution was computed "
                             f"with dense=False, got {t}")
        m = z.size // 2
        return (z[:m] + 1j * z[m:]).reshape(-1, self.omega.size)

    def states(self, t) -> np.ndarray:
        """H_x(j omega, t), shape (n_states, len(omega)): the system function of every state."""
        return self._rows(self._time(t))[: self.system.n_states]

    def output(self, t) -> np.ndarray:
        """c(t)^T H_x(j omega, t), shape (len(omega),): the output's system function (for a
        cascade, the combined system function H_c of eq. (18))."""
        t = self._time(t)
        return np.asarray(self.system.c(t), dtype=float) @ self.states(t)

    def rate(self, t) -> np.ndarray:
        """dH_x/dt = (A(t) - j omega I) H_x + B(t) from the equation itself, shape
        (n_states, len(omega)) [per s]."""
        t = self._time(t)
        H = self.states(t)
        return (np.asarray(self.system.A(t)) @ H - 1j * self.omega * H
                + np.asarray(self.system.B(t))[:, None])

    def derivatives(self, t) -> np.ndarray:
        """d^n H_s / d s^n (s = j omega) for n = 0 .. n_derivatives, shape
        (n_derivatives + 1, len(omega)): the driven system's own system function from its
        input (filter state 0) to the output, with the output's direct part c_0 in n = 0."""
        if self.split is None:
            raise ValueError("derivatives needs a cascade: call state_system_function with "
                             "split= (and n_derivatives=)")
        t = self._time(t)
        n, ns = self.system.n_states, self.system.n_states - self.split
        G = self._rows(t)[n:].reshape(self.n_derivatives + 1, ns, self.omega.size)
        _, _, _, _, _, c_s, c_0 = _cascade_parts(self.system, self.split, t)
        out = np.einsum("i,nik->nk", c_s, G)
        out[0] += c_0
        return out


def state_system_function(system: TimeVaryingSystem, omega, t_end, *, initial: str = "causal",
                          split: int | None = None, n_derivatives: int = 0,
                          rtol: float = 1e-9, atol: float | None = None,
                          dense: bool = True) -> StateSystemFunction:
    """System functions of the states of x' = A(t) x + B(t) w from their differential equation
    (report section IV.8, eq. (35); with a cascade, section IV.3, eqs. (17)-(18)).

    For an input e^(j omega t) the state is H_x(j omega, t) e^(j omega t), so
    dH_x/dt = (A(t) - j omega I) H_x + B(t): the report's 2n real equations (35), integrated for
    every frequency in one `scipy.integrate.solve_ivp` run (DOP853) from t0 to t_end. The
    output's system function is c(t)^T H_x.

    A cascade (Figs. 17-18) is a system whose first ``split`` states are a filter driven by
    the noise and whose other states, the driven system, see only the filter's state 0 (the
    wind v_w of `flightlib.adjoint.combined_system`): A[:split, split:] = 0,
    A[split:, 1:split] = 0, B[split:] = 0 (checked at t0). Its combined system function by
    eq. (18), H_c = H_s(j omega + d/dt, t) H_f, is c^T H_x: the driven system's own
    system-function equation with H_f as its input. For Zadeh's product rule (17),
    H_c = sum_n (1/n!) d^n H_s/ds^n d^n H_f/dt^n, ``n_derivatives`` carries the s-derivatives
    G_n = d^n G_0/ds^n of the driven system's state system function G_0 as well, from
    dG_0/dt = (A_s - s) G_0 + b_s and dG_n/dt = (A_s - s) G_n - n G_(n-1) (the first
    differentiated n times with respect to s), b_s = A[split:, 0].

    Parameters
    ----------
    system : flightlib.adjoint.TimeVaryingSystem
    omega : array_like
        Frequencies [rad/s], >= 0.
    t_end : float
        End time [s], after t0.
    initial : {"causal", "frozen"}
        "causal": H_x(t0) = 0, the input starts at t0 (G_n(t0) = 0 too). "frozen": the
        coefficients are held at their t0 values before t0, so every function starts at its
        frozen value, H_x(t0) = (sI - A(t0))^-1 B(t0) and G_n(t0) = (-1)^n n! (sI -
        A_s(t0))^-(n+1) b_s(t0), as the report's analog runs started.
    split : int, optional
        Number of filter states of a cascade (1 <= split < n_states).
    n_derivatives : int
        Highest s-derivative carried (needs ``split``); 0 carries G_0 only.
    rtol : float
        The integrator's relative tolerance.
    atol : float, optional
        Its absolute tolerance; default rtol/100.
    dense : bool
        Keep the dense solution (the default), or only the state at t_end (DOP853's dense
        output costs three more evaluations of the equations per step).

    Returns
    -------
    StateSystemFunction
        ``states(t)``, ``output(t)``, ``rate(t)`` and ``derivatives(t)`` at any t in
        [t0, t_end] (at t_end only if ``dense=False``).

    See Also
    --------
    system_function : the same for the wind filter in altitude (eqs. (27)-(29)).
    flightlib.adjoint.adjoint_weighting_function : the weighting function, whose transform is
        the same system function by the report's route.
    flightlib.linear_systems.transfer_matrix : (sI - A)^-1 B of a constant system, the frozen
        value.

    Examples
    --------
    A constant first-order lag started from its frozen value stays there, 1/(s + 1):

    >>> from flightlib.adjoint import TimeVaryingSystem
    >>> lag = TimeVaryingSystem(lambda t: np.array([[-1.0]]), lambda t: np.array([1.0]),
    ...                         lambda t: np.array([1.0]), 0.0, np.zeros((1, 1)))
    >>> r = state_system_function(lag, [1.0], 5.0, initial="frozen")
    >>> complex(np.round(r.output(5.0)[0], 9))
    (0.5-0.5j)
    """
    _as_system(system)
    w = _omega(omega)
    t0 = system.t0
    t_end = as_scalar(t_end, "t_end")
    if not t_end > t0:
        raise ValueError(f"t_end must be later than t0 = {t0} s, got {t_end}")
    initial = as_choice(initial, "initial", ("causal", "frozen"))
    n = system.n_states
    if split is not None:
        split = as_int(split, "split", low=1, high=n - 1)
    n_derivatives = as_int(n_derivatives, "n_derivatives", low=0)
    rtol = as_scalar(rtol, "rtol", positive=True)
    atol = rtol * 1e-2 if atol is None else as_scalar(atol, "atol", positive=True)
    dense = as_flag(dense, "dense")
    k = w.size
    s = 1j * w
    A0 = np.asarray(system.A(t0), dtype=float)
    B0 = np.asarray(system.B(t0), dtype=float)
    if split is not None:
        _, _, _, As0, bs0, _, _ = _cascade_parts(system, split, t0)
        if (np.any(A0[:split, split:]) or np.any(A0[split:, 1:split]) or np.any(B0[split:])):
            raise ValueError(f"system must be a cascade at split = {split}: the filter (states "
                             f"0..{split - 1}) must not see the driven states, which must see "
                             "filter state 0 only, and the noise must enter the filter only")
        ns = n - split
    else:
        ns = 0
    n_rows = n + (n_derivatives + 1) * ns

    if initial == "causal":
        Z0 = np.zeros((n_rows, k), dtype=complex)
    else:
        Z0 = [_resolvent_powers(A0, B0, s, 1)[0]]
        if split is not None:
            G0 = _resolvent_powers(As0, bs0, s, n_derivatives + 1)
            Z0 += [(-1) ** q * factorial(q) * G0[q] for q in range(n_derivatives + 1)]
        Z0 = np.concatenate(Z0)

    def rhs(t, z):
        A, B = np.asarray(system.A(t)), np.asarray(system.B(t))
        Z = (z[: n_rows * k] + 1j * z[n_rows * k:]).reshape(n_rows, k)
        d = A @ Z[:n] - s * Z[:n] + B[:, None]
        if ns:
            G = Z[n:].reshape(n_derivatives + 1, ns, k)
            dG = np.einsum("ij,njk->nik", A[split:, split:], G) - s * G
            dG[0] += A[split:, :1]
            for q in range(1, n_derivatives + 1):
                dG[q] -= q * G[q - 1]
            d = np.concatenate([d, dG.reshape(-1, k)])
        return np.concatenate([d.real.ravel(), d.imag.ravel()])

    sol = solve_ivp(rhs, (t0, t_end), np.concatenate([Z0.real.ravel(), Z0.imag.ravel()]),
                    method="DOP853", rtol=rtol, atol=atol, dense_output=dense)
    return StateSystemFunction(system, w, t_end, split, n_derivatives, int(sol.t.size),
                               sol.sol if dense else sol.y[:, -1])


def taylor_remainder_moment(system: TimeVaryingSystem, t1, tau, *, split: int, order: int = 2,
                            past: float = 600.0, n_past: int = 3001,
                            rtol: float = 1e-10) -> float:
    """int |W_s(t1, lambda)| (t1 - lambda)^N / N! d lambda: the factor of the Taylor remainder
    of Zadeh's product rule (17) after N = ``order`` terms.

    Expanding the filter's H_f(j omega, lambda) about lambda = t1 under the driven system's
    weighting function W_s turns eq. (18) into (17) term by term; the remainder after N terms
    is at most sup |d^N H_f/dt^N| times this moment. W_s is the weighting function of the
    driven system (states ``split:``, input column A[split:, 0] from filter state 0, output
    c[split:]), with its coefficients frozen at their t0 values before t0 (as in
    `state_system_function`'s "frozen" start). It comes from one backward adjoint run over
    [t0 - past, t1], `flightlib.adjoint.adjoint_weighting_function`; the integral is taken by
    Simpson's rule on ``tau`` over [t0, t1] and on ``n_past`` points over the past.

    Parameters
    ----------
    system : flightlib.adjoint.TimeVaryingSystem
        A cascade (see `state_system_function`).
    t1 : float
        Observation time [s], after t0.
    tau : array_like
        Increasing grid from t0 to t1 [s] for Simpson's rule.
    split : int
        Number of filter states.
    order : int
        N >= 1.
    past : float
        Length of the frozen past integrated [s] (choose it long against the slowest decay
        of A_s(t0)).
    n_past : int
        Points on [0, past], odd (>= 3).
    rtol : float
        The adjoint run's relative tolerance.

    Returns
    -------
    float
        [output per unit input, times s^N].

    See Also
    --------
    state_system_function : the terms of (17) themselves.
    flightlib.adjoint.adjoint_weighting_function : the weighting function of a whole system.

    Examples
    --------
    A cascade whose driven part is a lag 1/(s + 2): W_s = exp(-2 (t1 - lambda)), and the
    moment of order 2 over all the past is 1/2^3:

    >>> from flightlib.adjoint import TimeVaryingSystem
    >>> s = TimeVaryingSystem(lambda t: np.array([[-1.0, 0.0], [1.0, -2.0]]),
    ...                       lambda t: np.array([1.0, 0.0]), lambda t: np.array([0.0, 1.0]),
    ...                       0.0, np.zeros((2, 2)))
    >>> round(taylor_remainder_moment(s, 5.0, np.linspace(0, 5, 501), split=1, past=40.0), 6)
    0.125
    """
    from scipy.integrate import simpson

    _as_system(system)
    t0, n = system.t0, system.n_states
    t1 = as_scalar(t1, "t1")
    if not t1 > t0:
        raise ValueError(f"t1 must be later than t0 = {t0} s, got {t1}")
    tt = as_increasing(tau, "tau", min_size=3)
    if tt[0] != t0 or tt[-1] != t1:
        raise ValueError(f"tau must run from t0 = {t0} to t1 = {t1} s, got {tt[0]} to {tt[-1]}")
    split = as_int(split, "split", low=1, high=n - 1)
    order = as_int(order, "order", low=1)
    past = as_scalar(past, "past", positive=True)
    n_past = as_int(n_past, "n_past", low=3)
    rtol = as_scalar(rtol, "rtol", positive=True)
    def driven(t):
        return _cascade_parts(system, split, max(t, t0))

    sub = TimeVaryingSystem(lambda t: driven(t)[3], lambda t: driven(t)[4],
                            lambda t: driven(t)[5], t0 - past, np.zeros((n - split,) * 2))
    u = np.linspace(0.0, past, n_past)            # time before t0: lambda = t0 - u
    W = adjoint_weighting_function(sub, t1, np.concatenate([t0 - u[:0:-1], tt]), rtol=rtol)
    W_s = W[n_past - 1:]                          # on tau, from t0
    W_past = W[n_past - 1::-1]                    # on u, from t0 backwards
    weight = 1.0 / factorial(order)
    return float(simpson(np.abs(W_s) * (t1 - tt) ** order * weight, x=tt)
                 + simpson(np.abs(W_past) * (t1 - t0 + u) ** order * weight, x=u))
