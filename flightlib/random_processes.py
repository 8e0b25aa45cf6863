"""Stationary random processes: averages, correlation, spectra, probability and extremes.

Etkin, *Dynamics of Atmospheric Flight* (1972), sec. 2.6. Arrays hold time (or frequency)
along the **last** axis; an ensemble of records is a 2-D array, one record per row.

Spectrum conventions
--------------------
Etkin's spectrum function is the Fourier integral of the correlation function with the
1/(2 pi) on the forward side (eq. (2.6,9)), so it is **two-sided in omega** [rad/s] and
the mean square is its area over (-inf, inf) (eq. (2.6,11)). The other conventions in use:

=====================================  =====================  ===========================
spectrum                               area over              from Etkin's Phi(omega)
=====================================  =====================  ===========================
Etkin two-sided, per rad/s             omega in (-inf, inf)   Phi(omega)
one-sided, per rad/s                   omega in (0, inf)      2 Phi(omega)
two-sided, per Hz                      f in (-inf, inf)       2 pi Phi(2 pi f)
one-sided, per Hz (``scipy.welch``)    f in (0, inf)          G(f) = 4 pi Phi(2 pi f)
spatial (gusts), per rad/m             Omega in (-inf, inf)   V Phi(omega = V Omega)
=====================================  =====================  ===========================

``spectrum_function`` returns Etkin's form directly; ``phi_from_onesided_hz`` and
``onesided_hz_from_phi`` convert to and from what ``scipy.signal.welch`` returns. The gust
spectra (Dryden, von Karman) are the concern of ``flightlib.turbulence``, and the extremes
built on sigma and sigma_dot (level crossings, peaks, failure probability, (2.6,41)-(2.6,54))
of ``flightlib.level_crossings``. ``ProcessRecord`` is the one record type of sampled signals
in the library: ``gaussian_process`` here and ``turbulence.simulate_filter`` both return it.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import scipy.integrate
import scipy.signal
from scipy.special import ndtr

from flightlib._validation import (
    as_array,
    as_choice,
    as_flag,
    as_generator,
    as_int,
    as_scalar,
    as_square_matrix,
    as_uniform_grid,
)

__all__ = [
    "time_average",
    "ensemble_average",
    "Correlation",
    "autocorrelation",
    "Spectrum",
    "spectrum_function",
    "phi_from_onesided_hz",
    "onesided_hz_from_phi",
    "exponential_correlation",
    "exponential_spectrum",
    "gaussian_correlation",
    "gaussian_spectrum",
    "second_order_spectrum",
    "SpectralMoments",
    "spectral_moments",
    "gaussian_pdf",
    "gaussian_cdf",
    "normal_pdf",
    "bivariate_normal_pdf",
    "two_time_pdf",
    "slope_joint_pdf",
    "ProcessRecord",
    "gaussian_process",
    "synthesis_correlation",
]

TWO_PI = 2.0 * math.pi


# --------------------------------------------------------------------------------------
# Averages and correlation, (2.6,1)-(2.6,8)
# --------------------------------------------------------------------------------------
def time_average(x):
    """Time average of each record, Etkin eq. (2.6,1)-(2.6,2).

    Parameters
    ----------
    x : array_like
        Samples on a uniform grid, time along the last axis (1-D, or 2-D for an ensemble).

    Returns
    -------
    float or ndarray
        The mean over the record (a float for 1-D input, one value per row for 2-D).

    See Also
    --------
    ensemble_average
        the average across records at each instant (2.6,3).

    Examples
    --------
    >>> time_average([1.0, 2.0, 3.0, 6.0])
    3.0
    """
    arr = as_array(x, "x", ndim=(1, 2))
    m = arr.mean(axis=-1)
    return float(m) if arr.ndim == 1 else m


def ensemble_average(x):
    """Ensemble average at each time, Etkin eq. (2.6,3): the mean over the records (rows).

    Parameters
    ----------
    x : array_like
        Ensemble, shape (n_records, n_times).

    Returns
    -------
    ndarray
        <u(t)> at each time, shape (n_times,).

    See Also
    --------
    time_average
        the average along each record (2.6,1)-(2.6,2).

    Examples
    --------
    >>> ensemble_average([[1.0, 2.0], [3.0, 6.0]])
    array([2., 4.])
    """
    arr = as_array(x, "x", ndim=2)
    if arr.shape[0] < 2:
        raise ValueError(f"x must hold at least 2 records (rows), got {arr.shape[0]}")
    return arr.mean(axis=0)


@dataclass(frozen=True)
class Correlation:
    """A correlation function on a lag grid.

    Attributes
    ----------
    tau : ndarray
        Lags [s], from -max_lag to +max_lag.
    R : ndarray
        R12(tau) = <v1(t) v2(t + tau)> [(unit)**2].
    """

    tau: np.ndarray
    R: np.ndarray


def autocorrelation(x, dt, max_lag, *, y=None, demean=True):
    """Correlation function estimated by time (and ensemble) averaging, Etkin eq. (2.6,5).

    R12(tau) = <v1(t) v2(t + tau)> is estimated, for each lag k dt, by the average of
    x[n] y[n + k] over the n - |k| overlapping samples (the unbiased time average; rows of a
    2-D input are averaged too). With ``y`` None it is the autocorrelation R11 (2.6,7), even in
    tau; otherwise the cross-correlation, with R12(tau) = R21(-tau) (2.6,8a).

    Parameters
    ----------
    x : array_like
        v1 samples, time along the last axis (1-D, or 2-D ensemble).
    dt : float
        Sample interval [s].
    max_lag : float
        Largest lag [s]; must be shorter than the record.
    y : array_like, optional
        v2 samples, same shape as ``x``.
    demean : bool
        Subtract each record's time average first (Etkin works with v = u - mean).

    Returns
    -------
    Correlation

    See Also
    --------
    spectrum_function
        its Fourier pair (2.6,9), estimated from the same samples.

    Examples
    --------
    >>> c = autocorrelation([1.0, -1.0, 1.0, -1.0, 1.0, -1.0], 0.5, 1.0)
    >>> c.tau
    array([-1. , -0.5,  0. ,  0.5,  1. ])
    >>> c.R
    array([ 1., -1.,  1., -1.,  1.])
    """
    a = as_array(x, "x", ndim=(1, 2), min_size=2)
    b = a if y is None else as_array(y, "y", ndim=(1, 2), min_size=2)
    if b.shape != a.shape:
        raise ValueError(f"y must have the shape of x {a.shape}, got {b.shape}")
    dt = as_scalar(dt, "dt", positive=True)
    max_lag = as_scalar(max_lag, "max_lag", nonnegative=True)
    demean = as_flag(demean, "demean")
    n = a.shape[-1]
    k_max = int(round(max_lag / dt))
    if k_max >= n:
        raise ValueError(f"max_lag must be shorter than the record ({(n - 1) * dt:g} s), "
                         f"got {max_lag:g}")
    a2 = np.atleast_2d(a)
    b2 = np.atleast_2d(b)
    if demean:
        a2 = a2 - a2.mean(axis=-1, keepdims=True)
        b2 = b2 - b2.mean(axis=-1, keepdims=True)
    nfft = int(2 ** math.ceil(math.log2(2 * n)))
    A = np.fft.rfft(a2, nfft, axis=-1)
    B = np.fft.rfft(b2, nfft, axis=-1)
    full = np.fft.irfft(np.conj(A) * B, nfft, axis=-1).mean(axis=0)  # sum_n x[n] y[n+k]
    k = np.arange(-k_max, k_max + 1)
    R = full[k % nfft] / (n - np.abs(k))
    return Correlation(tau=k * dt, R=R)


# --------------------------------------------------------------------------------------
# Spectra, (2.6,9)-(2.6,22)
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Spectrum:
    """A spectrum on a frequency grid, in the convention its producer states.

    Attributes
    ----------
    omega : ndarray
        Frequencies [rad/s] (or f [Hz] where the producer says so), ascending.
    Phi : ndarray
        Spectral density; real for an auto-spectrum, complex for a cross-spectrum.
    """

    omega: np.ndarray
    Phi: np.ndarray


def spectrum_function(x, dt, *, y=None, nperseg=None, noverlap=None, window="hann",
                      detrend="constant"):
    """Etkin's two-sided spectrum function estimated from samples (Welch's method).

    Phi12(omega) = (1/2 pi) integral R12(tau) exp(-i omega tau) d tau, Etkin eq. (2.6,9),
    equivalently the limit of V1T* V2T / (4 pi T), eq. (2.6,21). Computed with
    ``scipy.signal.csd(..., return_onesided=False, scaling="density")`` (a two-sided density
    per Hz, S(f)) and converted: Phi(omega) = S(f) / (2 pi) at omega = 2 pi f. The sum of
    Phi * d omega over the grid equals the record's mean square (2.6,11) (exactly, for a
    boxcar window without overlap; to the window's bias otherwise).

    Parameters
    ----------
    x : array_like
        v1 samples, time along the last axis; rows of a 2-D input are averaged.
    dt : float
        Sample interval [s].
    y : array_like, optional
        v2 samples for the cross-spectrum Phi12 (complex); default the auto-spectrum.
    nperseg : int, optional
        Welch segment length (default: the whole record, a single periodogram).
    noverlap : int, optional
        Samples shared by adjacent segments (default: half a segment, scipy's default).
    window : str
        Window passed to scipy (default "hann").
    detrend : str or False
        Passed to scipy; "constant" removes each segment's mean.

    Returns
    -------
    Spectrum
        ``omega`` [rad/s] ascending from -pi/dt, ``Phi`` [(unit)**2 per rad/s].

    See Also
    --------
    autocorrelation
        its Fourier pair (2.6,10), estimated from the same samples.
    phi_from_onesided_hz
        the same estimate from what scipy.signal.welch returns.

    Examples
    --------
    >>> import numpy as np
    >>> v = np.random.default_rng(0).standard_normal(4096)
    >>> s = spectrum_function(v, 0.01, window="boxcar", detrend=False)
    >>> bool(np.isclose(np.sum(s.Phi) * (s.omega[1] - s.omega[0]), np.mean(v**2)))
    True
    """
    a = as_array(x, "x", ndim=(1, 2), min_size=2)
    b = None if y is None else as_array(y, "y", ndim=(1, 2), min_size=2)
    if b is not None and b.shape != a.shape:
        raise ValueError(f"y must have the shape of x {a.shape}, got {b.shape}")
    dt = as_scalar(dt, "dt", positive=True)
    n = a.shape[-1]
    seg = n if nperseg is None else as_int(nperseg, "nperseg", low=2, high=n)
    over = None if noverlap is None else as_int(noverlap, "noverlap", low=0, high=seg - 1)
    if isinstance(window, (str, tuple)):
        try:
            scipy.signal.get_window(window, seg)
        except (ValueError, TypeError) as exc:
            raise ValueError(f"window must be a name scipy.signal.get_window knows ('hann', "
                             f"'boxcar', ...), got {window!r}") from exc
    elif as_array(window, "window", ndim=1).size != seg:
        raise ValueError(f"window must have nperseg = {seg} values, got {np.size(window)}")
    if detrend is not False and not callable(detrend):
        detrend = as_choice(detrend, "detrend", ("constant", "linear"))
    f, S = scipy.signal.csd(a, a if b is None else b, fs=1.0 / dt, window=window,
                            nperseg=seg, noverlap=over, detrend=detrend, return_onesided=False,
                            scaling="density", axis=-1)
    if S.ndim == 2:
        S = S.mean(axis=0)
    order = np.argsort(f, kind="stable")
    Phi = S[order] / TWO_PI
    if b is None:
        Phi = Phi.real
    return Spectrum(omega=TWO_PI * f[order], Phi=Phi)


def phi_from_onesided_hz(f_hz, G):
    """Etkin's two-sided spectrum per rad/s from a one-sided density per Hz.

    Phi(omega) = G(f) / (4 pi) at omega = 2 pi f: a factor 2 for one- to two-sided and 2 pi
    for per-Hz to per-rad/s. ``scipy.signal.welch`` (default ``return_onesided=True``) gives
    such a G; note that it does not double its f = 0 and Nyquist bins, for which the factor
    is 1/(2 pi) (irrelevant for a density, visible in sums over an estimate).

    Parameters
    ----------
    f_hz : array_like
        Frequencies [Hz], >= 0.
    G : array_like
        One-sided density [(unit)**2 per Hz], same shape.

    Returns
    -------
    Spectrum
        ``omega`` = 2 pi f [rad/s], ``Phi`` [(unit)**2 per rad/s].

    See Also
    --------
    onesided_hz_from_phi
        the inverse conversion.

    Examples
    --------
    >>> s = phi_from_onesided_hz([1.0], [4.0 * 3.141592653589793])
    >>> float(s.omega[0]), float(s.Phi[0])
    (6.283185307179586, 1.0)
    """
    f = as_array(f_hz, "f_hz", nonnegative=True)  # a one-sided spectrum: f >= 0
    g = as_array(G, "G")
    if g.shape != f.shape:
        raise ValueError(f"G must have the shape of f_hz {f.shape}, got {g.shape}")
    return Spectrum(omega=TWO_PI * f, Phi=g / (4.0 * math.pi))


def onesided_hz_from_phi(omega, Phi):
    """One-sided density per Hz, G(f) = 4 pi Phi(omega) at f = omega / (2 pi); the inverse
    of ``phi_from_onesided_hz``.

    Parameters
    ----------
    omega : array_like
        Frequencies [rad/s], >= 0.
    Phi : array_like
        Etkin's two-sided spectrum [(unit)**2 per rad/s], same shape.

    Returns
    -------
    Spectrum
        ``omega`` holds f [Hz] here, ``Phi`` holds G [(unit)**2 per Hz].

    See Also
    --------
    phi_from_onesided_hz
        the inverse conversion.

    Examples
    --------
    >>> s = onesided_hz_from_phi([6.283185307179586], [1.0])
    >>> round(float(s.omega[0]), 12), round(float(s.Phi[0]), 6)
    (1.0, 12.566371)
    """
    w = as_array(omega, "omega", nonnegative=True)  # a one-sided spectrum: omega >= 0
    p = as_array(Phi, "Phi")
    if p.shape != w.shape:
        raise ValueError(f"Phi must have the shape of omega {w.shape}, got {p.shape}")
    return Spectrum(omega=w / TWO_PI, Phi=4.0 * math.pi * p)


def exponential_correlation(tau, sigma, tau_c):
    """R(tau) = sigma**2 exp(-|tau| / tau_c) [(unit)**2]: the exponential-correlation process,
    at lags ``tau`` [s], rms ``sigma`` [unit], correlation time ``tau_c`` [s].

    See Also
    --------
    exponential_spectrum
        its Fourier pair (2.6,9).

    Examples
    --------
    >>> float(exponential_correlation(0.0, 2.0, 1.0))
    4.0
    """
    t = as_array(tau, "tau")
    sigma = as_scalar(sigma, "sigma", nonnegative=True)
    tau_c = as_scalar(tau_c, "tau_c", positive=True)
    return sigma**2 * np.exp(-np.abs(t) / tau_c)


def exponential_spectrum(omega, sigma, tau_c):
    """Etkin spectrum (2.6,9) of ``exponential_correlation``, two-sided per rad/s:
    Phi(omega) = (sigma**2 tau_c / pi) / (1 + (omega tau_c)**2) [(unit)**2 s/rad], at
    ``omega`` [rad/s]. It falls as omega**-2, so the slope variance is infinite.

    See Also
    --------
    exponential_correlation
        its Fourier pair (2.6,10).

    Examples
    --------
    >>> round(float(exponential_spectrum(0.0, 1.0, 3.141592653589793)), 12)
    1.0
    """
    w = as_array(omega, "omega")
    sigma = as_scalar(sigma, "sigma", nonnegative=True)
    tau_c = as_scalar(tau_c, "tau_c", positive=True)
    return (sigma**2 * tau_c / math.pi) / (1.0 + (w * tau_c) ** 2)


def gaussian_correlation(tau, sigma, Omega):
    """R(tau) = sigma**2 exp(-Omega**2 tau**2 / 2) [(unit)**2]: a smooth, differentiable
    process with rms ``sigma`` [unit], bandwidth ``Omega`` [rad/s] and slope rms
    sigma_dot = Omega sigma, at lags ``tau`` [s].

    See Also
    --------
    gaussian_spectrum
        its Fourier pair (2.6,9).

    Examples
    --------
    >>> float(gaussian_correlation(0.0, 3.0, 2.0))
    9.0
    """
    t = as_array(tau, "tau")
    sigma = as_scalar(sigma, "sigma", nonnegative=True)
    Omega = as_scalar(Omega, "Omega", positive=True)
    return sigma**2 * np.exp(-0.5 * (Omega * t) ** 2)


def gaussian_spectrum(omega, sigma, Omega):
    """Etkin spectrum of ``gaussian_correlation``, two-sided per rad/s:
    Phi(omega) = sigma**2 / (sqrt(2 pi) Omega) exp(-omega**2 / (2 Omega**2)), at ``omega``
    [rad/s].

    See Also
    --------
    gaussian_correlation
        its Fourier pair (2.6,10).

    Examples
    --------
    >>> from scipy.integrate import quad
    >>> round(quad(lambda w: gaussian_spectrum(w, 2.0, 5.0), -60, 60)[0], 9)
    4.0
    """
    w = as_array(omega, "omega")
    sigma = as_scalar(sigma, "sigma", nonnegative=True)
    Omega = as_scalar(Omega, "Omega", positive=True)
    return sigma**2 / (math.sqrt(TWO_PI) * Omega) * np.exp(-0.5 * (w / Omega) ** 2)


def second_order_spectrum(omega, sigma, omega_n, zeta):
    """Etkin spectrum of a second-order system (2.4,1) driven by white noise, scaled to rms
    ``sigma`` [unit]: Phi = sigma**2 (2 zeta omega_n**3 / pi) / ((omega_n**2 - omega**2)**2
    + (2 zeta omega_n omega)**2), two-sided per rad/s, at ``omega`` [rad/s], natural
    frequency ``omega_n`` [rad/s], damping ratio ``zeta`` > 0. Slope rms: omega_n sigma.
    A small ``zeta`` gives a narrow-band process, whose peaks and up-crossings pair off.

    Examples
    --------
    >>> round(float(second_order_spectrum(0.0, 1.0, 1.0, 0.5)), 6)  # 2 zeta / pi
    0.31831
    """
    w = as_array(omega, "omega")
    sigma = as_scalar(sigma, "sigma", nonnegative=True)
    omega_n = as_scalar(omega_n, "omega_n", positive=True)
    zeta = as_scalar(zeta, "zeta", positive=True)
    den = (omega_n**2 - w**2) ** 2 + (2.0 * zeta * omega_n * w) ** 2
    return sigma**2 * (2.0 * zeta * omega_n**3 / math.pi) / den


@dataclass(frozen=True)
class SpectralMoments:
    """Rms of a process and of its slope from its spectrum.

    Attributes
    ----------
    sigma : float
        sqrt of the integral of Phi, Etkin eq. (2.6,11) [unit].
    sigma_dot : float
        sqrt of the integral of omega**2 Phi, eq. (2.6,39) [unit/s]; the rms slope sigma_vdot
        (the chapter's name; Etkin's letter is lost in the excerpt).
    """

    sigma: float
    sigma_dot: float


def spectral_moments(spectrum, omega=None, *, omega_max=math.inf):
    """sigma and sigma_dot from a two-sided spectrum, Etkin eq. (2.6,11) and (2.6,39).

    Parameters
    ----------
    spectrum : callable or array_like
        Either Phi(omega) [(unit)**2 per rad/s], a function of an array (integrated by
        ``scipy.integrate.quad`` over (-omega_max, omega_max)), or samples of Phi on the
        uniform grid ``omega`` (summed: Phi d omega).
    omega : array_like, optional
        The grid [rad/s] of sampled ``spectrum`` (required then, ignored for a callable).
    omega_max : float
        Cut-off [rad/s] for a callable (default infinity). Spectra that fall as omega**-2
        or slower (Dryden, von Karman, exponential) have an infinite slope variance; give a
        cut-off for them.

    Returns
    -------
    SpectralMoments

    Examples
    --------
    >>> m = spectral_moments(lambda w: gaussian_spectrum(w, 2.0, 3.0))
    >>> round(m.sigma, 9), round(m.sigma_dot, 9)
    (2.0, 6.0)
    """
    if callable(spectrum):
        wmax = as_scalar(omega_max, "omega_max", positive=True, finite=False)

        def integral(power):
            def f(w):
                phi = float(np.asarray(spectrum(np.asarray(w, dtype=float))))
                if not math.isfinite(phi):
                    raise ValueError(f"spectrum must return finite values, got {phi} at "
                                     f"omega = {w:g}")
                return phi * w**power

            with warnings.catch_warnings():
                warnings.simplefilter("error", scipy.integrate.IntegrationWarning)
                try:
                    val, _ = scipy.integrate.quad(f, 0.0, wmax, limit=400, epsrel=1e-11)
                except scipy.integrate.IntegrationWarning as exc:
                    raise ValueError(
                        f"the integral of omega**{power} Phi does not converge on (0, "
                        f"{wmax:g}); if the spectrum falls as omega**-2 or slower the slope "
                        "variance is infinite: pass a finite omega_max") from exc
            if not math.isfinite(val):
                raise ValueError(f"the integral of omega**{power} Phi is not finite; "
                                 "pass a finite omega_max")
            return 2.0 * val  # Phi is even

        m0, m2 = integral(0), integral(2)
    else:
        Phi = as_array(spectrum, "spectrum", ndim=1, min_size=2)
        if omega is None:
            raise TypeError("omega must be given when spectrum is an array of samples")
        w = as_uniform_grid(omega, "omega")
        if w.shape != Phi.shape:
            raise ValueError(f"omega must have the shape of spectrum {Phi.shape}, got "
                             f"{w.shape}")
        dw = float(np.mean(np.diff(w)))
        m0 = float(np.sum(Phi) * dw)
        m2 = float(np.sum(w**2 * Phi) * dw)
    if m0 < 0 or m2 < 0:
        raise ValueError("spectrum must be non-negative (its integrals are negative)")
    return SpectralMoments(sigma=math.sqrt(m0), sigma_dot=math.sqrt(m2))


# --------------------------------------------------------------------------------------
# Probability densities, (2.6,24)-(2.6,36)
# --------------------------------------------------------------------------------------
def gaussian_pdf(v, sigma):
    """Normal probability density with zero mean, Etkin eq. (2.6,25).

    Parameters
    ----------
    v : array_like
        Values [unit].
    sigma : float
        Standard deviation (the rms, (2.6,26)) [unit], > 0.

    Returns
    -------
    ndarray
        f(v) [1/unit].

    See Also
    --------
    gaussian_cdf
        its integral (2.6,24a).
    normal_pdf
        the n-variable density (2.6,31).

    Examples
    --------
    >>> round(float(gaussian_pdf(0.0, 1.0)), 6)
    0.398942
    """
    v = as_array(v, "v")
    sigma = as_scalar(sigma, "sigma", positive=True)
    return np.exp(-0.5 * (v / sigma) ** 2) / (sigma * math.sqrt(TWO_PI))


def gaussian_cdf(v, sigma):
    """Cumulative distribution F(v) of the zero-mean normal, Etkin eq. (2.6,24a).

    Parameters
    ----------
    v : array_like
        Values [unit].
    sigma : float
        Standard deviation [unit], > 0.

    Returns
    -------
    ndarray
        F(v) = (1 + erf(v / (sigma sqrt 2))) / 2 [-].

    See Also
    --------
    gaussian_pdf
        its derivative, the density (2.6,25).

    Examples
    --------
    >>> float(gaussian_cdf(0.0, 2.0))
    0.5
    """
    v = as_array(v, "v")
    sigma = as_scalar(sigma, "sigma", positive=True)
    return ndtr(v / sigma)


def normal_pdf(v, M):
    """Multivariate normal density with zero mean, Etkin eq. (2.6,31).

    f(v) = (2 pi)**(-n/2) |M|**(-1/2) exp(-v^T M^-1 v / 2), M the matrix of second moments
    <v_i v_j>.

    Parameters
    ----------
    v : array_like
        Points, shape (..., n).
    M : array_like
        Symmetric positive-definite (n, n) matrix of second moments.

    Returns
    -------
    ndarray
        Densities, shape (...).

    See Also
    --------
    bivariate_normal_pdf
        the two-variable case (2.6,32), with the covariances as numbers.
    gaussian_pdf
        the one-variable case (2.6,25).

    Examples
    --------
    >>> round(float(normal_pdf([0.0, 0.0], [[1.0, 0.0], [0.0, 1.0]])), 6)
    0.159155
    """
    M = as_square_matrix(M, "M")
    n = M.shape[0]
    v = as_array(v, "v")
    if v.shape[-1] != n:
        raise ValueError(f"v must have last dimension {n} to match M, got shape {v.shape}")
    if not np.allclose(M, M.T, rtol=1e-12, atol=0.0):
        raise ValueError("M must be symmetric")
    try:
        Lc = np.linalg.cholesky(M)
    except np.linalg.LinAlgError as exc:
        raise ValueError("M must be positive definite (a matrix of second moments)") from exc
    z = np.linalg.solve(Lc, v[..., None])[..., 0]
    logdet = 2.0 * np.sum(np.log(np.diag(Lc)))
    return np.exp(-0.5 * np.sum(z**2, axis=-1) - 0.5 * logdet - 0.5 * n * math.log(TWO_PI))


def _broadcastable(a, b, a_name, b_name):
    try:
        np.broadcast_shapes(a.shape, b.shape)
    except ValueError as exc:
        raise ValueError(f"{b_name} must broadcast with {a_name}: got shapes {b.shape} and "
                         f"{a.shape}") from exc


def bivariate_normal_pdf(v1, v2, sigma1, sigma2, sigma12=0.0):
    """Bivariate normal density, Etkin eq. (2.6,32).

    f = exp(-(sigma2**2 v1**2 - 2 sigma12 v1 v2 + sigma1**2 v2**2) / (2 D)) / (2 pi sqrt D),
    D = sigma1**2 sigma2**2 - sigma12**2 (the OCR's "012" is sigma12 = <v1 v2>).

    Parameters
    ----------
    v1, v2 : array_like
        Values (broadcast together) [unit].
    sigma1, sigma2 : float
        Standard deviations [unit], > 0.
    sigma12 : float
        Covariance <v1 v2> [unit**2]; |sigma12| < sigma1 sigma2.

    Returns
    -------
    ndarray
        f(v1, v2) [1/unit**2].

    See Also
    --------
    normal_pdf
        any number of variables, from the matrix of second moments (2.6,31).
    two_time_pdf
        the special case sigma1 = sigma2, sigma12 = R(tau) (2.6,33).
    slope_joint_pdf
        the special case of a value and its slope, sigma12 = 0 (2.6,36).

    Examples
    --------
    >>> round(float(bivariate_normal_pdf(0.0, 0.0, 1.0, 1.0)), 6)
    0.159155
    """
    v1 = as_array(v1, "v1")
    v2 = as_array(v2, "v2")
    _broadcastable(v1, v2, "v1", "v2")
    s1 = as_scalar(sigma1, "sigma1", positive=True)
    s2 = as_scalar(sigma2, "sigma2", positive=True)
    s12 = as_scalar(sigma12, "sigma12")
    D = s1**2 * s2**2 - s12**2
    if not D > 0:
        raise ValueError(f"sigma12 must satisfy |sigma12| < sigma1 sigma2 = {s1 * s2:g}, got "
                         f"{s12:g}")
    q = s2**2 * v1**2 - 2.0 * s12 * v1 * v2 + s1**2 * v2**2
    return np.exp(-q / (2.0 * D)) / (TWO_PI * math.sqrt(D))


def two_time_pdf(v1, v2, sigma, R):
    """Joint density of v(t) and v(t + tau), Etkin eq. (2.6,33): (2.6,32) with sigma1 =
    sigma2 = sigma and sigma12 = R(tau). Its contours are ellipses with axes at 45 degrees.

    Parameters
    ----------
    v1, v2 : array_like
        v(t) and v(t + tau) [unit].
    sigma : float
        Rms of the process [unit].
    R : float
        Autocorrelation at the lag, R(tau) [unit**2]; |R| < sigma**2.

    Returns
    -------
    ndarray
        f(v1, v2; tau) [1/unit**2].

    See Also
    --------
    bivariate_normal_pdf
        the general two-variable density (2.6,32).

    Examples
    --------
    >>> round(float(two_time_pdf(0.0, 0.0, 1.0, 0.0)), 6)
    0.159155
    """
    sigma = as_scalar(sigma, "sigma", positive=True)
    R = as_scalar(R, "R")
    if not abs(R) < sigma**2:
        raise ValueError(f"R must satisfy |R| < sigma**2 = {sigma**2:g}, got {R:g}")
    return bivariate_normal_pdf(v1, v2, sigma, sigma, R)


def slope_joint_pdf(v, vdot, sigma, sigma_dot):
    """Joint density of a stationary Gaussian process and its slope, Etkin eq. (2.6,36).

    Because <v vdot> = 0 (2.6,35) they are independent: f(v, vdot) = f(v) f(vdot) =
    exp(-(v**2/sigma**2 + vdot**2/sigma_dot**2) / 2) / (2 pi sigma sigma_dot).

    Parameters
    ----------
    v : array_like
        Values [unit].
    vdot : array_like
        Slopes [unit/s].
    sigma : float
        Rms of v [unit].
    sigma_dot : float
        Rms of the slope (2.6,39) [unit/s], sigma_vdot (the chapter's name; Etkin's letter is
        lost in the excerpt).

    Returns
    -------
    ndarray
        f(v, vdot) [1/(unit**2/s)].

    See Also
    --------
    bivariate_normal_pdf
        the general two-variable density (2.6,32).

    Examples
    --------
    >>> round(float(slope_joint_pdf(0.0, 0.0, 1.0, 1.0)), 6)
    0.159155
    """
    v = as_array(v, "v")
    vdot = as_array(vdot, "vdot")
    _broadcastable(v, vdot, "v", "vdot")
    sigma = as_scalar(sigma, "sigma", positive=True)
    sigma_dot = as_scalar(sigma_dot, "sigma_dot", positive=True)
    return (np.exp(-0.5 * ((v / sigma) ** 2 + (vdot / sigma_dot) ** 2))
            / (TWO_PI * sigma * sigma_dot))


# --------------------------------------------------------------------------------------
# Sample paths
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ProcessRecord:
    """Sampled path(s) of a random process: the library's one record type of sampled signals.

    Returned by ``gaussian_process`` (synthesis from a spectrum) and by
    ``flightlib.turbulence.simulate_filter`` (a shaping filter's output).

    Attributes
    ----------
    t : ndarray
        Times [s], shape (n,).
    x : ndarray
        Samples, shape (n,) or (n_paths, n): time along the last axis.
    """

    t: np.ndarray
    x: np.ndarray


def _synthesis_grid(spectrum, duration, dt):
    """The frequency grid of `gaussian_process`: ``(N, d_omega, k, Phi(k d_omega))``."""
    if not callable(spectrum):
        raise TypeError(f"spectrum must be a callable Phi(omega), got {type(spectrum).__name__}")
    duration = as_scalar(duration, "duration", positive=True)
    dt = as_scalar(dt, "dt", positive=True)
    N = int(round(duration / dt))
    if N < 4:
        raise ValueError(f"duration must hold at least 4 samples of dt, got {duration / dt:g}")
    d_omega = TWO_PI / (N * dt)
    k = np.arange(N // 2 + 1)
    phi = as_array(spectrum(k * d_omega), "spectrum(omega)", nonnegative=True)
    if phi.shape != k.shape:
        raise ValueError(f"spectrum must return values of the shape of its argument {k.shape}, "
                         f"got {phi.shape}")
    return N, d_omega, k, phi


def gaussian_process(spectrum: Callable, duration, dt, rng=None, *, n_paths=None):
    """Sample paths of a stationary Gaussian process with a given Etkin spectrum.

    The discrete form of the Fourier-Stieltjes integral (2.6,4): x(t) = sum_k c_k
    exp(i omega_k t) on the grid omega_k = 2 pi k / (N dt), |k| <= N/2, with independent
    complex Gaussian c_k (c_-k = c_k*) of mean square E|c_k|**2 = Phi(omega_k) d omega, so
    that by (2.6,15) E[x**2] = sum_k Phi(omega_k) d omega, the Riemann sum of (2.6,11).
    Computed with one inverse real FFT. The path is periodic with period N dt (choose
    ``duration`` many correlation times long) and holds no power above the Nyquist frequency
    pi/dt (choose ``dt`` so that Phi is negligible there).

    Parameters
    ----------
    spectrum : callable
        Phi(omega), Etkin's two-sided spectrum [(unit)**2 per rad/s], evaluated on an array.
    duration : float
        Record length [s]; N = round(duration / dt) samples.
    dt : float
        Sample interval [s].
    rng : int or numpy.random.Generator, optional
        Seed or generator for ``numpy.random.default_rng``.
    n_paths : int, optional
        Number of independent paths (rows); default one path of shape (N,).

    Returns
    -------
    ProcessRecord

    See Also
    --------
    flightlib.turbulence.simulate_filter
        exact samples of a shaping filter's output, for rational spectra; it returns the same
        ProcessRecord.

    Examples
    --------
    >>> rec = gaussian_process(lambda w: gaussian_spectrum(w, 1.0, 2.0), 500.0, 0.05, rng=1)
    >>> rec.x.shape, round(float(rec.t[1]), 2)
    ((10000,), 0.05)
    """
    N, d_omega, k, phi = _synthesis_grid(spectrum, duration, dt)
    rows = 1 if n_paths is None else as_int(n_paths, "n_paths", low=1)
    gen = as_generator(rng)
    z = gen.standard_normal((rows, k.size)) + 1j * gen.standard_normal((rows, k.size))
    c = np.sqrt(phi * d_omega / 2.0) * z
    # Real coefficients at omega = 0 and (N even) at the Nyquist frequency.
    c[:, 0] = np.sqrt(phi[0] * d_omega) * z[:, 0].real
    if N % 2 == 0:
        c[:, -1] = np.sqrt(phi[-1] * d_omega) * z[:, -1].real
    x = np.fft.irfft(c * N, n=N, axis=-1)
    t = dt * np.arange(N)
    return ProcessRecord(t=t, x=x[0] if n_paths is None else x)


def synthesis_correlation(spectrum: Callable, duration, dt, lags):
    """Correlation coefficients of `gaussian_process`'s samples at ``lags`` steps of ``dt``.

    The exact ones of the synthesised sequence (not of the continuous process): the grid sum
    of ``Phi(omega_k) cos(omega_k m dt)`` over the same lines, weighted 1 at omega = 0 and at
    the Nyquist frequency and 2 elsewhere, as the generator's coefficients are. The spectrum is
    cut at the Nyquist frequency ``pi / dt``, so at small lags they differ from the continuous
    process's rho(m dt) by what lies beyond it.

    Returns
    -------
    ndarray
        rho at each lag (1 at lag 0).

    Examples
    --------
    >>> rho = synthesis_correlation(lambda w: gaussian_spectrum(w, 1.0, 2.0), 500.0, 0.05,
    ...                             [0, 1])
    >>> rho.round(4).tolist()
    [1.0, 0.995]
    """
    N, d_omega, k, phi = _synthesis_grid(spectrum, duration, dt)
    dt = as_scalar(dt, "dt", positive=True)
    m = as_array(lags, "lags", ndim=(0, 1))
    weight = np.where((k == 0) | (2 * k == N), 1.0, 2.0) * phi
    total = weight.sum()
    if total <= 0:
        raise ValueError("spectrum must be positive somewhere on the grid, got zero everywhere")
    return np.array([float(np.sum(weight * np.cos(k * d_omega * lag * dt)) / total)
                     for lag in np.atleast_1d(m)])
