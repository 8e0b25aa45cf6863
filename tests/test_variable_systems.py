"""Tests of flightlib.variable_systems: Barlow (1970) §4.2 eqs. (1)-(12)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from flightlib.variable_systems import (
    frequency_response_lines,
    impulse_response_spectrum,
    kernel_output,
    modulated_filter_impulse_spectrum,
    modulated_filter_kernel,
    modulated_filter_time_varying_response,
    output_by_route,
    time_varying_response,
)

ROUTES = ("impulse", "time-varying", "impulse-spectrum", "frequency")

# An analytic periodic example: a = 2 /s, eps = 0.6, period T = 1 s.
A, EPS, T = 2.0, 0.6, 1.0
OM = 2 * np.pi / T
N = 100
DT = T / N
M = int(30 / (A * DT))                     # e^{-a tau} below e^{-30} at the end of the window
KERNEL = modulated_filter_kernel(A, EPS, OM, DT, N, M)
# Trapezoid error on [0, inf) for g = e^{-(a + j w) tau}: dt^2 |a + j w|^2 / 12 relative; with
# |w| <= 2 pi (2 + 1) Hz and dt = 0.01 s that is 3e-3, so rtol 5e-3 below.
QUAD_RTOL = 5e-3


def test_lti_time_varying_response_is_first_order_lag_at_every_t():
    # Barlow eq. (7) for h(tau) = e^{-a tau}: H(t, f) = 1 / (a + j 2 pi f) for every t.
    dt = 1e-3
    h = np.repeat(np.exp(-A * dt * np.arange(int(30 / (A * dt))))[None, :], 4, axis=0)
    f = np.array([0.0, 0.3, -1.0, 2.0])
    H = time_varying_response(h, dt, f)
    exact = 1 / (A + 2j * np.pi * f)
    # trapezoid: dt^2 |a + j w|^2 / 12 = 1e-6 * 162 / 12 ~ 1.4e-5 relative
    np.testing.assert_allclose(H, np.broadcast_to(exact, H.shape), rtol=3e-5)
    # impulse-response spectrum reduces to the same function (Barlow, text after eq. (12))
    np.testing.assert_allclose(impulse_response_spectrum(h, dt, f), H, rtol=1e-13)


def test_lti_bifrequency_response_is_diagonal():
    # LTI limit of eqs. (11), (12): H(f_o, f_i) = H(f_i) delta(f_i - f_o): only the p = 0 line.
    h = np.repeat(np.exp(-A * DT * np.arange(M))[None, :], N, axis=0)
    for route in ("time-varying", "impulse-spectrum"):
        p, W = frequency_response_lines(h, DT, 0.7, route=route)
        off = np.linalg.norm(W[p != 0])
        assert off < 1e-12 * abs(W[p == 0][0])


def test_periodic_time_varying_response_matches_closed_form():
    # H(t, f) of the modulate-then-filter system
    t = DT * np.arange(N)
    f = np.array([0.0, 0.5, 2.0, -1.5])
    H = time_varying_response(KERNEL, DT, f)
    exact = modulated_filter_time_varying_response(A, EPS, OM, t, f)
    np.testing.assert_allclose(H, exact, rtol=QUAD_RTOL, atol=QUAD_RTOL * np.abs(exact).max())


def test_periodic_impulse_response_spectrum_matches_closed_form():
    # h(f_o, tbar) = (1 + eps cos Omega tbar) / (a + j 2 pi f_o)
    t = DT * np.arange(N)
    f = np.array([0.0, 1.0, -2.0])
    hs = impulse_response_spectrum(KERNEL, DT, f)
    exact = modulated_filter_impulse_spectrum(A, EPS, OM, t, f)
    np.testing.assert_allclose(hs, exact, rtol=QUAD_RTOL, atol=QUAD_RTOL * np.abs(exact).max())


def test_eq11_and_eq12_give_the_same_lines_and_the_closed_form_weights():
    f_i = 0.5
    p, W11 = frequency_response_lines(KERNEL, DT, f_i, route="time-varying")
    _, W12 = frequency_response_lines(KERNEL, DT, f_i, route="impulse-spectrum")
    # identical on the grid: the shift t = tbar + tau cancels exactly (rounding only)
    np.testing.assert_allclose(W12, W11, rtol=0, atol=1e-14 * np.abs(W11).max())
    # lines at f_i (weight 1/(a + j 2 pi f_i)) and f_i +- 1/T (weight (eps/2)/(a + j 2 pi f_o))
    expect = {0: 1 / (A + 2j * np.pi * f_i)}
    for q in (1, -1):
        expect[q] = 0.5 * EPS / (A + 2j * np.pi * (f_i + q / T))
    for q, value in expect.items():
        assert W11[p == q][0] == pytest.approx(value, rel=QUAD_RTOL)
    others = np.abs(W11[np.abs(p) > 1])
    assert others.max() < 1e-13


def test_cosine_input_gives_lines_only_at_f_and_f_plus_minus_shaft():
    # simulate w = cos(2 pi f_i t) through eq. (5), FFT z
    q0 = 7
    t = DT * np.arange(N)
    z = kernel_output(KERNEL, np.cos(2 * np.pi * q0 * t / T), DT)
    Z = np.fft.fft(z) / N
    p, W = frequency_response_lines(KERNEL, DT, q0 / T)
    _, Wm = frequency_response_lines(KERNEL, DT, -q0 / T)
    expect = np.zeros(N, dtype=complex)
    for pp, wp, wm in zip(p, W, Wm, strict=True):
        expect[(q0 + pp) % N] += 0.5 * wp
        expect[(-q0 + pp) % N] += 0.5 * wm
    np.testing.assert_allclose(Z, expect, rtol=0, atol=1e-13)
    nonzero = {(s * q0 + d) % N for s in (1, -1) for d in (-1, 0, 1)}
    assert set(np.flatnonzero(np.abs(Z) > 1e-12)) == nonzero


def test_four_routes_of_fig1_agree_for_random_input():
    # rtol 1e-10 (all routes are exact on the periodic grid)
    rng = np.random.default_rng(6)
    w = rng.standard_normal(N)
    ref = output_by_route(KERNEL, w, DT, route="impulse")
    for route in ROUTES[1:]:
        z = output_by_route(KERNEL, w, DT, route=route)
        np.testing.assert_allclose(z, ref, rtol=0, atol=1e-10 * np.abs(ref).max())
    assert np.abs(ref.imag).max() < 1e-12 * np.abs(ref).max()   # real system, real output


@settings(deadline=None, max_examples=20)
@given(n=st.integers(2, 9), m=st.integers(1, 12), seed=st.integers(0, 10_000))
def test_routes_agree_for_any_periodic_kernel(n, m, seed):
    rng = np.random.default_rng(seed)
    h = rng.standard_normal((n, m)) + 1j * rng.standard_normal((n, m))
    w = rng.standard_normal(n) + 1j * rng.standard_normal(n)
    ref = output_by_route(h, w, 0.1, route="impulse")
    scale = np.abs(h).sum() * np.abs(w).max() * 0.1
    for route in ROUTES[1:]:
        np.testing.assert_allclose(output_by_route(h, w, 0.1, route=route), ref, rtol=0,
                                   atol=1e-12 * scale)


def test_bad_inputs_name_the_argument():
    with pytest.raises(ValueError, match="dt"):
        time_varying_response(KERNEL, 0.0, [1.0])
    with pytest.raises(ValueError, match="kernel"):
        kernel_output(KERNEL, np.ones(N + 1), DT)
    with pytest.raises(ValueError, match="route"):
        output_by_route(KERNEL, np.ones(N), DT, route="laplace")
    with pytest.raises(ValueError, match="kernel"):
        time_varying_response(np.ones(3), DT, [1.0])
    with pytest.raises(ValueError, match="w"):
        kernel_output(KERNEL, np.ones((N, 2)), DT)
    with pytest.raises(ValueError, match="f_i"):
        time_varying_response(KERNEL, DT, [np.nan])
