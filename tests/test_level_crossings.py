"""Tests of flightlib.level_crossings (Etkin eq. (2.6,41)-(2.6,54)): closed forms, the
numbers of Figs. 2.11-2.13, and Monte Carlo counts on simulated paths."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq

from flightlib import level_crossings as lc
from flightlib import random_processes as rp


def test_rice_rate_return_period_and_reexport():
    s, s1 = 1.3, 4.1
    v = np.array([0.0, 1.0, 2.5])
    rate = lc.crossing_rate(v, s, s1)
    # (2.6,43): (1/2 pi)(sigma1/sigma) exp(-v^2/2 sigma^2); (2.6,42) counts both ways.
    np.testing.assert_allclose(rate, s1 / (2 * np.pi * s) * np.exp(-v**2 / (2 * s**2)),
                               rtol=1e-14)
    np.testing.assert_allclose(lc.crossing_rate(v, s, s1, direction="both"), 2 * rate)
    np.testing.assert_allclose(lc.return_period(v, s, s1) * rate, 1.0, rtol=1e-14)
    # r(0) sigma1 / sigma = 2 pi exactly.
    assert float(lc.return_period(0.0, s, s1)) * s1 / s == pytest.approx(2 * np.pi, rel=1e-15)


def test_fig_2_11_return_period_reaches_1000_at_3_72_sigma():
    # Fig. 2.11 plots r(v)/r(0) = exp((v/sigma)^2/2); it reaches 1000 at sqrt(2 ln 1000).
    v = brentq(lambda x: float(lc.return_period(x, 1.0, 1.0) / lc.return_period(0, 1, 1))
               - 1000.0, 0, 5)
    assert v == pytest.approx(3.717, abs=5e-4)


def test_fig_2_12_peak_distribution_maximum():
    # sigma r(0) times (2.6,45) is (v/sigma) exp(-(v/sigma)^2/2): max e^-1/2 at v = sigma.
    s, s1 = 2.0, 3.0
    v = np.linspace(0, 4 * s, 4001)
    scaled = s * lc.return_period(0.0, s, s1) * lc.peak_distribution(v, s, s1)
    assert scaled.max() == pytest.approx(math.exp(-0.5), rel=1e-6)
    assert v[np.argmax(scaled)] == pytest.approx(s, abs=v[1] - v[0])
    # -d(1/r)/dv: compare with a central difference of the crossing rate.
    h = 1e-5
    diff = -(lc.crossing_rate(v[1:-1] + h, s, s1) - lc.crossing_rate(v[1:-1] - h, s, s1)) / (
        2 * h)
    np.testing.assert_allclose(lc.peak_distribution(v[1:-1], s, s1), diff, rtol=1e-6,
                               atol=1e-12)


@pytest.mark.parametrize(("ratio", "v_half", "v_tenth"),
                         [(10.0, 2.310, 3.018), (1e2, 3.153, 3.703), (1e5, 4.874, 5.247)])
def test_fig_2_13_failure_probability_levels(ratio, v_half, v_tenth):
    # Fig. 2.13(b)-(c): p(v, t1) = 1 - exp(-(t1/r(0)) exp(-v^2/2)), curves t1/r(0) = ratio.
    r0 = float(lc.return_period(0.0, 1.0, 1.0))
    p = lambda v: float(lc.failure_probability(v, 1.0, 1.0, ratio * r0))  # noqa: E731
    assert brentq(lambda v: p(v) - 0.5, 0, 8) == pytest.approx(v_half, abs=5e-4)
    assert brentq(lambda v: p(v) - 0.1, 0, 8) == pytest.approx(v_tenth, abs=5e-4)


def test_failure_probability_at_one_return_period_and_steepness():
    # p(t1 = r) = 1 - 1/e = 0.63 (text after (2.6,52)).
    r = float(lc.return_period(2.0, 1.0, 1.0))
    assert float(lc.failure_probability(2.0, 1.0, 1.0, r)) == pytest.approx(1 - 1 / math.e)
    # For t1/r(0) = 1e5, p falls from 0.99 to 0.01 between v/sigma = 4.47 and 5.68.
    r0 = float(lc.return_period(0.0, 1.0, 1.0))
    p = lambda v: float(lc.failure_probability(v, 1.0, 1.0, 1e5 * r0))  # noqa: E731
    assert brentq(lambda v: p(v) - 0.99, 0, 8) == pytest.approx(4.47, abs=5e-3)
    assert brentq(lambda v: p(v) - 0.01, 0, 8) == pytest.approx(5.68, abs=5e-3)


def test_finite_intervals_converge_to_the_limit_as_1_over_n():
    # (2.6,49) -> (2.6,50): the error of (1 - x/n)^n against exp(-x) is about
    # x^2 exp(-x) / (2 n).
    v, t1 = 1.0, 30.0
    r = float(lc.return_period(v, 1.0, 1.0))
    x = t1 / r
    limit = float(lc.failure_probability(v, 1.0, 1.0, t1))
    for n in (10, 100, 1000):
        err = float(lc.failure_probability(v, 1.0, 1.0, t1, n_intervals=n)) - limit
        assert err == pytest.approx(x**2 * math.exp(-x) / (2 * n), rel=2 * x / n + 1e-3)
    with pytest.raises(ValueError, match="n_intervals"):
        lc.failure_probability(0.0, 1.0, 1.0, 100.0, n_intervals=2)


@settings(deadline=None, max_examples=40)
@given(s=st.floats(0.1, 10), s1=st.floats(0.1, 10), v=st.floats(-4, 4),
       t1=st.floats(0.0, 1e3))
def test_failure_probability_properties(s, s1, v, t1):
    p = float(lc.failure_probability(v * s, s, s1, t1))
    assert 0.0 <= p <= 1.0
    # Longer exposure never lowers p; a higher level never raises it.
    assert float(lc.failure_probability(v * s, s, s1, 2 * t1 + 1)) >= p
    assert float(lc.failure_probability(abs(v) * s + 0.5 * s, s, s1, t1)) <= \
        float(lc.failure_probability(abs(v) * s, s, s1, t1)) + 1e-15


def test_characteristic_time_eq_2_6_54():
    t = np.linspace(0, 60, 60001)
    assert lc.characteristic_time(t, np.exp(-t / 1.7)) == pytest.approx(1.7, rel=1e-6)
    Om = 2.0  # rho = exp(-Om^2 tau^2 / 2) gives tau* = sqrt(pi/2) / Om
    assert lc.characteristic_time(t, np.exp(-0.5 * (Om * t) ** 2)) == pytest.approx(
        math.sqrt(math.pi / 2) / Om, rel=1e-8)


def test_counters_on_known_sequences():
    x = np.array([0.0, 2.0, 0.0, 2.0, 3.0, 1.0, 4.0, 0.0])
    assert lc.count_upcrossings(x, 1.0) == 2
    assert lc.count_upcrossings(x, 2.5) == 2  # 2 -> 3 and 1 -> 4
    assert lc.count_peaks(x) == 3 and lc.count_peaks(x, 2.5) == 2
    np.testing.assert_array_equal(lc.count_upcrossings(np.vstack([x, -x]), 1.0), [2, 0])


def _gaussian_paths(n_paths, duration, rng):
    sigma, Om, dt = 1.0, 2.0, 0.05
    rec = rp.gaussian_process(lambda w: rp.gaussian_spectrum(w, sigma, Om), duration, dt,
                              rng=rng, n_paths=n_paths)
    return rec, sigma, Om * sigma, rec.x.shape[-1] * dt


@pytest.mark.parametrize("level", [0.0, 1.0, 2.0])
def test_rice_rate_against_monte_carlo_counts(level):
    rec, s, s1, T = _gaussian_paths(40, 2000.0, rng=100 + int(level))
    counts = lc.count_upcrossings(rec.x, level * s)
    predicted = float(lc.crossing_rate(level * s, s, s1)) * T
    # Independent paths: the standard error of the mean count comes from their spread.
    se = counts.std(ddof=1) / math.sqrt(counts.size)
    assert counts.mean() == pytest.approx(predicted, abs=4 * se)
    # Sampling at Om dt = 0.1 misses a crossing pair only within one step: bias << se.


def test_failure_probability_against_monte_carlo_fraction():
    # Fraction of independent records of length t1 with at least one up-crossing of 2.5
    # sigma, against 1 - exp(-t1/r); binomial standard error sqrt(p (1-p) / M).
    s, Om, dt, v = 1.0, 2.0, 0.05, 2.5
    r = float(lc.return_period(v, s, Om * s))
    t1 = 0.7 * r
    rec = rp.gaussian_process(lambda w: rp.gaussian_spectrum(w, s, Om), t1, dt, rng=77,
                              n_paths=3000)
    hit = lc.count_upcrossings(rec.x, v) > 0
    p = float(lc.failure_probability(v, s, Om * s, t1))
    assert hit.mean() == pytest.approx(p, abs=4 * math.sqrt(p * (1 - p) / hit.size))


def test_peaks_follow_upcrossings_for_a_narrow_band_process_only():
    # (2.6,45) assumes each peak above v follows an up-crossing of v. For a narrow-band
    # process (second order, zeta = 0.05) the counts agree within 3 % for v >= 1.5 sigma;
    # for the broadband Gaussian-spectrum process, low levels have many more peaks.
    rec = rp.gaussian_process(lambda w: rp.second_order_spectrum(w, 1.0, 1.0, 0.05),
                              20000.0, 0.1, rng=2, n_paths=4)
    for v in (1.5, 2.0, 2.5):
        peaks = lc.count_peaks(rec.x, v).sum()
        ups = lc.count_upcrossings(rec.x, v).sum()
        assert peaks == pytest.approx(ups, rel=0.03)
    broad, s, s1, T = _gaussian_paths(4, 2000.0, rng=3)
    assert lc.count_peaks(broad.x, 0.0).sum() > 1.2 * lc.count_upcrossings(broad.x, 0.0).sum()


def test_bad_inputs_name_the_argument():
    with pytest.raises(ValueError, match="sigma"):
        lc.crossing_rate(1.0, -1.0, 1.0)
    with pytest.raises(ValueError, match="sigma_dot"):
        lc.return_period(1.0, 1.0, 0.0)
    with pytest.raises(ValueError, match="level"):
        lc.peak_distribution([np.nan], 1.0, 1.0)
    with pytest.raises(ValueError, match="duration"):
        lc.failure_probability(1.0, 1.0, 1.0, -1.0)
    with pytest.raises(ValueError, match="direction"):
        lc.crossing_rate(1.0, 1.0, 1.0, direction="down")
    with pytest.raises(ValueError, match="tau"):
        lc.characteristic_time([1.0, 2.0], [1.0, 0.5])
    with pytest.raises(ValueError, match="x"):
        lc.count_upcrossings([0.0, np.inf], 0.5)


def test_one_concept_per_module_no_reexports():
    # The extremes live in level_crossings, the gust spectra in turbulence; random_processes
    # neither re-exports them nor names them in its __all__.
    from flightlib import turbulence as tb
    for name in lc.__all__ + ["dryden_spectrum", "von_karman_spectrum"]:
        assert not hasattr(rp, name), name
    # One record type for sampled signals: the shaping filter returns what gaussian_process does.
    rec = tb.simulate_filter(tb.dryden_filter(1.0, 300.0, 100.0), 1.0, 0.1, rng=0)
    assert type(rec) is rp.ProcessRecord
    assert not hasattr(tb, "FilterRecord")


def test_sampled_peak_ratio_against_scipy_and_a_simulated_sequence():
    import scipy.signal
    import scipy.stats

    from flightlib.level_crossings import count_peaks, count_upcrossings, sampled_peak_ratio

    r1, r2 = 0.9, 0.7
    ratio, p_peak, p_up = sampled_peak_ratio(r1, r2)
    cov = np.array([[2 * (1 - r1), 1 - 2 * r1 + r2, 1 - r1],
                    [1 - 2 * r1 + r2, 2 * (1 - r1), 1 - r1], [1 - r1, 1 - r1, 1.0]])
    # scipy's quasi-Monte Carlo cdf is good to its default abseps, 1e-5
    assert p_peak == pytest.approx(scipy.stats.multivariate_normal(
        np.zeros(3), cov, seed=0).cdf(np.zeros(3)), abs=1e-5)
    # an AR(2) sequence with those correlations: rho_k = a1 rho_{k-1} + a2 rho_{k-2}
    a2 = (r2 - r1 ** 2) / (1 - r1 ** 2)
    a1 = r1 * (1 - a2)
    rng = np.random.default_rng(5)
    n = 400_000
    v = scipy.signal.lfilter([1.0], [1.0, -a1, -a2], rng.standard_normal(n))[1000:]
    peaks, ups = count_peaks(v, 0.0), count_upcrossings(v, 0.0)
    # each count is near-Poisson over ~35 000 events: 4 standard errors of the ratio
    se = ratio * math.sqrt(1 / peaks + 1 / ups)
    assert peaks / ups == pytest.approx(ratio, abs=4 * se)
    assert peaks / v.size == pytest.approx(p_peak, rel=4 / math.sqrt(peaks))


def test_sampled_peak_ratio_refuses_impossible_correlations():
    from flightlib.level_crossings import sampled_peak_ratio

    with pytest.raises(ValueError, match="rho_1"):
        sampled_peak_ratio(1.0, 1.0)
    with pytest.raises(ValueError, match="not the correlations"):
        sampled_peak_ratio(0.9, -0.9)
