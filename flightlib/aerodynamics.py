"""Aerodynamic transfer functions of a thin aerofoil and a strip wing: Barlow (1970) §5.3.3.

Theodorsen's function C(k), the Sears function S(k) for a sinusoidal upwash gust, Liepmann's
approximation to |S|, and the strip-theory wing transfer function of Barlow's eq. (29)
(Liepmann's eq. (14a)), the constant-parameter case that the propeller of
`flightlib.propeller` generalises. Time dependence e^{+j omega t}; reduced frequencies on the
semichord, k = omega c / (2 U).
"""

from __future__ import annotations

import numpy as np
from scipy.special import hankel2

from ._validation import as_array, as_choice, as_scalar

__all__ = ["theodorsen", "sears", "sears_liepmann", "wing_gust_lift"]


def theodorsen(k) -> np.ndarray:
    """Theodorsen's function C(k) = H1(k) / (H1(k) + j H0(k)), Hankel functions of the 2nd kind.

    Time dependence e^{+j omega t}; k = omega b / U is the reduced frequency on the semichord b.

    See Also
    --------
    sears : the gust-entry function, built from C(k) and J_0, J_1.

    Examples
    --------
    >>> c = theodorsen(0.5)
    >>> round(float(c.real), 4), round(float(c.imag), 4)     # Theodorsen's table: F, G
    (0.5979, -0.1507)
    """
    k = as_array(k, "k", positive=True)      # C(0) = 1 is a limit, not a value
    H0, H1 = hankel2(0, k), hankel2(1, k)
    return H1 / (H1 + 1j * H0)


def sears(k, *, reference: str = "midchord") -> np.ndarray:
    r"""Sears function S(k): lift of a thin aerofoil entering a sinusoidal upwash gust.

    .. math:: S(k) = \frac{2}{\pi k \left[H_0^{(2)}(k) - j H_1^{(2)}(k)\right]}
              = \left[J_0(k) - j J_1(k)\right] C(k) + j J_1(k)

    The lift per unit span is ``pi rho c U w0 S(k) e^{j omega t}`` for the gust
    ``w0 e^{j omega (t - x/U)}``, x measured aft from the **mid-chord** (Barlow eq. (29) uses
    this S at k = pi k_x c, i.e. omega c / 2U). With ``reference="leading-edge"`` the gust phase
    is referred to the leading edge instead: ``S_LE(k) = S(k) e^{-j k}``, whose phase tends to
    -pi/4 at large k while the mid-chord phase winds round the origin.

    Parameters
    ----------
    k : array_like
        Reduced frequency omega c / (2 U) [-]. S(0) = 1; S(-k) = conj(S(k)).
    reference : {"midchord", "leading-edge"}

    Returns
    -------
    ndarray of complex

    See Also
    --------
    sears_liepmann : Liepmann's approximation to the modulus.
    theodorsen : the circulatory lift function C(k) of the second closed form.

    Examples
    --------
    >>> round(float(abs(sears(1.0))), 4)
    0.3896
    """
    k = as_array(k, "k")
    ref = as_choice(reference, "reference", ("midchord", "leading-edge"))
    ka = np.abs(k)
    out = np.ones(ka.shape, dtype=complex)
    pos = ka > 0
    kk = ka[pos]
    out[pos] = 2.0 / (np.pi * kk * (hankel2(0, kk) - 1j * hankel2(1, kk)))
    out = np.where(k < 0, np.conj(out), out)
    if ref == "leading-edge":
        out = out * np.exp(-1j * k)
    return out


def sears_liepmann(k) -> np.ndarray:
    """Liepmann's approximation to the modulus of the Sears function, |S|^2 ~ 1/(1 + 2 pi k).

    Returns |S(k)| ~ (1 + 2 pi |k|)^(-1/2): exact at k = 0, and with the right large-k limit
    1/sqrt(2 pi k) (Liepmann 1952).

    See Also
    --------
    sears : the exact function, complex.

    Examples
    --------
    >>> round(float(sears_liepmann(10.0)), 4), round(float(abs(sears(10.0))), 4)
    (0.1252, 0.1261)
    """
    k = as_array(k, "k")
    return 1.0 / np.sqrt(1.0 + 2.0 * np.pi * np.abs(k))


def wing_gust_lift(k_x, k_y, *, chord, semispan, speed, rho=1.225) -> np.ndarray:
    """Strip-theory lift of a rectangular wing per unit gust, Barlow eq. (29) (Liepmann (14a)).

    ``H(f_o, k, 0) = pi rho c U S(pi k_x c) sin(2 pi k_y b) / (pi k_y) delta(k_x U - f_o)``:
    one output line at f_o = k_x U [Hz], with this weight [N per m/s].

    Parameters
    ----------
    k_x, k_y : array_like
        Gust wave numbers along and across the flight path [cycles/m].
    chord, semispan : float
        c and b [m]; the span is 2 b.
    speed : float
        U [m/s].
    rho : float
        Air density [kg/m^3].

    Examples
    --------
    >>> lift = wing_gust_lift(0.0, 0.0, chord=1.0, semispan=5.0, speed=50.0)
    >>> round(float(lift.real), 3)     # pi rho c U * 2b: the quasi-steady value
    1924.226
    """
    kx = as_array(k_x, "k_x")
    ky = as_array(k_y, "k_y")
    try:
        np.broadcast_shapes(kx.shape, ky.shape)
    except ValueError as exc:
        raise ValueError(f"k_x and k_y must broadcast together, got shapes {kx.shape} and "
                         f"{ky.shape}") from exc
    c = as_scalar(chord, "chord", positive=True)
    b = as_scalar(semispan, "semispan", positive=True)
    U = as_scalar(speed, "speed", positive=True)
    rho = as_scalar(rho, "rho", positive=True)
    span = 2.0 * b * np.sinc(2.0 * ky * b)            # sin(2 pi k_y b) / (pi k_y)
    return np.pi * rho * c * U * sears(np.pi * kx * c) * span
