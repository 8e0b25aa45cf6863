"""Tests of flightlib.system_functions (NASA/Hayes report section IV, Table 1)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from flightlib import system_functions as sf
from flightlib import wind_models as wm


def constant_filter(a0=0.5, a1=1.2, b0=2.0, b1=0.7):
    k = np.linspace(0.0, 20.0, 9)
    one = np.ones_like(k)
    return wm.ShapingFilter(k, a0 * one, a1 * one, b0 * one, b1 * one)


def test_euler_closed_form_matches_the_system_function_ode():
    # Report eqs. (23)-(24): quadrature/1F1 and the ODE dH/dt + (jw + a/t)H = 1
    # agree; 1e-8 is the integrator's tolerance.
    w = np.array([0.1, 0.5, 2.0, 10.0])
    for a in (0.5, 1.0, 2.0):
        for t in (0.5, 3.0):
            exact = sf.euler_system_function(w, t, a)
            num = sf.euler_system_function_numeric(w, t, a)
            assert np.allclose(num, exact, rtol=1e-8, atol=1e-12)


def test_euler_closed_form_matches_quadrature_of_the_weighting_function():
    # H(jw, t) = int_0^t (tau/t)^a exp(-jw(t - tau)) dtau (eqs. (7), (23)), a = 2.
    from scipy.integrate import quad

    t, a, w = 2.0, 2.0, 1.3
    re = quad(lambda u: (u / t) ** a * np.cos(w * (t - u)), 0, t)[0]
    im = quad(lambda u: -(u / t) ** a * np.sin(w * (t - u)), 0, t)[0]
    assert sf.euler_system_function([w], t, a)[0] == pytest.approx(re + 1j * im, rel=1e-10)


def test_report_eq24_and_frozen_function_high_frequency():
    # Eq. (24) and the causal form satisfy the same ODE and differ by the start-up term;
    # the frozen 1/(jw + 1/t) approaches H as w grows: w^3 |H - H_f| -> 1/t^2.
    w, t = 50.0, 2.0
    H = sf.euler_system_function([w], t, 1.0, causal=False)[0]
    Hf = 1 / (1j * w + 1 / t)
    assert w**3 * abs(H - Hf) == pytest.approx(1 / t**2, rel=2e-3)   # next term O(1/w^2)


def test_system_function_equals_frozen_for_constant_coefficients():
    # Started from the frozen value with H' = 0, eqs. (28)-(29) keep H = H_f exactly.
    f = constant_filter()
    w = np.array([0.01, 0.1, 1.0, 5.0])
    h = np.linspace(0, 20, 21)
    H = sf.system_function(f, w, h, initial="frozen")
    Hf = sf.frozen_transfer_function(f, w, 5.0)
    assert np.allclose(H, Hf[:, None], rtol=1e-7, atol=1e-9)


def test_causal_system_function_is_the_transform_of_the_weighting_function():
    # Eq. (5) with the input starting at h0 = 0: compare with quadrature of
    # W(h, tau) = e1^T Phi(h, tau) B(tau), truth filter, h = 6 km, w = 0.7 rad/km.
    f = wm.truth_filter()
    h = np.linspace(0.0, 6.0, 1201)
    w = 0.7
    H = sf.system_function(f, [w], h)[0, -1]
    Phi, _ = wm.step_transitions(f, h)
    # Phi(h_end, tau_k) by backward products
    T = np.empty((h.size, 2, 2))
    T[-1] = np.eye(2)
    for k in range(h.size - 2, -1, -1):
        T[k] = T[k + 1] @ Phi[k]
    _, B = f.matrices(h)
    W = np.einsum("kj,kj->k", T[:, 0, :], B)
    from scipy.integrate import simpson
    quad = simpson(W * np.exp(-1j * w * (h[-1] - h)), x=h)
    assert H == pytest.approx(quad, rel=1e-6)


def test_frozen_spectrum_integrates_to_the_frozen_variance():
    # Parseval in Etkin's two-sided convention: int Phi d omega = sigma^2.
    from scipy.integrate import quad

    f = constant_filter()
    total = 2 * quad(lambda w: sf.frozen_spectrum(f, w, 3.0)[0], 0, np.inf, limit=200)[0]
    assert total == pytest.approx(float(sf.frozen_variance(f, 3.0)), rel=1e-7)


def test_table1_rows_are_reproduced_by_constant_coefficient_runs():
    # Report section IV.10: with the coefficients frozen, the system-function equation must
    # settle on the frozen function. Row t = 3 km: its two calculated values fix the frozen
    # coefficients (table1_inverse); from H = 0 the transient decays as exp(-a1 h / 2)
    # (complex roots), so after ln(1e6)/(a1/2) km it is below 1e-6 of its start, which differs
    # from H_f by at most |H_f| + b1/sqrt(a0): that bound is the tolerance.
    T = sf.table1()
    inv = sf.table1_inverse(T["calc_0.1"], T["calc_0.01"])
    c = {k: float(v[2]) for k, v in inv.items()}
    assert c["a1"] ** 2 < 4 * c["a0"]                  # complex roots: decay rate a1/2
    length = np.log(1e6) / (c["a1"] / 2)
    knots = np.linspace(0.0, length, 4)
    frozen = wm.ShapingFilter(knots, *(np.full(4, c[k]) for k in ("a0", "a1", "b0", "b1")))
    H = sf.system_function(frozen, [0.1, 0.01], np.linspace(0.0, length, 50), rtol=1e-10)
    printed = np.array([0.135 - 0.154j, 0.103 - 0.0019j])
    tol = 1e-6 * (np.abs(printed).max() + c["b1"] / np.sqrt(c["a0"])) + 1e-8
    assert np.all(np.abs(H[:, -1] - printed) <= tol)
    # the report: discrepancies "reduced considerably for the omega = 0.01 case"
    r1 = np.abs(T["comp_0.1"] - T["calc_0.1"]) / np.abs(T["calc_0.1"])
    r2 = np.abs(T["comp_0.01"] - T["calc_0.01"]) / np.abs(T["calc_0.01"])
    assert np.nanmedian(r2) < np.nanmedian(r1)


@settings(deadline=None, max_examples=30)
@given(a0=st.floats(0.001, 1.0), a1=st.floats(-0.5, 1.0), b0=st.floats(0.001, 1.0),
       b1=st.floats(0.001, 1.0))
def test_table1_inverse_round_trip(a0, a1, b0, b1):
    # Two frozen values determine the four coefficients (unless a pole cancels a zero).
    f = wm.ShapingFilter(np.linspace(0, 1, 4), *(np.full(4, v) for v in (a0, a1, b0, b1)))
    if abs(b0 / b1 * (b0 / b1 - a1) + a0) < 1e-3 * a0:     # zero near a pole: not unique
        return
    H1 = sf.frozen_transfer_function(f, 0.1, 0.5)[0]
    H2 = sf.frozen_transfer_function(f, 0.01, 0.5)[0]
    c = sf.table1_inverse(H1, H2)
    assert [float(c[k]) for k in ("a0", "a1", "b0", "b1")] == pytest.approx(
        [a0, a1, b0, b1], rel=1e-5, abs=1e-8)


@settings(deadline=None, max_examples=30)
@given(a0=st.floats(-1, 1), a1=st.floats(-1, 1))
def test_routh_verdict_matches_the_poles(a0, a1):
    # Eq. (38): s^2 + a1 s + a0 is stable iff a1 > 0 and a0 > 0; frozen_variance is NaN
    # exactly when it is not.
    if min(abs(a0), abs(a1)) < 1e-6:
        return
    f = wm.ShapingFilter(np.linspace(0, 1, 4), *(np.full(4, v) for v in (a0, a1, 1.0, 1.0)))
    stable = np.max(np.roots([1, a1, a0]).real) < 0
    assert stable == bool(np.isfinite(sf.frozen_variance(f, 0.5)))


def test_bad_input():
    f = wm.truth_filter()
    with pytest.raises(ValueError, match="omega"):
        sf.frozen_transfer_function(f, [-1.0], 3.0)
    with pytest.raises(ValueError, match="initial"):
        sf.system_function(f, [0.1], [0, 1, 2], initial="zero")
    with pytest.raises(ValueError, match="altitudes"):
        sf.system_function(f, [0.1], [0, 2, 1])
    with pytest.raises(ValueError, match="H1"):
        sf.table1_inverse([1, 2], [1])
    with pytest.raises(ValueError, match="a"):
        sf.euler_system_function([1.0], 1.0, 2.0, causal=False)


# --------------------------------------------------------------------------------------
# The Green's function from the Wronskian (section IV.4, eq. (22))
# --------------------------------------------------------------------------------------
def test_wronskian_green_function_of_a_constant_filter_is_the_damped_sine():
    # y'' + a1 y' + a0 y = 0 with a1^2 < 4 a0: G(h, tau) = exp(-a1 (h - tau)/2) sin(beta (h -
    # tau))/beta, beta = sqrt(a0 - a1^2/4); W(tau) = W(0) exp(-a1 tau) = exp(-a1 tau) (Abel).
    # Tolerance: each of the n steps adds a local error of at most rtol |y| + atol to phi1,
    # phi2 and their slopes (|y| <= M, the largest value on the range), so each is off by at
    # most eps = n (rtol M + atol); G = (p1 phi2 - p2 phi1)/W then by 4 M eps / W, and W by
    # 4 M eps (relative 4 M eps / W).
    a0, a1 = 0.5, 1.2
    f = constant_filter(a0=a0, a1=a1)
    tau, h = 3.0, np.linspace(0.0, 20.0, 201)
    rtol, atol = 1e-11, 1e-14
    r = sf.wronskian_green_function(f, tau, h, rtol=rtol, atol=atol)
    beta = np.sqrt(a0 - a1**2 / 4)
    u = h - tau
    exact = np.where(u >= 0, np.exp(-a1 * u / 2) * np.sin(beta * u) / beta, 0.0)
    M = 1.0 / beta                # |phi| and |phi'| stay below max(1, 1/beta) here
    eps = r.n_steps * (rtol * M + atol)
    W = np.exp(-a1 * tau)
    assert r.wronskian == pytest.approx(W, abs=4 * M * eps)
    assert np.all(np.abs(r.green - exact) <= 4 * M * eps / W * (1 + np.abs(exact)))
    assert np.all(r.green[h < tau] == 0.0)


def test_wronskian_of_the_truth_follows_abels_identity():
    # Abel: W(tau) = W(0) exp(-int_0^tau a1 dh) for any a1(h); quad over the spline's pieces.
    # Tolerance as above, with M = 2 (phi1, phi2 and slopes of the truth stay below 2 on 0-6 km,
    # printed by the chapter's Green's-function cell) and W(0) = 1.
    from scipy.integrate import quad

    f = wm.truth_filter()
    r = sf.wronskian_green_function(f, 6.0, [6.0, 7.0], rtol=1e-11, atol=1e-14)
    abel = np.exp(-quad(lambda h: float(f.coefficients(h)["a1"]), 0.0, 6.0, epsabs=1e-14,
                        epsrel=1e-13, points=f.altitudes[1:25], limit=200)[0])
    assert r.wronskian == pytest.approx(abel, abs=4 * 2 * r.n_steps * (1e-11 * 2 + 1e-14))
    assert r.green[0] == 0.0         # G(tau, tau) = 0: y is continuous, its slope jumps by 1


# --------------------------------------------------------------------------------------
# State system functions, the cascade and Zadeh's rule (sections IV.3, IV.8)
# --------------------------------------------------------------------------------------
def _constant_system(A, B, c, t0=0.0):
    from flightlib.adjoint import TimeVaryingSystem

    A, B, c = (np.asarray(x, dtype=float) for x in (A, B, c))
    return TimeVaryingSystem(lambda t: A, lambda t: B, lambda t: c, t0, np.zeros(A.shape))


def _varying_cascade():
    """A one-state filter driving a one-state lag, both varying with t, output with a direct
    part: x0' = -(1 + 0.3 sin t) x0 + w, x1' = -(2 + 0.5 cos t) x1 + (1 + 0.2 t) x0,
    y = 0.3 x0 + x1."""
    from flightlib.adjoint import TimeVaryingSystem

    def A(t):
        return np.array([[-(1 + 0.3 * np.sin(t)), 0.0], [1 + 0.2 * t, -(2 + 0.5 * np.cos(t))]])

    return TimeVaryingSystem(A, lambda t: np.array([1.0, 0.0]), lambda t: np.array([0.3, 1.0]),
                             0.0, np.zeros((2, 2)))


A_C = np.array([[-0.5, 1.0, 0.0], [-2.0, -0.3, 0.0], [0.7, 0.0, -1.5]])
B_C = np.array([0.0, 1.0, 0.0])
C_C = np.array([0.2, 0.0, 1.0])


def test_state_system_function_of_a_constant_system_in_closed_form():
    # Constant A, B: causal start H(t) = (sI - A)^-1 (I - exp((A - sI) t)) B and
    # dH/dt = exp((A - sI) t) B; frozen start H = (sI - A)^-1 B for all t (dH/dt = 0).
    # Tolerance: each of the n steps adds at most rtol |H| + atol (|H| <= max |(sI - A)^-1 B|
    # times 2), summed over the steps; the rate is A H - s H + B of those H, so (|A| + w) times.
    from scipy.linalg import expm

    from flightlib.linear_systems import transfer_matrix

    system = _constant_system(A_C, B_C, C_C)
    w = np.array([0.0, 0.4, 1.5, 6.0])
    rtol, atol, t = 1e-10, 1e-12, 7.0
    G = transfer_matrix(A_C, B_C, 1j * w)[:, 0]
    causal = sf.state_system_function(system, w, t, rtol=rtol, atol=atol)
    frozen = sf.state_system_function(system, w, t, initial="frozen", rtol=rtol, atol=atol)
    E = np.stack([expm((A_C - 1j * wk * np.eye(3)) * t) @ B_C for wk in w], axis=1)
    for r in (causal, frozen):
        eps = r.n_steps * (rtol * 2 * np.abs(G).max() + atol)
        grow = np.abs(A_C).sum(axis=1).max() + w.max()
        if r is causal:
            H_exact, rate_exact = G - np.linalg.solve(
                1j * w[:, None, None] * np.eye(3) - A_C, E.T[..., None])[..., 0].T, E
        else:
            H_exact, rate_exact = G, np.zeros_like(G)
        assert np.all(np.abs(r.states(t) - H_exact) <= eps)
        assert np.all(np.abs(r.output(t) - C_C @ H_exact) <= np.abs(C_C).sum() * eps)
        assert np.all(np.abs(r.rate(t) - rate_exact) <= grow * eps)
    last = sf.state_system_function(system, w, t, rtol=rtol, atol=atol, dense=False)
    assert np.allclose(last.states(t), causal.states(t), rtol=0, atol=2 * eps)
    with pytest.raises(ValueError, match="dense"):
        last.states(3.0)


def test_causal_state_system_function_is_the_transform_of_the_weighting_function():
    # The report's route (section IV.3): H(jw, t1) = int_t0^t1 W(t1, tau) exp(-jw (t1 - tau))
    # dtau with W from the adjoint run, here for a system whose coefficients vary. Simpson's
    # error falls sixteenfold when the points are doubled, so the change from 401 to 801
    # points bounds the finer result's error; the integrators' rtol (1e-10, about 200 steps)
    # is added.
    from scipy.integrate import simpson

    from flightlib.adjoint import adjoint_weighting_function

    system, t1 = _varying_cascade(), 6.0
    w = np.array([0.3, 1.0, 3.0])
    H = sf.state_system_function(system, w, t1, rtol=1e-10, atol=1e-12).output(t1)
    tau = np.linspace(0.0, t1, 801)
    W = adjoint_weighting_function(system, t1, tau, rtol=1e-10)
    quad = [simpson(W[::m] * np.exp(-1j * w[:, None] * (t1 - tau[::m])), x=tau[::m], axis=-1)
            for m in (2, 1)]
    assert np.all(np.abs(H - quad[1]) <= np.abs(quad[1] - quad[0]) + 200 * 1e-10 * np.abs(H))


def test_s_derivatives_are_the_frequency_derivatives_of_the_system_function():
    # d/ds = -j d/dw with s = jw: central differences in w of H_s from runs at w +- d. Their
    # truncation errors are d^2/6 |H_s'''| (first derivative) and d^2/12 |H_s''''| (second),
    # taken from the same function's higher derivatives; the integrators' error eps (n steps
    # of rtol |H| each) enters divided by d and by d^2/4.
    system, t1, d = _varying_cascade(), 5.0, 1e-2
    w0 = np.array([0.5, 2.0])
    rtol = 1e-12

    def run(w, n):
        return sf.state_system_function(system, w, t1, initial="frozen", split=1,
                                        n_derivatives=n, rtol=rtol, atol=1e-14)

    r = run(w0, 4)
    D = r.derivatives(t1)
    up, mid, down = (run(w0 + e, 0).derivatives(t1)[0] for e in (d, 0.0, -d))
    eps = r.n_steps * rtol * np.abs(D[0]).max()
    first = -1j * (up - down) / (2 * d)
    second = -(up - 2 * mid + down) / d**2
    assert np.all(np.abs(first - D[1]) <= d**2 / 6 * np.abs(D[3]) + eps / d)
    assert np.all(np.abs(second - D[2]) <= d**2 / 12 * np.abs(D[4]) + 4 * eps / d**2)
    assert np.allclose(mid, D[0], rtol=0, atol=2 * eps)     # H_s carries the direct part 0.3


def test_cascade_structure_and_other_refusals():
    system = _varying_cascade()
    with pytest.raises(ValueError, match="cascade"):
        sf.state_system_function(_constant_system(A_C.T, B_C, C_C), [1.0], 2.0, split=1)
    with pytest.raises(ValueError, match="split"):
        sf.state_system_function(system, [1.0], 2.0, split=2)
    with pytest.raises(ValueError, match="t_end"):
        sf.state_system_function(system, [1.0], 0.0)
    r = sf.state_system_function(system, [1.0], 2.0)
    with pytest.raises(ValueError, match="derivatives"):
        r.derivatives(2.0)
    with pytest.raises(ValueError, match="t"):
        r.states(2.5)
    with pytest.raises(TypeError, match="system"):
        sf.state_system_function("a system", [1.0], 2.0)


def test_taylor_remainder_moment_of_a_lag_in_closed_form():
    # Driven part a constant lag 1/(s + b): W_s(t1, lambda) = exp(-b (t1 - lambda)), so the
    # moment of order N over [t1 - T, t1], T = t1 - t0 + past, is P(N + 1, b T)/b^(N + 1)
    # (regularized incomplete gamma). Tolerance: composite Simpson's error bound,
    # length h^4 max|f''''|/180 on each of the two pieces, with f(u) = exp(-b u) u^N/N! and
    # f'''' from Leibniz's rule, plus the adjoint run's rtol 1e-10 times at most 1000 steps.
    from math import comb, factorial

    from scipy.special import gammainc

    b, t1, past = 0.7, 6.0, 80.0
    system = _constant_system([[-1.0, 0.0], [1.0, -b]], [1.0, 0.0], [0.0, 1.0])
    for order in (1, 2, 3):
        tau = np.linspace(0.0, t1, 301)
        got = sf.taylor_remainder_moment(system, t1, tau, split=1, order=order, past=past,
                                         n_past=2001)
        exact = gammainc(order + 1, b * (t1 + past)) / b ** (order + 1)
        u = np.linspace(0.0, t1 + past, 20001)
        f4 = np.abs(np.exp(-b * u) * sum(comb(4, k) * (-b) ** (4 - k) * u ** (order - k)
                                         / factorial(order - k) for k in range(min(4, order) + 1)))
        bound = (t1 * (t1 / 300) ** 4 * f4[u <= t1].max()
                 + past * (past / 2000) ** 4 * f4[u >= t1].max()) / 180
        assert got == pytest.approx(exact, abs=bound + 1000 * 1e-10 * exact)
    with pytest.raises(ValueError, match="tau"):
        sf.taylor_remainder_moment(system, t1, np.linspace(1.0, t1, 11), split=1)


def test_slowly_varying_recurrence_is_exact_for_quadratic_input_coefficients():
    # Constant a0, a1 and quadratic b0(h), b1(h), so B = b1 s + b0 is quadratic in h: the
    # particular solution of eq. (27), H'' + k H' + A H = B with k = a1 + 2s, is
    # H_p = B/A - k B'/A^2 + (k^2 - A) B''/A^3 (substitute: the B' and B'' terms cancel), and
    # the recurrence (32)-(34) reaches it in two steps and stays there. The not-a-knot splines
    # reproduce quadratics exactly, so only rounding remains, and each step amplifies it: a
    # spline through values off by e has slope errors up to about 3 e/dh and curvature errors
    # up to about 12 e/dh^2, so a step multiplies the error by G = (3|k|/dh + 12/dh^2)/|A|.
    # Starting from a few ulps of |H| (4 eps), three steps leave 4 eps |H| (1 + G + G^2 + G^3).
    knots = np.linspace(0.0, 10.0, 11)
    a0, a1 = 0.5, 0.8
    f = wm.ShapingFilter(knots, np.full(11, a0), np.full(11, a1),
                         1.0 + 0.3 * knots - 0.02 * knots**2, 2.0 - 0.1 * knots + 0.01 * knots**2)
    h, dh = np.linspace(0.0, 10.0, 11), 1.0
    w = np.array([0.2, 1.0, 5.0])
    H = sf.slowly_varying_system_function(f, w, h, n_corrections=3)
    s = 1j * w[:, None]
    A, k = s**2 + a1 * s + a0, a1 + 2 * s
    B = s * (2.0 - 0.1 * h + 0.01 * h**2) + (1.0 + 0.3 * h - 0.02 * h**2)
    dB, d2B = s * (-0.1 + 0.02 * h) + (0.3 - 0.04 * h), s * 0.02 - 0.04
    H_p = B / A - k * dB / A**2 + (k**2 - A) * d2B / A**3
    G = (3 * np.abs(k) / dh + 12 / dh**2) / np.abs(A)
    tol = 4 * np.finfo(float).eps * np.abs(H_p).max(axis=1, keepdims=True) * (1 + G + G**2 + G**3)
    assert np.all(np.abs(H[0] - B / A) <= tol)                          # H_0 is H_f
    assert np.all(np.abs(H[2] - H_p) <= tol) and np.all(np.abs(H[3] - H_p) <= tol)
    assert np.all(np.abs(H[1] - H_p) > 1e3 * tol)                       # one step is not enough


def test_slowly_varying_recurrence_refuses_bad_input():
    f = wm.truth_filter()
    with pytest.raises(ValueError, match="n_corrections"):
        sf.slowly_varying_system_function(f, [1.0], np.linspace(0, 5, 11), n_corrections=-1)
    with pytest.raises(ValueError, match="altitudes"):
        sf.slowly_varying_system_function(f, [1.0], [0.0, 2.0, 1.0, 3.0])
