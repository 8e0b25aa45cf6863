"""Atmospheric turbulence: Dryden and von Karman gust spectra and their shaping filters.

The gust velocity components u (along the flight path), v (lateral) and w (vertical) are
modelled as stationary Gaussian random processes in space, frozen while the aircraft flies
through them at true airspeed ``V`` (Taylor's hypothesis), so that a spatial frequency
``Omega`` [rad/m] is met as the temporal frequency ``omega = Omega * V`` [rad/s].

Conventions (read this once; every function below follows it)
---------------------------------------------------------------

**Two-sided, Etkin.** By default a spectrum is returned in Etkin's convention (Etkin eq.
(2.6,9)-(2.6,11)): two-sided, even in frequency, with the mean square equal to the integral
over ``(-inf, inf)``. ``onesided=True`` returns the form printed in the military documents,
defined for frequency >= 0 only, whose integral over ``(0, inf)`` is sigma**2; it is exactly
twice the two-sided value.

**Spatial or temporal.** With ``V=None`` the frequency is spatial, Omega [rad/m], and the
spectrum is per rad/m, [(m/s)**2 / (rad/m)]. With ``V`` [m/s] given, the frequency is temporal,
omega [rad/s], and the spectrum is per rad/s: Phi(omega) = Phi(Omega = omega / V) / V, so the
area (the variance) is the same.

**Per Hz.** ``scipy.signal.welch`` returns a one-sided spectrum per Hz, G(f); Etkin's
two-sided spectrum per rad/s is Phi(omega) = G(f) / (4 pi) at omega = 2 pi f
(``flightlib.random_processes.phi_from_onesided_hz`` and its inverse).

**The two military forms.** MIL-F-8785C and MIL-HDBK-1797 describe the *same* turbulence;
they differ in what the symbol L means for the v and w components. Write ell for the length
that actually enters the formulas and x = ell * Omega, y = a * ell * Omega. Then:

==============================  ======================  ======================
quantity                        MIL-F-8785C             MIL-HDBK-1797
==============================  ======================  ======================
ell for u                       L_u                     L_u
ell for v and w                 L_v, L_w                2 L_v, 2 L_w
high altitude, Dryden           L_u = L_v = L_w         L_u = 2 L_v = 2 L_w
                                = 1750 ft (533.4 m)     = 1750 ft (533.4 m)
high altitude, von Karman       L_u = L_v = L_w         L_u = 2 L_v = 2 L_w
                                = 2500 ft (762 m)       = 2500 ft (762 m)
Dryden u, one-sided / sigma^2   (2L/pi) / (1 + x^2)     same
Dryden v,w, one-sided / sigma^2 (L/pi) (1 + 3 x^2)      (2L/pi) (1 + 12 (L Om)^2)
                                / (1 + x^2)^2           / (1 + 4 (L Om)^2)^2
von K. u, one-sided / sigma^2   (2L/pi) / (1+y^2)^(5/6) same
von K. v,w, one-sided / sigma^2 (L/pi) (1 + 8/3 y^2)    (2L/pi) (1 + 8/3 (2aL Om)^2)
                                / (1 + y^2)^(11/6)      / (1 + (2aL Om)^2)^(11/6)
Etkin two-sided                 one half of the above, for Omega in (-inf, inf)
temporal (per rad/s)            Phi(omega) = Phi(Omega = omega/V) / V
==============================  ======================  ======================

Written in ell the two documents agree term by term: the leading factor is 2 ell/pi for u
and ell/pi for v, w, and 1797's 2 L, 12 and 4 are 8785C's ell, 3 and 1 with ell = 2 L. The
pi is that of the one-sided-per-radian convention: Etkin's two-sided form has ell/pi (u) and
ell/(2 pi) (v, w), the per-Hz one-sided form 4 pi times the two-sided per-rad/s value. The
von Karman constant is a = Gamma(1/3) / (sqrt(pi) Gamma(5/6)) = 1.338985..., the value that
makes the variance exactly sigma**2; the documents print it rounded to 1.339, which would
change the variance by 1.1e-5 relative. This module uses the exact value.

**Shaping filters and the noise they expect.** A filter H(s) driven by white noise n(t) with
E[n(t) n(t + tau)] = Q delta(tau) (two-sided Etkin spectrum Phi_n = Q / (2 pi)) gives the
output spectrum Phi_y(omega) = |H(i omega)|^2 Q / (2 pi). The gains printed in MIL-HDBK-1797,
e.g. H_u(s) = sigma sqrt(2 L_u / (pi V)) / (1 + (L_u / V) s), assume noise of unit *one-sided*
spectrum per rad/s, which is Q = pi. A sampled sequence N(0, 1) / sqrt(dt) approximates
Q = 1; using the printed gains with it would make the variance pi times too small, unless the
gain is multiplied by sqrt(pi). The ``noise`` argument of the filter functions names the
convention and scales the gain so that the output has exactly the stated spectrum:

==========  ===============================  =================  ====================
``noise``   E[n(t) n(t+tau)]                 Etkin Phi_n        gain relative to MIL
==========  ===============================  =================  ====================
"MIL"       pi delta(tau)                    1/2  per rad/s     1
"unit"      delta(tau)                       1/(2 pi)           sqrt(pi)
"etkin"     2 pi delta(tau)                  1                  1/sqrt(2)
==========  ===============================  =================  ====================

References: Etkin (1972), sec. 2.6 (spectrum conventions); MIL-F-8785C (1980), sec. 3.7
"Atmospheric disturbances"; MIL-HDBK-1797 (1997), the turbulence models of its appendix;
von Karman (1948) for the spectrum form.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import scipy.linalg
import scipy.signal
from scipy.special import gamma

from flightlib._validation import (
    as_array,
    as_choice,
    as_flag,
    as_generator,
    as_int,
    as_scalar,
)
from flightlib.random_processes import ProcessRecord

__all__ = [
    "VON_KARMAN_A",
    "COMPONENTS",
    "FORMS",
    "NOISE_CONVENTIONS",
    "effective_scale",
    "dryden_spectrum",
    "von_karman_spectrum",
    "noise_strength",
    "dryden_filter",
    "von_karman_filter",
    "filter_variance",
    "simulate_filter",
]

#: a = Gamma(1/3) / (sqrt(pi) Gamma(5/6)): the von Karman constant printed as 1.339 [-].
VON_KARMAN_A = float(gamma(1.0 / 3.0) / (math.sqrt(math.pi) * gamma(5.0 / 6.0)))
COMPONENTS = ("u", "v", "w")
FORMS = ("MIL-F-8785C", "MIL-HDBK-1797")
#: Strength Q of E[n(t) n(t+tau)] = Q delta(tau) for each white-noise convention.
NOISE_CONVENTIONS = {"MIL": math.pi, "unit": 1.0, "etkin": 2.0 * math.pi}


def effective_scale(L, component: str = "w", form: str = "MIL-HDBK-1797") -> float:
    """The length ell that enters the spectrum formulas, from the documents' scale ``L``.

    Parameters
    ----------
    L : float
        Scale length of the component as the document ``form`` defines it [m].
    component : {"u", "v", "w"}
    form : {"MIL-F-8785C", "MIL-HDBK-1797"}

    Returns
    -------
    float
        ell [m]: ``L`` for u in both forms and for v, w in MIL-F-8785C; ``2 L`` for v, w in
        MIL-HDBK-1797 (whose L_v = L_w = L_u / 2 at high altitude).

    Examples
    --------
    >>> effective_scale(266.7, "w", "MIL-HDBK-1797")
    533.4
    """
    L = as_scalar(L, "L", positive=True)
    component = as_choice(component, "component", COMPONENTS)
    form = as_choice(form, "form", FORMS)
    if component != "u" and form == "MIL-HDBK-1797":
        return 2.0 * L
    return L


def _prepare(frequency, sigma, L, component, V, form, onesided):
    """Check the common arguments; return (Omega [rad/m], sigma, ell, component, jacobian)."""
    onesided = as_flag(onesided, "onesided")
    # the one-sided spectrum is defined for non-negative frequencies only
    f = as_array(frequency, "frequency", nonnegative=onesided)
    sigma = as_scalar(sigma, "sigma", nonnegative=True)
    ell = effective_scale(L, component, form)
    component = as_choice(component, "component", COMPONENTS)
    if V is None:
        Omega, per = np.abs(f), 1.0
    else:
        V = as_scalar(V, "V", positive=True)
        Omega, per = np.abs(f) / V, 1.0 / V  # Phi(omega) = Phi(Omega) / V
    factor = per if onesided else 0.5 * per
    return Omega, sigma, ell, component, factor


def dryden_spectrum(frequency, sigma, L, *, component="w", V=None, form="MIL-HDBK-1797",
                    onesided=False):
    """Dryden gust spectrum of one velocity component.

    One-sided, in ell (see the module table; ell = L, or 2 L for v, w in MIL-HDBK-1797):

    .. math::

        \\Phi_u(\\Omega) = \\sigma^2 \\frac{2\\ell}{\\pi} \\frac{1}{1 + (\\ell\\Omega)^2},
        \\qquad
        \\Phi_{v,w}(\\Omega) = \\sigma^2 \\frac{\\ell}{\\pi}
            \\frac{1 + 3(\\ell\\Omega)^2}{(1 + (\\ell\\Omega)^2)^2}.

    Parameters
    ----------
    frequency : array_like
        Spatial frequency Omega [rad/m] if ``V`` is None, else temporal omega [rad/s].
        Negative values are allowed for the two-sided form (the spectrum is even).
    sigma : float
        Rms gust velocity of the component [m/s].
    L : float
        Scale length as defined by ``form`` [m].
    component : {"u", "v", "w"}
    V : float, optional
        True airspeed [m/s]; given, the spectrum is temporal, Phi(omega) = Phi(omega/V)/V.
    form : {"MIL-F-8785C", "MIL-HDBK-1797"}
    onesided : bool
        False (default): Etkin's two-sided spectrum, integral over (-inf, inf) = sigma**2.
        True: the documents' one-sided spectrum, integral over (0, inf) = sigma**2.

    Returns
    -------
    ndarray
        Spectrum [(m/s)**2 per rad/m] (``V`` None) or [(m/s)**2 per rad/s], shaped like
        ``frequency``.

    See Also
    --------
    von_karman_spectrum
        the non-rational form, Kolmogorov's -5/3 law at high frequency.

    Examples
    --------
    >>> import numpy as np
    >>> from scipy.integrate import quad
    >>> area, _ = quad(lambda w: dryden_spectrum(w, 2.0, 300.0, V=50.0), -np.inf, np.inf)
    >>> round(area, 9)  # sigma**2, Etkin eq. (2.6,11)
    4.0
    """
    Omega, sigma, ell, component, factor = _prepare(frequency, sigma, L, component, V, form,
                                                    onesided)
    x2 = (ell * Omega) ** 2
    if component == "u":
        shape = (2.0 * ell / math.pi) / (1.0 + x2)
    else:
        shape = (ell / math.pi) * (1.0 + 3.0 * x2) / (1.0 + x2) ** 2
    return sigma**2 * factor * shape


def von_karman_spectrum(frequency, sigma, L, *, component="w", V=None, form="MIL-HDBK-1797",
                        onesided=False):
    """Von Karman gust spectrum of one velocity component.

    One-sided, in ell (see the module table), with a = ``VON_KARMAN_A`` = 1.338985...:

    .. math::

        \\Phi_u(\\Omega) = \\sigma^2 \\frac{2\\ell}{\\pi}
            \\frac{1}{(1 + (a\\ell\\Omega)^2)^{5/6}},
        \\qquad
        \\Phi_{v,w}(\\Omega) = \\sigma^2 \\frac{\\ell}{\\pi}
            \\frac{1 + \\tfrac{8}{3}(a\\ell\\Omega)^2}{(1 + (a\\ell\\Omega)^2)^{11/6}}.

    At high frequency they fall as Omega**(-5/3), Kolmogorov's inertial range, where the
    Dryden forms fall as Omega**(-2).

    Parameters
    ----------
    frequency : array_like
        Spatial frequency Omega [rad/m] if ``V`` is None, else temporal omega [rad/s].
    sigma : float
        Rms gust velocity of the component [m/s].
    L : float
        Scale length as defined by ``form`` [m].
    component : {"u", "v", "w"}
    V : float, optional
        True airspeed [m/s]; given, the spectrum is temporal, Phi(omega) = Phi(omega/V)/V.
    form : {"MIL-F-8785C", "MIL-HDBK-1797"}
    onesided : bool
        False (default): Etkin's two-sided spectrum, integral over (-inf, inf) = sigma**2.
        True: the one-sided form, integral over (0, inf) = sigma**2.

    Returns
    -------
    ndarray
        Spectrum [(m/s)**2 per rad/m] (``V`` None) or [(m/s)**2 per rad/s].

    See Also
    --------
    dryden_spectrum
        the rational form, realised exactly by ``dryden_filter``.

    Examples
    --------
    >>> import numpy as np
    >>> from scipy.integrate import quad
    >>> f = lambda W: von_karman_spectrum(W, 1.5, 762.0, component="u", onesided=True)
    >>> round(quad(f, 0, np.inf, limit=200)[0], 7)
    2.25
    """
    Omega, sigma, ell, component, factor = _prepare(frequency, sigma, L, component, V, form,
                                                    onesided)
    y2 = (VON_KARMAN_A * ell * Omega) ** 2
    if component == "u":
        shape = (2.0 * ell / math.pi) / (1.0 + y2) ** (5.0 / 6.0)
    else:
        shape = (ell / math.pi) * (1.0 + (8.0 / 3.0) * y2) / (1.0 + y2) ** (11.0 / 6.0)
    return sigma**2 * factor * shape


def noise_strength(noise: str = "MIL") -> float:
    """Strength Q of the white noise a filter expects: E[n(t) n(t + tau)] = Q delta(tau).

    Parameters
    ----------
    noise : {"MIL", "unit", "etkin"}
        "MIL": unit one-sided spectrum per rad/s (Q = pi, the gains printed in MIL-HDBK-1797);
        "unit": unit covariance (Q = 1, what N(0, 1)/sqrt(dt) samples approximate);
        "etkin": unit two-sided Etkin spectrum per rad/s (Q = 2 pi).

    Returns
    -------
    float
        Q [(input unit)**2 s]; the noise's Etkin spectrum is Q / (2 pi).

    Examples
    --------
    >>> round(noise_strength("MIL"), 6)
    3.141593
    """
    return NOISE_CONVENTIONS[as_choice(noise, "noise", tuple(NOISE_CONVENTIONS))]


def _filter_args(sigma, L, V, component, form, noise):
    sigma = as_scalar(sigma, "sigma", nonnegative=True)
    ell = effective_scale(L, component, form)
    V = as_scalar(V, "V", positive=True)
    component = as_choice(component, "component", COMPONENTS)
    q = noise_strength(noise)
    # The MIL gains assume Q = pi; sqrt(pi / Q) rescales them for the chosen convention.
    return sigma * math.sqrt(math.pi / q), ell, ell / V, V, component


def dryden_filter(sigma, L, V, *, component="w", form="MIL-HDBK-1797", noise="MIL"):
    """Shaping filter whose output, driven by white noise, has the Dryden spectrum.

    With T = ell / V [s] (ell from the module table) and the MIL-HDBK-1797 gains,

    .. math::

        H_u(s) = \\sigma\\sqrt{\\frac{2\\ell}{\\pi V}} \\frac{1}{1 + T s},
        \\qquad
        H_{v,w}(s) = \\sigma\\sqrt{\\frac{\\ell}{\\pi V}} \\frac{1 + \\sqrt{3}\\,T s}{(1 + T s)^2},

    multiplied by sqrt(pi / Q) for the noise convention ``noise`` (see ``noise_strength``).
    Driven by that noise the output's Etkin two-sided spectrum is exactly
    ``dryden_spectrum(omega, sigma, L, V=V, component=..., form=...)`` and its variance is
    exactly sigma**2 (``filter_variance`` checks it by the Lyapunov equation).

    Parameters
    ----------
    sigma : float
        Rms gust velocity [m/s].
    L : float
        Scale length as defined by ``form`` [m].
    V : float
        True airspeed [m/s].
    component : {"u", "v", "w"}
    form : {"MIL-F-8785C", "MIL-HDBK-1797"}
    noise : {"MIL", "unit", "etkin"}
        The white noise the filter will be driven by.

    Returns
    -------
    control.TransferFunction
        From noise to gust velocity [m/s], in s [1/s].

    See Also
    --------
    von_karman_filter
        rational approximations of the von Karman spectrum.

    Examples
    --------
    >>> H = dryden_filter(2.0, 533.4, 100.0, component="u")
    >>> round(filter_variance(H), 9)
    4.0
    """
    import control  # python-control imports pyplot: only where a filter is made

    gain, ell, T, V, component = _filter_args(sigma, L, V, component, form, noise)
    if component == "u":
        k = gain * math.sqrt(2.0 * ell / (math.pi * V))
        return control.tf([k], [T, 1.0])
    k = gain * math.sqrt(ell / (math.pi * V))
    return control.tf([k * math.sqrt(3.0) * T, k], [T * T, 2.0 * T, 1.0])


# Rational approximations of the von Karman shaping filters, as given (MIL-HDBK-1797 and the
# MathWorks Aerospace Blockset, which follows it) in powers of T s with T = ell / V.
_VK_U_NUM = (0.25, 1.0)
_VK_U_DEN = (0.1987, 1.357, 1.0)
_VK_VW_NUM = (0.3398, 2.7478, 1.0)
_VK_VW_DEN = (0.1539, 1.9754, 2.9958, 1.0)


def von_karman_filter(sigma, L, V, *, component="w", form="MIL-HDBK-1797", noise="MIL"):
    """Rational shaping filter approximating the von Karman spectrum (MIL-HDBK-1797).

    The von Karman spectrum is not rational (it falls as omega**(-5/3)), so no finite filter
    reproduces it exactly. The handbook's approximations, with T = ell / V,

    .. math::

        H_u(s) = \\sigma\\sqrt{\\frac{2\\ell}{\\pi V}}
            \\frac{1 + 0.25 T s}{1 + 1.357 T s + 0.1987 (T s)^2},

        H_{v,w}(s) = \\sigma\\sqrt{\\frac{\\ell}{\\pi V}}
            \\frac{1 + 2.7478 T s + 0.3398 (T s)^2}
                  {1 + 2.9958 T s + 1.9754 (T s)^2 + 0.1539 (T s)^3},

    scaled by sqrt(pi / Q) for the ``noise`` convention, fit the spectrum within a few
    per cent over the band that matters; their variance is close to, not exactly, sigma**2
    (``filter_variance`` gives it; the tests record the actual numbers).

    Parameters
    ----------
    sigma : float
        Rms gust velocity [m/s].
    L : float
        Scale length as defined by ``form`` [m].
    V : float
        True airspeed [m/s].
    component : {"u", "v", "w"}
    form : {"MIL-F-8785C", "MIL-HDBK-1797"}
    noise : {"MIL", "unit", "etkin"}

    Returns
    -------
    control.TransferFunction

    See Also
    --------
    dryden_filter
        the exact filters of the Dryden spectra.

    Examples
    --------
    >>> H = von_karman_filter(1.0, 381.0, 100.0, component="w")
    >>> 0.9 < filter_variance(H) < 1.1
    True
    """
    import control  # python-control imports pyplot: only where a filter is made

    gain, ell, T, V, component = _filter_args(sigma, L, V, component, form, noise)
    if component == "u":
        k = gain * math.sqrt(2.0 * ell / (math.pi * V))
        num, den = _VK_U_NUM, _VK_U_DEN
    else:
        k = gain * math.sqrt(ell / (math.pi * V))
        num, den = _VK_VW_NUM, _VK_VW_DEN

    def powers(coeffs):  # coefficients of (T s)^n, highest first -> of s^n
        n = len(coeffs) - 1
        return [c * T ** (n - i) for i, c in enumerate(coeffs)]

    return control.tf([k * c for c in powers(num)], powers(den))


def _state_space(system, name: str):
    import control

    if isinstance(system, control.TransferFunction):
        if system.ninputs != 1 or system.noutputs != 1:
            raise ValueError(f"{name} must be single-input single-output")
        system = control.tf2ss(system)
    if not isinstance(system, control.StateSpace):
        raise TypeError(f"{name} must be a control.TransferFunction or StateSpace, got "
                        f"{type(system).__name__}")
    if system.isdtime(strict=True):
        raise ValueError(f"{name} must be a continuous-time system")
    A, B, C, D = (np.asarray(m, dtype=float) for m in (system.A, system.B, system.C, system.D))
    if np.any(np.abs(D) > 0):
        raise ValueError(f"{name} must be strictly proper (D = 0): white noise passed "
                         "straight through has infinite variance")
    if A.size and np.max(np.linalg.eigvals(A).real) >= 0:
        raise ValueError(f"{name} must be stable (all poles in the left half-plane) to have "
                         "a stationary output")
    return A, B, C


def filter_variance(system, *, noise="MIL") -> float:
    """Stationary output variance of a stable, strictly proper filter driven by white noise.

    Solves the Lyapunov equation A P + P A^T + Q B B^T = 0 and returns C P C^T, with Q the
    noise strength of ``noise`` (Etkin ch. 3's y' = A y + C x is McLean's x' = A x + B u;
    here the python-control letters A, B, C are used).

    Parameters
    ----------
    system : control.TransferFunction or control.StateSpace
        Single-input single-output, continuous time.
    noise : {"MIL", "unit", "etkin"}
        The convention of the driving white noise (see ``noise_strength``).

    Returns
    -------
    float
        Output variance [(output unit)**2].

    See Also
    --------
    flightlib.wind_models.filter_variance
        the variance of the nonstationary wind shaping filter, an array over altitude (a
        different model, not this stationary Lyapunov solution).

    Examples
    --------
    >>> import control
    >>> round(filter_variance(control.tf([1.0], [1.0, 1.0]), noise="unit"), 12)  # 1/(2a)
    0.5
    """
    A, B, C = _state_space(system, "system")
    q = noise_strength(noise)
    P = scipy.linalg.solve_continuous_lyapunov(A, -q * B @ B.T)
    return float((C @ P @ C.T).item())


def _psd_factor(M):
    """A factor F with F F^T = M for a symmetric positive semi-definite M (eigen-based, so a
    singular M, e.g. a noise entering one state only, is fine)."""
    vals, vecs = np.linalg.eigh(0.5 * (M + M.T))
    return vecs * np.sqrt(np.clip(vals, 0.0, None))


def simulate_filter(system, duration, dt, rng=None, *, noise="MIL", n_records=None):
    """Sample the stationary output of a filter driven by continuous white noise, exactly.

    The continuous system is discretised without approximation for a white-noise input:
    x[k+1] = Ad x[k] + w[k], with Ad = exp(A dt) and w[k] ~ N(0, Qd), Qd = integral over
    (0, dt) of exp(A s) Q B B^T exp(A^T s) ds (Van Loan's method). The first state is drawn
    from the stationary covariance (Lyapunov), so the record is stationary from t = 0 and
    its samples have exactly the process's variance and autocorrelation at the sample times
    (no zero-order-hold error, no start-up transient).

    Parameters
    ----------
    system : control.TransferFunction or control.StateSpace
        Stable, strictly proper, single-input single-output.
    duration : float
        Length of the record [s].
    dt : float
        Sample interval [s].
    rng : int or numpy.random.Generator, optional
        Seed or generator for ``numpy.random.default_rng``.
    noise : {"MIL", "unit", "etkin"}
        The convention the filter's gain was built for (see ``noise_strength``).
    n_records : int, optional
        Number of independent records (rows); default one record, ``y`` of shape (n,).

    Returns
    -------
    flightlib.random_processes.ProcessRecord
        ``t`` [s] and the output samples ``x``, shape (n,) or (n_records, n): the record type
        ``random_processes.gaussian_process`` returns too.

    See Also
    --------
    flightlib.random_processes.gaussian_process : sample paths straight from a spectrum (by
        FFT synthesis), for spectra that no finite filter realises (von Karman).

    Examples
    --------
    >>> rec = simulate_filter(dryden_filter(1.0, 300.0, 100.0), 60.0, 0.01, rng=1)
    >>> rec.x.shape
    (6001,)
    """
    A, B, C = _state_space(system, "system")
    duration = as_scalar(duration, "duration", positive=True)
    dt = as_scalar(dt, "dt", positive=True)
    if dt > duration:
        raise ValueError(f"dt must not exceed duration, got dt={dt} and duration={duration}")
    rows = 1 if n_records is None else as_int(n_records, "n_records", low=1)
    q = noise_strength(noise)
    n = A.shape[0]
    n_samples = int(math.floor(duration / dt + 1e-9)) + 1
    # Van Loan: expm([[-A, Q B B^T], [0, A^T]] dt) = [[., Ad^-1 Qd], [0, Ad^T]].
    M = np.zeros((2 * n, 2 * n))
    M[:n, :n] = -A
    M[:n, n:] = q * B @ B.T
    M[n:, n:] = A.T
    E = scipy.linalg.expm(M * dt)
    Ad = E[n:, n:].T
    Qd = Ad @ E[:n, n:]
    Qd = 0.5 * (Qd + Qd.T)
    P = scipy.linalg.solve_continuous_lyapunov(A, -q * B @ B.T)
    Lq = _psd_factor(Qd)
    Lp = _psd_factor(P)
    gen = as_generator(rng)
    x0 = gen.standard_normal((rows, n)) @ Lp.T        # stationary start, x0 ~ N(0, P)
    # w[k] = Lq e[k]; the last e never reaches the output (b[0] = 0 below), it only keeps
    # the arrays the same length.
    e = gen.standard_normal((n, rows, n_samples))
    # y[k] = C Ad^k x0 + sum_{m<k} C Ad^(k-1-m) Lq e[m]: each term is a scalar discrete
    # filter C (zI - Ad)^-1 b, run by scipy.signal.lfilter instead of a Python loop.
    y = np.zeros((rows, n_samples))
    impulse = np.zeros(n_samples + 1)
    impulse[0] = 1.0
    for j in range(n):
        b, a = scipy.signal.ss2tf(Ad, Lq[:, [j]], C, np.zeros((1, 1)))
        y += scipy.signal.lfilter(b[0], a, e[j], axis=-1)
        unit = np.zeros((n, 1))
        unit[j] = 1.0
        b, a = scipy.signal.ss2tf(Ad, unit, C, np.zeros((1, 1)))
        g = scipy.signal.lfilter(b[0], a, impulse)[1:]  # g[k] = C Ad^k e_j
        y += x0[:, [j]] * g[None, :]
    t = dt * np.arange(n_samples)
    return ProcessRecord(t=t, x=y[0] if n_records is None else y)


# ---------------------------------------------------------------- isotropic energy spectrum --
# The three-dimensional view of the same isotropic field, used by flightlib.propeller for the
# loads of a propeller disk (Barlow's Part IV, lost, carried on by the companion).

__all__ += ["TURBULENCE_MODELS", "energy_spectrum"]

#: The one-dimensional models from which `energy_spectrum` builds E(k).
TURBULENCE_MODELS = ("von-karman", "dryden")


def energy_spectrum(k, sigma, L, *, model: str = "von-karman") -> np.ndarray:
    """Energy spectrum E(k) of isotropic turbulence from the longitudinal gust spectrum.

    For isotropic turbulence the two-sided longitudinal spectrum Phi_u(Omega) fixes E through
    ``E(k) = k^3 d/dk[(1/k) dPhi_u/dk] = k^2 Phi_u'' - k Phi_u'`` (Batchelor's relation), here
    by five-point differences of `von_karman_spectrum` or `dryden_spectrum` in the
    MIL-F-8785C form with one scale for u, v and w (the isotropic set), relative step 1e-2.
    Below k L = 0.02, where the differences lose digits, the exact small-k law E ~ k^4 of both
    models is continued from k L = 0.02.

    Parameters
    ----------
    k : array_like
        Wave-number magnitude [rad/m], >= 0.
    sigma : float
        Rms of each velocity component [m/s].
    L : float
        Longitudinal scale L_u [m] (the ell of the u spectrum).
    model : {"von-karman", "dryden"}

    Returns
    -------
    ndarray
        E(k) [m^3/s^2], with integral over (0, inf) = (3/2) sigma^2; the spectrum tensor is
        Phi_ij(k) = E(k) / (4 pi k^2) (delta_ij - k_i k_j / k^2), per (rad/m)^3.

    See Also
    --------
    von_karman_spectrum, dryden_spectrum : the one-dimensional spectra E is built from.

    Examples
    --------
    >>> from scipy.integrate import quad
    >>> area = quad(lambda k: energy_spectrum(k, 1.0, 10.0), 0, np.inf, limit=200)[0]
    >>> round(area, 4)
    1.5
    """
    kk = as_array(k, "k", nonnegative=True)
    sigma = as_scalar(sigma, "sigma", nonnegative=True)
    L = as_scalar(L, "L", positive=True)
    model = as_choice(model, "model", TURBULENCE_MODELS)
    fn = von_karman_spectrum if model == "von-karman" else dryden_spectrum
    k0 = 0.02 / L
    x = np.maximum(kk, k0)
    h = 1e-2 * x
    f = [fn(x + j * h, sigma, L, component="u", form="MIL-F-8785C") for j in (-2, -1, 0, 1, 2)]
    d1 = (f[0] - 8 * f[1] + 8 * f[3] - f[4]) / (12 * h)
    d2 = (-f[0] + 16 * f[1] - 30 * f[2] + 16 * f[3] - f[4]) / (12 * h**2)
    E = x**2 * d2 - x * d1
    return np.where(kk < k0, E * (kk / k0) ** 4, E)


__all__ += ["RandomFourierModes", "random_fourier_modes"]


@dataclasses.dataclass(frozen=True)
class RandomFourierModes:
    """Random Fourier modes of an isotropic field (see `random_fourier_modes`)."""

    wavevector: np.ndarray    # (n, 3) [cycles per unit length]
    direction: np.ndarray     # (n, 3) unit velocity directions, normal to the wavevector
    energy_fraction: float    # share of (3/2) sigma^2 that lies below k_max


def random_fourier_modes(n_modes, sigma, L, k_max, rng=None, *, model: str = "von-karman",
                         n_grid: int = 4000) -> RandomFourierModes:
    """Draw random Fourier modes of isotropic turbulence with energy spectrum `energy_spectrum`.

    Each mode has a wave-number magnitude |k| drawn from E(k) on (0, k_max] (inverse transform
    of its trapezoidal cumulative integral on a geometric grid of ``n_grid`` points from
    1e-6 k_max), a direction uniform on the sphere and a unit velocity direction uniform in the
    plane normal to k (incompressibility). A mode of amplitude sqrt(3 sigma^2 fraction) along
    its direction, averaged over the modes, has the field's energy below k_max; the modes
    above k_max are left out, and ``energy_fraction`` says how much that leaves out.

    Parameters
    ----------
    n_modes : int
        Number of modes, >= 1.
    sigma, L : float
        Rms of each velocity component and the longitudinal scale L_u, as for
        `energy_spectrum` (any consistent units).
    k_max : float
        Largest wave number kept [cycles per unit of L].
    rng : None, int or numpy.random.Generator
        Source of randomness (draws: |k|, then the directions, then the velocity directions).
    model : {"von-karman", "dryden"}
    n_grid : int
        Points of the grid on which the cumulative energy is tabulated, >= 2.

    Returns
    -------
    RandomFourierModes

    See Also
    --------
    energy_spectrum : the E(k) the magnitudes are drawn from.

    Examples
    --------
    >>> modes = random_fourier_modes(4, 1.0, 10.0, 2.0, rng=1)
    >>> modes.wavevector.shape, bool(np.allclose(np.sum(modes.wavevector * modes.direction, 1), 0))
    ((4, 3), True)
    """
    n_modes = as_int(n_modes, "n_modes", low=1)
    sigma = as_scalar(sigma, "sigma", positive=True)
    L = as_scalar(L, "L", positive=True)
    k_max = as_scalar(k_max, "k_max", positive=True)
    n_grid = as_int(n_grid, "n_grid", low=2)
    gen = as_generator(rng)
    kk = np.geomspace(1e-6 * k_max, k_max, n_grid)
    E = energy_spectrum(2 * np.pi * kk, sigma, L, model=model)
    cdf = np.concatenate([[0.0], np.cumsum(0.5 * (E[1:] + E[:-1]) * np.diff(2 * np.pi * kk))])
    kmag = np.interp(gen.random(n_modes), cdf / cdf[-1], kk)
    khat = gen.standard_normal((n_modes, 3))
    khat /= np.linalg.norm(khat, axis=1, keepdims=True)
    e = gen.standard_normal((n_modes, 3))
    e -= np.sum(e * khat, axis=1, keepdims=True) * khat
    e /= np.linalg.norm(e, axis=1, keepdims=True)
    return RandomFourierModes(kmag[:, None] * khat, e, float(cdf[-1] / (1.5 * sigma**2)))
