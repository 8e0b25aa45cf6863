"""Aircraft data sets for the modes chapter, each with its source and its reliability.

SI units throughout. Every set says where its numbers come from.

Provenance of the Boeing 747 numbers: they were typed from memory of Etkin & Reid and of
Heffley & Jewell (below), without access to the tables, and could not be verified against
either source here. The tests below check the recollections for consistency with one
another, not against the printed tables.

Boeing 747, Mach 0.8 at 40,000 ft (12,192 m), cruise
----------------------------------------------------
Source: B. Etkin and L. D. Reid, *Dynamics of Flight: Stability and Control*, 3rd ed.
(Wiley, 1996), the jet-transport example of ch. 6 (Table 6.1, longitudinal dimensional
derivatives; Table 6.5, lateral ones) and the data of Appendix E, which Etkin & Reid take
from Heffley & Jewell, *Aircraft Handling Qualities Data*, NASA CR-2144 (1972). The table
numbers, like the values, are recalled and may be off. What the tests check, and against
what (every item on both sides is a recollection of the same book):

* the recalled dimensional derivatives against the recalled nondimensional ones times the
  dynamic-pressure factors, to 3-4 figures (`tests/test_aircraft.py`);
* the matrix built from the dimensional derivatives against the recalled 4-figure system
  matrix `B747_PRINTED_LONGITUDINAL_A`, to 0.15 % element by element;
* its eigenvalues against the recalled roots -0.3719 +/- 0.8875i (short period) and
  -0.003289 +/- 0.0672i (phugoid), to 0.1 %.

The modes chapter shows the 747's roots beside McLean's printed DELTA roots (3.9)-(3.10),
a different aircraft in a similar condition (Mach 0.8 at 12.2 km against DELTA FC4's 13 km):
its phugoid rounds to McLean's figures and its short-period root is 0.26 % from his. That is
a comparison of two aircraft, shown and not checked.

Lateral: I trust Etkin & Reid's published roots only to two significant figures (roll
subsidence -0.56, spiral -0.0073, Dutch roll -0.033 +/- 0.95i), and the tests assert no more.

The **control derivatives** (elevator C_Z_delta_e = -0.3648, C_m_delta_e = -1.444; aileron
C_l_delta_a = -0.01368, C_n_delta_a = -1.973e-4; rudder C_y_delta_r = 0.1146,
C_l_delta_r = 0.006976, C_n_delta_r = -0.1257) are recalled with less confidence (I am not
sure they belong to this flight condition). They are used only to illustrate the shapes of
transfer functions; no check depends on them.

McLean's aircraft DELTA, flight condition 4
-------------------------------------------
McLean (1990) eq. (3.8) prints the longitudinal matrix of DELTA (Mach 0.8, 13,000 m, cruise;
Appendix B, absent from the excerpt). The excerpt's text of it lost the signs of the first
column and an exponent; `DELTA_FC4_AS_PRINTED` keeps the literal reading. Its trace, -0.971
(or -0.905 if X_u's lost sign is +), cannot give McLean's quoted roots (3.9)-(3.10), whose sum
is -0.7526, whatever the garbled off-diagonal entries are.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from ._validation import as_scalar
from .modes import G, LateralDerivatives, LongitudinalDerivatives

__all__ = [
    "B747_FLIGHT",
    "B747_LONGITUDINAL_DIMENSIONAL",
    "B747_LATERAL_DIMENSIONAL",
    "B747_LONGITUDINAL_NONDIMENSIONAL",
    "B747_LATERAL_NONDIMENSIONAL",
    "B747_PRINTED_LONGITUDINAL_A",
    "B747_PUBLISHED_EIGENVALUES",
    "DELTA_FC4_AS_PRINTED",
    "MCLEAN_DELTA_FC4_QUOTED",
    "b747_longitudinal",
    "b747_lateral",
    "etkin_longitudinal_to_mclean",
    "primed_lateral",
    "tuck_example",
    "third_oscillatory_example",
    "vtol_hover_exercise_2_4",
]

#: Flight condition and mass data of the 747 case (Etkin & Reid, 3rd ed., ch. 6 / App. E).
B747_FLIGHT = {
    "mach": 0.8,
    "altitude_m": 12192.0,        # 40,000 ft
    "rho": 0.3045,                # air density [kg/m^3]
    "U0": 235.9,                  # trim speed [m/s] (774 ft/s)
    "weight_N": 2.83176e6,        # 636,636 lb
    "S": 511.0,                   # wing area [m^2]
    "cbar": 8.324,                # mean aerodynamic chord [m]
    "b": 59.64,                   # span [m]
    "Ix": 0.247e8, "Iy": 0.449e8, "Iz": 0.673e8, "Izx": -0.212e7,   # stability axes [kg m^2]
    "C_L0": 0.654,                # trim lift coefficient
    "theta0": 0.0,                # level flight [rad]
}

#: Etkin & Reid's dimensional longitudinal derivatives [N/(m/s), N/(rad/s), N m/(m/s), ...]:
#: keys "X_u" = dX/du etc.; w-dot ones in N/(m/s^2) and N m/(m/s^2).
B747_LONGITUDINAL_DIMENSIONAL = {
    "X_u": -1.982e3, "X_w": 4.025e3, "X_q": 0.0, "X_wdot": 0.0,
    "Z_u": -2.595e4, "Z_w": -9.030e4, "Z_q": -4.524e5, "Z_wdot": 1.909e3,
    "M_u": 1.593e4, "M_w": -1.563e5, "M_q": -1.521e7, "M_wdot": -1.702e4,
}

#: Etkin & Reid's dimensional lateral derivatives (v in m/s, p and r in rad/s).
B747_LATERAL_DIMENSIONAL = {
    "Y_v": -1.610e4, "Y_p": 0.0, "Y_r": 0.0,
    "L_v": -3.062e5, "L_p": -1.076e7, "L_r": 9.925e6,
    "N_v": 2.131e5, "N_p": -1.330e6, "N_r": -8.934e6,
}

#: Nondimensional derivatives of the same case (hats: u/U0, q cbar/(2 U0), ...): the
#: cross-check of the dimensional table. C_Z_u excludes the -2 C_L0 term.
B747_LONGITUDINAL_NONDIMENSIONAL = {
    "C_X_u": -0.1080, "C_X_alpha": 0.2193, "C_Z_u": -0.1060, "C_Z_alpha": -4.920,
    "C_Z_q": -5.921, "C_Z_alphadot": 5.896, "C_m_u": 0.1043, "C_m_alpha": -1.023,
    "C_m_q": -23.92, "C_m_alphadot": -6.314,
}
B747_LATERAL_NONDIMENSIONAL = {
    "C_y_beta": -0.8771, "C_l_beta": -0.2797, "C_n_beta": 0.1946,
    "C_l_p": -0.3295, "C_n_p": -0.04073, "C_l_r": 0.3040, "C_n_r": -0.2737,
}

#: Control derivatives, recalled with low confidence (see the module docstring).
_B747_CONTROL_NONDIMENSIONAL = {
    "C_Z_de": -0.3648, "C_m_de": -1.444,
    "C_l_da": -1.368e-2, "C_n_da": -1.973e-4,
    "C_y_dr": 0.1146, "C_l_dr": 6.976e-3, "C_n_dr": -0.1257,
}

#: Etkin & Reid's printed longitudinal system matrix for x = [u, w, q, theta] (4 figures),
#: typed separately from memory of the book (not verified against a copy here); used as a
#: cross-check of the rebuild.
B747_PRINTED_LONGITUDINAL_A = np.array([
    [-0.006868, 0.01395, 0.0, -9.81],
    [-0.09055, -0.3151, 235.9, 0.0],
    [3.894e-4, -3.366e-3, -0.4285, 0.0],
    [0.0, 0.0, 1.0, 0.0]])

#: The published modal roots [1/s]. Phugoid imaginary part: 0.06722 or 0.06723 (I cannot
#: settle the fifth figure); lateral values to two figures only.
B747_PUBLISHED_EIGENVALUES = {
    "short period": -0.3719 + 0.8875j,
    "phugoid": -0.003289 + 0.0672j,
    "roll subsidence": -0.56 + 0.0j,
    "spiral": -0.0073 + 0.0j,
    "Dutch roll": -0.033 + 0.95j,
}

#: McLean (3.8), DELTA flight condition 4, as the excerpt prints it. Garbled there: the signs
#: of the first column (read here as -0.033, -0.168), an unreadable symbol between -0.168 and
#: -0.387 (dropped), and the exponent of "55 x 10^-?" (read as 5.5e-5).
DELTA_FC4_AS_PRINTED = np.array([
    [-0.033, 0.0001, 0.0, -9.81],
    [-0.168, -0.387, 260.0, 0.0],
    [5.5e-5, -0.0064, -0.551, 0.0],
    [0.0, 0.0, 1.0, 0.0]])

#: McLean's quoted results for DELTA FC4: eqs. (3.9), (3.10) and the text after them. The
#: excerpt prints (3.9) as "+ 0.0033 + 70.0672" (sign lost, j read as 7): restored here.
MCLEAN_DELTA_FC4_QUOTED = {
    "phugoid": -0.0033 + 0.0672j, "short period": -0.373 + 0.889j,
    "zeta_phugoid": 0.0489, "omega_phugoid": 0.067,
    "zeta_short_period": 0.387, "omega_short_period": 0.964,
}


def etkin_longitudinal_to_mclean(dim: dict, *, mass: float, Iy: float, U0: float,
                                 g: float = G, controls: dict | None = None
                                 ) -> LongitudinalDerivatives:
    """Convert Etkin's dimensional longitudinal derivatives to McLean's normalised set.

    Etkin (& Reid) keep Z_wdot and Z_q; eliminating w-dot from the Z equation divides the Z row
    by m - Z_wdot, and Z_q + m U0 replaces m U0. In McLean's notation that is Z_u = Z_u/(m -
    Z_wdot), Z_w = Z_w/(m - Z_wdot), Z_q(McLean) = (Z_q + m U0)/(m - Z_wdot) - U0, and
    M_x = M_x/I_y, M_wdot = M_wdot/I_y. X_q and X_wdot must be zero (they are for the 747).

    Parameters
    ----------
    dim : dict
        Keys X_u, X_w, Z_u, Z_w, Z_q, Z_wdot, M_u, M_w, M_q, M_wdot [N, N m per m/s, rad/s or
        m/s^2]; optional X_q, X_wdot (must be 0).
    mass : float
        [kg].
    Iy : float
        [kg m^2].
    U0 : float
        [m/s].
    controls : dict, optional
        Dimensional X_dE, Z_dE, M_dE [N/rad, N m/rad].

    Examples
    --------
    >>> d = b747_longitudinal()
    >>> round(d.X_u, 6)
    -0.006866
    """
    m = as_scalar(mass, "mass", positive=True)
    Iy = as_scalar(Iy, "Iy", positive=True)
    U0 = as_scalar(U0, "U0", nonnegative=True)
    for arg, value in (("dim", dim), ("controls", {} if controls is None else controls)):
        if not isinstance(value, Mapping):
            raise TypeError(f"{arg} must be a dict of derivatives, got {type(value).__name__}")
    need = ("X_u", "X_w", "Z_u", "Z_w", "Z_q", "Z_wdot", "M_u", "M_w", "M_q", "M_wdot")
    missing = [k for k in need if k not in dim]
    if missing:
        raise ValueError(f"dim is missing the derivatives {missing}")
    if dim.get("X_q", 0.0) != 0.0 or dim.get("X_wdot", 0.0) != 0.0:
        raise ValueError("dim must have X_q = X_wdot = 0: McLean's (3.1) has no place for them")
    mz = m - dim["Z_wdot"]
    c = controls or {}
    return LongitudinalDerivatives(
        X_u=dim["X_u"] / m, X_w=dim["X_w"] / m, Z_u=dim["Z_u"] / mz, Z_w=dim["Z_w"] / mz,
        M_u=dim["M_u"] / Iy, M_w=dim["M_w"] / Iy, M_q=dim["M_q"] / Iy, U0=U0,
        M_wdot=dim["M_wdot"] / Iy, Z_q=(dim["Z_q"] + m * U0) / mz - U0, g=g,
        X_dE=c.get("X_dE", 0.0) / m, Z_dE=c.get("Z_dE", 0.0) / mz, M_dE=c.get("M_dE", 0.0) / Iy)


def primed_lateral(L: float, N: float, *, Ix: float, Iz: float, Izx: float) -> tuple[float, float]:
    """Inertia-coupled (primed) moments: (L', N') = (L/I'_x + I'_zx N, I'_zx L + N/I'_z).

    I'_x = (Ix Iz - Izx^2)/Iz, I'_z = (Ix Iz - Izx^2)/Ix, I'_zx = Izx/(Ix Iz - Izx^2)
    (Etkin & Reid, 3rd ed., sec. 4.9; McLean's L', N' of (3.3)).

    Examples
    --------
    >>> primed_lateral(1.0, 0.0, Ix=2.0, Iz=1.0, Izx=0.0)
    (0.5, 0.0)
    """
    L = as_scalar(L, "L")
    N = as_scalar(N, "N")
    Ix = as_scalar(Ix, "Ix", positive=True)
    Iz = as_scalar(Iz, "Iz", positive=True)
    Izx = as_scalar(Izx, "Izx")
    det = Ix * Iz - Izx**2
    if det <= 0:
        raise ValueError(f"Ix Iz - Izx^2 must be positive, got {det:g}")
    return L * Iz / det + Izx / det * N, Izx / det * L + N * Ix / det


def _b747_q_factors():
    f = B747_FLIGHT
    qS = 0.5 * f["rho"] * f["U0"] ** 2 * f["S"]
    return f, qS


def b747_longitudinal() -> LongitudinalDerivatives:
    """The 747 cruise case (Mach 0.8, 40,000 ft) in McLean's form, with elevator derivatives.

    Examples
    --------
    >>> d = b747_longitudinal()
    >>> round(d.U0 + d.Z_q, 2)
    235.89
    """
    f, qS = _b747_q_factors()
    m = f["weight_N"] / G
    c = _B747_CONTROL_NONDIMENSIONAL
    controls = {"Z_dE": c["C_Z_de"] * qS, "M_dE": c["C_m_de"] * qS * f["cbar"]}
    return etkin_longitudinal_to_mclean(B747_LONGITUDINAL_DIMENSIONAL, mass=m, Iy=f["Iy"],
                                        U0=f["U0"], controls=controls)


def b747_lateral() -> LateralDerivatives:
    """The 747 cruise case in McLean's lateral form (3.3), beta = v/U0, primed L', N'.

    Examples
    --------
    >>> round(b747_lateral().Y_v, 5)
    -0.05577
    """
    f, qS = _b747_q_factors()
    m, U0, dim = f["weight_N"] / G, f["U0"], B747_LATERAL_DIMENSIONAL
    inertia = {"Ix": f["Ix"], "Iz": f["Iz"], "Izx": f["Izx"]}
    Lb, Nb = primed_lateral(dim["L_v"] * U0, dim["N_v"] * U0, **inertia)
    Lp, Np = primed_lateral(dim["L_p"], dim["N_p"], **inertia)
    Lr, Nr = primed_lateral(dim["L_r"], dim["N_r"], **inertia)
    c, qSb = _B747_CONTROL_NONDIMENSIONAL, qS * f["b"]
    LdA, NdA = primed_lateral(c["C_l_da"] * qSb, c["C_n_da"] * qSb, **inertia)
    LdR, NdR = primed_lateral(c["C_l_dr"] * qSb, c["C_n_dr"] * qSb, **inertia)
    return LateralDerivatives(
        Y_v=dim["Y_v"] / m, L_beta=Lb, L_p=Lp, L_r=Lr, N_beta=Nb, N_p=Np, N_r=Nr, U0=U0,
        Y_p=dim["Y_p"] / m, Y_r=dim["Y_r"] / m, Ystar_dA=0.0,
        Ystar_dR=c["C_y_dr"] * qS / (m * U0), L_dA=LdA, L_dR=LdR, N_dA=NdA, N_dR=NdR)


def tuck_example(M_u: float = -2.0e-3) -> LongitudinalDerivatives:
    """The 747 cruise derivatives with M_u made strongly negative (a Mach-tuck value).

    McLean 3.2.2: when M_u is negative enough, a4 = g(M_w Z_u - M_u Z_w) < 0 and the phugoid
    splits into two real roots, one divergent (the tuck mode). For these derivatives that
    happens below M_u* = Z_u M_w/Z_w = -1.00e-3 1/(m s). The default -2.0e-3 is chosen for
    illustration; no aircraft is claimed to have it.

    Examples
    --------
    >>> from flightlib.modes import classify_longitudinal_modes, longitudinal_matrix
    >>> [m.name for m in classify_longitudinal_modes(longitudinal_matrix(tuck_example()))]
    ['aperiodic phugoid', 'tuck', 'short period']
    """
    return b747_longitudinal().replace(M_u=as_scalar(M_u, "M_u"))


def third_oscillatory_example(M_w: float = 0.0048) -> LongitudinalDerivatives:
    """A constructed aft-c.g. aircraft with a third oscillatory mode (McLean 3.2.3).

    X_u = -0.02, X_w = 0.05, Z_u = -0.2, Z_w = -0.5 [1/s], M_u = 0.002, M_w [1/(m s)],
    M_q = -2.0 [1/s], U0 = 100 m/s (a set constructed for this companion). As M_w rises from
    negative values the short period turns real, then the phugoid, then a short-period and a
    phugoid real root merge into the third oscillatory pair
    (`mode_sensitivity.root_coalescences` finds the three values; the modes chapter prints
    them); at M_w* = M_u Z_w/Z_u = 0.005 a real root
    turns positive. Illustrative, not a real aircraft.

    Examples
    --------
    >>> third_oscillatory_example().M_w
    0.0048
    """
    return LongitudinalDerivatives(X_u=-0.02, X_w=0.05, Z_u=-0.2, Z_w=-0.5, M_u=0.002,
                                   M_w=as_scalar(M_w, "M_w"), M_q=-2.0, U0=100.0)


def vtol_hover_exercise_2_4() -> LongitudinalDerivatives:
    """McLean exercise 2.4, VTOL in hover, in the reading adopted by the chapter.

    OCR: "X_u = -0.2(?)... g = 9.81, M_u = 0.001(?), Z_u = -0.1(?), Z_delta = 2.6,
    M_delta = 0.75, 0.4". Read as X_u = -0.02, M_u = 0.001, Z_w = -0.1 (the OCR's "Z_u"),
    Z_dE = 2.6, M_dE = 0.75, M_q = -0.4, all others zero, U0 = 0 (hover).

    Examples
    --------
    >>> vtol_hover_exercise_2_4().Z_w
    -0.1
    """
    return LongitudinalDerivatives(X_u=-0.02, X_w=0.0, Z_u=0.0, Z_w=-0.1, M_u=0.001, M_w=0.0,
                                   M_q=-0.4, U0=0.0, Z_dE=2.6, M_dE=0.75)
