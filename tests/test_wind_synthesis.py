"""Tests of flightlib.wind_synthesis: from soundings to a shaping filter (NASA/Hayes report
sections II.3, III.2-III.3, Appendix III)."""

import numpy as np
import pytest

from flightlib import wind_models as wm
from flightlib import wind_synthesis as ws
from tests.helpers import WIND_H as H
from tests.helpers import WIND_INTERIOR as INTERIOR


def test_ensemble_statistics_by_hand():
    # Section II.3 divides by n.
    y = np.array([[0.0, 1.0, 2.0], [0.0, 3.0, 2.0], [0.0, 2.0, 5.0]])
    s = ws.ensemble_statistics(y, [0.0, 1.0, 2.0])
    assert s.covariance[1, 1] == pytest.approx(2.0 / 3.0)
    assert s.covariance[1, 2] == pytest.approx(((-1) * (-1) + 1 * (-1) + 0 * 2) / 3)
    assert s.n == 3


def test_synthesis_on_the_exact_covariance_recovers_the_truth(wind_truth):
    # Required accuracy: 1e-3 on every coefficient, away from the end points where the
    # regression windows are cut short.
    f, C, _ = wind_truth
    syn = ws.synthesize_from_covariance(C, H)
    got, want = syn.filter.coefficients(H[INTERIOR]), f.coefficients(H[INTERIOR])
    for k in ("a0", "a1", "b0", "b1"):
        assert np.max(np.abs(got[k] / want[k] - 1)) < 1e-3, k
    assert np.allclose(syn.b1_squared[INTERIOR], want["b1"] ** 2, rtol=1e-3)


def test_method_2_second_stage_with_the_true_constant_denominator():
    # A filter with constant a1, a0: given those constants (method 2's first stage exact),
    # the regressions of steps 2-3 must return b1 and b0 as method 1 does (same 1e-3).
    k = np.linspace(0.0, 20.0, 81)
    f = wm.ShapingFilter(k, np.full(k.size, 0.3), np.full(k.size, 0.9),
                         1.8 + 7.2 * np.exp(-(((k - 8.6) / 2.6) ** 2)),
                         3 + 6 * np.exp(-(((k - 9) / 3) ** 2)))
    C = wm.filter_covariance(f, H)
    syn = ws.synthesize_from_covariance(C, H, denominator=(0.9, 0.3))
    got, want = syn.filter.coefficients(H[INTERIOR]), f.coefficients(H[INTERIOR])
    assert np.all(got["a1"] == 0.9) and np.all(got["a0"] == 0.3)
    for key in ("b0", "b1"):
        assert np.max(np.abs(got[key] / want[key] - 1)) < 1e-3, key


def test_synthesis_error_shrinks_from_200_to_600_soundings():
    # Seeded; averaged over three ensembles because one ensemble's error is itself random
    # (its spread is ~30 % of its mean). Metrics: the model-implied variance (the report's
    # "within 10 per cent") and the coefficient b1.
    f = wm.truth_filter()
    v = wm.filter_variance(f, H)
    c = f.coefficients(H[INTERIOR])
    err = {}
    for n in (200, 600):
        e_var, e_b1 = [], []
        for seed in (1, 2, 3):
            syn = ws.synthesize_shaping_filter(wm.simulate_profiles(f, H, n, rng=seed), H)
            vm = wm.filter_variance(syn.filter, H)
            e_var.append(np.median(np.abs(vm[INTERIOR] / v[INTERIOR] - 1)))
            b1 = syn.filter.coefficients(H[INTERIOR])["b1"]
            e_b1.append(np.sqrt(np.mean((b1 / c["b1"] - 1) ** 2)))
        err[n] = (np.mean(e_var), np.mean(e_b1))
    assert err[600][0] < err[200][0] and err[600][1] < err[200][1]
    # The model is fitted to the sample variance, whose relative standard error is
    # sqrt(2/(n-1)) (10 % at n = 200); its median error must lie within 3 of them.
    assert err[200][0] < 3 * np.sqrt(2 / 199)


def test_smoothing_keeps_an_exact_covariance(wind_truth):
    # Local cubics over 1 km on a smooth covariance: changes below 1 % of the peak.
    _, C, _ = wind_truth
    S = ws.smooth_covariance(C, H, window_km=1.0)
    assert np.max(np.abs(S - C)) < 0.01 * C.max()
    assert np.allclose(S, S.T)


def test_appendix3_findings():
    # Appendix III: as printed (base e) phi1, phi2 are orthogonal on [0, 19000 m]; both solve
    # y'' + 2 alpha y' + (alpha^2 + beta^2) y = 0; a1 = 2 alpha matches .021 but
    # alpha^2 + beta^2 = 0.02745 is not .00684 = (pi/38)^2; the table is base 10.
    r = ws.appendix3_fit()
    assert abs(r["inner"]) < 1e-9 * r["norm1"]
    assert r["a1"] == pytest.approx(r["a1_printed"], rel=0.01)      # printed to 2 figures
    assert r["a0"] == pytest.approx(0.027450, rel=1e-4)
    assert r["a0_printed"] == pytest.approx(r["a0_half_frequency"], rel=0.001)
    assert max(r["misfit_10"]) < 0.007 < 0.12 < min(r["misfit_e"])
    assert r["best_rate"] == pytest.approx(0.2 * np.log(10), rel=0.01)


def test_appendix3_functions_solve_their_equation():
    # phi'' + 2 alpha phi' + (alpha^2 + beta^2) phi = 0 with t in metres; central differences
    # with step 1 m leave ~1e-6 of the individual terms.
    alpha, beta = 0.2 / 19000, np.pi / 19000
    t = np.array([3000.0, 9000.0, 15000.0])
    for k in (0, 1):
        f = [ws.appendix3_functions(t + d)[k] for d in (-1.0, 0.0, 1.0)]
        d2, d1 = f[2] - 2 * f[1] + f[0], (f[2] - f[0]) / 2
        assert np.allclose(d2 + 2 * alpha * d1 + (alpha**2 + beta**2) * f[1], 0,
                           atol=1e-6 * (alpha**2 + beta**2))


def test_orthonormal_fit_recovers_a_constant_filter():
    # Method 2 (Appendix III) is exact for constant coefficients: the covariance below the
    # diagonal lies in the span of exp(-alpha h) sin / cos(beta h), alpha = a1/2,
    # beta^2 = a0 - a1^2/4. 1e-3 allows for the optimizer's tolerance.
    k = np.linspace(0.0, 20.0, 9)
    f = wm.ShapingFilter(k, 0.5 * np.ones(9), 1.2 * np.ones(9), 2.0 * np.ones(9),
                         0.7 * np.ones(9))
    r = ws.orthonormal_fit(wm.filter_covariance(f, H), H)
    assert r["a1"] == pytest.approx(1.2, rel=1e-3)
    assert r["a0"] == pytest.approx(0.5, rel=1e-3)
    assert r["rms"] < 1e-4


# -- bad input ---------------------------------------------------------------------------

def test_bad_arguments_are_refused():
    with pytest.raises(ValueError, match="altitudes"):
        ws.ensemble_statistics(np.zeros((5, 3)), [0.0, 2.0, 1.0])
    with pytest.raises(ValueError, match="profiles"):
        ws.ensemble_statistics(np.zeros((5, 4)), [0.0, 1.0, 2.0])
    with pytest.raises(ValueError, match="covariance"):
        ws.synthesize_from_covariance(np.eye(5), H)
    with pytest.raises(ValueError, match="denominator"):
        ws.synthesize_from_covariance(np.eye(H.size), H, denominator=(0.9, -0.3))
    with pytest.raises(ValueError, match="denominator"):
        ws.synthesize_from_covariance(np.eye(H.size), H, denominator=(0.9, 0.3, 1.0))
    with pytest.raises(ValueError, match="profiles"):
        ws.synthesize_shaping_filter(np.zeros((2, H.size)), H)
    with pytest.raises(ValueError, match="window_km"):
        ws.smooth_covariance(np.eye(H.size), H, window_km=-1.0)
