"""Extremes of a stationary Gaussian process: level crossings, peaks, failure probability.

The concept of this module is the *extreme-value* side of Etkin, *Dynamics of Atmospheric
Flight* (1972), sec. 2.6, eq. (2.6,41)-(2.6,54): what a designer asks of a random response
once its spectrum is known. How often is a level crossed (Rice's rate, (2.6,41)-(2.6,43)),
how long between crossings (the return period, (2.6,44)), how high do the peaks go ((2.6,45)),
how likely is at least one crossing, a "failure", in a given exposure ((2.6,46)-(2.6,52)),
and are the intervals of that argument independent (the characteristic time, (2.6,53)-
(2.6,54)). ``count_upcrossings`` and ``count_peaks`` count the same events on sampled paths,
so that each formula can be checked against a simulation.

The statistics these formulas take as input (averages, correlation, spectra, densities and
sample paths) are the concern of ``flightlib.random_processes``; this module only needs two
numbers from them: ``sigma``, the rms of the process (2.6,26), and ``sigma_dot``, the rms of
its slope, sigma_vdot of (2.6,36)-(2.6,39) (the chapter's name; Etkin's letter is lost in
the excerpt), which ``random_processes.spectral_moments`` returns. Arrays hold time along the
last axis.
"""

from __future__ import annotations

import math

import numpy as np
import scipy.integrate

from flightlib._validation import as_array, as_choice, as_increasing, as_int, as_scalar

__all__ = [
    "crossing_rate",
    "return_period",
    "peak_distribution",
    "failure_probability",
    "characteristic_time",
    "count_upcrossings",
    "count_peaks",
    "sampled_peak_ratio",
]

TWO_PI = 2.0 * math.pi


def _extreme_args(level, sigma, sigma_dot):
    v = as_array(level, "level")
    sigma = as_scalar(sigma, "sigma", positive=True)
    sigma_dot = as_scalar(sigma_dot, "sigma_dot", positive=True)
    return v, sigma, sigma_dot


def crossing_rate(level, sigma, sigma_dot, *, direction="up"):
    """Average number of crossings of a level per unit time (Rice), Etkin eq. (2.6,42)-(2.6,43).

    Up-crossings ("positive events"): (1 / 2 pi) (sigma_dot / sigma) exp(-v**2 / 2 sigma**2);
    both directions: twice that (N(v)/T of (2.6,42)).

    Parameters
    ----------
    level : array_like
        Level v [unit].
    sigma : float
        Rms of the process [unit].
    sigma_dot : float
        Rms of its slope [unit/s] (2.6,39).
    direction : {"up", "both"}

    Returns
    -------
    ndarray
        Crossings per second [1/s].

    See Also
    --------
    return_period
        its reciprocal (2.6,44).
    count_upcrossings
        the same events counted on sampled paths.

    Examples
    --------
    >>> round(float(crossing_rate(0.0, 1.0, 6.283185307179586)), 12)
    1.0
    """
    v, sigma, sigma_dot = _extreme_args(level, sigma, sigma_dot)
    direction = as_choice(direction, "direction", ("up", "both"))
    rate = sigma_dot / (TWO_PI * sigma) * np.exp(-0.5 * (v / sigma) ** 2)
    return rate if direction == "up" else 2.0 * rate


def return_period(level, sigma, sigma_dot):
    """Mean time between up-crossings of a level, Etkin eq. (2.6,44).

    r(v) = 2 pi (sigma / sigma_dot) exp(v**2 / 2 sigma**2); r(0) = 2 pi sigma / sigma_dot.

    Parameters
    ----------
    level : array_like
        Level v [unit].
    sigma : float
        Rms of the process [unit].
    sigma_dot : float
        Rms of its slope [unit/s].

    Returns
    -------
    ndarray
        r(v) [s].

    See Also
    --------
    crossing_rate
        its reciprocal, Rice's rate (2.6,43).

    Examples
    --------
    >>> round(float(return_period(0.0, 1.0, 1.0)), 6)
    6.283185
    """
    v, sigma, sigma_dot = _extreme_args(level, sigma, sigma_dot)
    return TWO_PI * sigma / sigma_dot * np.exp(0.5 * (v / sigma) ** 2)


def peak_distribution(level, sigma, sigma_dot):
    """Approximate density of peaks per unit time, Etkin eq. (2.6,45).

    For high levels nearly every peak above v follows an up-crossing of v, so the number of
    peaks above v per unit time is about 1/r(v), and the density of peak heights per unit
    time is -d(1/r)/dv = (sigma_dot / (2 pi sigma**3)) v exp(-v**2 / 2 sigma**2) (a
    Rayleigh shape, Fig. 2.12). Negative for v < 0, where the approximation has no meaning.

    Parameters
    ----------
    level : array_like
        Peak height v [unit].
    sigma : float
        Rms of the process [unit].
    sigma_dot : float
        Rms of its slope [unit/s].

    Returns
    -------
    ndarray
        Peaks per second per unit of v [1/(s unit)].

    See Also
    --------
    count_peaks
        the peaks counted on sampled paths.

    Examples
    --------
    >>> import math
    >>> p = peak_distribution(1.0, 1.0, 2 * math.pi)  # sigma r(0) p = (v/s) exp(-(v/s)^2/2)
    >>> round(float(p), 4)
    0.6065
    """
    v, sigma, sigma_dot = _extreme_args(level, sigma, sigma_dot)
    return sigma_dot / (TWO_PI * sigma**3) * v * np.exp(-0.5 * (v / sigma) ** 2)


def failure_probability(level, sigma, sigma_dot, duration, *, n_intervals=None):
    """Probability of at least one up-crossing of ``level`` in ``duration``, Etkin
    eq. (2.6,48)-(2.6,52).

    p = 1 - exp(-t1 / r(v)) (2.6,51b)-(2.6,52), the zero-event Poisson probability
    subtracted from one; with ``n_intervals`` = n, the finite form (2.6,49),
    p = 1 - (1 - t1 / (n r))**n, which needs t1 / n < r (condition (i) of the text).

    Parameters
    ----------
    level : array_like
        Level v [unit].
    sigma : float
        Rms of the process [unit].
    sigma_dot : float
        Rms of its slope [unit/s].
    duration : float
        Exposure time t1 [s], >= 0.
    n_intervals : int, optional
        Number of independent intervals n for (2.6,49); default the limit n -> inf.

    Returns
    -------
    ndarray
        p(v, t1) [-].

    See Also
    --------
    return_period
        the r(v) that enters p = 1 - exp(-t1 / r).

    Examples
    --------
    >>> import math
    >>> r0 = return_period(0.0, 1.0, 1.0)
    >>> round(float(failure_probability(0.0, 1.0, 1.0, float(r0))), 4)  # 1 - 1/e
    0.6321
    """
    v, sigma, sigma_dot = _extreme_args(level, sigma, sigma_dot)
    t1 = as_scalar(duration, "duration", nonnegative=True)
    r = return_period(v, sigma, sigma_dot)
    if n_intervals is None:
        return -np.expm1(-t1 / r)
    n = as_int(n_intervals, "n_intervals", low=1)
    x = t1 / (n * r)
    if np.any(x >= 1.0):
        raise ValueError(f"n_intervals must make each interval t1/n shorter than r(v) "
                         f"(condition (i)); got t1/n = {t1 / n:g} s with r = {r.min():g} s")
    return -np.expm1(n * np.log1p(-x))


def characteristic_time(tau, rho):
    """Characteristic correlation time, Etkin eq. (2.6,54): the area under rho(tau) on
    tau >= 0, i.e. the width of a unit-height rectangle of equal area (Fig. 2.15).

    Parameters
    ----------
    tau : array_like
        Increasing lags from 0 [s] (a grid long enough for rho to have died out).
    rho : array_like
        Correlation coefficient R(tau)/sigma**2 (2.6,8) on ``tau``.

    Returns
    -------
    float
        tau* [s].

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0.0, 40.0, 40001)
    >>> round(characteristic_time(t, np.exp(-t / 2.0)), 6)
    2.0
    """
    t = as_increasing(tau, "tau", nonnegative=True)
    r = as_array(rho, "rho", ndim=1, min_size=2)
    if r.shape != t.shape:
        raise ValueError(f"rho must have the shape of tau {t.shape}, got {r.shape}")
    if t[0] != 0.0:
        raise ValueError(f"tau must start at 0, got tau[0] = {t[0]!r}")
    return float(scipy.integrate.trapezoid(r, t))


def count_upcrossings(x, level):
    """Number of up-crossings of ``level`` in each record: samples with x[k] < level <=
    x[k + 1]. The Monte Carlo counterpart of ``crossing_rate`` times the duration.

    Parameters
    ----------
    x : array_like
        Samples, time along the last axis (1-D or 2-D).
    level : float
        Level [unit].

    Returns
    -------
    int or ndarray of int
        Count per record.

    See Also
    --------
    crossing_rate
        the rate predicted from sigma and sigma_dot (2.6,43).

    Examples
    --------
    >>> count_upcrossings([0.0, 2.0, 0.0, 2.0, 3.0], 1.0)
    2
    """
    a = as_array(x, "x", ndim=(1, 2), min_size=2)
    level = as_scalar(level, "level")
    n = np.sum((a[..., :-1] < level) & (a[..., 1:] >= level), axis=-1)
    return int(n) if a.ndim == 1 else n


def count_peaks(x, level=-math.inf):
    """Number of local maxima above ``level`` in each record (x[k-1] < x[k] >= x[k+1]).

    Parameters
    ----------
    x : array_like
        Samples, time along the last axis (1-D or 2-D).
    level : float
        Count only peaks with x[k] > level (default: all).

    Returns
    -------
    int or ndarray of int
        Count per record.

    See Also
    --------
    peak_distribution
        the distribution predicted for high levels (2.6,45).

    Examples
    --------
    >>> count_peaks([0.0, 2.0, 0.0, 0.5, 0.0], 1.0)
    1
    """
    a = as_array(x, "x", ndim=(1, 2), min_size=3)
    level = as_scalar(level, "level", finite=False)
    mid = a[..., 1:-1]
    is_peak = (mid > a[..., :-2]) & (mid >= a[..., 2:]) & (mid > level)
    n = np.sum(is_peak, axis=-1)
    return int(n) if a.ndim == 1 else n


def sampled_peak_ratio(rho_1, rho_2):
    """Peaks above the mean per up-crossing of it, of a stationary Gaussian *sequence*.

    What `count_peaks` (with ``level=0``) and `count_upcrossings` (``level=0``) count on
    samples ``v_k`` whose correlation coefficients at one and two steps are ``rho_1`` and
    ``rho_2``. A sample is a peak above the mean when ``v_k - v_{k-1}``, ``v_k - v_{k+1}`` and
    ``v_k`` are all positive: the orthant probability of a trivariate normal with correlations
    ``r_ij``, ``1/8 + (arcsin r_12 + arcsin r_13 + arcsin r_23) / (4 pi)``. An up-crossing of
    the mean between two samples has probability ``arccos(rho_1) / (2 pi)``. On a finely
    sampled path the ratio tends to Rice's continuous ``(1 + N_1)/2``; on a coarse one the
    samples miss maxima and it is smaller.

    Returns
    -------
    (ratio, p_peak, p_up) : tuple of float
        The ratio, and the two probabilities per sample.

    Examples
    --------
    Independent samples: a sample is the largest of three and positive with probability
    1/3 - 1/24 = 7/24, and an up-crossing has probability 1/4:

    >>> round(sampled_peak_ratio(0.0, 0.0)[0] * 6, 12)
    7.0
    """
    r1 = as_scalar(rho_1, "rho_1", low=-1.0, high=1.0)
    r2 = as_scalar(rho_2, "rho_2", low=-1.0, high=1.0)
    if r1 >= 1.0:
        raise ValueError(f"rho_1 must be below 1 (samples that are not all equal), got {r1}")
    cov = np.array([[2 * (1 - r1), 1 - 2 * r1 + r2, 1 - r1],
                    [1 - 2 * r1 + r2, 2 * (1 - r1), 1 - r1],
                    [1 - r1, 1 - r1, 1.0]])
    corr = cov / np.sqrt(np.outer(np.diag(cov), np.diag(cov)))
    if np.any(np.linalg.eigvalsh(corr) < -1e-12):
        raise ValueError(f"rho_1 = {r1} and rho_2 = {r2} are not the correlations of a "
                         f"stationary sequence (their covariance is not positive semidefinite)")
    r = np.clip(corr[np.triu_indices(3, 1)], -1.0, 1.0)
    p_peak = float(1 / 8 + np.arcsin(r).sum() / (4 * math.pi))
    p_up = math.acos(r1) / TWO_PI
    return p_peak / p_up, p_peak, p_up
