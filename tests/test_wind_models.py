"""Tests of flightlib.wind_models: the shaping filter and its exact statistics (NASA/Hayes report
sections II-III, Appendix II)."""

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from flightlib import wind_models as wm
from flightlib import wind_synthesis as ws
from tests.helpers import WIND_H as H


def constant_filter(a0=0.5, a1=1.2, b0=2.0, b1=0.7):
    k = np.linspace(0.0, 40.0, 9)
    one = np.ones_like(k)
    return wm.ShapingFilter(k, a0 * one, a1 * one, b0 * one, b1 * one)


def test_truth_has_the_report_features(wind_truth):
    # Report section III: variance largest between 10 and 11 km, winds correlated over km.
    f, C, v = wind_truth
    assert 10.0 <= H[np.argmax(v)] <= 11.0
    rho = C[100, 1:] / np.sqrt(C[100, 100] * v[1:])        # v = 0 at h = 0
    assert rho[89] > 0.6 and rho[109] > 0.6   # +-1 km


def test_covariance_is_symmetric_psd_with_the_variance_on_its_diagonal(wind_truth):
    f, C, v = wind_truth
    assert np.allclose(C, C.T, rtol=0, atol=1e-12 * C.max())
    assert np.allclose(np.diag(C), v, rtol=1e-12)
    # PSD up to round-off of a 201x201 matrix
    assert np.linalg.eigvalsh(C).min() > -1e-9 * C.max()


def test_constant_filter_reaches_the_stationary_variance():
    # Closed form for y'' + a1 y' + a0 y = b1 x' + b0 x with R_x = delta:
    # sigma^2 = (b0^2/a0 + b1^2) / (2 a1). At h = 40 the start-up transient is ~exp(-a1 h)
    # = exp(-48), so 1e-8 is the integrator's tolerance, not the physics.
    f = constant_filter()
    v = wm.filter_variance(f, np.linspace(0, 40, 81))
    assert v[-1] == pytest.approx((2.0**2 / 0.5 + 0.7**2) / (2 * 1.2), rel=1e-8)
    # A looser integrator tolerance moves the result by about that tolerance, no more.
    v6 = wm.filter_variance(f, np.linspace(0, 40, 81), rtol=1e-6)
    assert v6[-1] == pytest.approx(v[-1], rel=1e-4)


def test_covariance_equation_holds_below_the_diagonal(wind_truth):
    # Appendix II: D(p, h) C(h, tau) = 0 for h > tau, at h = 12 km, tau = 8 km. Five-point
    # differences on the 0.1 km grid leave an O(dh^4) residual; 1e-4 of the largest term
    # bounds it.
    f, C, _ = wind_truth
    i, j, dh = 120, 80, 0.1
    c_m2, c_m1, c_0, c_p1, c_p2 = C[i - 2: i + 3, j]
    d1 = (c_m2 - 8 * c_m1 + 8 * c_p1 - c_p2) / (12 * dh)
    d2 = (-c_m2 + 16 * c_m1 - 30 * c_0 + 16 * c_p1 - c_p2) / (12 * dh**2)
    c = f.coefficients(H[i])
    resid = d2 + c["a1"] * d1 + c["a0"] * c_0
    assert abs(resid) < 1e-4 * abs(d2) + 1e-4 * abs(c_0)


def test_slope_jump_across_the_diagonal_is_minus_b1_squared():
    # Appendix III: dC/dh1|+ - dC/dh1|- = -b1(h2)^2. One-sided first differences at
    # dh = 0.02 km have an O(dh) error: 2 %.
    f = wm.truth_filter()
    h = np.linspace(0.0, 10.0, 501)
    C = wm.filter_covariance(f, h)
    for j in (200, 400):                   # 4 and 8 km
        plus = (C[j + 1, j] - C[j, j]) / 0.02
        minus = (C[j, j] - C[j - 1, j]) / 0.02
        b1 = f.coefficients(h[j])["b1"]
        assert plus - minus == pytest.approx(-(b1**2), rel=0.02)


def test_simulated_ensemble_variance_matches_within_sampling_error(wind_truth):
    # Sample variance of n Gaussian values: relative standard error sqrt(2/n).
    # Five altitudes at 4 standard errors each: a false alarm has probability < 3e-4.
    f, _, v = wind_truth
    n = 400
    y = wm.simulate_profiles(f, H, n, rng=20260)
    s = ws.ensemble_statistics(y, H)
    for k in (20, 60, 100, 140, 180):
        assert abs(s.variance[k] / v[k] - 1) < 4 * np.sqrt(2 / n)
    assert np.all(np.abs(s.mean[1:] / np.sqrt(v[1:])) < 4 / np.sqrt(n))


@settings(deadline=None, max_examples=15)
@given(a0=st.floats(0.1, 2.0), a1=st.floats(0.3, 3.0), b0=st.floats(-3, 3),
       b1=st.floats(0.1, 3.0))
def test_constant_filter_state_form_matches_its_stationary_variance(a0, a1, b0, b1):
    # Invariant: the realization B = [b1, b0 - a1 b1] reproduces the closed-form stationary
    # variance for any stable constant coefficients. The slowest pole must have decayed by
    # h = 40 km: with |Re p| > 0.25 the transient is below exp(-2 * 0.25 * 40) = 2e-9.
    assume(np.max(np.roots([1.0, a1, a0]).real) < -0.25)
    f = constant_filter(a0, a1, b0, b1)
    v = wm.filter_variance(f, np.linspace(0, 40, 41))[-1]
    assert v == pytest.approx((b0**2 / a0 + b1**2) / (2 * a1), rel=2e-4)


# -- bad input ---------------------------------------------------------------------------

def test_non_increasing_altitudes_are_refused():
    with pytest.raises(ValueError, match="altitudes"):
        wm.filter_covariance(wm.truth_filter(), [0.0, 1.0, 1.0])


def test_mismatched_shapes_are_refused():
    with pytest.raises(ValueError, match="b1"):
        wm.ShapingFilter(H, H, H, H, H[:-1])


def test_other_bad_arguments():
    with pytest.raises(TypeError, match="filter"):
        wm.filter_variance("truth", H)
    with pytest.raises(ValueError, match="rtol"):
        wm.filter_variance(wm.truth_filter(), H, rtol=-1e-8)
    with pytest.raises(ValueError, match="n"):
        wm.simulate_profiles(wm.truth_filter(), H, 0)
    with pytest.raises(ValueError, match="altitudes"):
        wm.simulate_profiles(wm.truth_filter(), H + 1.0, 3)


@settings(deadline=None, max_examples=10)
@given(a0=st.floats(0.05, 2.0), a1=st.floats(0.2, 3.0), b0=st.floats(-3, 3),
       b1=st.floats(0.1, 3.0))
def test_filter_covariance_is_symmetric_psd_for_any_stable_filter(a0, a1, b0, b1):
    # Invariant: C(h1, h2) of a shaping filter is a covariance, so symmetric and
    # positive semi-definite, with the variance on its diagonal. Tolerances: round-off of the
    # transition products (1e-10 of the largest entry) and of a 31x31 eigenvalue problem.
    f = constant_filter(a0, a1, b0, b1)
    h = np.linspace(0.0, 6.0, 31)
    C = wm.filter_covariance(f, h)
    scale = np.abs(C).max()
    assert np.allclose(C, C.T, rtol=0, atol=1e-10 * scale)
    assert np.allclose(np.diag(C), wm.filter_variance(f, h), rtol=1e-8, atol=1e-12 * scale)
    assert np.linalg.eigvalsh(C).min() > -1e-9 * scale


def test_mean_profile_is_added_exactly_and_recovered_within_sampling_error(wind_truth):
    # Appendix I: the mean of the output is the response to the mean input; here the mean is
    # added to the zero-mean filter output. Same seed with and without it: the difference is
    # the mean exactly. Over 400 soundings the sample mean lies within 3 standard errors
    # sigma/sqrt(n) at five altitudes 4 km apart (nearly independent).
    f, _, v = wind_truth
    mean = wm.mean_wind_profile(H)
    y0 = wm.simulate_profiles(f, H, 400, rng=11)
    y1 = wm.simulate_profiles(f, H, 400, rng=11, mean=mean)
    assert np.allclose(y1 - y0, mean, rtol=0, atol=1e-12)
    k = np.searchsorted(H, [2.0, 6.0, 10.0, 14.0, 18.0])
    z = np.abs(y1.mean(0)[k] - mean[k]) / np.sqrt(v[k] / 400)
    assert np.all(z < 3)
    assert float(wm.mean_wind_profile(11.5)) == 25.0
    with pytest.raises(ValueError, match="mean"):
        wm.simulate_profiles(f, H, 3, rng=1, mean=np.ones(5))


def test_fast_path_equals_the_checked_path(wind_truth):
    f = wind_truth[0]
    h = np.array([0.5, 9.3, 17.0])
    a, b = f.coefficients(h), f.coefficients(h, check=False)
    assert all(np.array_equal(a[k], b[k]) for k in a)
    A1, B1 = f.matrices(h)
    A2, B2 = f.matrices(h, check=False)
    assert np.array_equal(A1, A2) and np.array_equal(B1, B2)
    with pytest.raises(TypeError, match="check"):
        f.coefficients(h, check=1)
    with pytest.raises(TypeError, match="wind"):
        wm.as_shaping_filter("a filter", "wind")
