r"""Aircraft longitudinal and lateral modes: state equations, quartic, modes, sensitivity.

McLean, *Automatic Flight Control Systems* (1990), end of ch. 2 and sections 3.1-3.2, with
the modal measures of Etkin, *Dynamics of Atmospheric Flight* (1972), section 3.3.

State and control ordering (McLean (2.112)-(2.113), (3.1)-(3.4)):

============  ==================================  ==========================
motion        state x                             control u
============  ==================================  ==========================
longitudinal  [u, w, q, theta]  [m/s, m/s, rad/s, rad]   [delta_E, delta_th]
lateral       [beta, p, r, phi] [rad, rad/s, rad/s, rad] [delta_A, delta_R]
============  ==================================  ==========================

McLean writes x' = A x + B u (Etkin writes y' = A y + C x for the same thing). The
stability derivatives are McLean's *dimensional* ones, already divided by the mass or
the moment of inertia (e.g. X_u = (dX/du)/m [1/s], M_w = (dM/dw)/I_y [1/(m s)]); the
lateral rotary ones are the inertia-coupled "primed" derivatives L', N'.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from ._validation import as_array, as_choice, as_int, as_scalar, as_square_matrix, as_uniform_grid

__all__ = [
    "G",
    "LONGITUDINAL_STATES",
    "LATERAL_STATES",
    "LongitudinalDerivatives",
    "LateralDerivatives",
    "longitudinal_matrix",
    "longitudinal_input_matrix",
    "lateral_matrix",
    "lateral_input_matrix",
    "state_matrix",
    "stability_quartic",
    "quasi_static_phugoid",
    "longitudinal_quartic",
    "damping_and_frequency",
    "quadratic_roots",
    "Mode",
    "classify_longitudinal_modes",
    "classify_lateral_modes",
    "ModeShape",
    "mode_shape",
    "short_period_approximation",
    "phugoid_approximation",
    "lanchester_phugoid",
    "roll_subsidence_approximation",
    "dutch_roll_approximation",
    "free_response",
    "state_space",
    "transfer_function",
]

#: Gravitational acceleration used by McLean's examples [m/s^2].
G = 9.81
LONGITUDINAL_STATES = ("u", "w", "q", "theta")
LONGITUDINAL_INPUTS = ("delta_E", "delta_th")
LATERAL_STATES = ("beta", "p", "r", "phi")
LATERAL_INPUTS = ("delta_A", "delta_R")


# --------------------------------------------------------------------------------------
# Derivative sets and the state equations (McLean (3.1)-(3.4))
# --------------------------------------------------------------------------------------
class _Derivatives:
    """Validation and ``replace`` shared by the two derivative sets."""

    _positive: tuple[str, ...] = ()
    _nonnegative: tuple[str, ...] = ()

    def __post_init__(self):
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            x = as_scalar(value, f.name, positive=f.name in self._positive,
                          nonnegative=f.name in self._nonnegative)
            object.__setattr__(self, f.name, x)

    @classmethod
    def names(cls) -> tuple[str, ...]:
        """The derivative (field) names, in declaration order."""
        return tuple(f.name for f in dataclasses.fields(cls))

    def replace(self, **changes):
        """A copy with some derivatives changed; an unknown name is a ``ValueError``."""
        for key in changes:
            as_choice(key, "derivative name", self.names())
        return dataclasses.replace(self, **changes)


@dataclass(frozen=True)
class LongitudinalDerivatives(_Derivatives):
    """McLean's longitudinal dimensional stability derivatives (per unit mass or inertia).

    Parameters
    ----------
    X_u, X_w : float
        Axial force derivatives / m [1/s].
    Z_u, Z_w : float
        Normal force derivatives / m [1/s] (Z_w already divided by m - Z_wdot if Etkin's
        Z_wdot is kept; see `flightlib.aircraft`).
    M_u, M_w : float
        Pitching moment derivatives / I_y [1/(m s)].
    M_q : float
        Pitch damping / I_y [1/s].
    U0 : float
        Trim speed [m/s] (zero for hover).
    M_wdot : float
        Downwash-lag derivative / I_y [1/m]; folded in as McLean's M-tilde terms.
    Z_q : float
        Normal force per unit pitch rate / m [m/(s rad)], added to U0 in row 2 (McLean drops it).
    g : float
        Gravity [m/s^2].
    X_dE, Z_dE, M_dE, X_dth, Z_dth, M_dth : float
        Control derivatives per rad of elevator and per unit of throttle (McLean (3.2)).
    """

    X_u: float
    X_w: float
    Z_u: float
    Z_w: float
    M_u: float
    M_w: float
    M_q: float
    U0: float
    M_wdot: float = 0.0
    Z_q: float = 0.0
    g: float = G
    X_dE: float = 0.0
    Z_dE: float = 0.0
    M_dE: float = 0.0
    X_dth: float = 0.0
    Z_dth: float = 0.0
    M_dth: float = 0.0

    _nonnegative = ("U0",)
    _positive = ("g",)

    @property
    def M_tilde(self) -> tuple[float, float, float]:
        """McLean's (M~_u, M~_w, M~_q) with the M_wdot terms folded in [1/(m s), 1/(m s), 1/s]."""
        Uq = self.U0 + self.Z_q
        return (self.M_u + self.M_wdot * self.Z_u, self.M_w + self.M_wdot * self.Z_w,
                self.M_q + self.M_wdot * Uq)


@dataclass(frozen=True)
class LateralDerivatives(_Derivatives):
    """McLean's lateral dimensional derivatives, rotary ones primed (inertia-coupled).

    Parameters
    ----------
    Y_v : float
        Side force per side velocity / m [1/s] (the beta row of (3.3)).
    L_beta, N_beta : float
        L'_beta, N'_beta [1/s^2].
    L_p, L_r, N_p, N_r : float
        L'_p, L'_r, N'_p, N'_r [1/s].
    U0 : float
        Trim speed [m/s] (must be positive: beta = v/U0).
    Y_p, Y_r : float
        Side force per roll and yaw rate / m [m/(s rad)]; McLean drops them (default 0).
    g : float
        Gravity [m/s^2].
    Ystar_dA, Ystar_dR : float
        McLean's Y*_delta = Y_delta/(m U0) [1/s per rad].
    L_dA, L_dR, N_dA, N_dR : float
        L'_delta, N'_delta [1/s^2 per rad].
    """

    Y_v: float
    L_beta: float
    L_p: float
    L_r: float
    N_beta: float
    N_p: float
    N_r: float
    U0: float
    Y_p: float = 0.0
    Y_r: float = 0.0
    g: float = G
    Ystar_dA: float = 0.0
    Ystar_dR: float = 0.0
    L_dA: float = 0.0
    L_dR: float = 0.0
    N_dA: float = 0.0
    N_dR: float = 0.0

    _positive = ("U0", "g")


def _need(d, cls, name="derivatives"):
    if not isinstance(d, cls):
        raise TypeError(f"{name} must be a {cls.__name__}, got {type(d).__name__}")
    return d


def longitudinal_matrix(derivatives: LongitudinalDerivatives) -> np.ndarray:
    r"""McLean's longitudinal state matrix A, eq. (3.1), for x = [u, w, q, theta].

    .. math::
        A = \begin{bmatrix} X_u & X_w & 0 & -g\\ Z_u & Z_w & U_0 + Z_q & 0\\
        \tilde M_u & \tilde M_w & \tilde M_q & 0\\ 0 & 0 & 1 & 0\end{bmatrix},\quad
        \tilde M_u = M_u + M_{\dot w} Z_u,\ \tilde M_w = M_w + M_{\dot w} Z_w,\
        \tilde M_q = M_q + M_{\dot w}(U_0 + Z_q)

    Parameters
    ----------
    derivatives : LongitudinalDerivatives

    Returns
    -------
    ndarray, shape (4, 4)

    Examples
    --------
    >>> d = LongitudinalDerivatives(X_u=-0.02, X_w=0.05, Z_u=-0.2, Z_w=-0.5, M_u=0.0,
    ...                             M_w=-0.01, M_q=-2.0, U0=100.0)
    >>> longitudinal_matrix(d)[1, 2]
    np.float64(100.0)
    """
    d = _need(derivatives, LongitudinalDerivatives)
    Mu, Mw, Mq = d.M_tilde
    return np.array([[d.X_u, d.X_w, 0.0, -d.g],
                     [d.Z_u, d.Z_w, d.U0 + d.Z_q, 0.0],
                     [Mu, Mw, Mq, 0.0],
                     [0.0, 0.0, 1.0, 0.0]])


def longitudinal_input_matrix(derivatives: LongitudinalDerivatives) -> np.ndarray:
    """McLean's longitudinal driving matrix B, eq. (3.2), for u = [delta_E, delta_th].

    The moment row carries M~_delta = M_delta + M_wdot Z_delta (the same fold as (3.1)).

    Examples
    --------
    >>> d = LongitudinalDerivatives(0, 0, 0, -0.5, 0, -0.01, -2.0, 100.0, Z_dE=-10.0,
    ...                             M_dE=-5.0)
    >>> longitudinal_input_matrix(d)[:, 0].tolist()
    [0.0, -10.0, -5.0, 0.0]
    """
    d = _need(derivatives, LongitudinalDerivatives)
    return np.array([[d.X_dE, d.X_dth],
                     [d.Z_dE, d.Z_dth],
                     [d.M_dE + d.M_wdot * d.Z_dE, d.M_dth + d.M_wdot * d.Z_dth],
                     [0.0, 0.0]])


def lateral_matrix(derivatives: LateralDerivatives) -> np.ndarray:
    r"""McLean's lateral state matrix A, eq. (3.3), for x = [beta, p, r, phi].

    .. math::
        A = \begin{bmatrix} Y_v & Y_p/U_0 & Y_r/U_0 - 1 & g/U_0\\
        L'_\beta & L'_p & L'_r & 0\\ N'_\beta & N'_p & N'_r & 0\\ 0 & 1 & 0 & 0\end{bmatrix}

    (McLean's (3.3) has Y_p = Y_r = 0.)

    Examples
    --------
    >>> d = LateralDerivatives(-0.1, -5.0, -1.0, 0.3, 1.0, -0.05, -0.2, U0=100.0)
    >>> lateral_matrix(d)[0].tolist()
    [-0.1, 0.0, -1.0, 0.0981]
    """
    d = _need(derivatives, LateralDerivatives)
    return np.array([[d.Y_v, d.Y_p / d.U0, d.Y_r / d.U0 - 1.0, d.g / d.U0],
                     [d.L_beta, d.L_p, d.L_r, 0.0],
                     [d.N_beta, d.N_p, d.N_r, 0.0],
                     [0.0, 1.0, 0.0, 0.0]])


def lateral_input_matrix(derivatives: LateralDerivatives) -> np.ndarray:
    """McLean's lateral driving matrix B, eq. (3.4), for u = [delta_A, delta_R].

    Examples
    --------
    >>> d = LateralDerivatives(-0.1, -5.0, -1.0, 0.3, 1.0, -0.05, -0.2, U0=100.0, L_dA=2.0)
    >>> lateral_input_matrix(d)[1].tolist()
    [2.0, 0.0]
    """
    d = _need(derivatives, LateralDerivatives)
    return np.array([[d.Ystar_dA, d.Ystar_dR], [d.L_dA, d.L_dR], [d.N_dA, d.N_dR], [0.0, 0.0]])


def _need_set(d):
    if not isinstance(d, (LongitudinalDerivatives, LateralDerivatives)):
        raise TypeError("derivatives must be a LongitudinalDerivatives or LateralDerivatives, "
                        f"got {type(d).__name__}")
    return d


def state_matrix(derivatives) -> np.ndarray:
    """The state matrix A of either derivative set: (3.1) for longitudinal, (3.3) for lateral.

    Parameters
    ----------
    derivatives : LongitudinalDerivatives or LateralDerivatives

    Returns
    -------
    ndarray, shape (4, 4)

    See Also
    --------
    longitudinal_matrix, lateral_matrix : the two cases.

    Examples
    --------
    >>> d = LateralDerivatives(-0.1, -5.0, -1.0, 0.3, 1.0, -0.05, -0.2, U0=100.0)
    >>> bool(np.array_equal(state_matrix(d), lateral_matrix(d)))
    True
    """
    d = _need_set(derivatives)
    if isinstance(d, LongitudinalDerivatives):
        return longitudinal_matrix(d)
    return lateral_matrix(d)


# --------------------------------------------------------------------------------------
# Stability quartic and quadratic factors (McLean (3.5)-(3.7), (3.11)-(3.12))
# --------------------------------------------------------------------------------------
def stability_quartic(A) -> np.ndarray:
    """Coefficients [1, a1, a2, a3, a4] of |lambda I - A| = 0, McLean (3.5)-(3.6).

    Examples
    --------
    >>> stability_quartic(np.diag([-1.0, -2.0, -3.0, -4.0])).tolist()
    [1.0, 10.0, 35.0, 50.0, 24.0]
    """
    A = as_square_matrix(A, "A")
    return np.real(np.poly(A))


def longitudinal_quartic(derivatives: LongitudinalDerivatives) -> np.ndarray:
    r"""The longitudinal quartic's coefficients (3.6) in closed form from the derivatives.

    With U = U0 + Z_q and McLean's M~ terms,

    * a1 = -(X_u + Z_w + M~_q)
    * a2 = M~_q X_u + M~_q Z_w - M~_w U + X_u Z_w - X_w Z_u
    * a3 = -M~_q X_u Z_w + M~_q X_w Z_u - M~_u U X_w + g M~_u + M~_w U X_u
    * a4 = g (M~_w Z_u - M~_u Z_w) = det A

    Returns
    -------
    ndarray, shape (5,)
        [1, a1, a2, a3, a4].

    Examples
    --------
    >>> d = LongitudinalDerivatives(-0.02, 0.05, -0.2, -0.5, 0.002, -0.01, -2.0, 100.0)
    >>> bool(np.allclose(longitudinal_quartic(d), stability_quartic(longitudinal_matrix(d))))
    True
    """
    d = _need(derivatives, LongitudinalDerivatives)
    Mu, Mw, Mq = d.M_tilde
    U, g, Xu, Xw, Zu, Zw = d.U0 + d.Z_q, d.g, d.X_u, d.X_w, d.Z_u, d.Z_w
    a1 = -(Xu + Zw + Mq)
    a2 = Mq * Xu + Mq * Zw - Mw * U + Xu * Zw - Xw * Zu
    a3 = -Mq * Xu * Zw + Mq * Xw * Zu - Mu * U * Xw + g * Mu + Mw * U * Xu
    a4 = g * (Mw * Zu - Mu * Zw)
    return np.array([1.0, a1, a2, a3, a4])


def damping_and_frequency(eigenvalues) -> tuple[np.ndarray, np.ndarray]:
    """Damping ratio and natural frequency of roots, inverting McLean (3.12).

    zeta = -Re(lambda)/|lambda|, omega_n = |lambda| (Etkin (3.3,29): omega_n = (n^2+omega^2)^1/2,
    zeta = -n/omega_n). For a real root this gives zeta = +1 or -1, as ``control.damp`` does.

    Returns
    -------
    zeta : ndarray [-]
    omega_n : ndarray [rad/s]

    Examples
    --------
    >>> z, w = damping_and_frequency(-0.373 + 0.889j)
    >>> round(float(z), 3), round(float(w), 3)
    (0.387, 0.964)
    """
    lam = as_array(eigenvalues, "eigenvalues", complex_ok=True).astype(complex)
    omega_n = np.abs(lam)
    if np.any(omega_n == 0):
        raise ValueError("eigenvalues must be nonzero to have a damping ratio, got a zero root")
    return -lam.real / omega_n, omega_n


def quadratic_roots(zeta, omega_n) -> np.ndarray:
    """Roots of lambda^2 + 2 zeta omega_n lambda + omega_n^2 = 0, McLean (3.11)-(3.12).

    Returns
    -------
    ndarray, shape (2,) complex
        [-zeta w + j w sqrt(1-zeta^2), -zeta w - j w sqrt(1-zeta^2)] (real roots if |zeta| >= 1).

    Examples
    --------
    >>> quadratic_roots(0.0, 2.0).imag.tolist()
    [2.0, -2.0]
    """
    z = as_scalar(zeta, "zeta")
    w = as_scalar(omega_n, "omega_n", positive=True)
    root = np.sqrt(complex(z * z - 1.0))
    return np.array([-z * w + w * root, -z * w - w * root]) if abs(z) >= 1 else \
        np.array([complex(-z * w, w * np.sqrt(1 - z * z)),
                  complex(-z * w, -w * np.sqrt(1 - z * z))])


# --------------------------------------------------------------------------------------
# Modes and their measures (Etkin (3.3,25)-(3.3,29); McLean 3.2)
# --------------------------------------------------------------------------------------
LN2 = float(np.log(2.0))   # a Python float, so the modes' times print as numbers


@dataclass(frozen=True)
class Mode:
    """One natural mode: a real root or a complex pair, with Etkin's measures (3.3,29).

    Attributes
    ----------
    name : str
    eigenvalues : tuple of complex
        One real root, or the pair with the positive imaginary part first [1/s].
    damping_ratio, natural_frequency, damped_frequency, period : float or None
        zeta [-], omega_n [rad/s], omega [rad/s], T = 2 pi/omega [s]; None for a real root.
    time_to_half, time_to_double : float or None
        ln 2/|n| [s] (Etkin (3.3,25), (3.3,29a)); the one that applies, the other None.
    cycles_to_half_or_double : float or None
        N = (ln 2/2 pi) omega/|n| (3.3,29b); oscillatory modes only.
    log_decrement : float or None
        delta = -2 pi n/omega (3.3,29c); oscillatory modes only.
    time_constant : float or None
        -1/lambda [s] for a real root.
    """

    name: str
    eigenvalues: tuple
    damping_ratio: float | None
    natural_frequency: float | None
    damped_frequency: float | None
    period: float | None
    time_to_half: float | None
    time_to_double: float | None
    cycles_to_half_or_double: float | None
    log_decrement: float | None
    time_constant: float | None

    @property
    def oscillatory(self) -> bool:
        return len(self.eigenvalues) == 2

    @property
    def stable(self) -> bool:
        return self.eigenvalues[0].real < 0

    @classmethod
    def from_eigenvalue(cls, name: str, eigenvalue) -> Mode:
        """The mode of one real root or of the pair lambda, conj(lambda) (pass either member).

        Examples
        --------
        >>> m = Mode.from_eigenvalue("phugoid", -0.0033 - 0.0672j)
        >>> round(m.period, 1), round(m.time_to_half)
        (93.5, 210)
        """
        if not isinstance(name, str):
            raise TypeError(f"name must be a str, got {type(name).__name__} {name!r:.60}")
        lam = complex(as_array(eigenvalue, "eigenvalue", ndim=0, complex_ok=True))
        n, w = lam.real, abs(lam.imag)
        half = LN2 / -n if n < 0 else None
        double = LN2 / n if n > 0 else None
        if w == 0.0:
            return cls(name, (complex(n, 0.0),), None, None, None, None, half, double, None,
                       None, (-1.0 / n) if n != 0 else None)
        zeta, omega_n = (float(v[0]) for v in damping_and_frequency([lam]))
        cycles = LN2 / (2 * np.pi) * w / abs(n) if n != 0 else None
        return cls(name, (complex(n, w), complex(n, -w)), zeta, omega_n, w, 2 * np.pi / w,
                   half, double, cycles, -2 * np.pi * n / w, None)


def _eig(A):
    A = as_square_matrix(A, "A")
    if A.shape != (4, 4):
        raise ValueError(f"A must be a 4 x 4 state matrix, got shape {A.shape}")
    lam, vec = np.linalg.eig(A)
    return lam, vec


def _groups(lam, rtol=1e-9):
    """Split eigenvalues into complex pairs (upper member) and real roots, ordered by |lambda|."""
    scale = max(1.0, float(np.max(np.abs(lam))))
    items = []
    for i, x in enumerate(lam):
        if abs(x.imag) <= rtol * scale:
            items.append((abs(x), complex(x.real, 0.0), i, 1))
        elif x.imag > 0:
            items.append((abs(x), x, i, 2))
    items.sort(key=lambda t: t[0])
    return items


def classify_longitudinal_modes(A) -> tuple[Mode, ...]:
    """Name the four longitudinal roots of A (McLean 3.2.1-3.2.3), slowest first.

    The roots are ordered by |lambda| and given positions 0-3 (a pair fills two). Then

    * a pair at 2-3 is the **short period**, at 0-1 the **phugoid**, and at 1-2 (between a
      slow and a fast real root) the **third oscillatory** mode of McLean 3.2.3;
    * a real root at 0-1 while the pair (if any) is at 2-3 belongs to the phugoid family:
      **tuck** if divergent (McLean 3.2.2), **aperiodic phugoid** if convergent;
    * a real root at 2-3 is an **aperiodic short period** (or a **pitch divergence** if > 0);
    * with a third oscillatory pair, the real roots are the **slow aperiodic** mode (the
      phugoid's remnant; **slow divergence** if > 0) and the **fast real** mode (**fast
      divergence** if > 0).

    Returns
    -------
    tuple of Mode

    Examples
    --------
    >>> A = [[-0.02, 0.05, 0, -9.81], [-0.2, -0.5, 100, 0], [0.002, -0.05, -2, 0], [0, 0, 1, 0]]
    >>> [m.name for m in classify_longitudinal_modes(A)]
    ['phugoid', 'short period']
    """
    lam, _ = _eig(A)
    items = _groups(lam)
    pos, placed = 0, []
    for _, x, _, width in items:
        placed.append((pos, x, width))
        pos += width
    pair_at = {p for p, _, w in placed if w == 2}
    third = 1 in pair_at
    modes = []
    for p, x, width in placed:
        if width == 2:
            name = {2: "short period", 0: "phugoid", 1: "third oscillatory"}[p]
        elif third:
            slow = p == 0
            name = ("slow " if slow else "fast ") + ("divergence" if x.real > 0 else
                                                     ("aperiodic" if slow else "real"))
        elif p <= 1:
            name = "tuck" if x.real > 0 else "aperiodic phugoid"
        else:
            name = "pitch divergence" if x.real > 0 else "aperiodic short period"
        modes.append(Mode.from_eigenvalue(name, x))
    return tuple(modes)


def classify_lateral_modes(A) -> tuple[Mode, ...]:
    """Name the four lateral roots of A: spiral, roll subsidence and Dutch roll, slowest first.

    With one complex pair, that pair is the **Dutch roll**, the faster real root the **roll
    subsidence** and the slower the **spiral**. With four real roots the fastest is the roll
    subsidence, the slowest the spiral and the middle two an **aperiodic Dutch roll**. With two
    pairs, the pair whose eigenvector has the larger |phi|/|beta| is the coupled **roll-spiral**
    oscillation and the other the Dutch roll.

    Examples
    --------
    >>> A = [[-0.1, 0, -1, 0.098], [-5, -1, 0.3, 0], [1, -0.05, -0.2, 0], [0, 1, 0, 0]]
    >>> [m.name for m in classify_lateral_modes(A)]
    ['spiral', 'Dutch roll', 'roll subsidence']
    """
    lam, vec = _eig(A)
    items = _groups(lam)
    pairs = [t for t in items if t[3] == 2]
    reals = [t for t in items if t[3] == 1]
    names = {}
    if len(pairs) == 1:
        names[pairs[0][2]] = "Dutch roll"
        names[reals[0][2]], names[reals[1][2]] = "spiral", "roll subsidence"
    elif len(pairs) == 0:
        names[reals[0][2]], names[reals[3][2]] = "spiral", "roll subsidence"
        names[reals[1][2]] = names[reals[2][2]] = "aperiodic Dutch roll"
    else:
        ratio = [abs(vec[3, t[2]]) / max(abs(vec[0, t[2]]), 1e-300) for t in pairs]
        k = int(np.argmax(ratio))
        names[pairs[k][2]], names[pairs[1 - k][2]] = "roll-spiral", "Dutch roll"
    return tuple(Mode.from_eigenvalue(names[i], x) for _, x, i, _ in items)


# --------------------------------------------------------------------------------------
# Mode shapes (Etkin (3.3,14)-(3.3,30))
# --------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ModeShape:
    """An eigenvector normalised so that one chosen state is 1 (a phasor diagram's data).

    Attributes
    ----------
    eigenvalue : complex
    states : tuple of str
    vector : ndarray (complex)
        The normalised eigenvector (after ``scale``).
    magnitude : ndarray
        |vector|, relative to the reference state.
    phase_deg : ndarray
        arg(vector) [deg], relative to the reference state.
    """

    eigenvalue: complex
    states: tuple
    vector: np.ndarray
    magnitude: np.ndarray
    phase_deg: np.ndarray


def mode_shape(A, eigenvalue, *, normalise_to=3, states=None, scale=None) -> ModeShape:
    """The mode shape of the eigenvalue of A nearest to ``eigenvalue``.

    Parameters
    ----------
    A : array_like, shape (n, n)
    eigenvalue : complex
        Which mode [1/s]; the nearest eigenvalue of A is used.
    normalise_to : int or str
        Index or name of the reference state (default 3: theta or phi).
    states : sequence of str, optional
        State names (default: the longitudinal or lateral names for n = 4).
    scale : array_like, optional
        n positive values; divide each state by this before normalising (e.g. [U0, U0, 1, 1]
        to show u/U0 and alpha = w/U0 beside q and theta, as Etkin does).

    Examples
    --------
    >>> ms = mode_shape(np.diag([-1.0, -2.0]), -2.0, normalise_to=1, states=("a", "b"))
    >>> ms.magnitude.tolist()
    [0.0, 1.0]
    """
    A = as_square_matrix(A, "A")
    n = A.shape[0]
    names = tuple(states) if states is not None else (LONGITUDINAL_STATES if n == 4 else
                                                        tuple(f"x{i}" for i in range(n)))
    if len(names) != n:
        raise ValueError(f"states must name {n} states, got {len(names)}")
    if isinstance(normalise_to, str):
        ref = names.index(as_choice(normalise_to, "normalise_to", names))
    else:
        ref = as_int(normalise_to, "normalise_to", low=0, high=n - 1)
    target = complex(as_array(eigenvalue, "eigenvalue", ndim=0, complex_ok=True))
    lam, vec = np.linalg.eig(A)
    i = int(np.argmin(np.abs(lam - target)))
    v = vec[:, i].astype(complex)
    if scale is not None:
        s = as_array(scale, "scale", ndim=1, positive=True)
        if s.size != n:
            raise ValueError(f"scale must hold {n} positive values, got {s.size}")
        v = v / s
    if abs(v[ref]) < 1e-12 * np.max(np.abs(v)):
        raise ValueError(f"normalise_to: state {names[ref]!r} does not take part in this mode")
    v = v / v[ref]
    return ModeShape(complex(lam[i]), names, v, np.abs(v), np.degrees(np.angle(v)))


# --------------------------------------------------------------------------------------
# Approximations
# --------------------------------------------------------------------------------------
def short_period_approximation(derivatives: LongitudinalDerivatives) -> tuple[float, float]:
    """(zeta, omega_n) of the short-period approximation (w and q only, u = 0).

    lambda^2 - (Z_w + M~_q) lambda + (Z_w M~_q - U M~_w) = 0 with U = U0 + Z_q; the
    standard two-degree-of-freedom approximation (McLean's own section on approximations is
    not in the excerpt).

    Examples
    --------
    >>> d = LongitudinalDerivatives(0, 0, 0, -1.0, 0, -0.01, -1.0, 100.0)
    >>> short_period_approximation(d)
    (0.7071067811865475, 1.4142135623730951)
    """
    d = _need(derivatives, LongitudinalDerivatives)
    _, Mw, Mq = d.M_tilde
    c1 = -(d.Z_w + Mq)
    c0 = d.Z_w * Mq - (d.U0 + d.Z_q) * Mw
    if c0 <= 0:
        raise ValueError(f"derivatives give a statically unstable short period (stiffness {c0:g})")
    w = np.sqrt(c0)
    return float(c1 / (2 * w)), float(w)


def phugoid_approximation(derivatives: LongitudinalDerivatives) -> tuple[float, float]:
    """(zeta, omega_n) of the two-degree (u, theta) phugoid approximation with alpha = const.

    omega_n^2 = -g Z_u/U0 and 2 zeta omega_n = -X_u.

    Examples
    --------
    >>> d = LongitudinalDerivatives(-0.01, 0, -0.2, -1.0, 0, -0.01, -1.0, 100.0, g=10.0)
    >>> tuple(round(v, 4) for v in phugoid_approximation(d))
    (0.0354, 0.1414)
    """
    d = _need(derivatives, LongitudinalDerivatives)
    if d.U0 <= 0 or -d.g * d.Z_u / d.U0 <= 0:
        raise ValueError("derivatives need U0 > 0 and Z_u < 0 for a phugoid approximation")
    w = np.sqrt(-d.g * d.Z_u / d.U0)
    return float(-d.X_u / (2 * w)), float(w)


def quasi_static_phugoid(A, g: float = G) -> tuple[float, dict, float]:
    """The phugoid with w and q quasi-static, from McLean's longitudinal matrix A (3.8).

    With the w, q pair's stiffness omega_sp^2 = Z_w M~_q - U M~_w (U = U0 + Z_q, the (2,3)
    element), omega_ph^2 = g (Z_u M~_w - M~_u Z_w) / omega_sp^2 = a4 / omega_sp^2. For
    M~_u = 0 the damping is 2 zeta omega_ph = -X_u + M~_q X_w Z_u / omega_sp^2
    - a1 omega_ph^2 / omega_sp^2 (the drag through X_w of the angle of attack the speed changes
    induce, and the short period's finite lag); with M~_u != 0 those parts do not hold.

    Returns
    -------
    omega_ph : float
        Natural frequency [rad/s].
    damping_parts : dict
        The three parts of 2 zeta omega_ph, for M~_u = 0 only: ``"-X_u"``,
        ``"drag through X_w"``, ``"short-period lag"`` [1/s].
    stiffness : float
        omega_sp^2 of the w, q pair [1/s^2].

    Examples
    --------
    >>> A = [[-0.01, 0.0, 0.0, -10.0], [-0.2, -1.0, 100.0, 0.0],
    ...      [0.0, -0.01, -1.0, 0.0], [0.0, 0.0, 1.0, 0.0]]
    >>> round(quasi_static_phugoid(A, g=10.0)[0], 4)   # sqrt(10 * 0.002 / 2)
    0.1
    """
    A = as_square_matrix(A, "A")
    if A.shape != (4, 4):
        raise ValueError(f"A must be the 4x4 longitudinal matrix (u, w, q, theta), got "
                         f"{A.shape}")
    g = as_scalar(g, "g", positive=True)
    Xu, Xw, Zu, Zw, U = A[0, 0], A[0, 1], A[1, 0], A[1, 1], A[1, 2]
    Mu, Mw, Mq = A[2, 0], A[2, 1], A[2, 2]
    stiff = Zw * Mq - U * Mw
    square = g * (Zu * Mw - Mu * Zw) / stiff if stiff > 0 else -1.0
    if square <= 0:
        raise ValueError("A has no quasi-static phugoid: the w, q pair must be statically "
                         "stable and a4 / omega_sp^2 positive")
    omega = float(np.sqrt(square))
    a1 = stability_quartic(A)[1]
    parts = {"-X_u": float(-Xu), "drag through X_w": float(Mq * Xw * Zu / stiff),
             "short-period lag": float(-a1 * omega**2 / stiff)}
    return omega, parts, float(stiff)


def lanchester_phugoid(U0: float, g: float = G) -> tuple[float, float]:
    """Lanchester's phugoid: omega_n = sqrt(2) g/U0, zeta = 0 (no drag); returns (zeta, omega_n).

    Examples
    --------
    >>> lanchester_phugoid(100.0, 10.0)
    (0.0, 0.1414213562373095)
    """
    U0 = as_scalar(U0, "U0", positive=True)
    g = as_scalar(g, "g", positive=True)
    return 0.0, float(np.sqrt(2.0) * g / U0)


def roll_subsidence_approximation(derivatives: LateralDerivatives) -> float:
    """Root of the single-degree roll approximation, lambda = L'_p [1/s].

    Examples
    --------
    >>> roll_subsidence_approximation(LateralDerivatives(-0.1, -5, -1.5, 0.3, 1, 0, -0.2, 100.0))
    -1.5
    """
    return float(_need(derivatives, LateralDerivatives).L_p)


def dutch_roll_approximation(derivatives: LateralDerivatives) -> tuple[float, float]:
    """(zeta, omega_n) of the two-degree (beta, r) Dutch-roll approximation (no roll).

    lambda^2 - (Y_v + N'_r) lambda + (N'_beta + Y_v N'_r) = 0 (with Y_r = 0).

    Examples
    --------
    >>> z, w = dutch_roll_approximation(LateralDerivatives(-0.1, -5, -1, 0.3, 1.0, 0, -0.1, 100.0))
    >>> round(z, 4), round(w, 4)
    (0.0995, 1.005)
    """
    d = _need(derivatives, LateralDerivatives)
    c1 = -(d.Y_v + d.N_r)
    c0 = d.N_beta * (1 - d.Y_r / d.U0) + d.Y_v * d.N_r
    if c0 <= 0:
        raise ValueError(f"derivatives give a directionally unstable Dutch roll (stiffness {c0:g})")
    w = np.sqrt(c0)
    return float(c1 / (2 * w)), float(w)


# --------------------------------------------------------------------------------------
# Responses and transfer functions
# --------------------------------------------------------------------------------------
def free_response(A, x0, t) -> np.ndarray:
    """The autonomous response x(t) = e^{A t} x(0), Etkin (3.3,13), on a uniform grid.

    Parameters
    ----------
    A : array_like, shape (n, n)
    x0 : array_like, shape (n,)
    t : array_like, uniform grid [s] starting anywhere (x0 is the state at t[0])

    Returns
    -------
    ndarray, shape (n, len(t))

    See Also
    --------
    flightlib.linear_systems.autonomous_solution : the same motion on any time grid, by
        Etkin's three routes (sum of modes, expm, eigenbasis).

    Examples
    --------
    >>> x = free_response([[-1.0]], [1.0], np.linspace(0, 1, 3))
    >>> bool(np.allclose(x[0], np.exp(-np.linspace(0, 1, 3))))
    True
    """
    A = as_square_matrix(A, "A")
    x = as_array(x0, "x0", ndim=1)
    if x.size != A.shape[0]:
        raise ValueError(f"x0 must have {A.shape[0]} elements, got {x.size}")
    t = as_uniform_grid(t, "t")
    lam, V = np.linalg.eig(A)
    if np.linalg.cond(V) < 1e8:
        # modal sum y = sum_r u_r e^{lambda_r t}, Etkin (3.3,10), vectorised over t
        c = np.linalg.solve(V, x.astype(complex))
        with np.errstate(over="ignore", invalid="ignore"):
            out = np.real(V @ (c[:, None] * np.exp(lam[:, None] * (t - t[0]))))
    else:  # (nearly) defective A: step with the transition matrix instead
        phi = scipy.linalg.expm(A * (t[1] - t[0]))
        out = np.empty((x.size, t.size))
        out[:, 0] = x
        for k in range(1, t.size):
            x = phi @ x
            out[:, k] = x
    if not np.all(np.isfinite(out)):
        raise ArithmeticError("the response overflows on this time grid (a fast divergence)")
    return out


def state_space(derivatives):
    """A python-control StateSpace with named states, inputs and outputs.

    Longitudinal: outputs are the states plus ``a_z`` = w' - U0 q, the normal acceleration at
    the c.g. [m/s^2, positive down] (McLean's output equation for exercises 2.3-2.4).
    Lateral: outputs are the states.

    Parameters
    ----------
    derivatives : LongitudinalDerivatives or LateralDerivatives

    See Also
    --------
    flightlib.linear_systems.state_space : the same kind of object from Etkin's matrices
        (A, C) of any system, with an output matrix of the caller's choice.

    Examples
    --------
    >>> d = LongitudinalDerivatives(-0.02, 0.05, -0.2, -0.5, 0.002, -0.01, -2.0, 100.0,
    ...                             M_dE=-5.0)
    >>> state_space(d).output_labels
    ['u', 'w', 'q', 'theta', 'a_z']
    """
    import control

    d = _need_set(derivatives)
    if isinstance(d, LongitudinalDerivatives):
        A, B = longitudinal_matrix(d), longitudinal_input_matrix(d)
        az = A[1] - d.U0 * np.eye(4)[2]
        C = np.vstack([np.eye(4), az])
        D = np.vstack([np.zeros((4, 2)), B[1]])
        return control.ss(A, B, C, D, states=list(LONGITUDINAL_STATES),
                          inputs=list(LONGITUDINAL_INPUTS),
                          outputs=[*LONGITUDINAL_STATES, "a_z"])
    A, B = lateral_matrix(d), lateral_input_matrix(d)
    return control.ss(A, B, np.eye(4), np.zeros((4, 2)), states=list(LATERAL_STATES),
                      inputs=list(LATERAL_INPUTS), outputs=list(LATERAL_STATES))


def transfer_function(sys, output: str, input: str, *, rtol: float = 1e-9):
    """The transfer function output(s)/input(s) of a named StateSpace (python-control).

    Numerator coefficients below ``rtol`` times the largest are set to zero (``ss2tf`` leaves
    round-off such as 1e-17 where a coefficient vanishes exactly).

    Examples
    --------
    >>> d = LongitudinalDerivatives(0, 0, 0, -0.1, 0, 0, -0.4, 0.0, Z_dE=2.6, M_dE=0.75)
    >>> g = transfer_function(state_space(d), "a_z", "delta_E")
    >>> [round(float(p.real), 6) for p in g.poles() if abs(p + 0.1) < 1e-9]
    [-0.1]
    """
    import control

    if not isinstance(sys, control.StateSpace):
        raise TypeError(f"sys must be a control.StateSpace with named outputs and inputs (from "
                        f"state_space), got {type(sys).__name__}")
    rtol = as_scalar(rtol, "rtol", nonnegative=True)
    outs, ins = list(sys.output_labels), list(sys.input_labels)
    o = outs.index(as_choice(output, "output", outs))
    i = ins.index(as_choice(input, "input", ins))
    tf = control.ss2tf(sys[o, i])
    num = np.array(tf.num[0][0], dtype=float)
    num[np.abs(num) < rtol * np.max(np.abs(num), initial=0.0)] = 0.0
    nz = np.flatnonzero(num)
    num = num[nz[0]:] if nz.size else np.array([0.0])
    return control.tf(num, tf.den[0][0], inputs=[ins[i]], outputs=[outs[o]])
