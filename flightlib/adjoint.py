"""The combined vehicle-wind system and its statistics by the adjoint method (NASA/Hayes report
sections II.1-II.4 and V).

A linear time-varying system driven by unit white noise w(t),

    x' = A(t) x + B(t) w,   y = c(t)^T x,   E{x(t0) x(t0)^T} = P0,

has output variance sigma^2(t1) = int_t0^t1 W(t1, t2)^2 dt2 + lambda(t0)^T P0 lambda(t0), where
the weighting function W(t1, t2) = lambda(t2)^T B(t2) comes from ONE backward run of the
adjoint equations d lambda/dt2 = -A(t2)^T lambda, lambda(t1) = c(t1) (report section II.2,
after Lanning and Battin). The same variance follows from the forward differential Lyapunov
equation P' = A P + P A^T + B B^T, and from Monte Carlo; this module computes all three.

The launch vehicle is a documented stand-in for the report's Saturn V (its Table 2 values are
lost): rigid-body attitude and lateral drift with attitude and rate feedback to the engine
gimbal, coefficients varying along a vertical ascent, driven by the wind of a
`flightlib.wind_models.ShapingFilter` whose independent variable is changed from altitude to
time (report eqs. (47)-(50)). Time in s, altitude in km, speeds in m/s, moments in MN m.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, fields
from math import sqrt

import numpy as np
from scipy.integrate import solve_ivp
from scipy.linalg import expm, solve_toeplitz

from ._validation import (
    as_array,
    as_flag,
    as_generator,
    as_increasing,
    as_int,
    as_scalar,
    as_square_matrix,
)
from .wind_models import ShapingFilter, as_shaping_filter, filter_variance

__all__ = [
    "TimeVaryingSystem", "AscentTrajectory", "LaunchVehicle", "combined_system",
    "adjoint_weighting_function", "forward_weighting_function", "variance_adjoint",
    "variance_forward", "variance_monte_carlo", "MonteCarloVariance", "mean_wind_response",
    "optimal_weighting_function",
]


@dataclass(frozen=True, eq=False)
class TimeVaryingSystem:
    """x' = A(t) x + B(t) w, y = c(t)^T x, with w unit white noise and x(t0) ~ N(0, P0).

    Parameters
    ----------
    A : callable
        t [s] -> (n, n) array [1/s].
    B : callable
        t -> (n,) array, the single white-noise input's column.
    c : callable
        t -> (n,) array, the output row.
    t0 : float
        Start time [s].
    P0 : ndarray, shape (n, n)
        Covariance of the state at t0.

    Examples
    --------
    >>> s = TimeVaryingSystem(lambda t: np.array([[-1.0]]), lambda t: np.array([1.0]),
    ...                       lambda t: np.array([1.0]), 0.0, np.zeros((1, 1)))
    >>> round(float(variance_forward(s, [5.0])[0]), 6)   # (1 - exp(-10))/2
    0.499977
    """

    A: Callable
    B: Callable
    c: Callable
    t0: float
    P0: np.ndarray

    def __post_init__(self):
        for name in ("A", "B", "c"):
            if not callable(getattr(self, name)):
                raise TypeError(f"{name} must be a callable of time t, got "
                                f"{type(getattr(self, name)).__name__}")
        object.__setattr__(self, "t0", as_scalar(self.t0, "t0"))
        P0 = as_square_matrix(self.P0, "P0")
        n = as_square_matrix(self.A(self.t0), "A(t0)").shape
        if n != P0.shape:
            raise ValueError(f"P0 must have the shape of A(t0) {n}, got {P0.shape}")
        for name in ("B", "c"):
            v = as_array(getattr(self, name)(self.t0), f"{name}(t0)", ndim=1)
            if v.shape != n[:1]:
                raise ValueError(f"{name}(t0) must have {n[0]} elements to match A(t0), got "
                                 f"shape {v.shape}")
        if not np.allclose(P0, P0.T, rtol=1e-10, atol=1e-14 * np.abs(P0).max()) or \
                np.linalg.eigvalsh(P0).min() < -1e-10 * max(np.abs(P0).max(), 1e-300):
            raise ValueError("P0 must be a covariance: symmetric and positive semi-definite")
        object.__setattr__(self, "P0", P0)

    @property
    def n_states(self) -> int:
        return self.P0.shape[0]


def _check_system(system):
    if not isinstance(system, TimeVaryingSystem):
        raise TypeError(f"system must be a TimeVaryingSystem, got {type(system).__name__}")
    return system


def _times(t, system, name="t", *, increasing=False):
    tt = np.atleast_1d(as_array(t, name, ndim=(0, 1)))
    if increasing:
        as_increasing(tt, name, min_size=1)
    if np.any(tt <= system.t0):
        raise ValueError(f"{name} must be later than t0 = {system.t0} s, got {tt.min()}")
    return tt


def variance_forward(system: TimeVaryingSystem, t, *, rtol: float = 1e-10,
                     state: bool = False):
    """Output variance by the forward differential Lyapunov equation (report section II.1).

    P' = A P + P A^T + B B^T, P(t0) = P0, integrated by `scipy.integrate.solve_ivp`;
    sigma^2(t) = c(t)^T P(t) c(t).

    Parameters
    ----------
    system : TimeVaryingSystem
    t : array_like
        Increasing output times [s], after t0.
    rtol : float
        Relative tolerance of the integration.
    state : bool
        Also return P(t), shape (len(t), n, n).

    Returns
    -------
    ndarray
        sigma^2 at the times (units of y squared).

    See Also
    --------
    variance_adjoint : the same variance from one backward run per output time.
    variance_monte_carlo : the same by simulation.
    """
    _check_system(system)
    tt = _times(t, system, increasing=True)
    rtol = as_scalar(rtol, "rtol", positive=True)
    state = as_flag(state, "state")
    n = system.n_states

    def rhs(s, z):
        P = z.reshape(n, n)
        A, B = np.asarray(system.A(s)), np.asarray(system.B(s))
        AP = A @ P
        return (AP + AP.T + np.outer(B, B)).ravel()

    sol = solve_ivp(rhs, (system.t0, tt[-1]), system.P0.ravel(), method="DOP853", rtol=rtol,
                    atol=rtol * 1e-6 * max(1.0, np.abs(system.P0).max()), t_eval=tt)
    P = sol.y.T.reshape(-1, n, n)
    var = np.array([system.c(s) @ Pk @ system.c(s) for s, Pk in zip(tt, P, strict=True)])
    return (var, P) if state else var


def _adjoint_run(system, t1, rtol, dense):
    n = system.n_states

    def rhs(s, z):
        lam = z[:n]
        W = lam @ np.asarray(system.B(s))
        return np.concatenate([-np.asarray(system.A(s)).T @ lam, [-(W**2)]])

    z1 = np.concatenate([np.asarray(system.c(t1), dtype=float), [0.0]])
    return solve_ivp(rhs, (t1, system.t0), z1, method="DOP853", rtol=rtol,
                     atol=rtol * 1e-6 * max(1.0, np.abs(z1).max()), dense_output=dense)


def adjoint_weighting_function(system: TimeVaryingSystem, t1, t2, *, rtol: float = 1e-10):
    """Weighting function W(t1, t2) for all t2 from one backward adjoint run (report section II.1).

    d lambda/dt2 = -A(t2)^T lambda, lambda(t1) = c(t1); W(t1, t2) = lambda(t2)^T B(t2).

    Parameters
    ----------
    system : TimeVaryingSystem
    t1 : float
        Observation time [s].
    t2 : array_like
        Impulse times [s] in [t0, t1].

    Returns
    -------
    ndarray
        W(t1, t2), output per unit impulse.

    See Also
    --------
    forward_weighting_function : W(t1, t2) for all t1 at one t2.
    """
    _check_system(system)
    t1 = as_scalar(t1, "t1")
    _times(t1, system, "t1")
    s = np.atleast_1d(as_array(t2, "t2", ndim=(0, 1)))
    if np.any(s < system.t0) or np.any(s > t1):
        raise ValueError(f"t2 must lie in [t0, t1] = [{system.t0}, {t1}] s")
    rtol = as_scalar(rtol, "rtol", positive=True)
    sol = _adjoint_run(system, t1, rtol, dense=True)
    lam = sol.sol(s)[: system.n_states]
    return np.array([lam[:, k] @ np.asarray(system.B(sk)) for k, sk in enumerate(s)])


def forward_weighting_function(system: TimeVaryingSystem, t2, t1, *, rtol: float = 1e-10):
    """W(t1, t2) for all t1 from one forward run: x(t2+) = B(t2), x' = A x, W = c^T x.

    See Also
    --------
    adjoint_weighting_function : W(t1, t2) for all t2 at one t1.
    """
    _check_system(system)
    t2 = as_scalar(t2, "t2", low=system.t0)
    s = np.atleast_1d(as_array(t1, "t1", ndim=(0, 1)))
    if np.any(s <= t2):
        raise ValueError(f"t1 must be later than t2 = {t2} s")
    rtol = as_scalar(rtol, "rtol", positive=True)
    sol = solve_ivp(lambda t, x: np.asarray(system.A(t)) @ x, (t2, s.max()),
                    np.asarray(system.B(t2), dtype=float), method="DOP853", rtol=rtol,
                    atol=rtol * 1e-6, dense_output=True)
    x = sol.sol(s)
    return np.array([np.asarray(system.c(tk)) @ x[:, k] for k, tk in enumerate(s)])


def variance_adjoint(system: TimeVaryingSystem, t1, *, rtol: float = 1e-10) -> float:
    """Output variance at t1 by the adjoint method (report section II.1).

    sigma^2(t1) = int_t0^t1 W(t1, t2)^2 dt2 + lambda(t0)^T P0 lambda(t0), the integral carried
    as an extra state of the single backward `solve_ivp` run of the adjoint equations.

    See Also
    --------
    variance_forward : the forward differential Lyapunov equation.
    variance_monte_carlo : the same by simulation.

    Examples
    --------
    >>> s = TimeVaryingSystem(lambda t: np.array([[-1.0]]), lambda t: np.array([1.0]),
    ...                       lambda t: np.array([1.0]), 0.0, np.zeros((1, 1)))
    >>> round(variance_adjoint(s, 5.0), 6)
    0.499977
    """
    _check_system(system)
    t1 = as_scalar(t1, "t1")
    _times(t1, system, "t1")
    rtol = as_scalar(rtol, "rtol", positive=True)
    sol = _adjoint_run(system, t1, rtol, dense=False)
    z0 = sol.y[:, -1]
    lam0 = z0[: system.n_states]
    return float(z0[-1] + lam0 @ system.P0 @ lam0)


@dataclass(frozen=True)
class MonteCarloVariance:
    """Sample variance of the output over simulated paths, with its standard error.

    ``standard_error = variance * sqrt(2 / (n - 1))`` (Gaussian output, Appendix I)."""

    times: np.ndarray
    variance: np.ndarray
    standard_error: np.ndarray
    n_paths: int


def variance_monte_carlo(system: TimeVaryingSystem, t_end, n_paths, rng=None, *,
                         dt: float = 0.1) -> MonteCarloVariance:
    """Output variance by simulating ``n_paths`` noise paths (the report's Monte Carlo baseline).

    Each step of length dt uses the transition and noise covariance of the system frozen at
    the step's midpoint (Van Loan's matrix exponential), so the discretization error is
    O(dt^2); x(t0) ~ N(0, P0).

    Parameters
    ----------
    system : TimeVaryingSystem
    t_end : float
        Last time [s].
    n_paths : int
        Number of paths (>= 3).
    rng : int or numpy.random.Generator, optional
    dt : float
        Step [s].

    Returns
    -------
    MonteCarloVariance
        At the step times t0 + dt, ..., t_end.

    See Also
    --------
    variance_adjoint, variance_forward : the same variance without sampling error.
    """
    _check_system(system)
    t_end = as_scalar(t_end, "t_end")
    _times(t_end, system, "t_end")
    n_paths = as_int(n_paths, "n_paths", low=3)
    dt = as_scalar(dt, "dt", positive=True)
    rng = as_generator(rng)
    k = max(int(np.ceil((t_end - system.t0) / dt)), 1)
    times = system.t0 + (t_end - system.t0) * np.arange(1, k + 1) / k
    h = (t_end - system.t0) / k
    n = system.n_states
    mids = times - h / 2
    M = np.zeros((k, 2 * n, 2 * n))
    for j, s in enumerate(mids):
        A, B = np.asarray(system.A(s)), np.asarray(system.B(s))
        M[j, :n, :n] = -A * h
        M[j, :n, n:] = np.outer(B, B) * h
        M[j, n:, n:] = A.T * h
    G = expm(M)
    F = np.swapaxes(G[:, n:, n:], 1, 2)
    Qd = F @ G[:, :n, n:]
    Qd = 0.5 * (Qd + np.swapaxes(Qd, 1, 2))
    lam, V = np.linalg.eigh(Qd)
    L = V * np.sqrt(np.maximum(lam, 0.0))[:, None, :]
    lam0, V0 = np.linalg.eigh(system.P0)
    x = (V0 * np.sqrt(np.maximum(lam0, 0.0))) @ rng.standard_normal((n, n_paths))
    var = np.empty(k)
    for j in range(k):
        # einsum, not @: these 5 x 5 products are too small to gain from (threaded) BLAS,
        # which on a busy machine costs more in thread hand-offs than it saves
        x = np.einsum("ij,jk->ik", F[j], x) + np.einsum("ij,jk->ik", L[j],
                                                        rng.standard_normal((n, n_paths)))
        y = np.einsum("i,ik->k", np.asarray(system.c(times[j])), x)
        var[j] = y.var(ddof=1)
    return MonteCarloVariance(times, var, var * np.sqrt(2.0 / (n_paths - 1)), n_paths)


# --------------------------------------------------------------------------------------------
# The launch vehicle and the combined system (report sections II.2, II.4, V)
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class AscentTrajectory:
    """A vertical ascent h(t) = h_end (t / t_end)^p [km], standing in for the Saturn V's.

    Parameters
    ----------
    t_end : float
        Time at which h_end is reached [s] (default 100).
    h_end : float
        Altitude at t_end [km] (default 20).
    p : float
        Exponent (default 2.5: 2 km at 40 s, 11 km at 80 s).
    scale_height : float
        Density scale height [km] of rho = 1.225 exp(-h/H) [kg/m^3].

    Examples
    --------
    >>> round(float(AscentTrajectory().altitude(80.0)), 2)
    11.45
    """

    t_end: float = 100.0
    h_end: float = 20.0
    p: float = 2.5
    scale_height: float = 8.5

    def __post_init__(self):
        for name in ("t_end", "h_end", "p", "scale_height"):
            object.__setattr__(self, name, as_scalar(getattr(self, name), name, positive=True))

    @staticmethod
    def _t(t) -> np.ndarray:
        return as_array(t, "t", nonnegative=True)          # time from lift-off [s]

    def altitude(self, t):
        """h(t) [km]."""
        return self._altitude(self._t(t))

    def climb_rate(self, t):
        """dh/dt [km/s]."""
        return self._climb_rate(self._t(t))

    def speed(self, t):
        """V(t) [m/s] (vertical flight: V = 1000 dh/dt)."""
        return 1000.0 * self._climb_rate(self._t(t))

    def dynamic_pressure(self, t):
        """Q = rho V^2 / 2 [Pa]."""
        return self._dynamic_pressure(self._t(t))

    # unchecked forms for the integrators, which call them at every step
    def _altitude(self, t):
        return self.h_end * (np.asarray(t, dtype=float) / self.t_end) ** self.p

    def _climb_rate(self, t):
        t = np.asarray(t, dtype=float)
        return self.h_end * self.p * t ** (self.p - 1) / self.t_end**self.p

    def _dynamic_pressure(self, t):
        rho = 1.225 * np.exp(-self._altitude(t) / self.scale_height)
        return 0.5 * rho * (1000.0 * self._climb_rate(t)) ** 2


@dataclass(frozen=True)
class LaunchVehicle:
    """Rigid launch vehicle in the yaw plane with attitude control (after report eq. (39)).

    With z lateral (positive with the wind), phi the attitude, beta the gimbal angle and
    alpha = phi - z'/V + v_w/V the angle of attack, N = Q S C_N_alpha:

        I phi''  = -F_s X_E beta + N l_alpha alpha
        m z''    = (F - X) phi + F_s beta + N alpha
        beta     = k_phi phi + k_rate phi' + k_accel z''
        BM       = M'_alpha alpha + M'_beta beta,  M'_alpha = N l_M, M'_beta = F_s l_Mbeta

    (The report writes alpha = phi + y'/V - v_w/V, its y measured the other way.) The numbers
    are Saturn-V-like orders of magnitude, not the report's lost Table 2.

    Attributes (SI units): mass0 [kg], mass_rate [kg/s], gyration_radius [m], thrust F [N],
    axial_force_coefficient [-] (X = Q S C_A), gimbal_force F_s [N/rad], gimbal_arm X_E [m],
    area S [m^2], normal_force_slope C_N_alpha [1/rad], cp_arm l_alpha [m] (centre of pressure
    ahead of the centre of mass: aerodynamically unstable), k_phi [-], k_rate [s],
    k_accel [rad per m/s^2] (accelerometer feedback, as in the report's control law; 0 by
    default, the loop z'' -> beta -> z'' is solved algebraically, 1 - F_s k_accel/m != 0),
    moment_arm_alpha l_M [m], moment_arm_beta l_Mbeta [m].
    """

    trajectory: AscentTrajectory = AscentTrajectory()
    mass0: float = 2.9e6
    mass_rate: float = 1.3e4
    gyration_radius: float = 30.0
    thrust: float = 3.4e7
    axial_force_coefficient: float = 0.4
    gimbal_force: float = 2.7e7
    gimbal_arm: float = 40.0
    area: float = 80.0
    normal_force_slope: float = 3.0
    cp_arm: float = 40.0
    k_phi: float = 1.0
    k_rate: float = 1.2
    k_accel: float = 0.0
    moment_arm_alpha: float = 25.0
    moment_arm_beta: float = 10.0

    _POSITIVE = ("mass0", "gyration_radius", "thrust", "gimbal_force", "gimbal_arm", "area")
    _NONNEGATIVE = ("mass_rate", "axial_force_coefficient", "normal_force_slope")

    def __post_init__(self):
        if not isinstance(self.trajectory, AscentTrajectory):
            raise TypeError(f"trajectory must be an AscentTrajectory, got "
                            f"{type(self.trajectory).__name__}")
        for f in fields(self)[1:]:
            value = as_scalar(getattr(self, f.name), f.name, positive=f.name in self._POSITIVE,
                              nonnegative=f.name in self._NONNEGATIVE)
            object.__setattr__(self, f.name, value)

    def coefficients(self, t) -> dict:
        """Time-varying coefficients at t [s]: mu_alpha, mu_beta [1/s^2], lateral
        accelerations per rad g_phi, g_beta, g_alpha [m/s^2], V [m/s], M'_alpha, M'_beta
        [MN m/rad]."""
        t = as_scalar(t, "t", nonnegative=True)
        if self.mass0 - self.mass_rate * t <= 0:
            raise ValueError(f"t must come before the mass runs out "
                             f"({self.mass0 / self.mass_rate:g} s), got {t}")
        return self._coefficients(t)

    def _coefficients(self, t) -> dict:
        """`coefficients` without the input check (the integrators call it at every step)."""
        m = self.mass0 - self.mass_rate * t
        inertia = m * self.gyration_radius**2
        Q = float(self.trajectory._dynamic_pressure(t))
        N = Q * self.area * self.normal_force_slope
        X = Q * self.area * self.axial_force_coefficient
        return {
            "mu_alpha": N * self.cp_arm / inertia,
            "mu_beta": self.gimbal_force * self.gimbal_arm / inertia,
            "g_phi": (self.thrust - X) / m, "g_beta": self.gimbal_force / m, "g_alpha": N / m,
            "V": float(1000.0 * self.trajectory._climb_rate(t)),
            "M_alpha": N * self.moment_arm_alpha / 1e6,
            "M_beta": self.gimbal_force * self.moment_arm_beta / 1e6,
        }


_OUTPUTS = ("bending_moment", "angle_of_attack", "wind", "attitude", "drift_rate")


def combined_system(vehicle: LaunchVehicle, wind: ShapingFilter, *, t0: float = 20.0,
                    output: str = "bending_moment") -> TimeVaryingSystem:
    """The combined wind-vehicle system driven by white noise (report section II.4, eq. (48)).

    States x = [v_w, x2, phi, phi', z'] (wind filter in its state form, then the vehicle).
    The filter's independent variable is changed from altitude to time with dh/dt from the
    trajectory (report eqs. (49)-(50)): d/dt = (dh/dt) d/dh, and unit white noise in altitude
    becomes white noise in time of intensity 1/(dh/dt), so the filter rows are
    x_f' = (dh/dt) A_f(h) x_f + sqrt(dh/dt) B_f(h) w(t) with w unit white noise in time.
    At t0 the wind states carry the filter covariance at h(t0); the vehicle starts at rest.

    Parameters
    ----------
    vehicle : LaunchVehicle
    wind : ShapingFilter
    t0 : float
        Start time [s] (> 0, where V > 0).
    output : {"bending_moment", "angle_of_attack", "wind", "attitude", "drift_rate"}
        The output row c(t): BM [MN m], alpha [rad], v_w [m/s], phi [rad] or z' [m/s].

    Examples
    --------
    >>> from flightlib.wind_models import truth_filter
    >>> s = combined_system(LaunchVehicle(), truth_filter())
    >>> s.n_states
    5
    """
    from ._validation import as_choice

    if not isinstance(vehicle, LaunchVehicle):
        raise TypeError(f"vehicle must be a LaunchVehicle, got {type(vehicle).__name__}")
    as_shaping_filter(wind, "wind")
    t0 = as_scalar(t0, "t0", positive=True)
    output = as_choice(output, "output", _OUTPUTS)
    traj = vehicle.trajectory

    beta0_row = (0.0, 0.0, vehicle.k_phi, vehicle.k_rate, 0.0)
    k_accel = vehicle.k_accel
    memo = {}

    def at(t):
        """A, B and c at time t, computed once per t (solve_ivp asks for A and B together).
        The rows are built from Python floats (numpy's per-call overhead on 5-element rows
        was most of the cost), element by element with the arithmetic of the row formulas."""
        t = float(t)
        if memo.get("t") != t:
            k = vehicle._coefficients(t)
            hdot = float(traj._climb_rate(t))
            Af, Bf = wind.matrices(float(traj._altitude(t)), check=False)
            V = k["V"]
            alpha = [1 / V, 0.0, 1.0, 0.0, -1 / V]         # alpha = phi - z'/V + v_w/V
            # z'' = g_phi phi + g_beta beta + g_alpha alpha with beta = beta0 + k_accel z''
            g_alpha, g_beta = k["g_alpha"], k["g_beta"]
            rest = [g_alpha * a + g_beta * b for a, b in zip(alpha, beta0_row, strict=True)]
            rest[2] += k["g_phi"]
            loop = 1.0 - g_beta * k_accel
            if abs(loop) < 1e-9:
                raise ValueError(f"k_accel = {k_accel} makes the accelerometer loop "
                                 f"singular at t = {t} s (1 - F_s k_accel/m = 0)")
            zdd = [r / loop for r in rest]
            beta_row = [b + k_accel * z for b, z in zip(beta0_row, zdd, strict=True)]
            mu_beta, mu_alpha = -k["mu_beta"], k["mu_alpha"]
            (f00, f01), (f10, f11) = Af.tolist()
            M = np.array([
                [hdot * f00, hdot * f01, 0.0, 0.0, 0.0],
                [hdot * f10, hdot * f11, 0.0, 0.0, 0.0],
                [0.0, 0.0, 0.0, 1.0, 0.0],
                [mu_beta * b + mu_alpha * a for b, a in zip(beta_row, alpha, strict=True)],
                zdd])
            root = sqrt(hdot)
            B = np.array([root * Bf[0], root * Bf[1], 0.0, 0.0, 0.0])
            if output == "bending_moment":
                m_alpha, m_beta = k["M_alpha"], k["M_beta"]
                c = np.array([m_alpha * a + m_beta * b
                              for a, b in zip(alpha, beta_row, strict=True)])
            elif output == "angle_of_attack":
                c = np.array(alpha)
            else:                                       # one state: a unit row
                c = np.eye(5)[{"wind": 0, "attitude": 2, "drift_rate": 4}[output]]
            memo.update(t=t, A=M, B=B, c=c)
        return memo

    def A(t):
        return at(t)["A"]

    def B(t):
        return at(t)["B"]

    def c(t):
        return at(t)["c"]

    h0 = float(traj._altitude(t0))
    grid = np.linspace(wind.altitudes[0], h0, max(int(np.ceil(h0 / 0.05)), 2) + 1)
    P0 = np.zeros((5, 5))
    P0[:2, :2] = filter_variance(wind, grid, state=True)[-1]
    return TimeVaryingSystem(A, B, c, t0, P0)


def mean_wind_response(vehicle: LaunchVehicle, wind: ShapingFilter, mean_wind, t, *,
                       t0: float = 20.0, output: str = "bending_moment",
                       method: str = "forward", rtol: float = 1e-10) -> np.ndarray:
    """Response of an output to a deterministic wind profile, e.g. the mean wind (report
    Appendix I: the mean of the output obeys the system driven by the mean input; section V,
    the deterministic run of Fig. 32).

    The profile v(h) is added to the filter's (zero-mean) wind state in the angle of attack,
    alpha = phi - z'/V + (v_w + v(h(t)))/V, with the vehicle at rest at t0. So the response is
    y(t1) = c_w(t1) v(t1) + int_t0^t1 lambda(t2)^T b_v(t2) v(t2) dt2, with b_v the wind
    column of the vehicle rows and c_w the output's wind entry.

    Parameters
    ----------
    vehicle : LaunchVehicle
    wind : ShapingFilter
        The filter of the random part (fixes the combined system's states).
    mean_wind : callable
        h [km] -> wind [m/s], e.g. `flightlib.wind_models.mean_wind_profile`.
    t : array_like
        Increasing output times [s], after t0.
    t0 : float
        Start time [s] (> 0).
    output : str
        As in `combined_system`.
    method : {"forward", "adjoint"}
        "forward": one forward integration of x' = A x + b_v v. "adjoint": one backward
        adjoint run per output time and the weighting integral above.
    rtol : float
        Relative tolerance of `scipy.integrate.solve_ivp`.

    Returns
    -------
    ndarray
        The output at the times (units of the output).

    See Also
    --------
    variance_adjoint : the variance about this mean, by the same adjoint runs.

    Examples
    --------
    >>> from flightlib.wind_models import mean_wind_profile, truth_filter
    >>> v, f = LaunchVehicle(), truth_filter()
    >>> fw = mean_wind_response(v, f, mean_wind_profile, [60.0])
    >>> ad = mean_wind_response(v, f, mean_wind_profile, [60.0], method="adjoint")
    >>> bool(np.isclose(fw[0], ad[0], rtol=1e-6))
    True
    """
    from ._validation import as_choice

    if not callable(mean_wind):
        raise TypeError(f"mean_wind must be a callable of altitude h [km], got "
                        f"{type(mean_wind).__name__}")
    system = combined_system(vehicle, wind, t0=t0, output=output)
    tt = _times(t, system, increasing=True)
    method = as_choice(method, "method", ("forward", "adjoint"))
    rtol = as_scalar(rtol, "rtol", positive=True)
    traj = vehicle.trajectory

    def v(s):
        h = float(traj._altitude(s))
        value = np.asarray(mean_wind(h), dtype=float)
        if value.size != 1 or not np.isfinite(value).all():
            raise ValueError(f"mean_wind must return one finite wind [m/s] per altitude, got "
                             f"{value!r} at h = {h:.3f} km")
        return float(value.reshape(()))

    def b_v(s):
        col = np.array(system.A(s)[:, 0], dtype=float)
        col[:2] = 0.0                                  # the filter rows do not see the mean
        return col

    n = system.n_states
    if method == "forward":
        sol = solve_ivp(lambda s, x: np.asarray(system.A(s)) @ x + b_v(s) * v(s),
                        (system.t0, tt[-1]), np.zeros(n), method="DOP853", rtol=rtol,
                        atol=rtol * 1e-6, t_eval=tt)
        x = sol.y
        return np.array([system.c(s) @ x[:, k] + system.c(s)[0] * v(s)
                         for k, s in enumerate(tt)])
    out = []
    for t1 in tt:
        def rhs(s, z):
            lam = z[:n]
            return np.concatenate([-np.asarray(system.A(s)).T @ lam, [-(lam @ b_v(s)) * v(s)]])

        z1 = np.concatenate([np.asarray(system.c(t1), dtype=float), [0.0]])
        sol = solve_ivp(rhs, (t1, system.t0), z1, method="DOP853", rtol=rtol,
                        atol=rtol * 1e-6 * max(1.0, np.abs(z1).max()))
        out.append(sol.y[-1, -1] + system.c(t1)[0] * v(t1))
    return np.array(out)


# --------------------------------------------------------------------------------------------
# Appendix IV: optimal weighting function
# --------------------------------------------------------------------------------------------

def optimal_weighting_function(autocorrelation, cross_correlation, dt) -> np.ndarray:
    """Discrete Wiener-Hopf solution of the report's Appendix IV.

    The weighting h(tau) on [0, T] minimizing <e^2> satisfies
    gamma_id(r) = int_0^T h(tau) Gamma_ii(r - tau) dtau for 0 <= r <= T; on a grid of step dt
    this is a symmetric Toeplitz system solved by `scipy.linalg.solve_toeplitz`. For white
    input, Gamma_ii = (A/2) delta, it reduces to h(r) = (2/A) gamma_id(r).

    Parameters
    ----------
    autocorrelation : array_like
        Gamma_ii at lags 0, dt, 2 dt, ... (same length as ``cross_correlation``). A white
        input of intensity A/2 is [A/(2 dt), 0, 0, ...].
    cross_correlation : array_like
        gamma_id(r) at the same lags.
    dt : float
        Lag step.

    Returns
    -------
    ndarray
        h at the lags.

    Examples
    --------
    >>> optimal_weighting_function([2.0 / 0.1, 0, 0], [1.0, 0.5, 0.25], 0.1).round(6).tolist()
    [0.5, 0.25, 0.125]
    """
    r = as_array(autocorrelation, "autocorrelation", ndim=1)
    g = as_array(cross_correlation, "cross_correlation", ndim=1)
    if r.shape != g.shape:
        raise ValueError(f"autocorrelation and cross_correlation must have the same length, "
                         f"got {r.size} and {g.size}")
    dt = as_scalar(dt, "dt", positive=True)
    return solve_toeplitz(r * dt, g)
