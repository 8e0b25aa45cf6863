"""Tests of flightlib.modes: McLean (3.1)-(3.12) and Etkin (3.3,25)-(3.3,29)."""

import numpy as np
import pytest
import scipy.linalg
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from flightlib import mode_sensitivity as MS
from flightlib import modes as M
from flightlib.aircraft import third_oscillatory_example

# A constructed, conventional set (two well separated complex pairs): the set of
# flightlib.aircraft.third_oscillatory_example at M_w = -0.05.
CONV = third_oscillatory_example(M_w=-0.05)
LAT = M.LateralDerivatives(Y_v=-0.1, L_beta=-5.0, L_p=-1.0, L_r=0.3, N_beta=1.0, N_p=-0.05,
                           N_r=-0.2, U0=100.0)


# ---------------------------------------------------------------- state equations, quartic
def test_longitudinal_matrix_places_mclean_terms():
    # McLean (3.1): M~_u = M_u + M_wdot Z_u, M~_w = M_w + M_wdot Z_w, M~_q = M_q + M_wdot U0
    d = CONV.replace(M_wdot=-0.01, Z_q=5.0)
    A = M.longitudinal_matrix(d)
    assert A[1, 2] == 105.0 and A[0, 3] == -9.81 and A[3, 2] == 1.0
    np.testing.assert_allclose(A[2, :3], [0.002 - 0.01 * -0.2, -0.05 - 0.01 * -0.5,
                                          -2.0 - 0.01 * 105.0], rtol=1e-15)


def test_lateral_matrix_places_mclean_terms():
    A = M.lateral_matrix(LAT.replace(Y_r=10.0))
    np.testing.assert_allclose(A[0], [-0.1, 0.0, 10.0 / 100 - 1, 9.81 / 100], rtol=1e-15)
    assert A[3, 1] == 1.0


def test_quartic_closed_form_is_the_characteristic_polynomial_symbolically():
    # McLean (3.6) with its coefficients derived here with sympy from (3.1)
    Xu, Xw, Zu, Zw, Mu, Mw, Mq, U, g, lam = sp.symbols("Xu Xw Zu Zw Mu Mw Mq U g lam")
    A = sp.Matrix([[Xu, Xw, 0, -g], [Zu, Zw, U, 0], [Mu, Mw, Mq, 0], [0, 0, 1, 0]])
    charpoly = sp.Poly((lam * sp.eye(4) - A).det(), lam).all_coeffs()
    d = CONV.replace(M_wdot=-0.003, Z_q=2.0)
    Mt = d.M_tilde
    subs = {Xu: d.X_u, Xw: d.X_w, Zu: d.Z_u, Zw: d.Z_w, Mu: Mt[0], Mw: Mt[1], Mq: Mt[2],
            U: d.U0 + d.Z_q, g: d.g}
    expected = np.array([float(c.subs(subs)) for c in charpoly])
    np.testing.assert_allclose(M.longitudinal_quartic(d), expected, rtol=1e-12, atol=1e-15)


@settings(deadline=None, max_examples=25)
@given(st.lists(st.floats(-1.0, 1.0), min_size=8, max_size=8))
def test_quartic_round_trip_derivatives_matrix_quartic_roots(v):
    # derivative -> matrix -> quartic -> roots equals eig(A) (a round trip)
    d = M.LongitudinalDerivatives(X_u=-0.05 * abs(v[0]), X_w=0.05 * v[1], Z_u=-0.3 * abs(v[2]),
                                  Z_w=-1.0 * abs(v[3]) - 0.1, M_u=0.002 * v[4],
                                  M_w=-0.01 * abs(v[5]), M_q=-2 * abs(v[6]) - 0.1,
                                  U0=100 + 50 * v[7])
    q = M.longitudinal_quartic(d)
    A = M.longitudinal_matrix(d)
    np.testing.assert_allclose(q, M.stability_quartic(A), rtol=1e-9, atol=1e-12)
    roots = np.sort_complex(np.roots(q))
    eig = np.sort_complex(np.linalg.eigvals(A))
    # polynomial roots are ill-conditioned for clustered roots: compare the polynomials
    # rebuilt from each set instead of the roots themselves
    np.testing.assert_allclose(np.real(np.poly(roots)), np.real(np.poly(eig)), atol=1e-9)


def test_det_a_is_a4():
    # McLean (3.6): a4 = det A = g (M~_w Z_u - M~_u Z_w)
    A = M.longitudinal_matrix(CONV)
    assert M.longitudinal_quartic(CONV)[4] == pytest.approx(np.linalg.det(A), rel=1e-12)


# ---------------------------------------------------------------- damping and frequency
@settings(deadline=None, max_examples=40)
@given(st.floats(0.0, 0.999), st.floats(1e-3, 1e2))
def test_quadratic_roots_round_trip(zeta, omega):
    # (3.12) forward, then its inverse, returns (zeta, omega_n)
    lam = M.quadratic_roots(zeta, omega)
    z, w = M.damping_and_frequency(lam)
    np.testing.assert_allclose(z, zeta, atol=1e-12)
    np.testing.assert_allclose(w, omega, rtol=1e-12)
    np.testing.assert_allclose(np.poly(lam).real, [1, 2 * zeta * omega, omega**2],
                               rtol=1e-12, atol=1e-12 * omega**2)


def test_quadratic_roots_overdamped_are_real():
    # zeta = 1.25, omega = 2: lambda^2 + 5 lambda + 4 = (lambda+1)(lambda+4)
    np.testing.assert_allclose(np.sort(M.quadratic_roots(1.25, 2.0).real), [-4.0, -1.0])


def test_mode_measures_etkin_3_3_29():
    # Etkin (3.3,29): t_half = ln2/|n|, N = 0.110 omega/|n|, delta = -2 pi n/omega
    m = M.Mode.from_eigenvalue("x", -0.2 + 3.0j)
    assert m.time_to_half == pytest.approx(np.log(2) / 0.2)
    assert m.time_to_double is None
    # Etkin prints 0.110 (= ln2/2 pi to 3 figures): half a unit of its last figure is 5e-3
    assert m.cycles_to_half_or_double == pytest.approx(0.110 * 3.0 / 0.2, rel=5e-3)
    assert m.log_decrement == pytest.approx(2 * np.pi * 0.2 / 3.0)
    assert m.period == pytest.approx(2 * np.pi / 3.0)
    # delta = 2 pi zeta / sqrt(1 - zeta^2)
    assert m.log_decrement == pytest.approx(2 * np.pi * m.damping_ratio /
                                            np.sqrt(1 - m.damping_ratio**2))
    r = M.Mode.from_eigenvalue("y", 0.5)
    assert r.time_to_double == pytest.approx(np.log(2) / 0.5) and r.time_to_half is None
    assert r.damping_ratio is None and r.period is None and not r.stable


def test_simulated_mode_halves_in_ln2_over_n():
    # Etkin C15 check: start a mode at y(0) = a (3.3,28); its peaks fall by e^{2 pi n/omega}
    A = M.longitudinal_matrix(CONV)
    lam, vec = np.linalg.eig(A)
    i = int(np.argmax(lam.imag))  # the short-period upper member
    a = 2 * vec[:, i].real
    n, w = lam[i].real, lam[i].imag
    t = np.linspace(0.0, 4 * 2 * np.pi / w, 8001)
    y = M.free_response(A, a, t)[3]
    peaks = [k for k in range(1, t.size - 1) if y[k - 1] < y[k] > y[k + 1]]
    ratio = y[peaks[1]] / y[peaks[0]]
    # the sampled peaks sit within dt of the true ones: relative error ~ (w dt)^2
    assert ratio == pytest.approx(np.exp(2 * np.pi * n / w), rel=1e-5)


# ---------------------------------------------------------------- classification
def _pairs(d):
    lam = np.linalg.eigvals(M.longitudinal_matrix(d))
    return int(np.sum(lam.imag > 1e-12))


def test_third_mode_sweep_pair_counts_and_names():
    # complex pairs versus M_w go 2, 1, 0, 1 (McLean 3.2.3)
    base = CONV
    counts = [_pairs(base.replace(M_w=v)) for v in (-0.05, -0.005, 0.0046, 0.0048)]
    assert counts == [2, 1, 0, 1]
    names = [m.name for m in M.classify_longitudinal_modes(
        M.longitudinal_matrix(base.replace(M_w=0.0048)))]
    assert names == ["slow aperiodic", "third oscillatory", "fast real"]
    names = [m.name for m in M.classify_longitudinal_modes(
        M.longitudinal_matrix(base.replace(M_w=0.0046)))]
    assert names == ["aperiodic phugoid"] * 2 + ["aperiodic short period"] * 2


def test_third_mode_comes_from_a_short_period_and_a_phugoid_root():
    # McLean 3.2.3: the merging pair comes from the 2nd and 3rd smallest real roots
    sweep = MS.root_sweep(CONV, "M_w", np.linspace(0.0046, 0.0048, 41))
    start = sweep.roots[0].real
    order = np.argsort(np.abs(start))
    end = sweep.roots[-1]
    paired = np.flatnonzero(np.abs(end.imag) > 1e-9)
    assert sorted(paired) == sorted(order[1:3])


def test_tuck_names_and_boundary():
    # McLean 3.2.2: M_u below M_u* = Z_u M_w / Z_w (a4 = 0) gives a divergent real phugoid root
    star = CONV.Z_u * CONV.M_w / CONV.Z_w
    found = MS.stability_boundary(CONV, "M_u", 0.5 * star, 2.0 * star)
    assert found == pytest.approx(star, rel=1e-9)  # brentq xtol 1e-15 on a simple root
    names = [m.name for m in M.classify_longitudinal_modes(
        M.longitudinal_matrix(CONV.replace(M_u=1.5 * star)))]
    assert sorted(names) == ["aperiodic phugoid", "short period", "tuck"]
    tuck = next(m for m in M.classify_longitudinal_modes(
        M.longitudinal_matrix(CONV.replace(M_u=1.5 * star))) if m.name == "tuck")
    assert tuck.eigenvalues[0].real > 0 and tuck.time_to_double is not None


def test_aft_cg_instability_at_m_w_star():
    # instability onset at M_w* = M_u Z_w / Z_u = 0.005 (a4 = 0 in closed form)
    found = MS.stability_boundary(CONV, "M_w", 0.0048, 0.006)
    assert found == pytest.approx(0.002 * -0.5 / -0.2, rel=1e-9)


def test_lateral_classification_one_pair_and_all_real():
    names = [m.name for m in M.classify_lateral_modes(M.lateral_matrix(LAT))]
    assert sorted(names) == ["Dutch roll", "roll subsidence", "spiral"]
    assert names[0] == "spiral"  # slowest first
    # strong yaw and roll damping, weak weathercock and dihedral: all four roots real
    d = LAT.replace(N_beta=0.1, N_r=-2.0, L_beta=-0.2, L_p=-5.0)
    names = [m.name for m in M.classify_lateral_modes(M.lateral_matrix(d))]
    assert names[0] == "spiral" and names[-1] == "roll subsidence"
    assert names[1:3] == ["aperiodic Dutch roll"] * 2


def test_lateral_classification_two_pairs_finds_roll_spiral():
    # a coupled roll-spiral pair: roll damping tiny and spiral stiffness large
    d = LAT.replace(L_p=-0.01, L_beta=-0.5, N_beta=2.0, N_p=0.0, N_r=-0.5, L_r=-0.3)
    modes = M.classify_lateral_modes(M.lateral_matrix(d))
    assert sorted(m.name for m in modes) == ["Dutch roll", "roll-spiral"]


# ---------------------------------------------------------------- mode shapes
def test_mode_shape_is_an_eigenvector_normalised_to_theta():
    A = M.longitudinal_matrix(CONV)
    lam = np.linalg.eigvals(A)
    target = lam[np.argmax(lam.imag)]
    ms = M.mode_shape(A, target + 1e-6, normalise_to="theta")
    np.testing.assert_allclose(A @ ms.vector, ms.eigenvalue * ms.vector, atol=1e-10)
    assert ms.vector[3] == 1 and ms.phase_deg[3] == 0.0
    # theta-dot = q, so q/theta = lambda: magnitude |lambda|, phase arg(lambda)
    assert ms.magnitude[2] == pytest.approx(abs(ms.eigenvalue))
    assert ms.phase_deg[2] == pytest.approx(np.degrees(np.angle(ms.eigenvalue)))
    scaled = M.mode_shape(A, target, scale=[100.0, 100.0, 1.0, 1.0])
    assert scaled.vector[1] == pytest.approx(ms.vector[1] / 100.0)


# ---------------------------------------------------------------- approximations
def test_short_period_approximation_closed_form():
    # lambda^2 + 3 lambda + (1*2 + 100*0.01) = lambda^2 + 3 lambda + 3
    d = M.LongitudinalDerivatives(0, 0, 0, -1.0, 0, -0.01, -2.0, 100.0)
    z, w = M.short_period_approximation(d)
    assert w == pytest.approx(np.sqrt(3.0)) and z == pytest.approx(3 / (2 * np.sqrt(3.0)))


def test_phugoid_and_lanchester():
    d = CONV
    z, w = M.phugoid_approximation(d)
    assert w == pytest.approx(np.sqrt(9.81 * 0.2 / 100)) and z == pytest.approx(0.02 / (2 * w))
    assert M.lanchester_phugoid(100.0)[1] == pytest.approx(np.sqrt(2) * 9.81 / 100)


def test_dutch_roll_approximation_closed_form():
    z, w = M.dutch_roll_approximation(LAT)
    # lambda^2 + 0.3 lambda + (1.0 + 0.02)
    assert w == pytest.approx(np.sqrt(1.02)) and z == pytest.approx(0.3 / (2 * np.sqrt(1.02)))


# ---------------------------------------------------------------- responses and transfer functions
def test_free_response_matches_expm():
    A = M.longitudinal_matrix(CONV)
    t = np.linspace(0, 30, 301)
    x = M.free_response(A, [1.0, 2.0, 0.0, 0.0], t)
    np.testing.assert_allclose(x[:, -1], scipy.linalg.expm(A * 30) @ [1.0, 2.0, 0.0, 0.0],
                               rtol=1e-9, atol=1e-12)


def test_free_response_of_a_defective_matrix():
    # Jordan block: x = [1 + t, 1] e^{-t} from x0 = [1, 1] (Etkin (3.3,31)-(3.3,34))
    t = np.linspace(0, 5, 51)
    x = M.free_response([[-1.0, 1.0], [0.0, -1.0]], [1.0, 1.0], t)
    np.testing.assert_allclose(x, [(1 + t) * np.exp(-t), np.exp(-t)], rtol=1e-12, atol=1e-14)


def test_transfer_function_poles_are_eigenvalues():
    d = CONV.replace(Z_dE=-5.0, M_dE=-3.0)
    g = M.transfer_function(M.state_space(d), "q", "delta_E")
    np.testing.assert_allclose(np.sort_complex(g.poles()),
                               np.sort_complex(np.linalg.eigvals(M.longitudinal_matrix(d))),
                               rtol=1e-8)


def test_hover_normal_acceleration_transfer_function():
    # McLean exercise 2.4 reading: a_z/delta = Z_d s/(s - Z_w) when U0 = 0 and Z_u = 0
    d = M.LongitudinalDerivatives(X_u=-0.02, X_w=0, Z_u=0, Z_w=-0.1, M_u=0.001, M_w=0,
                                  M_q=-0.4, U0=0.0, Z_dE=2.6, M_dE=0.75)
    import control

    g = control.minreal(M.transfer_function(M.state_space(d), "a_z", "delta_E"), verbose=False)
    np.testing.assert_allclose(g.num[0][0], [2.6, 0.0], atol=1e-9)
    np.testing.assert_allclose(g.den[0][0], [1.0, 0.1], atol=1e-9)


# ---------------------------------------------------------------- bad input
def test_bad_inputs_name_the_argument():
    with pytest.raises(ValueError, match="X_u"):
        CONV.replace(X_u=np.nan)
    with pytest.raises(ValueError, match="derivative name"):
        CONV.replace(M_x=1.0)
    with pytest.raises(ValueError, match="name"):
        MS.root_sweep(CONV, "M_alpha", [0.0, 1.0])
    with pytest.raises(ValueError, match="U0"):
        CONV.replace(U0=-1.0)
    with pytest.raises(ValueError, match="U0"):
        LAT.replace(U0=0.0)
    with pytest.raises(TypeError, match="M_q"):
        CONV.replace(M_q="fast")
    with pytest.raises(TypeError, match="derivatives"):
        M.longitudinal_matrix(LAT)
    with pytest.raises(ValueError, match="A"):
        M.classify_longitudinal_modes(np.eye(3))
    with pytest.raises(ValueError, match="A"):
        M.classify_lateral_modes([[1.0, 2.0, 3.0]])
    with pytest.raises(ValueError, match="A"):
        M.stability_quartic([[np.inf, 0], [0, 1]])
    with pytest.raises(ValueError, match="normalise_to"):
        M.mode_shape(np.eye(4) * -1 + np.diag([0, 0, -1, 0]), -2.0, normalise_to="alpha")
    with pytest.raises(ValueError, match="x0"):
        M.free_response(np.eye(2), [1.0], [0.0, 1.0])
    with pytest.raises(ValueError, match="values"):
        MS.root_sweep(CONV, "M_w", [0.0, np.inf])
    with pytest.raises(ValueError, match="low and high"):
        MS.stability_boundary(CONV, "M_w", -0.05, -0.04)
    with pytest.raises(ValueError, match="output"):
        M.transfer_function(M.state_space(CONV), "alpha", "delta_E")
    with pytest.raises(ValueError, match="zeta|omega_n"):
        M.quadratic_roots(0.5, 0.0)


def test_quasi_static_phugoid_is_the_quartics_a4_over_the_short_period_stiffness():
    """omega_ph^2 = a4 / omega_sp^2 with M~_u kept (an identity of the coefficients, to
    rounding), and the damping parts are the closed forms of the matrix elements."""
    from flightlib.aircraft import b747_longitudinal

    A = M.longitudinal_matrix(b747_longitudinal())
    omega, parts, stiff = M.quasi_static_phugoid(A)
    a = M.stability_quartic(A)
    assert stiff == pytest.approx(A[1, 1] * A[2, 2] - A[1, 2] * A[2, 1], rel=1e-15)
    assert omega**2 == pytest.approx(a[4] / stiff, rel=1e-12)   # np.poly's rounding, ~1e-15
    assert parts["-X_u"] == -A[0, 0]
    assert parts["short-period lag"] == pytest.approx(-a[1] * omega**2 / stiff, rel=1e-15)
    with pytest.raises(ValueError, match="4x4"):
        M.quasi_static_phugoid(np.eye(3))
