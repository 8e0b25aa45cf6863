"""Tests of flightlib.random_processes (Etkin sec. 2.6): averages, correlation, spectra,
probability densities and sample paths."""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.signal
import scipy.stats
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from flightlib import random_processes as rp
from flightlib import turbulence as tb


# ---------------------------------------------------------------- averages, (2.6,1)-(2.6,3)
def test_ergodic_ensemble_time_and_ensemble_averages_agree():
    # Random-phase sinusoids plus an offset: stationary and ergodic.
    rng = np.random.default_rng(11)
    N, offset = 2000, 0.7
    t = np.linspace(0.0, 200.0, 4001)
    phase = rng.uniform(0, 2 * np.pi, (N, 1))
    u = offset + np.sin(1.3 * t + phase)
    ens = rp.ensemble_average(u)
    # Each <u(t1)> has standard error sqrt(1/2 / N) (variance of sin is 1/2); allow 4 of them.
    np.testing.assert_allclose(ens[[0, 1000, 4000]], offset, atol=4 * math.sqrt(0.5 / N))
    # The time average of one member over 200 s differs from the offset by at most
    # 2 / (omega T) (a partial period of a unit sine).
    assert rp.time_average(u[0]) == pytest.approx(offset, abs=2 / (1.3 * 200))
    assert rp.time_average(u).shape == (N,)


def test_random_offset_ensemble_is_stationary_but_not_ergodic():
    rng = np.random.default_rng(12)
    offsets = rng.normal(0.0, 1.0, (500, 1))
    u = offsets + 0.1 * rng.standard_normal((500, 300))
    # Each member's time average is its own offset, not the ensemble mean (0).
    np.testing.assert_allclose(rp.time_average(u), offsets[:, 0], atol=4 * 0.1 / math.sqrt(300))
    assert np.std(rp.time_average(u)) > 0.8  # members disagree: not ergodic


# ----------------------------------------------------------- correlation, (2.6,5)-(2.6,8b)
def test_autocorrelation_of_a_known_sequence():
    # x = [1, 2, 3]: sum x[n] x[n+k] / (n - k) = 14/3, 8/2, 3/1 for k = 0, 1, 2.
    c = rp.autocorrelation([1.0, 2.0, 3.0], 1.0, 2.0, demean=False)
    np.testing.assert_allclose(c.tau, [-2, -1, 0, 1, 2])
    np.testing.assert_allclose(c.R, [3.0, 4.0, 14 / 3, 4.0, 3.0], rtol=1e-13)


def test_cross_correlation_symmetry_and_delay():
    rng = np.random.default_rng(3)
    dt, d = 0.1, 7  # v2(t) = v1(t + d dt)
    base = rp.gaussian_process(lambda w: rp.gaussian_spectrum(w, 1.0, 2.0), 400.0, dt,
                               rng=rng).x
    v1, v2 = base[:-d], base[d:]
    c12 = rp.autocorrelation(v1, dt, 2.0, y=v2)
    c21 = rp.autocorrelation(v2, dt, 2.0, y=v1)
    # (2.6,8a): R12(tau) = R21(-tau), the same products summed: to rounding.
    np.testing.assert_allclose(c12.R, c21.R[::-1], rtol=1e-10, atol=1e-12)
    # R12(tau) = R11(tau + d dt) peaks at tau = -d dt.
    assert c12.tau[np.argmax(c12.R)] == pytest.approx(-d * dt)
    auto = rp.autocorrelation(v1, dt, 2.0)
    np.testing.assert_allclose(auto.R, auto.R[::-1], rtol=1e-12)  # R11 is even


def test_sinusoid_correlation_eq_2_6_23():
    # R(tau) = a^2/2 cos(omega1 tau) over whole periods; values at 0, pi/(2 w1), pi/w1.
    a, w1, dt = 1.7, 2.0, np.pi / 200
    t = np.arange(0, 400) * dt * 10  # 20 whole periods
    c = rp.autocorrelation(a * np.sin(w1 * t), dt * 10, np.pi / w1, demean=False)
    tau = c.tau
    for lag, expect in ((0.0, a**2 / 2), (np.pi / (2 * w1), 0.0), (np.pi / w1, -a**2 / 2)):
        k = np.argmin(np.abs(tau - lag))
        # The unbiased average over n - k samples of a sinusoid with a whole number of
        # periods in n but not in n - k: error below a^2 / (n - k) * (period in samples).
        assert c.R[k] == pytest.approx(expect, abs=a**2 * 20 / (400 - abs(k - len(tau) // 2)))


def test_autocorrelation_of_simulated_exponential_process():
    sigma, tau_c, dt = 1.3, 0.5, 0.02
    rec = rp.gaussian_process(lambda w: rp.exponential_spectrum(w, sigma, tau_c), 400.0, dt,
                              rng=21, n_paths=20)
    c = rp.autocorrelation(rec.x, dt, 2.0)
    R = rp.exponential_correlation(c.tau, sigma, tau_c)
    # Standard error of a time-averaged R over T_total = 8000 s is about
    # sigma^2 sqrt(2 tau_c / T_total) (Bartlett); allow 5 of them.
    assert np.max(np.abs(c.R - R)) < 5 * sigma**2 * math.sqrt(2 * tau_c / 8000.0)


# --------------------------------------------------------- spectrum, (2.6,9)-(2.6,22a)
def test_parseval_exact_for_the_periodogram():
    # (2.6,11) on a finite record: sum Phi d omega = mean square, exactly for boxcar.
    v = np.random.default_rng(4).standard_normal(1000) + 0.3
    s = rp.spectrum_function(v, 0.02, window="boxcar", detrend=False)
    d_omega = s.omega[1] - s.omega[0]
    assert d_omega == pytest.approx(2 * np.pi / (1000 * 0.02))
    assert np.sum(s.Phi) * d_omega == pytest.approx(np.mean(v**2), rel=1e-12)
    # Welch average, non-overlapping boxcar segments: still exact.
    s = rp.spectrum_function(v, 0.02, nperseg=100, noverlap=0, window="boxcar",
                             detrend=False)
    assert np.sum(s.Phi) * (s.omega[1] - s.omega[0]) == pytest.approx(np.mean(v**2),
                                                                      rel=1e-12)
    assert np.all(np.diff(s.omega) > 0) and s.omega[0] < 0


def test_sinusoid_line_spectrum_eq_2_6_23a():
    # On a grid with omega1 on a bin, Phi d omega has two bins of a^2/4 at +-omega1.
    a, n, dt = 2.0, 512, 0.01
    w1 = 2 * np.pi * 8 / (n * dt)
    t = np.arange(n) * dt
    s = rp.spectrum_function(a * np.sin(w1 * t), dt, window="boxcar", detrend=False)
    P = s.Phi * (s.omega[1] - s.omega[0])
    for w in (-w1, w1):
        assert P[np.argmin(np.abs(s.omega - w))] == pytest.approx(a**2 / 4, rel=1e-10)
    assert np.sum(P) == pytest.approx(a**2 / 2, rel=1e-10)


def test_cross_spectrum_symmetries_eq_2_6_17a():
    rng = np.random.default_rng(5)
    v1 = rng.standard_normal(2048)
    v2 = np.roll(v1, 5) + 0.3 * rng.standard_normal(2048)
    s12 = rp.spectrum_function(v1, 0.01, y=v2, nperseg=256)
    s21 = rp.spectrum_function(v2, 0.01, y=v1, nperseg=256)
    np.testing.assert_allclose(s21.Phi, np.conj(s12.Phi), rtol=1e-12, atol=1e-15)
    # Phi12(-omega) = Phi12*(omega): pair bins k and -k (index 0 is -Nyquist, unpaired).
    mid = len(s12.omega) // 2
    assert s12.omega[mid] == 0.0
    np.testing.assert_allclose(s12.Phi[mid + 1:], np.conj(s12.Phi[1:mid][::-1]), rtol=1e-12)


def test_welch_conversion_matches_spectrum_function_and_round_trips():
    v = np.random.default_rng(6).standard_normal(4096)
    dt = 0.05
    f, G = scipy.signal.welch(v, fs=1 / dt, nperseg=512)
    conv = rp.phi_from_onesided_hz(f, G)
    two = rp.spectrum_function(v, dt, nperseg=512)
    # Interior bins (0 < f < Nyquist): G = 2 S, Phi = S / (2 pi) = G / (4 pi).
    inner = slice(1, -1)
    pos = np.searchsorted(two.omega, conv.omega[inner])
    np.testing.assert_allclose(conv.Phi[inner], two.Phi[pos], rtol=1e-10)
    back = rp.onesided_hz_from_phi(conv.omega, conv.Phi)
    np.testing.assert_allclose(back.omega, f, rtol=1e-14)
    np.testing.assert_allclose(back.Phi, G, rtol=1e-14)


def test_welch_estimate_of_a_simulated_gust_record_is_within_its_confidence_band():
    # Dryden w (MIL-HDBK-1797), sigma = 1.5 m/s, L_w = 300 m, V = 120 m/s, exact sampling.
    sigma, L, V, dt, seg, K = 1.5, 300.0, 120.0, 0.1, 1024, 64
    H = tb.dryden_filter(sigma, L, V, component="w")
    rec = tb.simulate_filter(H, (seg * K - 1) * dt, dt, rng=2024)
    f, G = scipy.signal.welch(rec.x, fs=1 / dt, window="hann", nperseg=seg, noverlap=0)
    est = rp.phi_from_onesided_hz(f, G)
    band = (est.omega > 0.3) & (est.omega < 5.0)  # away from leakage (low) and aliasing
    truth = tb.dryden_spectrum(est.omega[band], sigma, L, V=V, component="w")
    ratio = est.Phi[band] / truth
    # K independent segments: each bin is Phi chi2(2K)/(2K); 99 % two-sided band.
    lo, hi = scipy.stats.chi2.ppf([0.005, 0.995], 2 * K) / (2 * K)
    inside = np.mean((ratio > lo) & (ratio < hi))
    assert inside > 0.95  # 1 % expected outside; > 5 % would be a convention error
    # The mean ratio over the n bins: standard error 1/sqrt(K n); allow 4.
    assert np.mean(ratio) == pytest.approx(1.0, abs=4 / math.sqrt(K * band.sum()))


# --------------------------------------------------------- model spectra and moments
@pytest.mark.parametrize(("R", "Phi"), [
    (lambda t: rp.exponential_correlation(t, 1.7, 0.4), lambda w: rp.exponential_spectrum(
        w, 1.7, 0.4)),
    (lambda t: rp.gaussian_correlation(t, 1.7, 2.5), lambda w: rp.gaussian_spectrum(
        w, 1.7, 2.5)),
])
def test_model_spectra_are_the_fourier_integrals_of_their_correlations(R, Phi):
    # (2.6,9): Phi(omega) = (1/2 pi) int R(tau) cos(omega tau) d tau (R even).
    for w in (0.0, 0.7, 3.1):
        val = 2 * quad(lambda t, w=w: float(R(t)) * math.cos(w * t), 0, np.inf, limit=400)[0]
        assert val / (2 * np.pi) == pytest.approx(float(Phi(w)), rel=1e-7)
    # (2.6,11): area = sigma^2.
    assert 2 * quad(lambda w: float(Phi(w)), 0, np.inf)[0] == pytest.approx(1.7**2, rel=1e-9)


def test_spectral_moments_closed_forms():
    m = rp.spectral_moments(lambda w: rp.gaussian_spectrum(w, 1.4, 3.3))
    assert (m.sigma, m.sigma_dot) == pytest.approx((1.4, 1.4 * 3.3), rel=1e-9)
    m = rp.spectral_moments(lambda w: rp.second_order_spectrum(w, 0.8, 2.5, 0.2))
    assert (m.sigma, m.sigma_dot) == pytest.approx((0.8, 0.8 * 2.5), rel=1e-8)
    # Sampled spectrum: Riemann sum on a fine uniform grid.
    w = np.linspace(-40, 40, 8001)
    m = rp.spectral_moments(rp.gaussian_spectrum(w, 1.4, 3.3), w)
    assert (m.sigma, m.sigma_dot) == pytest.approx((1.4, 1.4 * 3.3), rel=1e-9)
    # The exponential process has no slope variance; with a cut-off W the integral is
    # (2 sigma^2 / pi) (W tau_c - atan(W tau_c)) / tau_c^2.
    with pytest.raises(ValueError, match="omega_max"):
        rp.spectral_moments(lambda w: rp.exponential_spectrum(w, 1.0, 0.5))
    m = rp.spectral_moments(lambda w: rp.exponential_spectrum(w, 1.0, 0.5), omega_max=100.0)
    expect = 2 / np.pi * (100 * 0.5 - math.atan(50.0)) / 0.25
    assert m.sigma_dot**2 == pytest.approx(expect, rel=1e-9)


# ------------------------------------------------------- densities, (2.6,24)-(2.6,36)
def test_gaussian_density_cdf_and_moments():
    s = 1.9
    assert quad(lambda v: float(rp.gaussian_pdf(v, s)), -np.inf, np.inf)[0] == \
        pytest.approx(1.0, rel=1e-12)
    v = np.linspace(-5, 5, 11)
    np.testing.assert_allclose(rp.gaussian_cdf(v, s), 0.5 * (1 + scipy.special.erf(
        v / (s * math.sqrt(2)))), rtol=1e-13)
    def moment(g):
        return quad(lambda v: g(v) * float(rp.gaussian_pdf(v, s)), -np.inf, np.inf)[0]

    # (2.6,28): <v> = 0, <v^2> = sigma^2, <v^4> = 3 sigma^4, <|v|> = sigma sqrt(2/pi).
    assert moment(lambda v: v) == pytest.approx(0.0, abs=1e-12)
    assert moment(lambda v: v**2) == pytest.approx(s**2, rel=1e-10)
    assert moment(lambda v: v**4) == pytest.approx(3 * s**4, rel=1e-10)
    assert moment(abs) == pytest.approx(s * math.sqrt(2 / math.pi), rel=1e-10)


def test_bivariate_and_multivariate_normal_match_scipy():
    s1, s2, s12 = 1.2, 0.7, -0.5
    M = [[s1**2, s12], [s12, s2**2]]
    pts = np.random.default_rng(8).normal(size=(20, 2))
    ref = scipy.stats.multivariate_normal(mean=[0, 0], cov=M).pdf(pts)
    np.testing.assert_allclose(rp.bivariate_normal_pdf(pts[:, 0], pts[:, 1], s1, s2, s12), ref,
                               rtol=1e-12)
    np.testing.assert_allclose(rp.normal_pdf(pts, M), ref, rtol=1e-12)
    M3 = np.array([[2.0, 0.3, 0.1], [0.3, 1.0, -0.2], [0.1, -0.2, 0.5]])
    p3 = np.random.default_rng(9).normal(size=(5, 3))
    np.testing.assert_allclose(rp.normal_pdf(p3, M3),
                               scipy.stats.multivariate_normal(cov=M3).pdf(p3), rtol=1e-12)


def test_two_time_density_returns_R_and_has_45_degree_axes():
    sigma, R = 1.1, 0.6
    g = np.linspace(-8, 8, 641)
    V1, V2 = np.meshgrid(g, g)
    f = rp.two_time_pdf(V1, V2, sigma, R)
    dA = (g[1] - g[0]) ** 2
    # (2.6,34): the double integral of v1 v2 f is R; the grid sum of a Gaussian on +-7 sigma
    # is exact to ~1e-10.
    assert np.sum(V1 * V2 * f) * dA == pytest.approx(R, rel=1e-8)
    assert np.sum(f) * dA == pytest.approx(1.0, rel=1e-8)
    vals, vecs = np.linalg.eigh([[sigma**2, R], [R, sigma**2]])
    np.testing.assert_allclose(np.abs(vecs), 1 / math.sqrt(2), rtol=1e-12)


def test_slope_joint_density_is_the_product_eq_2_6_36():
    v, vd = np.meshgrid(np.linspace(-3, 3, 7), np.linspace(-9, 9, 5))
    np.testing.assert_allclose(rp.slope_joint_pdf(v, vd, 1.0, 3.0),
                               rp.gaussian_pdf(v, 1.0) * rp.gaussian_pdf(vd, 3.0), rtol=1e-13)


def test_sample_value_and_slope_are_uncorrelated_with_the_predicted_slope_variance():
    # (2.6,35) <v vdot> = 0 and (2.6,39) <vdot^2> = int omega^2 Phi = Omega^2 sigma^2.
    sigma, Om, dt = 1.0, 2.0, 0.01
    rec = rp.gaussian_process(lambda w: rp.gaussian_spectrum(w, sigma, Om), 2000.0, dt, rng=31)
    v = rec.x
    vdot = np.gradient(v, dt)
    n_eff = 2000.0 * Om / math.sqrt(math.pi)  # about T / tau* independent samples
    assert np.corrcoef(v, vdot)[0, 1] == pytest.approx(0.0, abs=4 / math.sqrt(n_eff))
    # Central differences bias vdot^2 down by (Om dt)^2 / 3 relative; 6 % sampling slack.
    assert np.var(vdot) == pytest.approx((Om * sigma) ** 2, rel=0.06)


# ----------------------------------------------------------------- sample paths
def test_gaussian_process_variance_spectrum_and_seed():
    sigma, Om, dt = 2.0, 1.5, 0.05
    spec = lambda w: rp.gaussian_spectrum(w, sigma, Om)  # noqa: E731
    rec = rp.gaussian_process(spec, 100.0, dt, rng=1, n_paths=4000)
    assert rec.x.shape == (4000, 2000) and rec.t.shape == (2000,)
    # The variance at one time across 4000 independent paths: standard error
    # sigma^2 sqrt(2 / 4000); allow 4.
    assert np.var(rec.x[:, 123]) == pytest.approx(sigma**2, abs=4 * sigma**2 * math.sqrt(
        2 / 4000))
    # Ensemble periodogram = Phi at the grid frequencies within its chi2 band.
    s = rp.spectrum_function(rec.x, dt, window="boxcar", detrend=False)
    keep = np.abs(s.omega) < 3 * Om
    ratio = s.Phi[keep] / spec(s.omega[keep])
    assert np.all(np.abs(ratio - 1) < 5 / math.sqrt(4000))  # chi2(2)/2 per path: sd 1/sqrt(n)
    again = rp.gaussian_process(spec, 100.0, dt, rng=1, n_paths=4000)
    np.testing.assert_array_equal(rec.x, again.x)


@settings(deadline=None, max_examples=20)
@given(sigma=st.floats(0.1, 10.0), Om=st.floats(0.2, 5.0))
def test_gaussian_process_expected_power_is_the_riemann_sum(sigma, Om):
    # E[x^2] = sum_k Phi(omega_k) d omega exactly; for a single path the time mean square
    # equals sum |c_k|^2 (Parseval), so mean over paths of mean(x^2) estimates it.
    dt, dur = 0.1, 200.0
    spec = lambda w: rp.gaussian_spectrum(w, sigma, Om)  # noqa: E731
    rec = rp.gaussian_process(spec, dur, dt, rng=0, n_paths=200)
    n = rec.x.shape[-1]
    dw = 2 * np.pi / (n * dt)
    k = np.arange(-(n // 2) + 1, n // 2 + 1)
    expect = np.sum(spec(k * dw)) * dw
    # Each path's mean square is chi2 with about 2 * (bandwidth / dw) degrees of freedom.
    dof = 2 * (2 * Om * math.sqrt(math.pi)) / dw
    assert np.mean(rec.x**2) == pytest.approx(expect, rel=5 * math.sqrt(2 / dof / 200))


# ----------------------------------------------------------------- bad inputs
def test_bad_inputs_name_the_argument():
    with pytest.raises(ValueError, match="x"):
        rp.time_average([1.0, np.nan])
    with pytest.raises(ValueError, match="x"):
        rp.ensemble_average([[1.0, np.inf], [0.0, 0.0]])
    with pytest.raises(ValueError, match="x"):
        rp.autocorrelation([1.0, np.nan, 2.0], 0.1, 0.1)
    with pytest.raises(ValueError, match="max_lag"):
        rp.autocorrelation([1.0, 2.0, 3.0], 1.0, 5.0)
    with pytest.raises(ValueError, match="dt"):
        rp.spectrum_function([1.0, 2.0, 3.0], -1.0)
    with pytest.raises(ValueError, match="x"):
        rp.spectrum_function([1.0, np.nan, 3.0], 0.1)
    with pytest.raises(ValueError, match="y"):
        rp.spectrum_function([1.0, 2.0, 3.0], 0.1, y=[1.0, 2.0])
    with pytest.raises(ValueError, match="f_hz"):
        rp.phi_from_onesided_hz([-1.0, 1.0], [1.0, 1.0])
    with pytest.raises(ValueError, match="sigma"):
        rp.gaussian_pdf(0.0, -1.0)
    with pytest.raises(ValueError, match="sigma12"):
        rp.bivariate_normal_pdf(0.0, 0.0, 1.0, 1.0, 1.0)
    with pytest.raises(ValueError, match="M"):
        rp.normal_pdf([0.0, 0.0], [[1.0, 2.0], [2.0, 1.0]])
    with pytest.raises(ValueError, match="R"):
        rp.two_time_pdf(0.0, 0.0, 1.0, 1.0)
    with pytest.raises(ValueError, match="tau_c"):
        rp.exponential_spectrum(1.0, 1.0, 0.0)
    with pytest.raises(TypeError, match="spectrum"):
        rp.gaussian_process([1.0, 2.0], 10.0, 0.1)
    with pytest.raises(ValueError, match="spectrum"):
        rp.gaussian_process(lambda w: -np.ones_like(w), 10.0, 0.1)
    with pytest.raises(ValueError, match="duration"):
        rp.gaussian_process(lambda w: np.ones_like(w), 0.1, 0.1)
    with pytest.raises(ValueError, match="n_paths"):
        rp.gaussian_process(lambda w: np.ones_like(w), 10.0, 0.1, n_paths=0)
    with pytest.raises(TypeError, match="omega"):
        rp.spectral_moments(np.ones(5))


def test_synthesis_correlation_is_that_of_the_generated_samples():
    from flightlib.random_processes import (
        gaussian_process,
        gaussian_spectrum,
        synthesis_correlation,
    )

    def phi(w):
        return gaussian_spectrum(w, 1.0, 2.0)

    rho = synthesis_correlation(phi, 20.0, 0.25, [0, 1, 2, 5])
    paths = gaussian_process(phi, 20.0, 0.25, rng=3, n_paths=4000).x
    # the synthesis's exact variance, the same grid sum at lag 0 (80 samples, d_omega = 2 pi/20)
    k = np.arange(41)
    w = 2 * np.pi * k / 20.0
    variance = np.sum(np.where((k == 0) | (k == 40), 1.0, 2.0) * phi(w)) * 2 * np.pi / 20.0
    x = paths / np.sqrt(variance)
    # lag-m products of each path, averaged along the path (the sequence is periodic, as the
    # FFT synthesis makes it), then over paths: their spread over paths gives the standard error
    for lag, expected in zip([1, 2, 5], rho[1:], strict=True):
        per_path = np.mean(x * np.roll(x, -lag, axis=-1), axis=-1)
        se = per_path.std(ddof=1) / np.sqrt(per_path.size)
        assert per_path.mean() == pytest.approx(expected, abs=4 * se)
    assert rho[0] == 1.0
