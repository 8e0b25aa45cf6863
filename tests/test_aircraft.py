"""Tests of flightlib.aircraft: the data sets against their published numbers.

Published values (see the module docstring): Etkin & Reid, *Dynamics of Flight*, 3rd ed.
(1996), ch. 6, Boeing 747 at Mach 0.8, 40,000 ft (data of Heffley & Jewell, NASA CR-2144);
McLean (1990) eqs. (3.8)-(3.10) for aircraft DELTA, flight condition 4.
"""

import math

import numpy as np
import pytest

from flightlib import aircraft as ac
from flightlib import modes as M


def half_unit(x: float, figures: int) -> float:
    """Half a unit in the last of ``figures`` significant figures of x (printing precision)."""
    if x == 0:
        return 0.0
    return 0.5 * 10.0 ** (math.floor(math.log10(abs(x))) - figures + 1)


def _upper_roots(A):
    lam = np.linalg.eigvals(A)
    return np.sort_complex(lam[lam.imag > 0])  # [short period, phugoid] (more negative first)


F = ac.B747_FLIGHT
HALF_RHO_U_S = 0.5 * F["rho"] * F["U0"] * F["S"]
QUARTER_RHO_S = 0.25 * F["rho"] * F["S"]


def test_b747_longitudinal_dimensional_equals_nondimensional():
    # Etkin & Reid ch. 6: X_u = (1/2) rho U0 S C_Xu, Z_u = (1/2) rho U0 S (C_Zu - 2 C_L0),
    # Z_q = (1/4) rho U0 cbar S C_Zq, Z_wdot = (1/4) rho cbar S C_Zalphadot, M ones times cbar.
    # Both tables are printed to 4 figures: agreement to 1e-3 (two roundings plus rho, S).
    n, d, c = ac.B747_LONGITUDINAL_NONDIMENSIONAL, ac.B747_LONGITUDINAL_DIMENSIONAL, F["cbar"]
    pairs = {
        "X_u": HALF_RHO_U_S * n["C_X_u"], "X_w": HALF_RHO_U_S * n["C_X_alpha"],
        "Z_u": HALF_RHO_U_S * (n["C_Z_u"] - 2 * F["C_L0"]), "Z_w": HALF_RHO_U_S * n["C_Z_alpha"],
        "Z_q": QUARTER_RHO_S * F["U0"] * c * n["C_Z_q"],
        "Z_wdot": QUARTER_RHO_S * c * n["C_Z_alphadot"],
        "M_u": HALF_RHO_U_S * c * n["C_m_u"], "M_w": HALF_RHO_U_S * c * n["C_m_alpha"],
        "M_q": QUARTER_RHO_S * F["U0"] * c**2 * n["C_m_q"],
        "M_wdot": QUARTER_RHO_S * c**2 * n["C_m_alphadot"],
    }
    for key, value in pairs.items():
        assert value == pytest.approx(d[key], rel=1e-3), key


def test_b747_lateral_dimensional_equals_nondimensional():
    # Y_v = (1/2) rho U0 S C_ybeta, L_v = (1/2) rho U0 S b C_lbeta, L_p = (1/4) rho U0 S b^2 C_lp
    n, d, b = ac.B747_LATERAL_NONDIMENSIONAL, ac.B747_LATERAL_DIMENSIONAL, F["b"]
    pairs = {
        "Y_v": HALF_RHO_U_S * n["C_y_beta"], "L_v": HALF_RHO_U_S * b * n["C_l_beta"],
        "N_v": HALF_RHO_U_S * b * n["C_n_beta"],
        "L_p": QUARTER_RHO_S * F["U0"] * b**2 * n["C_l_p"],
        "L_r": QUARTER_RHO_S * F["U0"] * b**2 * n["C_l_r"],
        "N_p": QUARTER_RHO_S * F["U0"] * b**2 * n["C_n_p"],
        "N_r": QUARTER_RHO_S * F["U0"] * b**2 * n["C_n_r"],
    }
    for key, value in pairs.items():
        assert value == pytest.approx(d[key], rel=1e-3), key


def test_b747_matrix_agrees_with_printed_matrix():
    # the rebuild from the 4-figure derivatives against Etkin & Reid's 4-figure matrix:
    # worst element 1.3e-3 (M~_w, a difference of two rounded terms), so rtol 1.5e-3
    A = M.longitudinal_matrix(ac.b747_longitudinal())
    np.testing.assert_allclose(A, ac.B747_PRINTED_LONGITUDINAL_A, rtol=1.5e-3, atol=1e-12)


def test_b747_printed_matrix_gives_published_roots_to_printed_precision():
    # Etkin & Reid: -0.3719 +/- 0.8875i, -0.003289 +/- 0.0672i (atol: half a printed unit)
    sp, ph = _upper_roots(ac.B747_PRINTED_LONGITUDINAL_A)
    pub = ac.B747_PUBLISHED_EIGENVALUES
    assert abs(sp.real - pub["short period"].real) <= half_unit(-0.3719, 4)
    assert abs(sp.imag - pub["short period"].imag) <= half_unit(0.8875, 4)
    assert abs(ph.real - pub["phugoid"].real) <= half_unit(-0.003289, 4)
    assert abs(ph.imag - pub["phugoid"].imag) <= half_unit(0.0672, 3)


def test_b747_rebuilt_roots_within_the_rounding_of_the_derivatives():
    # The derivatives are printed to 4 figures (I_y to 3): the tolerance is the worst-case
    # shift of each root when every input moves by half a unit of its last figure, plus half
    # a unit of the published root.
    dim = ac.B747_LONGITUDINAL_DIMENSIONAL
    m = F["weight_N"] / M.G

    def roots(d=dim, Iy=F["Iy"], U0=F["U0"]):
        return _upper_roots(M.longitudinal_matrix(
            ac.etkin_longitudinal_to_mclean(d, mass=m, Iy=Iy, U0=U0)))

    base = roots()
    bound = np.zeros(2, dtype=complex)

    def add(shift):
        nonlocal bound
        bound = bound + (np.abs(shift.real) + 1j * np.abs(shift.imag))

    for key, value in dim.items():
        add(roots(d={**dim, key: value + half_unit(value, 4)}) - base)
    add(roots(Iy=F["Iy"] + half_unit(F["Iy"], 3)) - base)
    add(roots(U0=F["U0"] + half_unit(F["U0"], 4)) - base)
    pub = np.array([ac.B747_PUBLISHED_EIGENVALUES["short period"],
                    ac.B747_PUBLISHED_EIGENVALUES["phugoid"]])
    tol_re = bound.real + [half_unit(-0.3719, 4), half_unit(-0.003289, 4)]
    tol_im = bound.imag + [half_unit(0.8875, 4), half_unit(0.0672, 3)]
    assert np.all(np.abs(base.real - pub.real) <= tol_re)
    assert np.all(np.abs(base.imag - pub.imag) <= tol_im)
    # and the tolerance is a genuine constraint: below 0.2 % of each root
    assert np.all(np.abs(tol_re + 1j * tol_im) < 2e-3 * np.abs(pub))


def test_b747_reproduces_mcleans_phugoid_to_printed_precision():
    # McLean (3.9): -0.0033 +/- j0.0672, zeta 0.0489, omega 0.067 rad/s
    modes = {m.name: m for m in M.classify_longitudinal_modes(
        M.longitudinal_matrix(ac.b747_longitudinal()))}
    ph = modes["phugoid"]
    q = ac.MCLEAN_DELTA_FC4_QUOTED
    assert abs(ph.eigenvalues[0].real - q["phugoid"].real) <= half_unit(-0.0033, 2)
    assert abs(ph.eigenvalues[0].imag - q["phugoid"].imag) <= half_unit(0.0672, 3)
    assert abs(ph.damping_ratio - q["zeta_phugoid"]) <= half_unit(0.0489, 3)
    assert abs(ph.natural_frequency - q["omega_phugoid"]) <= half_unit(0.067, 2)


def test_b747_reproduces_mcleans_short_period_to_half_a_percent():
    # McLean (3.10): -0.373 +/- j0.889, omega 0.964 rad/s, zeta 0.387. The 747 gives
    # -0.3717 +/- j0.8869: 2-3 units of McLean's third figure away, i.e. McLean's own DELTA
    # derivatives differ slightly from Etkin & Reid's 747; 0.5 % is the agreement claimed.
    modes = {m.name: m for m in M.classify_longitudinal_modes(
        M.longitudinal_matrix(ac.b747_longitudinal()))}
    sp = modes["short period"]
    q = ac.MCLEAN_DELTA_FC4_QUOTED
    assert sp.eigenvalues[0] == pytest.approx(q["short period"], rel=5e-3)
    assert sp.natural_frequency == pytest.approx(q["omega_short_period"], rel=5e-3)
    assert sp.damping_ratio == pytest.approx(q["zeta_short_period"], rel=5e-3)


def test_delta_fc4_printed_matrix_cannot_give_mcleans_roots():
    # The sum of the roots is the trace; McLean's quoted roots sum to -0.7526, the printed
    # diagonal to -0.971, independent of every garbled off-diagonal entry.
    q = ac.MCLEAN_DELTA_FC4_QUOTED
    quoted_sum = 2 * (q["phugoid"].real + q["short period"].real)
    assert quoted_sum == pytest.approx(-0.7526, abs=1e-12)
    assert np.trace(ac.DELTA_FC4_AS_PRINTED) == pytest.approx(-0.971, abs=1e-12)
    # X_u's sign is lost with the rest of the first column: +0.033 does not close the gap
    assert np.trace(ac.DELTA_FC4_AS_PRINTED) + 2 * 0.033 == pytest.approx(-0.905, abs=1e-12)
    sp, _ = _upper_roots(ac.DELTA_FC4_AS_PRINTED)
    assert abs(sp - q["short period"]) / abs(q["short period"]) > 0.3


def test_b747_lateral_roots_to_two_figures():
    # Etkin & Reid's lateral roots, trusted to two significant figures only
    modes = {m.name: m for m in M.classify_lateral_modes(M.lateral_matrix(ac.b747_lateral()))}
    pub = ac.B747_PUBLISHED_EIGENVALUES
    assert set(modes) == {"spiral", "roll subsidence", "Dutch roll"}
    assert abs(modes["roll subsidence"].eigenvalues[0].real - pub["roll subsidence"].real) <= \
        half_unit(-0.56, 2)
    assert abs(modes["spiral"].eigenvalues[0].real - pub["spiral"].real) <= half_unit(-0.0073, 2)
    dr = modes["Dutch roll"].eigenvalues[0]
    assert abs(dr.real - pub["Dutch roll"].real) <= half_unit(-0.033, 2)
    assert abs(dr.imag - pub["Dutch roll"].imag) <= half_unit(0.95, 2)


def test_primed_lateral_inverts_the_inertia_coupling():
    # (L', N') solve Ix p' - Izx r' = L, Iz r' - Izx p' = N for (p', r')
    Ix, Iz, Izx, L, N = 2.0, 5.0, -0.7, 3.0, -1.0
    pdot, rdot = ac.primed_lateral(L, N, Ix=Ix, Iz=Iz, Izx=Izx)
    np.testing.assert_allclose([Ix * pdot - Izx * rdot, Iz * rdot - Izx * pdot], [L, N],
                               rtol=1e-14)
    with pytest.raises(ValueError, match="Izx"):
        ac.primed_lateral(1.0, 1.0, Ix=1.0, Iz=1.0, Izx=2.0)


def test_constructed_cases_show_their_modes():
    tuck = [m.name for m in M.classify_longitudinal_modes(
        M.longitudinal_matrix(ac.tuck_example()))]
    assert sorted(tuck) == ["aperiodic phugoid", "short period", "tuck"]
    third = [m.name for m in M.classify_longitudinal_modes(
        M.longitudinal_matrix(ac.third_oscillatory_example()))]
    assert third == ["slow aperiodic", "third oscillatory", "fast real"]
    # tuck_example's docstring: M_u* = Z_u M_w / Z_w = -1.00e-3 for the 747 set
    d = ac.b747_longitudinal()
    assert d.Z_u * d.M_w / d.Z_w == pytest.approx(-1.000e-3, rel=1e-3)


def test_conversion_refuses_bad_input():
    dim = dict(ac.B747_LONGITUDINAL_DIMENSIONAL)
    with pytest.raises(ValueError, match="mass"):
        ac.etkin_longitudinal_to_mclean(dim, mass=-1.0, Iy=1.0, U0=1.0)
    with pytest.raises(ValueError, match="missing"):
        ac.etkin_longitudinal_to_mclean({"X_u": 1.0}, mass=1.0, Iy=1.0, U0=1.0)
    with pytest.raises(ValueError, match="X_q"):
        ac.etkin_longitudinal_to_mclean({**dim, "X_q": 1.0}, mass=1.0, Iy=1.0, U0=1.0)
    with pytest.raises(TypeError, match="M_u"):
        ac.tuck_example(M_u="low")
