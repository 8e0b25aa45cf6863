"""Tests of flightlib.admittances: first- and second-order responses (Etkin 3.4)."""

import control
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from flightlib.admittances import (
    first_order_frequency_response,
    first_order_impulse,
    first_order_indicial,
    resonance_peak,
    second_order_frequency_response,
    second_order_impulse,
    second_order_indicial,
    singularity_frequency_response,
)

T_GRID = np.linspace(0.0, 12.0, 241)
# python-control's responses use the exact zero-order-hold discretisation (a matrix
# exponential), so for impulse and step inputs they are exact up to rounding: 1e-9 relative
# to the response's scale covers expm's error.
PC_TOL = 1e-9


def _second_order_tf(zeta, omega_n):
    return control.tf([1.0], [1.0, 2 * zeta * omega_n, omega_n**2])  # (3.4,11)


@pytest.mark.parametrize("zeta", [0.0, 0.1, 0.5, 0.7, 1.0, 1.0 + 1e-9, 2.0, 5.0, -0.1])
@pytest.mark.parametrize("omega_n", [0.5, 2.0])
def test_second_order_impulse_matches_python_control(zeta, omega_n):
    h = second_order_impulse(T_GRID, zeta, omega_n)
    ref = control.impulse_response(_second_order_tf(zeta, omega_n), timepts=T_GRID).outputs
    assert np.allclose(h, ref, rtol=0, atol=PC_TOL * np.max(np.abs(ref)))


@pytest.mark.parametrize("zeta", [0.0, 0.1, 0.5, 1.0, 1.0 - 1e-9, 2.0, 5.0])
@pytest.mark.parametrize("omega_n", [0.5, 2.0])
def test_second_order_indicial_matches_python_control(zeta, omega_n):
    A = second_order_indicial(T_GRID, zeta, omega_n)
    ref = control.step_response(_second_order_tf(zeta, omega_n), timepts=T_GRID).outputs
    assert np.allclose(A, ref, rtol=0, atol=PC_TOL * np.max(np.abs(ref)))


@pytest.mark.parametrize("T", [0.3, 1.0, 4.0])
def test_first_order_matches_python_control(T):
    G = control.tf([1.0], [1.0, 1.0 / T])  # (3.4,9) with lambda = -1/T
    h = control.impulse_response(G, timepts=T_GRID).outputs
    A = control.step_response(G, timepts=T_GRID).outputs
    assert np.allclose(first_order_impulse(T_GRID, T), h, atol=PC_TOL)
    assert np.allclose(first_order_indicial(T_GRID, T), A, atol=PC_TOL * T)


def test_first_order_hand_values():
    # (3.4,10) h(T) = 1/e; (3.4,20) A(T) = T (1 - 1/e), gap T/e to the final value T
    T = 2.5
    assert np.isclose(first_order_impulse(T, T), np.exp(-1), rtol=1e-15)
    assert np.isclose(T - first_order_indicial(T, T), T / np.e, rtol=1e-14)
    assert first_order_impulse(-1.0, T) == 0.0 and first_order_indicial(-1.0, T) == 0.0


def test_second_order_hand_values():
    # zeta = 0.1: first peak of omega_n h at omega_n t = atan(sqrt(1-z^2)/z)/sqrt(1-z^2);
    # by hand, 0.8626 at 1.478 (4 figures)
    z = 0.1
    wd = np.sqrt(1 - z * z)
    tp = np.arctan(wd / z) / wd
    hp = np.exp(-z * tp) * np.sin(wd * tp) / wd
    assert np.isclose(second_order_impulse(tp, z, 1.0), hp, rtol=1e-14)
    assert np.isclose(tp, 1.4780, atol=1e-4) and np.isclose(hp, 0.8626, atol=1e-4)
    # step overshoot e^{-pi z / sqrt(1 - z^2)} at omega t = pi
    over = second_order_indicial(np.pi / wd, z, 1.0) - 1.0
    assert np.isclose(over, np.exp(-np.pi * z / wd), rtol=1e-13)


@settings(max_examples=60, deadline=None)
@given(st.floats(0.05, 3.0), st.floats(0.2, 5.0))
def test_indicial_is_integral_of_impulse(zeta, omega_n):
    # (3.4,19) A = int_0^t h; trapezoid on a fine grid: error ~ dt^2 h''/12, below 1e-5 here
    t = np.linspace(0.0, 20.0 / omega_n, 20001)
    h = second_order_impulse(t, zeta, omega_n)
    A = second_order_indicial(t, zeta, omega_n)
    integral = np.concatenate(([0.0], np.cumsum(0.5 * (h[1:] + h[:-1]) * np.diff(t))))
    assert np.allclose(A, integral, atol=1e-5 / omega_n**2)


@settings(max_examples=60, deadline=None)
@given(st.floats(0.0, 3.0), st.floats(0.1, 10.0))
def test_continuous_through_critical_damping(t, omega_n):
    # the sinc/expm1 forms leave no 0/0 at zeta = 1; the response is smooth in zeta, so values
    # at zeta = 1 -+ 1e-7 differ from zeta = 1 by O(1e-7) of the scale t e^{-omega_n t}
    for f in (second_order_impulse, second_order_indicial):
        mid = f(t, 1.0, omega_n)
        for z in (1.0 - 1e-7, 1.0 + 1e-7):
            assert np.isclose(f(t, z, omega_n), mid, rtol=1e-5, atol=1e-12)


def test_second_order_frequency_response_matches_python_control():
    omega = np.geomspace(0.01, 100.0, 400)
    for zeta in (0.05, 0.4, 1.0, 2.0):
        omega_n = 1.7
        fr = second_order_frequency_response(omega, zeta, omega_n)
        G = _second_order_tf(zeta, omega_n)
        resp = control.frequency_response(G, omega)
        mag, phase = resp.magnitude, np.unwrap(resp.phase)
        assert np.allclose(fr.M * fr.K, mag, rtol=1e-12)  # same formula up to rounding
        assert np.allclose(fr.phi, phase, atol=1e-12)
        assert np.allclose(fr.G_over_K * fr.K, G(1j * omega), rtol=1e-12)


def test_second_order_frequency_response_hand_values():
    # (3.4,32): phi(u=1) = -90 deg for every zeta, M(1) = 1/(2 zeta)
    for zeta in (0.1, 0.4, 2.0):
        fr = second_order_frequency_response([1.0], zeta, 1.0)
        assert np.isclose(fr.phi[0], -np.pi / 2, rtol=1e-15)
        assert np.isclose(fr.M[0], 1 / (2 * zeta), rtol=1e-15)
    # Fig. 3.15: zeta = 0.4 Nyquist point at u = 1 is -1.25 i
    assert np.isclose(second_order_frequency_response([1.0], 0.4, 1.0).G_over_K[0], -1.25j)
    # undamped: infinite at resonance without a warning
    assert np.isinf(second_order_frequency_response([2.0], 0.0, 2.0).M[0])


def test_resonance_peak():
    # M_max = 1/(2 zeta sqrt(1 - zeta^2)) at u = sqrt(1 - 2 zeta^2); zeta = 0.2: 2.5516 at 0.9592
    u, m = resonance_peak(0.2)
    assert np.isclose(u, 0.9592, atol=5e-5) and np.isclose(m, 2.5516, atol=5e-5)
    uu = np.linspace(0.0, 2.0, 200001)
    M = second_order_frequency_response(uu, 0.2, 1.0).M
    assert np.isclose(M.max(), m, rtol=1e-9) and np.isclose(uu[M.argmax()], u, atol=1e-5)
    assert resonance_peak(0.8) == (0.0, 1.0)


def test_first_order_frequency_response():
    # (3.4,30) at omega T = 1: M = 0.7071 (-3.01 dB), phi = -45 deg; locus a semicircle (Fig 3.13)
    fr = first_order_frequency_response([0.5], 2.0)
    assert np.isclose(fr.M[0], 2**-0.5, rtol=1e-15)
    assert np.isclose(fr.decibels[0], -3.0103, atol=1e-4)
    assert np.isclose(fr.phi[0], -np.pi / 4, rtol=1e-15)
    w = np.geomspace(1e-3, 1e3, 500)
    g = first_order_frequency_response(w, 0.7).G_over_K
    assert np.allclose(np.abs(g - 0.5), 0.5, rtol=1e-12)
    slope = np.diff(first_order_frequency_response([100.0, 1000.0], 1.0).decibels)[0]
    assert np.isclose(slope, -20.0, atol=1e-3)  # -20 dB/decade, corrections O((wT)^-2)


@settings(max_examples=50, deadline=None)
@given(st.lists(st.tuples(st.floats(-2, 2), st.floats(-3, 3)), min_size=0, max_size=3),
       st.lists(st.tuples(st.floats(-2, -0.01), st.floats(-3, 3)), min_size=1, max_size=4),
       st.floats(0.1, 10.0))
def test_vector_formula_equals_direct_evaluation(zeros, poles, gain):
    z = np.array([complex(*p) for p in zeros])
    p = np.array([complex(*q) for q in poles])
    omega = np.linspace(0.0, 4.0, 41)
    s = 1j * omega
    direct = gain * np.prod(s[:, None] - z, axis=1) / np.prod(s[:, None] - p, axis=1)
    mag, ph = singularity_frequency_response(omega, z, p, gain)
    assert np.allclose(mag * np.exp(1j * ph), direct, rtol=1e-10, atol=1e-12)


def test_near_axis_pole_and_zero_fig_3_12():
    omega = np.linspace(0.8, 1.2, 401)
    pair = [-0.02 + 1j, -0.02 - 1j]
    _, ph = singularity_frequency_response(omega, [], pair)
    assert np.isclose(ph[-1] - ph[0], -np.pi, atol=np.radians(15))  # case 1: drop ~180 deg
    mag_z, ph_z = singularity_frequency_response(omega, pair, [])
    assert np.isclose(ph_z[-1] - ph_z[0], np.pi, atol=np.radians(15))  # case 2: rise
    mag_r, ph_r = singularity_frequency_response(omega, np.conj(pair) * -1, [])
    assert np.isclose(ph_r[-1] - ph_r[0], -np.pi, atol=np.radians(15))  # case 3: RHP zero
    assert np.allclose(mag_r, mag_z, rtol=1e-12)  # mirror image: same distances


@pytest.mark.parametrize("call, name", [
    (lambda: second_order_impulse([0.0, 1.0], 0.5, 0.0), "omega_n"),
    (lambda: second_order_indicial([0.0, 1.0], np.nan, 1.0), "zeta"),
    (lambda: first_order_impulse([0.0, np.inf], 1.0), "t"),
    (lambda: first_order_indicial([0.0], -1.0), "T"),
    (lambda: second_order_frequency_response([-1.0], 0.5, 1.0), "omega"),
    (lambda: resonance_peak(0.0), "zeta"),
    (lambda: singularity_frequency_response([1.0], [], [-1.0], 0.0), "gain"),
])
def test_bad_input(call, name):
    with pytest.raises(ValueError, match=name):
        call()


def test_bad_type():
    with pytest.raises(TypeError, match="zeta"):
        second_order_impulse([0.0], "0.5", 1.0)
