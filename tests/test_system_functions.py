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
    # Report eqs. (23)-(24), notes F.10: quadrature/1F1 and the ODE dH/dt + (jw + a/t)H = 1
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
    # the frozen 1/(jw + 1/t) approaches H as w grows: w^3 |H - H_f| -> 1/t^2 (notes F.10).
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
