"""Propeller forces in a turbulent atmosphere: Barlow (1970), §5-§7, carried on to spectra.

A propeller advancing through a frozen gust field is a periodic linear system (Barlow Fig. 3):
the same gust pattern gives different forces depending on where the blades are when they meet
it. This module holds

* `Propeller`, the geometry and operating state, and `generic_three_blade`, the documented
  substitute for the Yaggy-Rogallo propeller (whose geometry is not in the source);
* the quasi-static lifting-line blade-element model: the 6x3 perturbation derivative matrix per
  unit span (Barlow eqs. (35)-(55)), its wind-frame form (58) and the Sears correction;
* `propeller_transfer_lines`: the output lines of Barlow's eq. (75) (Fourier series in blade
  azimuth, Jacobi-Anger expansion, blade-sum factor B(p)), and `simulate_gust_response`, an
  independent time-domain sweep of the blades through a sinusoidal gust;
* **beyond the source** (the excerpt stops after eq. (75)): the point approximation, the
  time-averaged power spectral densities of the six loads in isotropic turbulence, and rms
  loads as a fraction of thrust.

Dimensionless variables (Barlow §6, Appendix B, here written out because Appendix B is lost):
velocities per tip speed Omega R, lengths per radius R, time theta_1 = Omega t, frequencies in
shaft orders (units of Omega / 2 pi), wave numbers in cycles per radius. Forces are per
rho (Omega R)^2 R^2, moments per rho (Omega R)^2 R^3, forces per unit span per rho (Omega R)^2 R.
Outputs are ordered (X, Y, Z, L, M, N) on the hub frame oxyz (x along the shaft, forward);
inputs (u, v, w) are fluid velocity components, on oxyz for `perturbation_matrix(frame="hub")`
and on the flight frame o'x'y'z' otherwise.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np
from scipy.special import jv

from ._validation import as_array, as_choice, as_flag, as_increasing, as_int, as_scalar
from .aerodynamics import sears
from .turbulence import TURBULENCE_MODELS, dryden_spectrum, energy_spectrum, von_karman_spectrum

__all__ = [
    "OUTPUTS", "INPUTS", "blade_sum", "Propeller", "generic_three_blade", "BladeState",
    "blade_state",
    "perturbation_matrix", "azimuth_harmonics", "steady_loads", "TransferLines",
    "propeller_transfer_lines", "simulate_gust_response", "lines_from_simulation",
    "point_lines", "transform_T", "LoadSpectrum", "load_spectrum", "point_load_spectrum",
    "disk_load_spectrum",
]

OUTPUTS = ("X", "Y", "Z", "L", "M", "N")
INPUTS = ("u", "v", "w")
SEARS_MODES = ("none", "modulus", "per-line")


def blade_sum(p, blades) -> np.ndarray:
    """Blade-sum factor B(p) = sum_m exp(j 2 pi p (m - 1) / B), Barlow eqs. (72)-(74).

    Equal to B when p / B is an integer (including 0 and negatives), else 0: only harmonics
    of the blade frequency survive the sum over blades.

    Examples
    --------
    >>> blade_sum([0, 1, 2, 3, -3, 4], 3).tolist()
    [3, 0, 0, 3, 3, 0]
    """
    B = as_int(blades, "blades", low=1)
    p = as_array(p, "p")
    if np.any(p != np.round(p)):
        raise ValueError("p must hold integers")
    return np.where(np.round(p).astype(int) % B == 0, B, 0)


# ---------------------------------------------------------------- geometry --------------------

class _PropellerCache:
    """What a (frozen) `Propeller` computes once and keeps: its blade state, the lift and drag
    harmonics of its kernel per number of azimuth samples, and its disk integrals per set of
    lines. Each value is built on the first request by the function passed in."""

    __slots__ = ("state", "_split", "_disk")

    def __init__(self):
        self.state = None                 # BladeState, set by blade_state
        self._split = {}                  # n_theta -> (l, shifts, h_lift, h_drag)
        self._disk = {}                   # tuple of line numbers p -> disk integrals

    def split_harmonics(self, n_theta, build):
        if n_theta not in self._split:
            self._split[n_theta] = build()
        return self._split[n_theta]

    def disk_integrals(self, P, build):
        key = tuple(int(x) for x in P)
        if key not in self._disk:
            self._disk[key] = build()
        return self._disk[key]


def _table(values, name):
    arr = as_array(values, name, ndim=1, min_size=2)
    arr = arr.copy()
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, eq=False)
class Propeller:
    """A propeller's geometry and operating state (Barlow §6.2, Figs. 7-9).

    Parameters
    ----------
    blades : int
        Number of blades B >= 1.
    radius : float
        Tip radius R [m].
    eta, chord, twist : array_like
        Table of radial stations eta = r/R (increasing, first = hub cut-off, last = 1), chord
        ratio sigma = c/R [-] and blade angle beta [rad] (zero-lift line to the plane of
        rotation), linearly interpolated.
    lift_slope : float
        Section lift-curve slope a [1/rad].
    drag : float
        Section drag coefficient c_D0 [-], taken constant.
    advance_ratio : float
        lambda = U/(Omega R) [-] (Barlow's "advance coefficient"; J = U/(nD) = pi lambda),
        0 <= lambda <= 1.
    alpha_T : float
        Thrust-axis angle of attack [rad], |alpha_T| <= 60 deg.
    tip_speed : float
        Omega R [m/s]; used only to turn gust intensities in m/s into Omega R units.
    sears : {"modulus", "none", "per-line"}
        Unsteady factor on the lift part (the a-terms) of the perturbations. ``"modulus"``
        (default): |S(k_r)| at one cycle per revolution, k_r = sigma / (2 V_0), on every line
        alike: this book's reading of Barlow's "Sears function factor based on the rotational
        speed" (abstract; the excerpt gives no formula for it).
        ``"none"``: quasi-static sections. ``"per-line"``: the complex S at the frequency of
        each azimuth harmonic of the section's upwash, k = (f_eff + n + m) sigma / (2 V_0) for
        the Bessel term n of the gust and the harmonic m of the upwash projection (m = 0 for
        the axial component u, m = +-1 for v sin(theta) - w cos(theta) on the hub frame); it
        keeps H(-f) = H*(f) because S(-k) = conj S(k), and is applied in the frequency domain
        only
        (`propeller_transfer_lines`, `point_lines`, `point_load_spectrum`,
        `disk_load_spectrum`), so
        `perturbation_matrix` and `simulate_gust_response` are quasi-static in this mode.
    n_radial : int
        Gauss-Legendre nodes over [eta_hub, 1].
    """

    blades: int
    radius: float
    eta: np.ndarray
    chord: np.ndarray
    twist: np.ndarray
    lift_slope: float = 0.9 * 2.0 * math.pi
    drag: float = 0.01
    advance_ratio: float = 0.25
    alpha_T: float = 0.0
    tip_speed: float = 200.0
    sears: str = "modulus"
    n_radial: int = 24
    _nodes: tuple = field(init=False, repr=False)
    _cache: _PropellerCache = field(init=False, repr=False, compare=False,
                                    default_factory=_PropellerCache)

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "blades", as_int(self.blades, "blades", low=1))
        set_(self, "radius", as_scalar(self.radius, "radius", positive=True))
        eta = _table(as_increasing(self.eta, "eta", positive=True), "eta")
        if abs(eta[-1] - 1.0) > 1e-12:
            raise ValueError(f"eta must increase from a hub cut-off > 0 to 1, got {eta.tolist()}")
        chord = _table(as_array(self.chord, "chord", positive=True), "chord")
        twist = _table(self.twist, "twist")
        for name, arr in (("chord", chord), ("twist", twist)):
            if arr.shape != eta.shape:
                raise ValueError(f"{name} must have the shape of eta {eta.shape}, got {arr.shape}")
        if np.any(np.abs(twist) >= np.pi / 2):
            raise ValueError("twist must lie within (-pi/2, pi/2) rad")
        set_(self, "eta", eta)
        set_(self, "chord", chord)
        set_(self, "twist", twist)
        set_(self, "lift_slope", as_scalar(self.lift_slope, "lift_slope", positive=True))
        set_(self, "drag", as_scalar(self.drag, "drag", nonnegative=True))
        set_(self, "advance_ratio", as_scalar(self.advance_ratio, "advance_ratio", low=0.0,
                                              high=1.0))
        set_(self, "alpha_T", as_scalar(self.alpha_T, "alpha_T", low=-np.pi / 3, high=np.pi / 3))
        set_(self, "tip_speed", as_scalar(self.tip_speed, "tip_speed", positive=True))
        set_(self, "sears", as_choice(self.sears, "sears", SEARS_MODES))
        set_(self, "n_radial", as_int(self.n_radial, "n_radial", low=2, high=400))
        x, w = np.polynomial.legendre.leggauss(self.n_radial)
        half = 0.5 * (1.0 - eta[0])
        set_(self, "_nodes", (eta[0] + half * (x + 1.0), half * w))

    def replace(self, **changes) -> Propeller:
        """A copy with some fields changed (validated again)."""
        return dataclasses.replace(self, **changes)

    @property
    def nodes(self) -> tuple[np.ndarray, np.ndarray]:
        """Gauss-Legendre nodes eta_q and weights over [eta_hub, 1]."""
        return self._nodes


def _check_propeller(prop) -> Propeller:
    if not isinstance(prop, Propeller):
        raise TypeError(f"prop must be a Propeller, got {type(prop).__name__}")
    return prop


def _check_state(state) -> None:
    if state is not None and not isinstance(state, BladeState):
        raise TypeError(f"state must be None or a BladeState (from blade_state), got "
                        f"{type(state).__name__}")


def generic_three_blade(**changes) -> Propeller:
    """The chapter's substitute propeller (NOT Barlow's Yaggy-Rogallo propeller).

    Three blades, R = 1.5 m, hub cut-off eta = 0.2, chord ratio tapering linearly from 0.08 at
    the hub to 0.05 at the tip (solidity, blade area over disk area B integral c dr / (pi R^2),
    0.050; B c(0.75 R) / (pi R) = 0.057), helical twist
    beta = atan(lambda_d / eta) + 4 deg for a design advance ratio lambda_d = 0.25
    (J_d = 0.785), so that every section meets the design flow at 4 deg (plus the induced
    inflow); a = 0.9 x 2 pi, c_D0 = 0.01, Omega R = 200 m/s. Keyword arguments override fields.

    Examples
    --------
    >>> prop = generic_three_blade()
    >>> prop.blades, prop.advance_ratio
    (3, 0.25)
    """
    eta = np.linspace(0.2, 1.0, 33)                 # fine enough that linear interpolation
                                                    # keeps the helical twist (error < 0.05 deg)
    base = dict(blades=3, radius=1.5, eta=eta, chord=0.08 - 0.03 * (eta - 0.2) / 0.8,
                twist=np.arctan(0.25 / eta) + np.radians(4.0))
    base.update(changes)
    return Propeller(**base)


# ---------------------------------------------------------------- blade elements -------------

@dataclass(frozen=True)
class BladeState:
    """Reference (u = v = w = 0) flow at the radial nodes, Barlow eqs. (32)-(34), Fig. 8a.

    Attributes: ``eta``, ``weight`` (quadrature), ``sigma`` (c/R), ``beta`` [rad], ``lam0``
    (axial inflow lambda cos alpha_T + u_i, induced part u_i from simple momentum theory),
    ``u_i`` [-], all shape (n_radial,).
    """

    eta: np.ndarray
    weight: np.ndarray
    sigma: np.ndarray
    beta: np.ndarray
    lam0: np.ndarray
    u_i: np.ndarray


def _element_forces(a, cd, sigma, beta, lam, nu):
    """X' and F' per unit span (Barlow §6.2.2): (1/2) sigma V (a alpha nu - c_D lambda), ..."""
    V = np.hypot(lam, nu)
    alpha = beta - np.arctan2(lam, nu)
    X = 0.5 * sigma * V * (a * alpha * nu - cd * lam)
    F = 0.5 * sigma * V * (a * alpha * lam + cd * nu)
    return X, F


def blade_state(prop: Propeller) -> BladeState:
    """Solve blade-element / simple momentum theory for the induced axial inflow u_i.

    Each annulus satisfies Glauert's momentum relation
    B X'(lambda_0) = 4 pi eta u_i [lambda_0^2 + (lambda sin alpha_T)^2]^(1/2), with
    u_i = lambda_0 - lambda cos alpha_T: thrust = mass flux through the annulus (axial and
    edgewise parts of the resultant velocity) times twice the induced velocity; no swirl, no
    tip loss, inflow uniform in azimuth as in Ribner's treatment (the source's reference flow,
    Fig. 8a, is not given numerically). In axial flight it is simple momentum theory.
    Solved per station by bisection on [lambda_a / 2, lambda_a + 1].

    Examples
    --------
    >>> st = blade_state(generic_three_blade())
    >>> bool(np.all(st.u_i > 0))
    True
    """
    eta, wq = _check_propeller(prop).nodes
    sigma = np.interp(eta, prop.eta, prop.chord)
    beta = np.interp(eta, prop.eta, prop.twist)
    lam_a = prop.advance_ratio * math.cos(prop.alpha_T)
    lam_e2 = (prop.advance_ratio * math.sin(prop.alpha_T)) ** 2        # edgewise, squared
    B, a, cd = prop.blades, prop.lift_slope, prop.drag

    def g(l0):
        return B * _element_forces(a, cd, sigma, beta, l0, eta)[0] - 4 * np.pi * eta * (
            l0 - lam_a) * np.sqrt(l0**2 + lam_e2)

    if prop._cache.state is not None:
        return prop._cache.state
    lo = np.full_like(eta, 0.5 * lam_a)
    hi = np.full_like(eta, lam_a + 1.0)
    if np.any(g(lo) < 0):
        raise ValueError(f"advance_ratio {prop.advance_ratio} puts blade sections so far into "
                         "windmilling that simple momentum theory has no solution; lower it")
    for _ in range(24):                        # bisection to 6e-8 of the bracket, then Newton
        mid = 0.5 * (lo + hi)
        up = g(mid) > 0
        lo = np.where(up, mid, lo)
        hi = np.where(up, hi, mid)
    lam0 = 0.5 * (lo + hi)
    for _ in range(3):                         # quadratic convergence: 1e-15 after two steps
        d = 1e-7 * (1.0 + lam0)
        lam0 = lam0 - 2 * d * g(lam0) / (g(lam0 + d) - g(lam0 - d))
    state = BladeState(eta, wq, sigma, beta, lam0, lam0 - lam_a)
    prop._cache.state = state                 # the propeller is frozen: solve once
    return state


def _sears_factor(prop, sigma, V0):
    """The factor on the lift part of the time-domain kernel: |S(k_r)| for "modulus", else 1
    (the "per-line" factor is applied line by line in the frequency domain)."""
    if prop.sears != "modulus":
        return np.ones_like(V0)
    return np.abs(sears(sigma / (2.0 * V0)))


def transform_T(alpha_T) -> np.ndarray:
    """Barlow eq. (58): fluid velocity on oxyz = T(alpha_T) @ (u', v', w') on o'x'y'z'."""
    alpha_T = as_scalar(alpha_T, "alpha_T")
    c, s = math.cos(alpha_T), math.sin(alpha_T)
    return np.array([[c, 0.0, -s], [0.0, 1.0, 0.0], [s, 0.0, c]])


def perturbation_matrix(prop: Propeller, theta, *, frame: str = "wind",
                        state: BladeState | None = None, part: str = "total") -> np.ndarray:
    """The 6x3 perturbation derivative matrix per unit span, Barlow eqs. (35)-(55) and (58).

    With lambda = lambda_0 - u and nu = nu_0 + v sin(theta) - w cos(theta) (Fig. 8b), the
    element forces X' (axial) and F' (in plane, against rotation) give the hub-frame loads
    X' , Y' = F' sin, Z' = -F' cos, L' = -eta F', M' = eta X' sin, N' = -eta X' cos; their
    derivatives with respect to (u, v, w) are, with V_0 = (lambda_0^2 + nu_0^2)^(1/2),

    * F'_u = (sigma/2)[a(lambda nu - 2 alpha lambda^2 - alpha nu^2) - c_D lambda nu] / V_0 (35)
    * F'_v, F'_w = sin(theta) F_nu, -cos(theta) F_nu,
      F_nu = (sigma/2)[a(lambda^2 + alpha lambda nu) + c_D(lambda^2 + 2 nu^2)] / V_0
    * X'_u = (sigma/2)[a(nu^2 - alpha lambda nu) + c_D(2 lambda^2 + nu^2)] / V_0
    * X'_v, X'_w = sin(theta) X_nu, -cos(theta) X_nu,
      X_nu = (sigma/2)[a(lambda nu + alpha(lambda^2 + 2 nu^2)) - c_D lambda nu] / V_0

    (all at the reference flow, nu_0 = eta + lambda cos(theta) sin(alpha_T), eq. (33)). With
    ``sears="modulus"`` the factor |S(k_r)| multiplies the a-terms; with "none" and
    "per-line" the kernel is quasi-static. ``frame="wind"`` right-multiplies by T(alpha_T),
    eq. (58), so the inputs are the gust components on the flight frame o'x'y'z'.

    Parameters
    ----------
    prop : Propeller
    theta : array_like
        Blade azimuths [rad] (from oy towards oz), shape (n_theta,).
    frame : {"wind", "hub"}
    state : BladeState, optional
        Reuse a solved reference flow.
    part : {"total", "lift", "drag"}
        The whole kernel, its lift part (the a-terms) or its drag part (the c_D-terms).

    Returns
    -------
    ndarray, shape (6, 3, n_radial, n_theta)
        Rows X, Y, Z, L, M, N; columns u, v, w; at the radial nodes ``prop.nodes[0]``.

    Examples
    --------
    >>> h = perturbation_matrix(generic_three_blade(), [0.0, 1.0])
    >>> h.shape
    (6, 3, 24, 2)
    """
    _check_propeller(prop)
    _check_state(state)
    th = np.atleast_1d(as_array(theta, "theta", ndim=(0, 1)))
    which = as_choice(frame, "frame", ("wind", "hub"))
    part = as_choice(part, "part", ("total", "lift", "drag"))
    st = blade_state(prop) if state is None else state
    eta, s, c, (Fu, Fn, Xu, Xn) = _section_derivatives(prop, st, th, part)
    h = _assemble(eta, s, c, np.stack(np.broadcast_arrays(Fu, s * Fn, -c * Fn)),
                  np.stack(np.broadcast_arrays(Xu, s * Xn, -c * Xn)))
    if which == "wind":
        h = np.einsum("rinq,ij->rjnq", h, transform_T(prop.alpha_T))
    return h


def _section_derivatives(prop, st, th, part):
    """eta, sin, cos (shapes (n_eta, 1), (1, n_theta)) and the section derivatives F'_u,
    F_nu, X'_u, X_nu of `perturbation_matrix` (the a-terms, the c_D-terms or both)."""
    eta = st.eta[:, None]
    sig, beta, lam = st.sigma[:, None], st.beta[:, None], st.lam0[:, None]
    s, c = np.sin(th)[None, :], np.cos(th)[None, :]
    # eq. (33); independent of theta (and cheaper, one Sears value per station) in axial flight
    nu = eta + prop.advance_ratio * math.sin(prop.alpha_T) * c if prop.alpha_T else eta
    V0 = np.hypot(lam, nu)
    al = beta - np.arctan2(lam, nu)
    a = prop.lift_slope * _sears_factor(prop, sig, V0) * (part != "drag")
    cd = prop.drag * (part != "lift")
    half = 0.5 * sig / V0
    Fu = half * (a * (lam * nu - 2 * al * lam**2 - al * nu**2) - cd * lam * nu)
    Fn = half * (a * (lam**2 + al * lam * nu) + cd * (lam**2 + 2 * nu**2))
    Xu = half * (a * (nu**2 - al * lam * nu) + cd * (2 * lam**2 + nu**2))
    Xn = half * (a * (lam * nu + al * (lam**2 + 2 * nu**2)) - cd * lam * nu)
    return eta, s, c, (Fu, Fn, Xu, Xn)


def _assemble(eta, s, c, Fp, Xp):
    """Hub-frame loads (6, 3, n_eta, n_theta) from F' and X' per input, (3, n_eta, n_theta)."""
    return np.stack([Xp, Fp * s, -Fp * c, -eta * Fp, eta * Xp * s, -eta * Xp * c])


# the upwash of the section from a hub-frame input: delta lambda = -u, delta nu = v sin(theta)
# - w cos(theta); its azimuth harmonics m (coefficients of exp(j m theta)) per input (u, v, w)
_UPWASH_SHIFTS = (-1, 0, 1)
_NU_PROJECTION = {-1: (0.0, 0.5j, -0.5), 0: (0.0, 0.0, 0.0), 1: (0.0, -0.5j, -0.5)}


def _lift_pieces(prop, theta, state):
    """The wind-frame lift part of the kernel split by the harmonic m of the section's upwash:
    shape (3, 6, 3, n_eta, n_theta) for m = -1, 0, 1; the pieces add up to the lift part, and
    piece m responds to a gust term met at frequency f at the frequency f + m."""
    eta, s, c, (Fu, Fn, Xu, Xn) = _section_derivatives(prop, state, theta, "lift")
    e = np.exp(1j * theta)[None, :]
    out = []
    for m in _UPWASH_SHIFTS:
        lam_part = np.array([1.0 if m == 0 else 0.0, 0.0, 0.0])[:, None, None]
        nu_part = np.array(_NU_PROJECTION[m])[:, None, None] * e**m
        Fp = Fu * lam_part + Fn * nu_part                              # (3, n_eta, n_theta)
        Xp = Xu * lam_part + Xn * nu_part
        h = _assemble(eta, s, c, Fp, Xp)
        out.append(np.einsum("rinq,ij->rjnq", h, transform_T(prop.alpha_T)))
    return np.stack(out)


def azimuth_harmonics(prop: Propeller, *, n_theta: int = 64, state=None, part: str = "total"):
    """Fourier coefficients h^l(eta) of the wind-frame kernel in azimuth, Barlow eq. (63).

    ``h'(eta, theta) = sum_l h^l(eta) exp(-j l theta)``, from an FFT on ``n_theta`` azimuths
    (exact for alpha_T = 0, where only |l| <= 2 occur). Harmonics below 1e-15 of the largest
    are dropped. ``part`` selects the whole kernel or its lift or drag part
    (`perturbation_matrix`).

    Returns
    -------
    l : ndarray of int, shape (n_l,)
    h : ndarray of complex, shape (6, 3, n_l, n_radial)

    Examples
    --------
    >>> l, h = azimuth_harmonics(generic_three_blade())
    >>> l.tolist()
    [-2, -1, 0, 1, 2]
    """
    _check_propeller(prop)
    _check_state(state)
    n = as_int(n_theta, "n_theta", low=8)
    theta = 2 * np.pi * np.arange(n) / n
    h = perturbation_matrix(prop, theta, state=state, part=part)
    coef = np.fft.ifft(h, axis=-1)                                  # (1/N) sum h e^{+j l theta}
    l = np.rint(np.fft.fftfreq(n, 1.0 / n)).astype(int)
    size = np.abs(coef).max(axis=(0, 1, 2))
    keep = (size > 1e-15 * size.max()) & (np.abs(l) < n // 2)
    order = np.argsort(l[keep])
    return l[keep][order], np.moveaxis(coef[..., keep][..., order], -1, 2)


def steady_loads(prop: Propeller, *, n_theta: int = 64) -> np.ndarray:
    """Azimuth-averaged nonlinear steady loads (X, Y, Z, L, M, N) at the propeller's alpha_T.

    Blade-element forces with the full reference flow nu_0(theta) = eta + lambda cos(theta)
    sin(alpha_T) (Barlow eq. (33)), summed over B blades and averaged over a revolution: the
    zero-frequency loads against which Barlow compares Yaggy and Rogallo (§7.2.5, lost).
    X is the thrust. Quasi-static (no Sears factor).

    Examples
    --------
    >>> T = steady_loads(generic_three_blade())[0]
    >>> bool(T > 0)
    True
    """
    _check_propeller(prop)
    n = as_int(n_theta, "n_theta", low=8)
    st = blade_state(prop)
    th = 2 * np.pi * np.arange(n)[None, :] / n
    eta = st.eta[:, None]
    nu = eta + prop.advance_ratio * math.sin(prop.alpha_T) * np.cos(th)
    X, F = _element_forces(prop.lift_slope, prop.drag, st.sigma[:, None], st.beta[:, None],
                           st.lam0[:, None], nu)
    s, c = np.sin(th), np.cos(th)
    loads = np.stack([X, F * s, -F * c, -eta * F, eta * X * s, -eta * X * c])
    return prop.blades * np.einsum("rqt,q->r", loads, st.weight) / n


# ---------------------------------------------------------------- transfer lines -------------

@dataclass(frozen=True)
class TransferLines:
    """Output lines of the propeller transfer function for one gust wave, Barlow eq. (75).

    ``H(f_o, k, f_i) = sum_p amplitude[..., p] delta(f_o - f_eff - p)``, f in shaft orders:
    a unit gust ``exp{j 2 pi (k.r' + f_i t)}`` in input component j gives the load history
    ``sum_p amplitude[r, j, p] exp{j (f_eff + p) theta_1}``.

    Attributes
    ----------
    p : ndarray of int
        Harmonic numbers, multiples of B only (the blade-sum rule).
    f_o : ndarray
        Output frequencies f_eff + p [shaft orders].
    amplitude : ndarray of complex, shape (6, 3, n_p)
    f_eff : float
        Effective input frequency 2 pi k_x lambda + f_i [shaft orders].
    k_a, theta_k : float
        In-plane wave number [cycles/R] and its angle from oy [rad], eq. (61).
    """

    p: np.ndarray
    f_o: np.ndarray
    amplitude: np.ndarray
    f_eff: float
    k_a: float
    theta_k: float


def _wave(prop, wavenumber):
    _check_propeller(prop)
    k = as_array(wavenumber, "wavenumber", ndim=1)
    if k.size != 3:
        raise ValueError(f"wavenumber must be (k_x, k_y, k_z) [cycles/R], got {k.size} values")
    sa, ca = math.sin(prop.alpha_T), math.cos(prop.alpha_T)
    kp = k[0] * sa + k[2] * ca
    return k, math.hypot(k[1], kp), math.atan2(kp, k[1])


def propeller_transfer_lines(prop: Propeller, wavenumber, f_i=0.0, *, p_max=None,
                             n_theta: int = 64, harmonics=None) -> TransferLines:
    """Line amplitudes of Barlow's eq. (75) for one travelling sinusoidal gust.

    With the kernel's azimuth harmonics h^l(eta) (eq. (63)), the Jacobi-Anger expansion
    exp(j z cos phi) = sum_n j^n J_n(z) e^{j n phi} (eqs. (66)-(67), z = 2 pi k_a eta) and the
    blade sum B(n - l) (eqs. (72)-(74)), the load lines sit at f_o = f_eff + p, p = 0, +-B, ...
    (eq. (71)), with amplitudes

    ``A_p = B sum_l j^(p+l) exp(-j (p+l) theta_k) integral h^l(eta) J_(p+l)(2 pi k_a eta) deta``.

    Parameters
    ----------
    prop : Propeller
    wavenumber : array_like, shape (3,)
        (k_x, k_y, k_z) on the flight frame o'x'y'z' [cycles per radius].
    f_i : float
        Temporal frequency of the gust seen by a fixed observer [shaft orders]; 0 for a
        frozen field.
    p_max : int, optional
        Largest |p| kept; default covers every line above rounding level.
    n_theta : int
        Azimuth samples for the harmonics.
    harmonics : tuple, optional
        Precomputed ``azimuth_harmonics(prop, n_theta=...)``.

    With ``sears="per-line"`` the lift part of h^l is split by the harmonic m of the section's
    upwash (m = 0 for u, m = +-1 for the projection of v and w), and its term n is multiplied
    by S((f_eff + n + m) sigma / 2 V_0), the Sears function at the frequency of that harmonic
    of the upwash (V_0 the azimuth-mean section speed); the drag part is quasi-static.

    Returns
    -------
    TransferLines

    See Also
    --------
    simulate_gust_response, lines_from_simulation : the same lines by a time-domain sweep.
    point_lines : the limit k_a -> 0.

    Examples
    --------
    >>> lines = propeller_transfer_lines(generic_three_blade(), [0.0, 0.3, 0.0])
    >>> lines.p[:3].tolist(), lines.amplitude.shape[:2]
    ([-27, -24, -21], (6, 3))
    """
    k, k_a, theta_k = _wave(prop, wavenumber)
    f_i = as_scalar(f_i, "f_i")
    n_theta = as_int(n_theta, "n_theta", low=8)
    per_line = prop.sears == "per-line"
    if per_line and harmonics is not None:
        raise ValueError("harmonics must be None with sears='per-line' (the lift and drag "
                         "parts are needed separately)")
    if per_line:
        l, shifts, h_lift, h = _split_harmonics(prop, n_theta)
    elif harmonics is None:
        l, h = azimuth_harmonics(prop, n_theta=n_theta)
    else:
        if not isinstance(harmonics, tuple) or len(harmonics) != 2:
            raise TypeError(f"harmonics must be the pair (l, h) from azimuth_harmonics, got "
                            f"{type(harmonics).__name__}")
        l = np.asarray(harmonics[0])
        h = as_array(harmonics[1], "harmonics", ndim=4, complex_ok=True)
        if l.ndim != 1 or l.dtype.kind not in "iu" or \
                h.shape != (6, 3, l.size, prop.n_radial):
            raise ValueError(f"harmonics must be (l, h) from azimuth_harmonics(prop): l integer "
                             f"of shape (n_l,), h of shape (6, 3, n_l, {prop.n_radial}); got "
                             f"{l.shape} and {h.shape}")
    B = prop.blades
    if p_max is None:
        p_max = int(2 * np.pi * k_a + np.abs(l).max() + 25)
    p_max = as_int(p_max, "p_max", low=0)
    p = B * np.arange(-(p_max // B), p_max // B + 1)
    eta, wq = prop.nodes
    n = p[:, None] + l[None, :]                                           # (n_p, n_l)
    J = jv(n[..., None], 2 * np.pi * k_a * eta[None, None, :])            # (n_p, n_l, n_eta)
    G = (1j ** (n % 4))[..., None] * np.exp(-1j * n * theta_k)[..., None] * J * wq
    f_eff = 2 * np.pi * k[0] * prop.advance_ratio + f_i
    A = B * np.einsum("rjlq,plq->rjp", h, G)
    if per_line:         # the upwash harmonic m of the Bessel term n: frequency f_eff + n + m
        for m, h_m in zip(shifts, h_lift, strict=True):
            S = sears(_reduced_frequency(prop, f_eff + n + m))              # (n_p, n_l, n_eta)
            A = A + B * np.einsum("rjlq,plq->rjp", h_m, G * S)
    return TransferLines(p, f_eff + p, A, float(f_eff), float(k_a), float(theta_k))


def simulate_gust_response(prop: Propeller, wavenumber, f_i, theta1, *,
                           blade=None) -> np.ndarray:
    """Time-domain loads of the B blades sweeping a sinusoidal gust field, Barlow eq. (57).

    Each blade element is evaluated where it actually is, r'_m = (lambda theta_1 + eta sin
    theta_m sin alpha_T, eta cos theta_m, eta sin theta_m cos alpha_T) (eq. (31)), with the
    gust ``exp{j (2 pi k.r'_m + f_i theta_1)}`` and the kernel of `perturbation_matrix` at the
    blade's azimuth theta_m = theta_1 + 2 pi (m - 1)/B (eq. (30)); no Fourier series or Bessel
    functions are used, so it checks `propeller_transfer_lines` independently.

    Parameters
    ----------
    prop : Propeller
    wavenumber : array_like, shape (3,) or (n, 3)
        [cycles per radius] on o'x'y'z'; a stack of n wave vectors gives n responses (the
        kernel is evaluated once for all of them).
    f_i : float
        [shaft orders].
    theta1 : array_like
        Dimensionless times Omega t [rad].
    blade : int, optional
        Barlow's blade index m (1..B): the loads of that blade alone, which keeps the inflow of
        the B-blade disk; default, the sum over all blades.

    Returns
    -------
    ndarray of complex, shape (6, 3, n_t), or (n, 6, 3, n_t) for a stack of wave vectors
        Loads per unit gust amplitude in each input component, time along the last axis.

    See Also
    --------
    propeller_transfer_lines : the series route to the same loads.

    Examples
    --------
    >>> z = simulate_gust_response(generic_three_blade(), [0, 0, 0], 0.0, [0.0, 1.0])
    >>> bool(np.allclose(z[..., 0], z[..., 1]))     # a uniform steady gust: constant loads
    True
    >>> simulate_gust_response(generic_three_blade(), np.zeros((4, 3)), 0.0, [0.0, 1.0]).shape
    (4, 6, 3, 2)
    """
    _check_propeller(prop)
    k = as_array(wavenumber, "wavenumber", ndim=(1, 2))
    if k.shape[-1] != 3:
        raise ValueError("wavenumber must be (k_x, k_y, k_z) [cycles/R] or a stack of them, "
                         f"shape (n, 3); got shape {k.shape}")
    f_i = as_scalar(f_i, "f_i")
    t1 = np.atleast_1d(as_array(theta1, "theta1", ndim=(0, 1)))
    swept = range(prop.blades) if blade is None else \
        [as_int(blade, "blade", low=1, high=prop.blades) - 1]
    st = blade_state(prop)
    eta, wq = st.eta[:, None], st.weight
    sa, ca = math.sin(prop.alpha_T), math.cos(prop.alpha_T)
    stack = np.atleast_2d(k)                                             # (n, 3)
    out = np.zeros((stack.shape[0], 18, t1.size), dtype=complex)
    kx, ky, kz = (stack[:, i, None, None] for i in range(3))
    for m in swept:
        th = t1 + 2 * np.pi * m / prop.blades
        h = perturbation_matrix(prop, th, state=st)                     # (6, 3, n_eta, n_t)
        x = prop.advance_ratio * t1[None, :] + eta * np.sin(th) * sa
        y, z = eta * np.cos(th), eta * np.sin(th) * ca
        phase = np.exp(1j * (2 * np.pi * (kx * x + ky * y + kz * z) + f_i * t1))  # (n, q, t)
        # the sum over the radial nodes q, the real kernel times the real and imaginary parts
        # of the weighted phase (einsum's own loops: as fast as a batched matrix product here)
        hf = h.reshape(18, -1, t1.size)                                 # (18, q, t)
        pw = phase * wq[:, None]
        out += (np.einsum("fqt,nqt->nft", hf, pw.real)
                + 1j * np.einsum("fqt,nqt->nft", hf, pw.imag))
    out = out.reshape(stack.shape[0], 6, 3, t1.size)
    return out if k.ndim == 2 else out[0]


def lines_from_simulation(prop: Propeller, wavenumber, f_i=0.0, *, n_samples: int = 256,
                          blade=None):
    """Line amplitudes from `simulate_gust_response` on a periodic grid of one revolution.

    The loads times exp(-j f_eff theta_1) repeat every revolution, so an FFT over
    ``n_samples`` equally spaced theta_1 in [0, 2 pi) returns every line p exactly (no
    leakage) provided |p| < n_samples / 2 covers the lines present. ``blade`` (1..B) takes
    one blade's loads alone, as in `simulate_gust_response`; one blade has a line at every
    integer p, the B-blade sum only at multiples of B.

    Returns
    -------
    p : ndarray of int, shape (n_samples,)
    amplitude : ndarray of complex, shape (6, 3, n_samples)

    Examples
    --------
    >>> p, A = lines_from_simulation(generic_three_blade(), [0.0, 0.3, 0.0], n_samples=64)
    >>> A.shape
    (6, 3, 64)
    """
    _check_propeller(prop)
    n = as_int(n_samples, "n_samples", low=4)
    t1 = 2 * np.pi * np.arange(n) / n
    f_eff = 2 * np.pi * as_array(wavenumber, "wavenumber", ndim=1)[0] * prop.advance_ratio \
        + as_scalar(f_i, "f_i")
    z = simulate_gust_response(prop, wavenumber, f_i, t1, blade=blade) \
        * np.exp(-1j * f_eff * t1)
    return np.rint(np.fft.fftfreq(n, 1.0 / n)).astype(int), np.fft.fft(z, axis=-1) / n


def _split_harmonics(prop, n_theta=64):
    """Azimuth harmonics of the quasi-static kernel's lift part, split by the harmonic m of
    the section's upwash (`_lift_pieces`), and of its drag part, on one set of l.

    Returns ``(l, shifts, h_lift, h_drag)``: l (n_l,), shifts = (-1, 0, 1), h_lift of shape
    (3, 6, 3, n_l, n_radial), h_drag (6, 3, n_l, n_radial). They depend on the propeller alone
    (a frozen object), not on the wave, so its cache keeps them (a wave-number sweep asks for
    them at every wave vector), read-only."""
    return prop._cache.split_harmonics(n_theta, lambda: _build_split(prop, n_theta))


def _build_split(prop, n_theta):
    theta = 2 * np.pi * np.arange(n_theta) / n_theta
    st = blade_state(prop)
    lift = np.fft.ifft(_lift_pieces(prop, theta, st), axis=-1)
    drag = np.fft.ifft(perturbation_matrix(prop, theta, state=st, part="drag"), axis=-1)
    l = np.rint(np.fft.fftfreq(n_theta, 1.0 / n_theta)).astype(int)
    size = np.maximum(np.abs(lift).max(axis=(0, 1, 2, 3)), np.abs(drag).max(axis=(0, 1, 2)))
    keep = (size > 1e-15 * size.max()) & (np.abs(l) < n_theta // 2)
    order = np.argsort(l[keep])
    l = l[keep][order]
    h_lift = np.moveaxis(lift[..., keep][..., order], -1, 3)
    h_drag = np.moveaxis(drag[..., keep][..., order], -1, 2)
    shifts = np.array(_UPWASH_SHIFTS)
    for array in (l, shifts, h_lift, h_drag):
        array.setflags(write=False)
    return l, shifts, h_lift, h_drag


def _reduced_frequency(prop, f_local):
    """k = f sigma / (2 V_0) at the radial nodes for local frequencies f [shaft orders];
    V_0 = (lambda_0^2 + eta^2)^(1/2), the azimuth-mean section speed (exact for alpha_T = 0)."""
    st = blade_state(prop)
    return np.asarray(f_local)[..., None] * st.sigma / (2.0 * np.hypot(st.lam0, st.eta))


def point_lines(prop: Propeller, *, n_theta: int = 64, f_eff=0.0):
    """Point approximation (Barlow §7.2.4, lost; here rebuilt): gust uniform over the disk.

    With k_a -> 0 only the n = 0 Bessel term survives, so A_p = B integral h^(-p)(eta) d eta
    for p a multiple of B. For alpha_T = 0 and B >= 3 only p = 0 remains and the propeller is
    a constant 6x3 matrix (X_u, Y_v = Z_w, L_u, M_v = N_w and their signs); for B = 2 the
    l = +-2 harmonics add lines at p = +-2. With ``sears="per-line"`` the phase of S adds
    Z_v = -Y_w and N_v = -M_w (the symmetry keeps Y_v = Z_w), and the section meets the
    axial gust u at f_eff and the projection of v and w at f_eff -+ 1, so the lift part of
    each upwash harmonic m is multiplied by S((f_eff + m) sigma / 2 V_0) station by station;
    at f_eff = 0 that leaves X_u and L_u quasi-static and scales the lift part of Y_v, Z_w,
    M_v and N_w by Re S(sigma / 2 V_0).

    Parameters
    ----------
    prop : Propeller
    n_theta : int
        Azimuth samples for the harmonics.
    f_eff : float
        Effective input frequency [shaft orders]; used by ``sears="per-line"`` only.

    Returns
    -------
    p : ndarray of int
    A : ndarray, shape (6, 3, n_p)
        Real when the kernel is real.

    See Also
    --------
    propeller_transfer_lines : the lines for any wave vector (the point approximation is its
        k_a -> 0 limit).

    Examples
    --------
    >>> p, A = point_lines(generic_three_blade())
    >>> p.tolist()
    [0]
    """
    _check_propeller(prop)
    n_theta = as_int(n_theta, "n_theta", low=8)
    f_eff = as_scalar(f_eff, "f_eff")
    p, A = _point_amplitudes(prop, np.array([f_eff]), n_theta)
    A = A[..., 0]
    return p, (A.real if np.all(np.abs(A.imag) <= 1e-14 * np.abs(A).max()) else A)


def _point_amplitudes(prop, f_eff, n_theta=64):
    """p and A_p(f_eff) of the point approximation, shape (6, 3, n_p, n_f)."""
    wq = prop.nodes[1]
    if prop.sears == "per-line":
        l, shifts, h_lift, h_drag = _split_harmonics(prop, n_theta)
        S = sears(_reduced_frequency(prop, f_eff[:, None] + shifts))     # (n_f, 3, n_eta)
    else:
        l, h_drag = azimuth_harmonics(prop, n_theta=n_theta)
        h_lift = np.zeros((1, *h_drag.shape))
        S = np.zeros((f_eff.size, 1, wq.size))
    p = np.array(sorted({-x for x in l.tolist() if x % prop.blades == 0}), dtype=int)
    cols = [list(l).index(-q) for q in p]
    A = prop.blades * (np.einsum("rjpq,q->rjp", h_drag[:, :, cols], wq)[..., None]
                       + np.einsum("srjpq,fsq,q->rjpf", h_lift[:, :, :, cols], S, wq))
    return p, A


# ---------------------------------------------------------------- turbulence (extension) -----
# Barlow's Part IV (§8-§10) is not in the excerpt. From here on the method is carried on by this
# module: the 3-D spectrum tensor of isotropic turbulence is built from the chapter-2 gust
# spectra (flightlib.turbulence), never from a copy of their formulas.

def _one_dimensional(model, component, Omega, sigma, L):
    """Two-sided 1-D spectrum per rad/length at spatial frequency Omega (MIL-F-8785C with one
    L for u, v, w: the isotropic set)."""
    fn = von_karman_spectrum if model == "von-karman" else dryden_spectrum
    return fn(Omega, sigma, L, component=component, form="MIL-F-8785C")


@dataclass(frozen=True)
class LoadSpectrum:
    """Time-averaged power spectral densities of the six loads in isotropic turbulence.

    Attributes
    ----------
    f : ndarray
        Output frequency [shaft orders]; blade frequency is f = B.
    psd : ndarray, shape (6, n_f)
        Two-sided in f: mean square = integral of psd over f in (-inf, inf); loads in the
        module's units (forces per rho (Omega R)^2 R^2, moments per rho (Omega R)^2 R^3). In
        Etkin's convention per rad/s: Phi(omega) = psd / Omega at omega = f Omega.
    variance : ndarray, shape (6,)
        Mean squares from the wave-number integral (not from the sampled f grid).
    thrust : float
        Steady thrust in the same units.
    sigma : float
        Gust rms sigma / (Omega R) [-].
    point : bool
        True for the point approximation.
    """

    f: np.ndarray
    psd: np.ndarray
    variance: np.ndarray
    thrust: float
    sigma: float
    point: bool

    @property
    def rms(self) -> np.ndarray:
        """Rms loads (forces and moments in the module's units)."""
        return np.sqrt(self.variance)

    @property
    def rms_fraction(self) -> np.ndarray:
        """Rms loads over thrust: forces / T, moments / (T R)."""
        return self.rms / self.thrust


def _geometric_nodes(lo, hi, panels, order=8):
    edges = np.geomspace(lo, hi, panels + 1)
    x, w = np.polynomial.legendre.leggauss(order)
    a, b = edges[:-1, None], edges[1:, None]
    return (0.5 * (b - a) * (x + 1) + a).ravel(), (0.5 * (b - a) * w).ravel()


def _bessel_table(n_max, z):
    """J_n(z) for n = -n_max..n_max (index n, negative from the end), by the FFT of the
    generating function exp(j z sin phi) = sum_n J_n(z) e^{j n phi}; aliasing below 1e-15
    because the grid has more than 2 (n_max + max z + 40) points. Much faster than jv here."""
    m = 1 << int(np.ceil(np.log2(2 * (n_max + z.max() + 40))))
    phi = 2 * np.pi * np.arange(m) / m
    return np.moveaxis(np.fft.fft(np.exp(1j * z[..., None] * np.sin(phi)), axis=-1).real / m,
                       -1, 0)


def _spectrum_inputs(prop, f, sigma, scale, model):
    _check_propeller(prop)
    ff = np.atleast_1d(as_array(f, "f", ndim=(0, 1)))
    sig = as_scalar(sigma, "sigma", nonnegative=True) / prop.tip_speed
    ell = as_scalar(scale, "scale", positive=True) / prop.radius
    model = as_choice(model, "model", TURBULENCE_MODELS)
    if prop.advance_ratio <= 0:
        raise ValueError("advance_ratio must be > 0 for spectra (the propeller sweeps the frozen "
                         "field with its forward speed)")
    return ff, sig, ell, model, float(steady_loads(prop)[0])


def point_load_spectrum(prop: Propeller, f, *, sigma, scale, model: str = "von-karman",
                        decorrelation=0.0, nodes: int = 200) -> LoadSpectrum:
    """Time-averaged PSDs of the six loads in the point approximation (gust uniform over disk).

    **An extension of the source** (Barlow's Part IV is missing). Each line p of `point_lines`
    sees the one-dimensional spectra of u, v, w along the flight path at the wave number
    k_x = (f - p) / (2 pi lambda) [cycles/R]:
    ``S_r(f) = sum_p sum_i |A_p[r, i](f - p)|^2 Phi_ii(Omega) / lambda``, Omega = (f - p) /
    lambda [rad/R] (the two-sided 1-D spectra of `flightlib.turbulence`, per rad/R; df =
    lambda dOmega). The variance is sigma^2 sum |A_p|^2 when A does not depend on frequency,
    else the f-integral by Gauss-Legendre on geometric panels out to 1e6 / ell.

    Turbulence that is not frozen: with ``decorrelation`` gamma > 0 every Fourier mode loses
    its correlation in time as exp(-2 pi gamma |tau|) (gamma in shaft orders, the same for all
    wave numbers: an illustration, not a model of decaying turbulence), so S_w(k, f_i) =
    Phi(k) g(f_i) with the Lorentzian g = (gamma / pi) / (gamma^2 + f_i^2), and by Barlow's
    eq. (10) each line's frozen spectrum is convolved with g. The convolution of line p is
    split at the midpoint between its frozen peak (f = p, half-width c = lambda / ell) and
    the Lorentzian's peak (at f); each half is mapped by x = centre + width tan(psi) and
    integrated by Gauss-Legendre with ``nodes`` nodes. The variance is unchanged.

    Parameters
    ----------
    prop : Propeller
        advance_ratio > 0; any alpha_T and Sears mode.
    f : array_like
        Output frequencies [shaft orders].
    sigma : float
        Rms gust velocity of each component [m/s] (isotropic).
    scale : float
        Longitudinal scale L_u [m].
    model : {"von-karman", "dryden"}
    decorrelation : float
        gamma >= 0 [shaft orders]; 0 for frozen turbulence.
    nodes : int
        Gauss-Legendre nodes in each half of a convolution (used when gamma > 0).

    Returns
    -------
    LoadSpectrum

    See Also
    --------
    disk_load_spectrum : the full model, with the gust's variation over the disk.
    load_spectrum : chooses between the two.

    Examples
    --------
    >>> S = point_load_spectrum(generic_three_blade(), [0.0, 3.0], sigma=2.0, scale=300.0)
    >>> bool(S.psd[2, 0] > S.psd[2, 1])     # point approximation: no blade-frequency peak
    True
    """
    ff, sig, ell, model, thrust = _spectrum_inputs(prop, f, sigma, scale, model)
    gamma = as_scalar(decorrelation, "decorrelation", nonnegative=True)
    nodes = as_int(nodes, "nodes", low=8, high=20000)
    lam = prop.advance_ratio

    def spectra(fe):           # p (n_p,) and |A_p(f_eff)|^2 of shape (6, 3, n_p, n_f_eff)
        p, A = _point_amplitudes(prop, fe.ravel())
        A2 = np.abs(A) ** 2                                                # (6, 3, n_p, n)
        return p, A2

    p, A2 = spectra(np.zeros(1))

    def line_psd(i, q, fo):                # frozen PSD of line q at output frequencies fo
        fe = np.ravel(fo) - q
        A2f = spectra(fe)[1][:, :, i] if prop.sears == "per-line" else A2[:, :, i]
        Om = fe / lam                                                      # rad per R
        out = (A2f[:, 0] * _one_dimensional(model, "u", Om, sig, ell)
               + (A2f[:, 1] + A2f[:, 2]) * _one_dimensional(model, "w", Om, sig, ell)) / lam
        return out.reshape((6, *np.shape(fo)))

    psd = np.zeros((6, ff.size))
    if gamma == 0.0:
        for i, q in enumerate(p):
            psd += line_psd(i, q, ff)
    else:
        xg, wg = np.polynomial.legendre.leggauss(nodes)
        c = lam / ell                                 # the frozen line's half-width
        for i, q in enumerate(p):
            d = (ff - q)[:, None]
            s = np.where(d >= 0, 1.0, -1.0)
            x_all, w_all = [], []
            # the frozen peak's side of the midpoint, then the Lorentzian's side
            for centre, width, sign in ((q, c, s), (ff[:, None], gamma, -s)):
                top = np.arctan(0.5 * np.abs(d) / width)          # the split at the midpoint
                ang = 0.5 * (top + np.pi / 2) * (xg + 1) - np.pi / 2
                x_all.append(centre + sign * width * np.tan(ang))
                w_all.append(0.5 * (top + np.pi / 2) * wg * width / np.cos(ang) ** 2)
            x_all, w_all = np.concatenate(x_all, axis=1), np.concatenate(w_all, axis=1)
            g = (gamma / np.pi) / (gamma**2 + (ff[:, None] - x_all) ** 2)
            psd += np.einsum("rfx,fx->rf", line_psd(i, q, x_all), g * w_all)
    if prop.sears != "per-line":
        var = sig**2 * A2[..., 0].sum(axis=(1, 2))
    else:                                  # integral over f_eff of every line's spectrum
        x, w = _geometric_nodes(1e-6 * lam / ell, 1e6 * lam / ell, 48)
        fe = np.concatenate([-x[::-1], x])
        wf = np.concatenate([w[::-1], w])
        A2f = spectra(fe)[1]                                               # (6, 3, n_p, n)
        Om = fe / lam
        phi_u = _one_dimensional(model, "u", Om, sig, ell)
        phi_w = _one_dimensional(model, "w", Om, sig, ell)
        var = np.einsum("rpn,n->r", A2f[:, 0] * phi_u + (A2f[:, 1] + A2f[:, 2]) * phi_w,
                        wf) / lam
    return LoadSpectrum(ff, psd, var, thrust, sig, True)


def disk_load_spectrum(prop: Propeller, f, *, sigma, scale, model: str = "von-karman",
                       p_max=None) -> LoadSpectrum:
    """Time-averaged PSDs of (X, Y, Z, L, M, N) for a propeller in frozen isotropic turbulence.

    **An extension of the source** (Barlow's Part IV is missing). For homogeneous frozen
    turbulence (f_i = 0) with spectrum tensor Phi(k), the lines of eq. (75) give the
    time-averaged PSD ``S(f) = sum_p integral A_p(k) Phi(k) A_p(k)^H delta(f - 2 pi k_x lambda
    - p) dk`` (different wave vectors are uncorrelated, so lines p never interfere). The delta
    fixes k_x = (f - p) / (2 pi lambda); the (k_y, k_z) plane is integrated in polar form,
    the angle exactly (Parseval over the azimuth harmonics of each line) and k_a by
    Gauss-Legendre on geometric panels.

    With ``sears="per-line"`` the lift part of the Bessel term n = p + l of each line, upwash
    harmonic m, carries S((f_eff + n + m) sigma / 2 V_0) station by station, as in
    `propeller_transfer_lines`; at the output frequency f that is S((f + l + m) sigma / 2 V_0)
    for every line. The disk integrals then depend on the frequency: "per-line" recomputes
    them at each f and at each node of the variance's k_x integral, "none" and "modulus"
    compute them once per propeller and set of lines and keep them;
    benchmarks/bench_propeller.py measures both.

    Parameters
    ----------
    prop : Propeller
        Needs advance_ratio > 0 and alpha_T = 0; any Sears mode.
    f : array_like
        Output frequencies [shaft orders].
    sigma : float
        Rms gust velocity of each component [m/s] (isotropic).
    scale : float
        Longitudinal scale L_u [m].
    model : {"von-karman", "dryden"}
    p_max : int, optional
        Largest |p| kept (default: 2 B beyond the largest |f|, and at least 6 B).

    Returns
    -------
    LoadSpectrum

    See Also
    --------
    point_load_spectrum : the point approximation (gust uniform over the disk).
    load_spectrum : chooses between the two.

    Examples
    --------
    >>> S = disk_load_spectrum(generic_three_blade(), [3.0], sigma=2.0, scale=30.0)
    >>> S.psd.shape
    (6, 1)
    """
    ff, sig, ell, model, thrust = _spectrum_inputs(prop, f, sigma, scale, model)
    if prop.alpha_T != 0.0:
        raise ValueError("alpha_T must be 0 for the disk spectrum (use point_load_spectrum)")
    lam = prop.advance_ratio
    B = prop.blades
    if p_max is None:                # six blade orders at least, so the variance keeps them all
        p_max = max(6 * B, B * int(np.ceil(np.abs(ff).max() / B)) + 2 * B)
    p_max = as_int(p_max, "p_max", low=0)
    P = B * np.arange(-(p_max // B), p_max // B + 1)
    # the turbulence-independent part, once per propeller and set of lines
    disk = prop._cache.disk_integrals(P, lambda: _disk_integrals(prop, P))
    ka, wka = disk["ka"], disk["wka"]
    per_line = prop.sears == "per-line"
    # tabulate E once (log-log interpolation; 4000 points per 12 decades, error ~1e-5)
    Kt = np.geomspace(2 * np.pi * 1e-3 * ka[0], 2 * np.pi * 10 * ka[-1], 4000)
    Et = energy_spectrum(Kt, sig, ell, model=model)
    logK, logE = np.log(Kt), np.log(np.maximum(Et, 1e-300))

    def G(kx, Qa, Qb, Qxc):      # integral over k_a; kx (n, n_p), Q (6, p, ka) or (n, 6, p, ka)
        k2 = kx[..., None] ** 2 + ka**2
        E = np.exp(np.interp(0.5 * np.log(k2) + np.log(2 * np.pi), logK, logE))
        W = E / (2 * k2**2) * (ka * wka)                                  # (n, n_p, n_ka)
        sub = "rpk" if Qa.ndim == 3 else "nrpk"
        return (kx**2 * np.einsum(f"npk,{sub}->rnp", W, Qb)
                + np.einsum(f"npk,{sub}->rnp", W * ka**2, Qa)
                - kx * np.einsum(f"npk,{sub}->rnp", W * ka, Qxc))

    def forms(met):                   # the quadratic forms at met = frequency of each term
        if not per_line:
            return disk["forms"]
        return _forms(disk, _integrals_at(disk, met))

    kx = (ff[:, None] - P[None, :]) / (2 * np.pi * lam)                  # (n_f, n_p)
    # frequencies per block; the per-line block holds (n, 6, 3, p, l, k_a) complex integrals,
    # so its blocks are small (memory), the others' large (fewer calls)
    chunk = 4 if per_line else 64
    l = disk["l"]
    psd = np.concatenate(
        [G(kx[i:i + chunk], *forms(np.broadcast_to(
            ff[i:i + chunk, None, None] + l, (ff[i:i + chunk].size, P.size, l.size))))
         .sum(axis=-1) for i in range(0, ff.size, chunk)], axis=-1) / (2 * np.pi * lam)
    kxs, wkx = _geometric_nodes(1e-3 * ka[0], 20 * ka[-1], 24)
    # the kernel is real, so A_{-p}(-k) = conj A_p(k) (with the per-line factor too, since
    # S(-k) = conj S(k)), and Phi(-k) = Phi(k): the sum over the lines of the integrand is even
    # in k_x, so k_x > 0 is integrated and doubled
    kx_all, w_all = kxs, 2 * wkx
    n = P[:, None] + l[None, :]
    var = sum(np.einsum("rkp,k->r", G(np.repeat(kx_all[i:i + chunk, None], P.size, axis=1),
                                      *forms(2 * np.pi * lam * kx_all[i:i + chunk, None, None]
                                             + n)),
                        w_all[i:i + chunk]) for i in range(0, kx_all.size, chunk))
    return LoadSpectrum(ff, psd, var, thrust, sig, False)


def _disk_integrals(prop, P):
    """The turbulence-independent part of the disk spectrum: radial integrals of the lines.

    Returns a dict with the k_a nodes and weights (geometric panels from 1e-6 to beyond the
    largest Bessel order / 2 pi, cycles per R), the harmonics l, the blade number, the
    integrals ``I[r, j, p, l, k] = integral h^l(eta) J_(p+l)(2 pi k_a eta) d eta`` of the whole
    kernel (quasi-static or 1/rev modulus) or, for ``sears="per-line"``, of its drag part, with
    what `_integrals_at` needs to add the lift part at any frequency; and, when no factor
    depends on frequency, the quadratic forms of `_forms`.
    """
    fine = prop.replace(n_radial=max(prop.n_radial, 48))
    per_line = prop.sears == "per-line"
    if per_line:
        l, shifts, h_lift, h = _split_harmonics(fine)
    else:
        l, h = azimuth_harmonics(fine)
    eta, wq = fine.nodes
    k_hi = (np.abs(P).max() + np.abs(l).max() + 15) / (2 * np.pi) * 1.5
    ka, wka = _geometric_nodes(1e-6, k_hi, 28)
    n = P[:, None] + l[None, :]                                           # (n_p, n_l)
    Ju = _bessel_table(int(np.abs(n).max()), 2 * np.pi * ka[:, None] * eta) * wq  # (n, ka, eta)
    J = Ju[n]                                                             # (p, l, ka, eta)
    disk = dict(ka=ka, wka=wka, l=l, P=P, B=prop.blades,
                I=np.einsum("rjlq,plkq->rjplk", h, J, optimize=True))     # (6,3,p,l,ka)
    if per_line:
        disk.update(h_lift=h_lift, shifts=shifts, J=J, c=_reduced_frequency(fine, 1.0))
    else:
        disk["forms"] = _forms(disk, disk["I"])
    return disk


def _integrals_at(disk, met):
    """The radial integrals with the per-line factor, shape (n, 6, 3, p, l, ka): the
    frequency-independent part ``disk["I"]`` (the drag part) plus the lift part
    ``sum_m integral h_lift,m^l(eta) S((met[e, p, l] + m) sigma / 2 V_0) J_(p+l)(2 pi k_a eta)
    d eta``, where met (shape (n, p, l)) is the frequency at which the element meets the gust
    term [shaft orders] and m the harmonic of the upwash. Sears values are computed once per
    distinct frequency; per (p, l) one real matrix product takes the real and imaginary parts
    together (J is real), and the sum is written in place."""
    h_lift, J, c, base = disk["h_lift"], disk["J"], disk["c"], disk["I"]
    met = np.asarray(met, dtype=float)
    values, inverse = np.unique(met, return_inverse=True)
    S = sears((values[:, None] + disk["shifts"])[..., None] * c)          # (v, m, eta)
    S = S[inverse.reshape(met.shape)]                                     # (n, p, l, m, eta)
    n_e, n_p, n_l = met.shape
    out = np.empty((n_e, 6, 3, n_p, n_l, J.shape[2]), dtype=complex)
    for i in range(n_p):
        for j in range(n_l):
            left = np.einsum("mrjq,nmq->rjnq", h_lift[:, :, :, j], S[:, i, j])  # (6, 3, n, eta)
            parts = np.concatenate([left.real, left.imag]).reshape(-1, left.shape[-1])
            prod = (parts @ J[i, j].T).reshape(2, 6, 3, n_e, -1)           # one real GEMM
            target = np.moveaxis(out[:, :, :, i, j], 0, 2)                  # (6, 3, n, ka) view
            drag = base[:, :, i, j, None, :]
            target.real[...] = drag.real + prod[0]
            target.imag[...] = drag.imag + prod[1]
    return out


def _forms(disk, I):
    """Angle-integrated quadratic forms of the lines over the disk-plane wave numbers.

    Qa, Qb, Qxc of shape (..., 6, n_p, n_ka) such that the integral over theta_k of
    A Phi A^H is E/(2 k^4) (k_x^2 Qb + k_a^2 Qa - k_x k_a Qxc). The line is
    ``a_j(theta_k) = B sum_l j^(p+l) I_j[l] exp(-j l theta_k)`` (eq. (75) with the azimuth of
    the wave), and the angle integrals follow from Parseval: the mean of
    |sum_m c_m exp(-j m theta)|^2 is sum_m |c_m|^2. The combination a_v cos + a_w sin has the
    coefficients B j^(p+m) (u[m+1] + w[m-1]) / 2 with u = I_w + j I_v, w = I_w - j I_v, so every
    phase j^(p+m) cancels. ``I`` holds the integrals, shape (..., 6, 3, p, l, ka).
    """
    l, B = disk["l"], disk["B"]
    pos = {int(x): i for i, x in enumerate(l)}
    pairs1 = [(pos[m], pos[m + 1]) for m in pos if m + 1 in pos]  # (l, l + 1)
    pairs2 = [(pos[m], pos[m + 2]) for m in pos if m + 2 in pos]  # (l, l + 2)
    re, im = I.real, I.imag

    def dot(a_re, a_im, b_re, b_im):            # Re(a conj b) summed over l, ka kept
        return (np.einsum("...lk,...lk->...k", a_re, b_re)
                + np.einsum("...lk,...lk->...k", a_im, b_im))

    sq = dot(re, im, re, im)                                      # (..., 6, 3, p, ka)
    Sx, Svw = sq[..., 0, :, :], sq[..., 1, :, :] + sq[..., 2, :, :]
    x_re, x_im = re[..., 0, :, :, :], im[..., 0, :, :, :]
    v_re, v_im = re[..., 1, :, :, :], im[..., 1, :, :, :]
    w_re, w_im = re[..., 2, :, :, :], im[..., 2, :, :, :]
    u_re, u_im = w_re - v_im, w_im + v_re                         # u = I_w + j I_v
    w_re, w_im = w_re + v_im, w_im - v_re                         # w = I_w - j I_v
    i2, j2 = [i for i, _ in pairs2], [j for _, j in pairs2]
    i1, j1 = [i for i, _ in pairs1], [j for _, j in pairs1]
    cross2 = dot(u_re[..., j2, :], u_im[..., j2, :], w_re[..., i2, :], w_im[..., i2, :])
    cross1 = (dot(x_re[..., i1, :], x_im[..., i1, :], u_re[..., j1, :], u_im[..., j1, :])
              + dot(x_re[..., j1, :], x_im[..., j1, :], w_re[..., i1, :], w_im[..., i1, :]))
    c = 2 * np.pi * B**2
    # Q0 = c (Sx + Svw), Qxx = c Sx, Qcc = c (Svw + cross2) / 2, Qxc = c cross1
    return c * (Sx + 0.5 * Svw - 0.5 * cross2), c * Svw, c * cross1


def load_spectrum(prop: Propeller, f, *, sigma, scale, model: str = "von-karman",
                  point: bool = False, p_max=None) -> LoadSpectrum:
    """Time-averaged load PSDs in isotropic turbulence: `disk_load_spectrum`, or with
    ``point=True`` `point_load_spectrum` (``p_max`` is then refused: it is for the disk).

    See Also
    --------
    disk_load_spectrum, point_load_spectrum : the two models, with their input rules.

    Examples
    --------
    >>> S = load_spectrum(generic_three_blade(), [0.0], sigma=2.0, scale=300.0, point=True)
    >>> bool(S.point)
    True
    """
    if as_flag(point, "point"):
        if p_max is not None:
            raise ValueError("p_max is for the disk model; leave it None with point=True")
        return point_load_spectrum(prop, f, sigma=sigma, scale=scale, model=model)
    return disk_load_spectrum(prop, f, sigma=sigma, scale=scale, model=model, p_max=p_max)
