"""Tests of flightlib.aerodynamics: Sears, Theodorsen, Liepmann and Barlow's eq. (29)."""

import mpmath
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from flightlib.aerodynamics import sears, sears_liepmann, theodorsen, wing_gust_lift

# -- Sears function ---------------------------------------------------------------------------

def _sears_mpmath(k):
    """30-digit reference: S = 2 / (pi k (H0 - j H1)), H = J - j Y (2nd kind)."""
    with mpmath.workdps(30):
        k = mpmath.mpf(k)
        H0 = mpmath.besselj(0, k) - 1j * mpmath.bessely(0, k)
        H1 = mpmath.besselj(1, k) - 1j * mpmath.bessely(1, k)
        return complex(2 / (mpmath.pi * k * (H0 - 1j * H1)))


@pytest.mark.parametrize("k", [1e-3, 0.04, 0.1, 0.5, 1.0, 3.0, 10.0, 50.0])
def test_sears_against_high_precision_reference(k):
    # scipy's Hankel functions are good to ~1e-15; mpmath at 30 digits is the reference
    assert sears(k)[()] == pytest.approx(_sears_mpmath(k), rel=1e-13)


def test_sears_two_closed_forms_agree():
    # S = [J0 - j J1] C + j J1 (Sears 1941 with Theodorsen's C) against the Hankel form
    from scipy.special import jv

    k = np.geomspace(1e-3, 100, 200)
    other = (jv(0, k) - 1j * jv(1, k)) * theodorsen(k) + 1j * jv(1, k)
    np.testing.assert_allclose(sears(k), other, rtol=1e-12)


@pytest.mark.parametrize("k, F, G", [(0.1, 0.8319, -0.1723), (0.5, 0.5979, -0.1507),
                                     (1.0, 0.5394, -0.1003)])
def test_theodorsen_against_tabulated_values(k, F, G):
    # Theodorsen (1935) table of C(k) = F + jG, 4 decimals: tolerance half a unit in the 4th
    c = theodorsen(k)[()]
    assert abs(c.real - F) <= 5e-5 and abs(c.imag - G) <= 5e-5


def test_sears_against_the_bessel_j_y_form_of_theodorsen():
    # an independent route: Theodorsen's C = F + jG written with J and Y in real arithmetic
    # (F = [J1 (J1 + Y0) + Y1 (Y1 - J0)] / D, G = -[Y1 Y0 + J1 J0] / D,
    # D = (J1 + Y0)^2 + (Y1 - J0)^2), then S = (J0 - j J1) C + j J1; rounding of ~10 Bessel
    # values of relative accuracy 1e-15 each
    from scipy.special import jv, yv

    k = np.geomspace(1e-3, 100, 200)
    J0, J1, Y0, Y1 = jv(0, k), jv(1, k), yv(0, k), yv(1, k)
    D = (J1 + Y0) ** 2 + (Y1 - J0) ** 2
    C = (J1 * (J1 + Y0) + Y1 * (Y1 - J0)) / D - 1j * (Y1 * Y0 + J1 * J0) / D
    np.testing.assert_allclose(theodorsen(k), C, rtol=1e-12)
    np.testing.assert_allclose(sears(k), (J0 - 1j * J1) * C + 1j * J1, rtol=1e-12)


def test_sears_limits_and_reference_point():
    assert sears(0.0)[()] == 1.0
    assert sears(1e-9)[()] == pytest.approx(1.0, abs=1e-7)      # S = 1 - O(k log k)
    for k in (10.0, 100.0, 1000.0):
        # |S| -> 1/sqrt(2 pi k), correction O(1/k^2) (3.1e-4 at k = 10)
        assert abs(sears(k)[()]) * np.sqrt(2 * np.pi * k) == pytest.approx(1.0, abs=1 / k**2)
        # referred to the leading edge the phase tends to -pi/4, correction ~ 1/(8k)
        phase = np.angle(sears(k, reference="leading-edge")[()])
        assert phase == pytest.approx(-np.pi / 4, abs=0.2 / k)
    k = np.linspace(0.1, 5, 7)
    np.testing.assert_allclose(sears(k, reference="leading-edge"), sears(k) * np.exp(-1j * k))


@settings(deadline=None, max_examples=40)
@given(k=st.floats(1e-6, 1e3))
def test_sears_is_a_contraction_with_conjugate_symmetry(k):
    s = sears(k)[()]
    assert 0 < abs(s) <= 1
    assert sears(-k)[()] == pytest.approx(np.conj(s), rel=1e-14)
    assert abs(sears(1.01 * k)[()]) < abs(s)                       # |S| decreases


def test_liepmann_approximation():
    k = np.geomspace(1e-4, 1e3, 4001)
    ratio = sears_liepmann(k) / np.abs(sears(k))
    assert sears_liepmann(0.0)[()] == 1.0
    # largest error found: 7.52 % near k = 0.24; assert under 8 %
    assert np.abs(ratio - 1).max() < 0.08
    assert ratio[-1] == pytest.approx(1.0, abs=1e-3)      # same 1/sqrt(2 pi k) limit


def test_wing_eq29_span_factor_and_single_line():
    c, b, U, rho = 1.2, 6.0, 60.0, 1.1
    kx, ky = 0.05, 0.03
    lift = wing_gust_lift(kx, ky, chord=c, semispan=b, speed=U, rho=rho)[()]
    # strips: each has Sears lift pi rho c U S(pi kx c) w(y); sum over 4000 midpoint strips
    y = np.linspace(-b, b, 4001)
    ym, dy = 0.5 * (y[1:] + y[:-1]), np.diff(y)
    t = np.arange(64) / (64 * kx * U)             # one period of the encounter frequency
    strip = np.pi * rho * c * U * sears(np.pi * kx * c)[()]
    L_t = strip * np.exp(2j * np.pi * kx * U * t) * np.sum(np.exp(2j * np.pi * ky * ym) * dy)
    spectrum = np.fft.fft(L_t) / t.size
    assert np.flatnonzero(np.abs(spectrum) > 1e-9 * abs(lift)).tolist() == [1]   # f_o = kx U
    # midpoint rule error ~ (2 pi ky dy)^2 / 24 = 5e-9 relative
    assert spectrum[1] == pytest.approx(lift, rel=1e-7)
    # k_y -> 0: the span integral tends to 2b, and at f_o = 0 the quasi-steady lift
    assert wing_gust_lift(0.0, 0.0, chord=c, semispan=b, speed=U, rho=rho)[()] == pytest.approx(
        np.pi * rho * c * U * 2 * b, rel=1e-14)


def test_sears_bad_inputs():
    with pytest.raises(ValueError, match="k"):
        sears([np.inf])
    with pytest.raises(ValueError, match="reference"):
        sears(1.0, reference="quarter-chord")
    with pytest.raises(ValueError, match="chord"):
        wing_gust_lift(0.1, 0.1, chord=0.0, semispan=1.0, speed=10.0)
    with pytest.raises(ValueError, match="k"):
        theodorsen(0.0)
    with pytest.raises(TypeError, match="k"):
        sears("fast")
