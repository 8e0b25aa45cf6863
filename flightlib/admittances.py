r"""Closed-form responses of the building blocks: first- and second-order systems.

Etkin (1972) section 3.4. Every high-order transfer function is a chain of first- and
second-order factors (3.4,3) and Fig. 3.8, so their admittances carry the whole theory:

* first order, G = 1/(s + 1/T) (3.4,9): impulsive admittance h = e^{-t/T} (3.4,10), indicial
  admittance A = T(1 - e^{-t/T}) (3.4,20); frequency response G/K = 1/(1 + i omega T)
  (3.4,29) with M = (1 + omega^2 T^2)^{-1/2}, phi = -arctan(omega T) (3.4,30);
* second order, G = 1/(s^2 + 2 zeta omega_n s + omega_n^2) (3.4,11): h = e^{nt} sin(omega t)/omega
  (3.4,12) for zeta < 1, its sinh form (3.4,13) for zeta > 1, t e^{-omega_n t} at zeta = 1;
  A(t) from (3.4,21) and (2.5,5); M and phi of (3.4,32) with u = omega/omega_n.

The static gain K = G(0) is T (first order) and 1/omega_n^2 (second order); M = |G|/K is the
magnification factor and phi the phase angle by which the output leads the input (3.4,26).
Responses are zero for t < 0. The second-order formulas are written so that they stay
accurate through zeta = 1 (``numpy.sinc`` and ``numpy.expm1`` remove the 0/0).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._validation import as_array, as_scalar

__all__ = [
    "first_order_impulse",
    "first_order_indicial",
    "second_order_impulse",
    "second_order_indicial",
    "FrequencyResponse",
    "first_order_frequency_response",
    "second_order_frequency_response",
    "resonance_peak",
    "singularity_frequency_response",
]


@dataclass(frozen=True)
class FrequencyResponse:
    """Steady sinusoidal response G(i omega) = K M e^{i phi}, Etkin (3.4,26).

    Attributes
    ----------
    omega : ndarray
        Circular frequency [rad/s].
    M : ndarray
        Magnification factor |G| / K [-] (inf at an undamped resonance).
    phi : ndarray
        Phase angle [rad] by which the output leads the input.
    K : float
        Static gain G(0).
    """

    omega: np.ndarray
    M: np.ndarray
    phi: np.ndarray
    K: float

    @property
    def G_over_K(self) -> np.ndarray:
        """The vector G(i omega)/K = M e^{i phi} of the Nyquist diagram (Figs 3.13, 3.15)."""
        with np.errstate(invalid="ignore"):
            return self.M * np.exp(1j * self.phi)

    @property
    def decibels(self) -> np.ndarray:
        """20 log10 M [dB] (Fig. 3.14b)."""
        with np.errstate(divide="ignore"):
            return 20 * np.log10(self.M)


def _time(t) -> np.ndarray:
    return as_array(t, "t")


def first_order_impulse(t, T) -> np.ndarray:
    """Impulsive admittance of G = 1/(s + 1/T): h = e^{-t/T} for t >= 0, Etkin (3.4,10).

    Parameters
    ----------
    t : array_like
        Times [s].
    T : float
        Time constant [s] (eigenvalue lambda = -1/T), positive.

    Returns
    -------
    ndarray, shape of t [1/s per unit impulse, i.e. output units per (input units s)]

    Examples
    --------
    >>> first_order_impulse([0.0, 2.0], 2.0).round(6).tolist()
    [1.0, 0.367879]
    """
    tt = _time(t)
    T = as_scalar(T, "T", positive=True)
    return np.where(tt >= 0, np.exp(-np.maximum(tt, 0) / T), 0.0)


def first_order_indicial(t, T) -> np.ndarray:
    """Indicial admittance of G = 1/(s + 1/T): A = T (1 - e^{-t/T}), Etkin (3.4,20), Fig. 3.9b.

    Examples
    --------
    >>> first_order_indicial([0.0, 1e6], 2.0).tolist()
    [0.0, 2.0]
    """
    tt = _time(t)
    T = as_scalar(T, "T", positive=True)
    return np.where(tt >= 0, -T * np.expm1(-np.maximum(tt, 0) / T), 0.0)


def _second_order_parts(tt, zeta, omega_n):
    """e^{lambda_1 t} times (sin(omega t)/omega or sinh(omega' t)/omega') and the cos/cosh
    companion, accurate across zeta = 1. Returns (damped_sin, damped_cos), both at t >= 0."""
    t = np.maximum(tt, 0.0)
    n = -zeta * omega_n
    disc = 1.0 - zeta * zeta
    if disc > 0:  # underdamped (3.4,12): e^{nt} sin(wt)/w, e^{nt} cos(wt)
        w = omega_n * np.sqrt(disc)
        env = np.exp(n * t)
        return env * t * np.sinc(w * t / np.pi), env * np.cos(w * t)
    if disc == 0:  # critical: t e^{nt}
        env = np.exp(n * t)
        return env * t, env
    # overdamped (3.4,13): roots l1 = n + w', l2 = n - w'; with E = e^{-2 w' t},
    # e^{nt} sinh(w't)/w' = e^{l1 t} (1 - E)/(2 w'), e^{nt} cosh(w't) = e^{l1 t} (1 + E)/2
    wp = omega_n * np.sqrt(-disc)
    e1 = np.exp((n + wp) * t)
    em = np.expm1(-2 * wp * t)
    return e1 * (-em) / (2 * wp), e1 * (2 + em) / 2


def second_order_impulse(t, zeta, omega_n) -> np.ndarray:
    """Impulsive admittance of G = 1/(s^2 + 2 zeta omega_n s + omega_n^2), Etkin (3.4,11)-(3.4,13).

    h = e^{nt} sin(omega t)/omega with n = -zeta omega_n, omega = omega_n (1 - zeta^2)^{1/2}
    for zeta < 1 (3.4,12); t e^{-omega_n t} at zeta = 1; e^{nt} sinh(omega' t)/omega' with
    omega' = omega_n (zeta^2 - 1)^{1/2} for zeta > 1 (3.4,13). Negative zeta (unstable) is
    allowed.

    Parameters
    ----------
    t : array_like
        Times [s].
    zeta : float
        Damping ratio [-].
    omega_n : float
        Undamped natural frequency [rad/s], positive.

    Returns
    -------
    ndarray, shape of t [s per unit impulse]

    Examples
    --------
    >>> round(float(second_order_impulse(1.0, 1.0, 1.0)), 6)     # t e^{-t}
    0.367879
    """
    tt = _time(t)
    zeta = as_scalar(zeta, "zeta")
    omega_n = as_scalar(omega_n, "omega_n", positive=True)
    s, _ = _second_order_parts(tt, zeta, omega_n)
    return np.where(tt >= 0, s, 0.0)


def second_order_indicial(t, zeta, omega_n) -> np.ndarray:
    """Indicial admittance of the second-order system, Etkin (3.4,21) and (2.5,5), Fig. 3.11.

    A(t) = omega_n^{-2} {1 - e^{nt}[cos omega t - n sin(omega t)/omega]}, which for zeta < 1 is
    Etkin's 1 - e^{-zeta omega_n t}[cos omega t + zeta (1 - zeta^2)^{-1/2} sin omega t], and the
    cosh/sinh form for zeta > 1. Final value K = 1/omega_n^2 for zeta > 0.

    Examples
    --------
    >>> round(float(second_order_indicial(np.pi, 0.0, 1.0)), 12)   # undamped: maximum 2/omega_n^2
    2.0
    """
    tt = _time(t)
    zeta = as_scalar(zeta, "zeta")
    omega_n = as_scalar(omega_n, "omega_n", positive=True)
    s, c = _second_order_parts(tt, zeta, omega_n)
    n = -zeta * omega_n
    return np.where(tt >= 0, (1.0 - (c - n * s)) / omega_n**2, 0.0)


def _omega(omega) -> np.ndarray:
    return as_array(omega, "omega", nonnegative=True)   # [rad/s]


def first_order_frequency_response(omega, T) -> FrequencyResponse:
    """M and phi of G = T/(1 + T s), Etkin (3.4,28)-(3.4,30), Figs 3.13 and 3.14.

    M = (1 + omega^2 T^2)^{-1/2}, phi = -arctan(omega T); K = T.

    Examples
    --------
    >>> fr = first_order_frequency_response([1.0], 1.0)
    >>> round(float(fr.M[0]), 4), round(float(np.degrees(fr.phi[0])), 1)
    (0.7071, -45.0)
    """
    w = _omega(omega)
    T = as_scalar(T, "T", positive=True)
    x = w * T
    return FrequencyResponse(w, 1.0 / np.sqrt(1.0 + x * x), -np.arctan(x), T)


def second_order_frequency_response(omega, zeta, omega_n) -> FrequencyResponse:
    """M and phi of G = 1/(s^2 + 2 zeta omega_n s + omega_n^2), Etkin (3.4,31)-(3.4,32).

    With u = omega/omega_n: M = [(1 - u^2)^2 + 4 zeta^2 u^2]^{-1/2},
    phi = -arctan[2 zeta u / (1 - u^2)] taken continuously from 0 to -180 deg (for zeta > 0);
    K = 1/omega_n^2. M is inf at u = 1 when zeta = 0.

    Examples
    --------
    >>> fr = second_order_frequency_response([1.0], 0.2, 1.0)
    >>> float(fr.M[0]), float(np.degrees(fr.phi[0]))
    (2.5, -90.0)
    """
    w = _omega(omega)
    zeta = as_scalar(zeta, "zeta")
    omega_n = as_scalar(omega_n, "omega_n", positive=True)
    u = w / omega_n
    d2 = (1.0 - u * u) ** 2 + 4.0 * zeta * zeta * u * u
    M = np.divide(1.0, np.sqrt(d2), out=np.full_like(d2, np.inf), where=d2 > 0)
    phi = -np.arctan2(2.0 * zeta * u, 1.0 - u * u)
    return FrequencyResponse(w, M, phi, 1.0 / omega_n**2)


def resonance_peak(zeta) -> tuple[float, float]:
    """Frequency ratio and height of the resonance peak of M, from (3.4,32).

    u_peak = (1 - 2 zeta^2)^{1/2} and M_max = 1 / (2 zeta (1 - zeta^2)^{1/2}) for
    0 < zeta < 1/sqrt(2); for larger zeta M falls monotonically and (0.0, 1.0) is returned.

    Examples
    --------
    >>> tuple(round(v, 4) for v in resonance_peak(0.2))
    (0.9592, 2.5516)
    """
    zeta = as_scalar(zeta, "zeta", positive=True)
    if zeta >= np.sqrt(0.5):
        return 0.0, 1.0
    return float(np.sqrt(1 - 2 * zeta**2)), float(1 / (2 * zeta * np.sqrt(1 - zeta**2)))


def singularity_frequency_response(omega, zeros, poles, gain: float = 1.0):
    """|G(i omega)| and arg G from the vectors to the poles and zeros, Etkin Fig. 3.12b.

    G = K' prod(s - z_j) / prod(s - lambda_i); with s - lambda_i = rho_i e^{i alpha_i} and
    s - z_j = r_j e^{i beta_j} at s = i omega, |G| = |K'| prod r_j / prod rho_i and
    arg G = sum beta_j - sum alpha_i (+ pi if K' < 0).

    Parameters
    ----------
    omega : array_like, shape (N,)
        Circular frequencies [rad/s].
    zeros, poles : array_like of complex
        z_j and lambda_i [1/s].
    gain : float
        K' (not the static gain).

    Returns
    -------
    magnitude : ndarray, shape (N,)
    phase : ndarray, shape (N,)
        [rad], the sum of angles, each followed continuously along the omega grid (not
        wrapped to (-pi, pi]).

    Examples
    --------
    >>> mag, ph = singularity_frequency_response([1.0], [], [-1.0])
    >>> round(float(mag[0]), 4), round(float(np.degrees(ph[0])), 1)
    (0.7071, -45.0)
    """
    w = as_array(omega, "omega", ndim=1)
    z = as_array(zeros, "zeros", ndim=1, min_size=0, complex_ok=True).astype(complex)
    p = as_array(poles, "poles", ndim=1, min_size=0, complex_ok=True).astype(complex)
    gain = as_scalar(gain, "gain")
    if gain == 0:
        raise ValueError("gain must be nonzero")
    s = 1j * w[:, None]
    # each angle is followed continuously along the grid, so that a singularity passed on
    # the right (a zero in the right half plane) shows its 180 deg swing without a jump
    r, beta = np.abs(s - z), np.unwrap(np.angle(s - z), axis=0)
    rho, alpha = np.abs(s - p), np.unwrap(np.angle(s - p), axis=0)
    magnitude = abs(gain) * np.prod(r, axis=1) / np.prod(rho, axis=1)
    phase = beta.sum(axis=1) - alpha.sum(axis=1) + (np.pi if gain < 0 else 0.0)
    return magnitude, phase
