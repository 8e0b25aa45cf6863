"""Frozen transfer functions and Zadeh's system function of the wind model (NASA/Hayes report
section IV; notes F.8-F.13).

For a filter with altitude-varying coefficients the frozen transfer function H_f(j omega; h*)
freezes the coefficients at h*; the system function H(j omega, h) is the transform of the
weighting function W(h, tau) over the age h - tau (Zadeh), and obeys a differential equation in
h (eqs. (26)-(29)). Altitude is in km and the spatial frequency ``omega`` in rad/km, as in the
report (its Table 1 uses omega = 0.1 and 0.01); the Euler example is in s and rad/s.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from ._validation import as_array, as_choice, as_flag, as_scalar
from .wind_models import ShapingFilter, as_altitudes, as_shaping_filter

__all__ = [
    "frozen_transfer_function", "frozen_spectrum", "frozen_variance", "system_function",
    "euler_system_function", "euler_system_function_numeric", "table1", "table1_inverse",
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

    def rhs(s, z):
        c = filt.coefficients(s, check=False)
        Hr, dHr, Hi, dHi = z.reshape(4, k)
        ddHr = c["b0"] - c["a1"] * dHr + 2 * w * dHi - (c["a0"] - w**2) * Hr + c["a1"] * w * Hi
        ddHi = w * c["b1"] - c["a1"] * dHi - 2 * w * dHr - (c["a0"] - w**2) * Hi \
            - c["a1"] * w * Hr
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
