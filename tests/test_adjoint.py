"""Tests of flightlib.adjoint (NASA/Hayes report sections II, V and Appendix IV)."""

import numpy as np
import pytest

from flightlib import adjoint as ad
from flightlib import wind_models as wm


def random_ltv(seed=3):
    """A stable 3-state LTV system with smooth coefficients."""
    rng = np.random.default_rng(seed)
    A0, A1 = rng.normal(size=(3, 3)), rng.normal(size=(3, 3))
    b0, b1, c0 = rng.normal(size=3), rng.normal(size=3), rng.normal(size=3)

    def A(t):
        return -2.0 * np.eye(3) + 0.5 * A0 + 0.5 * np.sin(0.7 * t) * A1

    return ad.TimeVaryingSystem(A, lambda t: b0 + np.cos(t) * b1,
                                lambda t: c0 * (1 + 0.2 * t), 0.0, 0.1 * np.eye(3))


@pytest.fixture(scope="module")
def vehicle_system():
    return ad.combined_system(ad.LaunchVehicle(), wm.truth_filter())


def test_scalar_closed_form():
    # x' = -x + w from x(0) = 0: sigma^2(t) = (1 - exp(-2t))/2.
    s = ad.TimeVaryingSystem(lambda t: np.array([[-1.0]]), lambda t: np.array([1.0]),
                             lambda t: np.array([1.0]), 0.0, np.zeros((1, 1)))
    want = (1 - np.exp(-2 * 1.5)) / 2
    assert ad.variance_adjoint(s, 1.5) == pytest.approx(want, rel=1e-9)
    assert ad.variance_forward(s, [1.5])[0] == pytest.approx(want, rel=1e-9)


def test_adjoint_forward_and_weighting_functions_agree_for_a_random_ltv():
    # The forward Lyapunov route against the adjoint route to 1e-6 (both integrated at rtol
    # 1e-10), and the adjoint W(t1, .) equals the forward impulse responses W(., t2) sampled
    # at t1 (1e-8).
    s = random_ltv()
    t1 = 4.0
    assert ad.variance_adjoint(s, t1) == pytest.approx(ad.variance_forward(s, [t1])[0],
                                                       rel=1e-6)
    t2 = np.array([0.0, 1.0, 2.5, 3.9])
    W_adj = ad.adjoint_weighting_function(s, t1, t2)
    W_fwd = [ad.forward_weighting_function(s, tk, [t1])[0] for tk in t2]
    assert np.allclose(W_adj, W_fwd, rtol=1e-8, atol=1e-12)


def test_vehicle_variance_adjoint_against_forward(vehicle_system):
    # Required accuracy: adjoint against forward covariance propagation to 1e-6.
    for t1 in (50.0, 80.0):
        assert ad.variance_adjoint(vehicle_system, t1) == pytest.approx(
            ad.variance_forward(vehicle_system, [t1])[0], rel=1e-6)


def test_vehicle_variance_monte_carlo_within_sampling_error(vehicle_system):
    # Gaussian output: the sample variance has standard error sigma^2 sqrt(2/(n-1)); 4 SE
    # at two times. The O(dt^2) step error at dt = 0.1 s is far below one SE (2.2 %).
    mc = ad.variance_monte_carlo(vehicle_system, 80.0, 4000, rng=11, dt=0.1)
    for t1 in (50.0, 80.0):
        k = np.argmin(np.abs(mc.times - t1))
        exact = ad.variance_adjoint(vehicle_system, float(mc.times[k]))
        assert abs(mc.variance[k] - exact) < 4 * mc.standard_error[k]


def test_change_of_variable_altitude_to_time():
    # Eqs. (49)-(50): the wind state of the combined system, propagated in time, has the
    # filter's variance at h(t) computed in altitude (1e-6).
    veh, f = ad.LaunchVehicle(), wm.truth_filter()
    s = ad.combined_system(veh, f, output="wind")
    t = np.array([40.0, 70.0, 95.0])
    v_t = ad.variance_forward(s, t)
    for tk, vk in zip(t, v_t, strict=True):
        h = np.linspace(0.0, float(veh.trajectory.altitude(tk)), 400)
        assert vk == pytest.approx(wm.filter_variance(f, h)[-1], rel=1e-6)


def test_deterministic_input_forward_equals_weighting_integral():
    # Report section V: for a deterministic input u(t), y(t1) = int W(t1, t2) u(t2) dt2.
    from scipy.integrate import simpson, solve_ivp

    s = random_ltv()
    t1, u = 3.0, (lambda t: np.exp(-t) * np.sin(2 * t))
    sol = solve_ivp(lambda t, x: s.A(t) @ x + s.B(t) * u(t), (0, t1), np.zeros(3),
                    rtol=1e-11, atol=1e-13)
    y = s.c(t1) @ sol.y[:, -1]
    t2 = np.linspace(0, t1, 2001)
    W = ad.adjoint_weighting_function(s, t1, t2)
    assert simpson(W * u(t2), x=t2) == pytest.approx(y, rel=1e-8)


def test_optimal_weighting_white_input():
    # Appendix IV: for Gamma_ii = (A/2) delta, h(r) = (2/A) gamma_id(r) (1e-10).
    A, dt = 3.0, 0.05
    g = np.exp(-np.arange(40) * dt)
    auto = np.zeros(40)
    auto[0] = A / 2 / dt
    assert np.allclose(ad.optimal_weighting_function(auto, g, dt), 2 / A * g, rtol=1e-10)


def test_optimal_weighting_coloured_input_recovers_the_filter():
    # If d = h_true * i exactly, the Wiener-Hopf solution is h_true (orthogonality principle).
    from scipy.linalg import toeplitz

    dt, n = 0.1, 30
    lags = np.arange(n) * dt
    auto = np.exp(-lags)                      # Gamma_ii(r)
    h_true = lags * np.exp(-2 * lags)
    gamma = toeplitz(auto) @ h_true * dt      # gamma_id(r) = int h(tau) Gamma(r - tau)
    assert np.allclose(ad.optimal_weighting_function(auto, gamma, dt), h_true, rtol=1e-9,
                       atol=1e-12)


def test_bad_input(vehicle_system):
    with pytest.raises(TypeError, match="system"):
        ad.variance_adjoint("rocket", 50.0)
    with pytest.raises(ValueError, match="t1"):
        ad.variance_adjoint(vehicle_system, 10.0)
    with pytest.raises(ValueError, match="n_paths"):
        ad.variance_monte_carlo(vehicle_system, 50.0, 2)
    with pytest.raises(ValueError, match="P0"):
        ad.TimeVaryingSystem(lambda t: np.eye(2), lambda t: np.ones(2), lambda t: np.ones(2),
                             0.0, np.eye(3))
    with pytest.raises(TypeError, match="A"):
        ad.TimeVaryingSystem(np.eye(2), lambda t: np.ones(2), lambda t: np.ones(2), 0.0,
                             np.eye(2))
    with pytest.raises(ValueError, match="output"):
        ad.combined_system(ad.LaunchVehicle(), wm.truth_filter(), output="thrust")
    with pytest.raises(ValueError, match="cross_correlation"):
        ad.optimal_weighting_function([1.0, 0.0], [1.0], 0.1)


def test_mean_wind_response_forward_equals_adjoint_and_is_linear():
    # Appendix I / section V: the mean load is the response to the mean wind. One forward run
    # and the adjoint weighting integral must agree (both at rtol 1e-10; 1e-7 is the margin),
    # and the response is linear in the profile.
    v, f = ad.LaunchVehicle(k_accel=0.001), wm.truth_filter()
    t = [40.0, 70.0]
    fw = ad.mean_wind_response(v, f, wm.mean_wind_profile, t)
    adj = ad.mean_wind_response(v, f, wm.mean_wind_profile, t, method="adjoint")
    assert np.allclose(fw, adj, rtol=1e-7)
    double = ad.mean_wind_response(v, f, lambda h: 2 * wm.mean_wind_profile(h), t)
    assert np.allclose(double, 2 * fw, rtol=1e-8)
    zero = ad.mean_wind_response(v, f, lambda h: 0.0 * h, t)
    assert np.all(zero == 0.0)
    with pytest.raises(TypeError, match="mean_wind"):
        ad.mean_wind_response(v, f, 3.0, t)


def test_accelerometer_feedback_closes_its_algebraic_loop():
    # beta = k_phi phi + k_rate phi' + k_accel z'' with z'' = g_phi phi + g_beta beta +
    # g_alpha alpha: the drift-acceleration row of A must satisfy both at once.
    veh = ad.LaunchVehicle(k_accel=0.002)
    s = ad.combined_system(veh, wm.truth_filter())
    t = 60.0
    x = np.random.default_rng(4).normal(size=5)
    zdd = (s.A(t) @ x)[4]
    k = veh.coefficients(t)
    alpha = x[2] - x[4] / k["V"] + x[0] / k["V"]
    beta = veh.k_phi * x[2] + veh.k_rate * x[3] + veh.k_accel * zdd
    assert zdd == pytest.approx(k["g_phi"] * x[2] + k["g_beta"] * beta + k["g_alpha"] * alpha,
                                rel=1e-12)
    # k_accel = 0 is the attitude-and-rate law
    s0 = ad.combined_system(ad.LaunchVehicle(), wm.truth_filter())
    s1 = ad.combined_system(ad.LaunchVehicle(k_accel=0.0), wm.truth_filter())
    assert np.array_equal(s0.A(t), s1.A(t))
    with pytest.raises(ValueError, match="k_accel"):
        bad = ad.LaunchVehicle(k_accel=1 / k["g_beta"])
        ad.combined_system(bad, wm.truth_filter()).A(t)
