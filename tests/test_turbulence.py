"""Tests of flightlib.turbulence: gust spectra in every convention and their shaping filters."""

from __future__ import annotations

import math

import control
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad
from scipy.special import gamma

from flightlib import turbulence as tb

SPECTRA = (tb.dryden_spectrum, tb.von_karman_spectrum)
CASES = [(fn, form, comp) for fn in SPECTRA for form in tb.FORMS for comp in tb.COMPONENTS]
IDS = [f"{fn.__name__}-{form}-{comp}" for fn, form, comp in CASES]

# Parameters far from 1 so that a misplaced L, V or pi cannot cancel out.
SIGMA, L, V = 3.7, 41.3, 237.0


def _area(f, lo, hi):
    # Split at 0 and integrate the tails separately; quad to 1e-12 relative, far below the
    # 1e-6 the tests require.
    return quad(f, lo, hi, limit=500, epsabs=0.0, epsrel=1e-12)[0]


@pytest.mark.parametrize(("fn", "form", "comp"), CASES, ids=IDS)
@pytest.mark.parametrize("speed", [None, V], ids=["spatial", "temporal"])
def test_parseval_two_sided_and_one_sided(fn, form, comp, speed):
    # Etkin eq. (2.6,11): the area under the two-sided spectrum over (-inf, inf) is sigma^2;
    # the documents' one-sided form has the same area over (0, inf).
    two = _area(lambda x: fn(x, SIGMA, L, component=comp, V=speed, form=form),
                -np.inf, 0.0) + _area(lambda x: fn(x, SIGMA, L, component=comp, V=speed,
                                                   form=form), 0.0, np.inf)
    one = _area(lambda x: fn(x, SIGMA, L, component=comp, V=speed, form=form, onesided=True),
                0.0, np.inf)
    assert two == pytest.approx(SIGMA**2, rel=1e-6)
    assert one == pytest.approx(SIGMA**2, rel=1e-6)


@pytest.mark.parametrize(("fn", "form", "comp"), CASES, ids=IDS)
def test_two_sided_is_even_half_and_temporal_is_spatial_over_V(fn, form, comp):
    Om = np.logspace(-5, 1, 50)
    one = fn(Om, SIGMA, L, component=comp, form=form, onesided=True)
    two = fn(Om, SIGMA, L, component=comp, form=form)
    np.testing.assert_allclose(two, one / 2, rtol=1e-14)
    np.testing.assert_allclose(fn(-Om, SIGMA, L, component=comp, form=form), two, rtol=1e-14)
    # Phi(omega) d omega = Phi(Omega) d Omega with omega = V Omega.
    np.testing.assert_allclose(fn(Om * V, SIGMA, L, component=comp, V=V, form=form), two / V,
                               rtol=1e-14)


def test_dryden_matches_the_printed_formulas_of_both_documents():
    Om = np.logspace(-4, 0, 30)
    s2 = SIGMA**2
    # MIL-F-8785C, one-sided, L_u = L_v = L_w = L.
    u = s2 * (2 * L / math.pi) / (1 + (L * Om) ** 2)
    w_8785 = s2 * (L / math.pi) * (1 + 3 * (L * Om) ** 2) / (1 + (L * Om) ** 2) ** 2
    # MIL-HDBK-1797, one-sided, in its own L_w (= L_u / 2 at high altitude).
    w_1797 = s2 * (2 * L / math.pi) * (1 + 12 * (L * Om) ** 2) / (1 + 4 * (L * Om) ** 2) ** 2
    for form in tb.FORMS:
        np.testing.assert_allclose(
            tb.dryden_spectrum(Om, SIGMA, L, component="u", form=form, onesided=True), u,
            rtol=1e-14)
    np.testing.assert_allclose(tb.dryden_spectrum(Om, SIGMA, L, component="w",
                                                  form="MIL-F-8785C", onesided=True),
                               w_8785, rtol=1e-14)
    np.testing.assert_allclose(tb.dryden_spectrum(Om, SIGMA, L, component="v",
                                                  form="MIL-HDBK-1797", onesided=True),
                               w_1797, rtol=1e-14)


@pytest.mark.parametrize("fn", SPECTRA)
@pytest.mark.parametrize("comp", ["v", "w"])
def test_the_two_forms_are_the_same_turbulence_with_L_halved(fn, comp):
    # 1797's L_v = L_w = L_u / 2 is 8785C's L: the spectra must coincide.
    Om = np.logspace(-5, 1, 40)
    a = fn(Om, SIGMA, 2 * L, component=comp, form="MIL-F-8785C")
    b = fn(Om, SIGMA, L, component=comp, form="MIL-HDBK-1797")
    np.testing.assert_allclose(a, b, rtol=1e-14)


def test_von_karman_constant_and_printed_rounding():
    # a = Gamma(1/3) / (sqrt(pi) Gamma(5/6)); the documents print 1.339.
    assert tb.VON_KARMAN_A == pytest.approx(gamma(1 / 3) / (math.sqrt(math.pi) * gamma(5 / 6)),
                                            rel=1e-15)
    assert round(tb.VON_KARMAN_A, 3) == 1.339
    # With the printed 1.339 the u area would be a / 1.339 times sigma^2 (1.1e-5 off).
    Om = np.logspace(-4, 0, 20)
    printed = SIGMA**2 * (2 * L / math.pi) / (1 + (1.339 * L * Om) ** 2) ** (5 / 6)
    ours = tb.von_karman_spectrum(Om, SIGMA, L, component="u", onesided=True)
    np.testing.assert_allclose(ours, printed, rtol=3e-5)  # (1.339/a)^(5/3) - 1 < 3e-5


@pytest.mark.parametrize(("fn", "slope_u", "slope_w"),
                         [(tb.dryden_spectrum, -2.0, -2.0),
                          (tb.von_karman_spectrum, -5.0 / 3.0, -5.0 / 3.0)])
def test_high_frequency_slopes(fn, slope_u, slope_w):
    # Dryden falls as Omega^-2; von Karman as Omega^-5/3 (Kolmogorov's inertial range).
    Om = np.array([1e4, 1e5]) / L
    for comp, slope in (("u", slope_u), ("w", slope_w)):
        phi = fn(Om, SIGMA, L, component=comp)
        measured = np.log(phi[1] / phi[0]) / np.log(10.0)
        assert measured == pytest.approx(slope, abs=1e-3)  # 1e-3: the next term is O(x^-2)


@pytest.mark.parametrize("noise", list(tb.NOISE_CONVENTIONS))
@pytest.mark.parametrize("form", tb.FORMS)
@pytest.mark.parametrize("comp", tb.COMPONENTS)
def test_dryden_filter_has_exactly_the_spectrum_and_variance(noise, form, comp):
    H = tb.dryden_filter(SIGMA, L, V, component=comp, form=form, noise=noise)
    assert isinstance(H, control.TransferFunction)
    omega = np.logspace(-3, 3, 60) * V / L
    q = tb.noise_strength(noise)
    shaped = np.abs(H(1j * omega)) ** 2 * q / (2 * math.pi)  # Phi_y = |H|^2 Phi_n
    target = tb.dryden_spectrum(omega, SIGMA, L, component=comp, V=V, form=form)
    np.testing.assert_allclose(shaped, target, rtol=1e-12)
    # Lyapunov: A P + P A^T + Q B B^T = 0, variance C P C^T = sigma^2.
    assert tb.filter_variance(H, noise=noise) == pytest.approx(SIGMA**2, rel=1e-10)


@settings(deadline=None, max_examples=30)
@given(sigma=st.floats(0.01, 30.0), ell=st.floats(1.0, 3000.0), speed=st.floats(1.0, 400.0),
       comp=st.sampled_from(tb.COMPONENTS), form=st.sampled_from(tb.FORMS))
def test_dryden_filter_variance_property(sigma, ell, speed, comp, form):
    H = tb.dryden_filter(sigma, ell, speed, component=comp, form=form, noise="unit")
    assert tb.filter_variance(H, noise="unit") == pytest.approx(sigma**2, rel=1e-8)


@settings(deadline=None, max_examples=25)
@given(sigma=st.floats(0.1, 10.0), ell=st.floats(1.0, 3000.0),
       comp=st.sampled_from(tb.COMPONENTS), form=st.sampled_from(tb.FORMS),
       fn=st.sampled_from(SPECTRA))
def test_spectrum_parseval_property(sigma, ell, comp, form, fn):
    area = 2 * _area(lambda x: fn(x, sigma, ell, component=comp, form=form), 0.0, np.inf)
    assert area == pytest.approx(sigma**2, rel=1e-6)


@pytest.mark.parametrize("form", tb.FORMS)
@pytest.mark.parametrize("comp", tb.COMPONENTS)
def test_von_karman_filter_approximates_the_spectrum(form, comp):
    H = tb.von_karman_filter(SIGMA, L, V, component=comp, form=form)
    ell = tb.effective_scale(L, comp, form)
    omega = np.logspace(-2, np.log10(3.0), 80) * V / ell  # 0.01 <= ell Omega <= 3
    shaped = np.abs(H(1j * omega)) ** 2 * tb.noise_strength("MIL") / (2 * math.pi)
    target = tb.von_karman_spectrum(omega, SIGMA, L, component=comp, V=V, form=form)
    # The handbook's rational fits are within 3.5 % over this band (measured: 3.3 % for u,
    # 1.7 % for v, w); outside it they fall as omega^-2 instead of omega^-5/3.
    np.testing.assert_allclose(shaped, target, rtol=0.035)
    # Their variance is not sigma^2: Lyapunov equals the integral of their own spectrum.
    var = tb.filter_variance(H)
    integral = 2 * _area(lambda w: abs(H(1j * w)) ** 2 / 2, 0.0, np.inf)
    assert var == pytest.approx(integral, rel=1e-8)
    assert 0.95 * SIGMA**2 < var < SIGMA**2  # measured 0.969 (u) and 0.962 (v, w)


def test_simulated_dryden_records_have_the_analytic_autocorrelation():
    # Closed forms (Dryden, 8785C letters, xi = V |tau| / ell):
    #   R_u = sigma^2 exp(-xi),  R_w = sigma^2 exp(-xi) (1 - xi / 2).
    sigma, ell, speed, dt, n = 2.0, 300.0, 150.0, 0.5, 20000
    T = ell / speed
    lags = np.array([0, 1, 2, 4, 8])
    xi = lags * dt / T
    for comp, R in (("u", np.exp(-xi)), ("w", np.exp(-xi) * (1 - xi / 2))):
        H = tb.dryden_filter(sigma, ell, speed, component=comp, form="MIL-F-8785C",
                             noise="unit")
        rec = tb.simulate_filter(H, 8 * dt, dt, rng=7, n_records=n, noise="unit")
        assert rec.x.shape == (n, 9)
        est = np.mean(rec.x[:, [0]] * rec.x[:, lags], axis=0) / sigma**2
        # Ensemble estimate over n independent records: the standard error of the mean of
        # y0 yk / sigma^2 is at most sqrt((1 + rho^2) / n) <= sqrt(2/n); allow 4 of them.
        np.testing.assert_allclose(est, R, atol=4 * math.sqrt(2 / n))
        # Stationary from the first sample: the variance at t = 0 and at the end agree.
        v = rec.x.var(axis=0) / sigma**2
        np.testing.assert_allclose(v[[0, -1]], 1.0, atol=4 * math.sqrt(2 / n))


def test_simulate_filter_is_seeded_and_shaped():
    H = tb.dryden_filter(1.0, 300.0, 100.0)
    a = tb.simulate_filter(H, 10.0, 0.1, rng=3)
    b = tb.simulate_filter(H, 10.0, 0.1, rng=3)
    np.testing.assert_array_equal(a.x, b.x)
    assert a.x.shape == a.t.shape == (101,)
    assert a.t[-1] == pytest.approx(10.0)


def test_effective_scale_and_noise_strength():
    assert tb.effective_scale(100.0, "u", "MIL-HDBK-1797") == 100.0
    assert tb.effective_scale(100.0, "w", "MIL-HDBK-1797") == 200.0
    assert tb.effective_scale(100.0, "v", "MIL-F-8785C") == 100.0
    assert tb.noise_strength("MIL") == pytest.approx(math.pi)
    assert tb.noise_strength("unit") == 1.0
    assert tb.noise_strength("etkin") == pytest.approx(2 * math.pi)


@pytest.mark.parametrize("fn", SPECTRA)
def test_spectrum_bad_inputs(fn):
    with pytest.raises(ValueError, match="sigma"):
        fn(1.0, -1.0, 100.0)
    with pytest.raises(ValueError, match="L"):
        fn(1.0, 1.0, 0.0)
    with pytest.raises(ValueError, match="L"):
        fn(1.0, 1.0, -5.0)
    with pytest.raises(ValueError, match="component"):
        fn(1.0, 1.0, 100.0, component="x")
    with pytest.raises(ValueError, match="form"):
        fn(1.0, 1.0, 100.0, form="MIL-STD-210")
    with pytest.raises(ValueError, match="frequency"):
        fn([1.0, np.nan], 1.0, 100.0)
    with pytest.raises(ValueError, match="frequency"):
        fn([-1.0, 1.0], 1.0, 100.0, onesided=True)
    with pytest.raises(ValueError, match="V"):
        fn(1.0, 1.0, 100.0, V=0.0)
    with pytest.raises(TypeError, match="frequency"):
        fn("fast", 1.0, 100.0)
    with pytest.raises(TypeError, match="onesided"):
        fn(1.0, 1.0, 100.0, onesided="yes")


def test_filter_bad_inputs():
    with pytest.raises(ValueError, match="sigma"):
        tb.dryden_filter(-1.0, 100.0, 50.0)
    with pytest.raises(ValueError, match="L"):
        tb.von_karman_filter(1.0, 0.0, 50.0)
    with pytest.raises(ValueError, match="V"):
        tb.dryden_filter(1.0, 100.0, -50.0)
    with pytest.raises(ValueError, match="noise"):
        tb.dryden_filter(1.0, 100.0, 50.0, noise="pink")
    with pytest.raises(ValueError, match="strictly proper"):
        tb.filter_variance(control.tf([1.0, 0.0], [1.0, 1.0]))
    with pytest.raises(ValueError, match="stable"):
        tb.filter_variance(control.tf([1.0], [1.0, -1.0]))
    with pytest.raises(TypeError, match="system"):
        tb.filter_variance([1.0, 2.0])
    H = tb.dryden_filter(1.0, 100.0, 50.0)
    with pytest.raises(ValueError, match="dt"):
        tb.simulate_filter(H, 1.0, 2.0)
    with pytest.raises(ValueError, match="duration"):
        tb.simulate_filter(H, -1.0, 0.1)
    with pytest.raises(ValueError, match="n_records"):
        tb.simulate_filter(H, 1.0, 0.1, n_records=0)


# -- the isotropic energy spectrum (used by flightlib.propeller) --------------------------------

def test_energy_spectrum_against_closed_forms():
    # E = k^3 d/dk (k^-1 dPhi_u/dk) done by sympy on the printed two-sided forms
    import sympy

    k, ell, a = sympy.symbols("k ell a", positive=True)
    forms = {"von-karman": ell / sympy.pi / (1 + (a * ell * k) ** 2) ** sympy.Rational(5, 6),
             "dryden": ell / sympy.pi / (1 + (ell * k) ** 2)}
    for model, phi in forms.items():
        E = sympy.lambdify((k, ell, a),
                           sympy.simplify(k**3 * sympy.diff(sympy.diff(phi, k) / k, k)))
        kk = np.geomspace(0.05, 50, 30) / 10.0
        exact = E(kk, 10.0, tb.VON_KARMAN_A)
        # five-point differences with relative step 1e-2: truncation ~1e-8 relative
        np.testing.assert_allclose(tb.energy_spectrum(kk, 1.0, 10.0, model=model), exact,
                                   rtol=1e-6)


def test_energy_spectrum_reproduces_the_transverse_spectrum():
    # isotropy: Phi_w(k1) = integral over the plane of E/(4 pi k^2)(1 - k2^2/k^2); compare with
    # chapter 2's w spectrum (MIL-F-8785C, same L): Phi_22 = 1/2 int_k1^inf E/k (1 + k1^2/k^2) dk
    for model, fn in (("von-karman", tb.von_karman_spectrum),
                      ("dryden", tb.dryden_spectrum)):
        for k1 in (0.01, 0.1, 1.0):
            def integrand(k, model=model, k1=k1):
                E = tb.energy_spectrum(k, 1.3, 10.0, model=model)[()]
                return E / k * (1 + k1**2 / k**2) / 4

            val = quad(integrand, k1, np.inf, limit=400)[0]
            ref = fn(k1, 1.3, 10.0, component="w", form="MIL-F-8785C")[()]
            assert val == pytest.approx(ref, rel=1e-5)


def test_random_fourier_modes_are_isotropic_and_keep_the_energy_below_k_max():
    from scipy.integrate import quad

    from flightlib.turbulence import energy_spectrum, random_fourier_modes

    modes = random_fourier_modes(4000, 1.0, 1.0, 3.0, rng=7)
    k = np.linalg.norm(modes.wavevector, axis=1)
    assert np.allclose(np.linalg.norm(modes.direction, axis=1), 1.0)
    assert np.allclose(np.sum(modes.wavevector * modes.direction, axis=1), 0.0, atol=1e-12)
    assert k.max() <= 3.0
    # energy below k_max by adaptive quadrature, against the tabulated trapezoid (4000 geometric
    # points: relative error well below 1e-4)
    below = quad(lambda q: energy_spectrum(q, 1.0, 1.0), 0, 2 * np.pi * 3.0, limit=200)[0]
    assert modes.energy_fraction == pytest.approx(below / 1.5, rel=1e-4)
    # the directions are uniform on the sphere: each component's mean square is 1/3, within 4
    # standard errors (the square of a uniform-sphere component has variance 4/45)
    khat = modes.wavevector / k[:, None]
    se = np.sqrt(4 / 45 / len(k))
    assert np.all(np.abs(np.mean(khat**2, axis=0) - 1 / 3) < 4 * se)
    # |k| follows E: the share of modes below k_max / 3 is the energy share there, within 4 s.e.
    share = quad(lambda q: energy_spectrum(q, 1.0, 1.0), 0, 2 * np.pi * 1.0, limit=200)[0] / below
    assert abs(np.mean(k < 1.0) - share) < 4 * np.sqrt(share * (1 - share) / len(k))
