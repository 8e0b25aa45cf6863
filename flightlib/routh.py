r"""Routh's stability criterion: Etkin's test functions and the general Routh-Hurwitz array.

Etkin (1972) section 3.3, "Stability criteria", (3.3,55): the characteristic equation

.. math:: c_n s^n + c_{n-1} s^{n-1} + \dots + c_1 s + c_0 = 0, \qquad c_n > 0,

has no root that is zero or has a positive real part (asymptotic stability) if and only if all
n + 1 *test functions* are positive. Etkin builds them without division: write the
coefficients in two rows (c_n, c_{n-2}, ...) and (c_{n-1}, c_{n-3}, ...), and form each new
row by cross-multiplication, p_{i,j} = p_{i-1,1} p_{i-2,j+1} - p_{i-2,1} p_{i-1,j+1}; the test
functions are the first column, and the last always contains the product c_0 F_{n-1} (the
cross-multiplication leaves it times earlier leading entries, which Etkin drops). This gives
exactly his printed forms:

* cubic  A s^3 + B s^2 + C s + D: F = (A, B, BC - AD, D F_2);
* quartic A s^4 + ... + E: F = (A, B, BC - AD, F_2 D - B^2 E, E F_3), with Routh's
  discriminant R = D(BC - AD) - B^2 E = F_3;
* quintic A s^5 + ... + F: F = (A, B, BC - AD, F_2 D - B(BE - AF), F_3(BE - AF) - F_2^2 F, F F_4).

The division-free entries grow like a Fibonacci power of the coefficients, so for high degrees
the classical Routh array (each row divided by its leading element) is used for the decision;
its first column has the same signs while the earlier entries are positive.

Coefficients are given highest power first (numpy order) and must be real (complex
coefficients need Morris's criteria, Etkin's ref. 3.7, not provided).
"""

from __future__ import annotations

import numpy as np

from ._validation import as_choice, as_polynomial, as_scalar

__all__ = [
    "routh_test_functions",
    "routh_array",
    "hurwitz_determinants",
    "etkin_conditions",
    "routh_discriminant",
    "is_stable_polynomial",
    "right_half_plane_count",
]


def _coefficients(coefficients) -> np.ndarray:
    """Checked coefficients with a positive leading term (Etkin: change signs throughout)."""
    c = as_polynomial(coefficients, "coefficients", min_degree=1)
    return -c if c[0] < 0 else c


def routh_test_functions(coefficients) -> np.ndarray:
    """Etkin's test functions F_0 ... F_n by the division-free cross-multiplication scheme.

    Parameters
    ----------
    coefficients : array_like, shape (n + 1,)
        c_n ... c_0, highest power first; a negative leading coefficient is made positive by
        changing all signs (Etkin (3.3,55)).

    Returns
    -------
    ndarray, shape (n + 1,)
        F_0 = c_n, F_1 = c_{n-1}, ..., F_n = c_0 F_{n-1}. All positive <=> asymptotically stable.

    Raises
    ------
    ValueError
        If the entries overflow (very high degree or large coefficients): use `routh_array`.

    Examples
    --------
    >>> routh_test_functions([1.0, 6.0, 11.0, 6.0]).tolist()     # (s+1)(s+2)(s+3)
    [1.0, 6.0, 60.0, 360.0]
    """
    c = [float(v) for v in _coefficients(coefficients)]
    n = len(c) - 1
    rows = [c[0::2], c[1::2]]
    width = len(rows[0])
    rows = [r + [0.0] * (width + 1 - len(r)) for r in rows]
    for _ in range(2, n + 1):
        a, b = rows[-2], rows[-1]
        rows.append([b[0] * a[j + 1] - a[0] * b[j + 1] for j in range(width)] + [0.0])
    F = [r[0] for r in rows[:n]] + [c[-1] * rows[n - 1][0]]
    if not all(np.isfinite(F)):
        raise ValueError(f"coefficients of degree {n} overflow Etkin's division-free test "
                         "functions; use routh_array or is_stable_polynomial")
    return np.array(F)


def routh_array(coefficients) -> np.ndarray:
    """The classical Routh array, each new row divided by the leading element of the row above.

    Parameters
    ----------
    coefficients : array_like, shape (n + 1,)
        Highest power first.

    Returns
    -------
    ndarray, shape (n + 1, ceil((n + 1) / 2))
        Row k holds the coefficients of the k-th Sturm-like polynomial. If a leading element
        is zero the later rows are undefined and set to nan (the polynomial is then not
        asymptotically stable).

    Examples
    --------
    >>> routh_array([1.0, 6.0, 11.0, 6.0])[:, 0].tolist()
    [1.0, 6.0, 10.0, 6.0]
    """
    c = _coefficients(coefficients)
    n = c.size - 1
    width = (n + 2) // 2
    R = np.zeros((n + 1, width + 1))
    R[0, : len(c[0::2])] = c[0::2]
    R[1, : len(c[1::2])] = c[1::2]
    for i in range(2, n + 1):
        if R[i - 1, 0] == 0:
            R[i:, :] = np.nan
            break
        R[i, :-1] = (R[i - 1, 0] * R[i - 2, 1:] - R[i - 2, 0] * R[i - 1, 1:]) / R[i - 1, 0]
    return R[:, :width]


def hurwitz_determinants(coefficients) -> np.ndarray:
    """Leading principal minors Delta_1 ... Delta_n of the Hurwitz matrix.

    For a_0 s^n + a_1 s^{n-1} + ... + a_n the Hurwitz matrix has H_ij = a_{2j - i}
    (1-based, zero outside 0..n). Etkin's F_2 = Delta_2 and F_3 = Delta_3; the quintic
    F_4 = B Delta_4.

    Examples
    --------
    >>> hurwitz_determinants([1.0, 6.0, 11.0, 6.0]).round(9).tolist()
    [6.0, 60.0, 360.0]
    """
    a = _coefficients(coefficients)
    n = a.size - 1
    H = np.zeros((n, n))
    for i in range(n):
        for j in range(n):
            k = 2 * (j + 1) - (i + 1)
            if 0 <= k <= n:
                H[i, j] = a[k]
    return np.array([np.linalg.det(H[:k, :k]) for k in range(1, n + 1)])


def routh_discriminant(coefficients) -> float:
    """Routh's discriminant R = D(BC - AD) - B^2 E of the quartic A s^4 + B s^3 + C s^2 + D s + E.

    Etkin (printed as (3.3,50)); R = 0 is the boundary of divergent oscillation, where a
    root pair sits at s = +-i (D/B)^(1/2).

    Examples
    --------
    >>> routh_discriminant([1.0, 2.0, 3.0, 4.0, 5.0])
    -12.0
    """
    c = _coefficients(coefficients)
    if c.size != 5:
        raise ValueError(f"coefficients must be those of a quartic (5 values), got {c.size}")
    A, B, C, D, E = c
    return float(D * (B * C - A * D) - B * B * E)


def etkin_conditions(coefficients) -> dict[str, float]:
    """The quantities Etkin requires to be positive for the cubic, quartic and quintic.

    * cubic: A, B, D, BC - AD (then C > 0 follows);
    * quartic: A, B, D, E and Routh's discriminant R (then C > 0 follows);
    * quintic: A, B, D, F, F_2, F_4 (then C, E > 0 follow).

    These are the Lienard-Chipart forms of the Routh-Hurwitz conditions.

    Returns
    -------
    dict
        Name -> value; all positive <=> asymptotically stable.

    Examples
    --------
    >>> etkin_conditions([1.0, 6.0, 11.0, 6.0])
    {'A': 1.0, 'B': 6.0, 'D': 6.0, 'BC - AD': 60.0}
    """
    c = _coefficients(coefficients)
    n = c.size - 1
    if n == 3:
        A, B, C, D = (float(v) for v in c)
        return {"A": A, "B": B, "D": D, "BC - AD": B * C - A * D}
    if n == 4:
        A, B, C, D, E = (float(v) for v in c)
        return {"A": A, "B": B, "D": D, "E": E, "R": routh_discriminant(c)}
    if n == 5:
        A, B, C, D, E, F = (float(v) for v in c)
        t = routh_test_functions(c)
        return {"A": A, "B": B, "D": D, "F": F, "F2": float(t[2]), "F4": float(t[4])}
    raise ValueError(f"coefficients must be of degree 3, 4 or 5 for Etkin's printed "
                     f"conditions, got degree {n}")


def is_stable_polynomial(coefficients, *, method: str = "routh") -> bool:
    """True if every root has a negative real part (asymptotic stability), without roots.

    Parameters
    ----------
    coefficients : array_like
        Characteristic polynomial, highest power first, real, degree >= 1.
    method : {"routh", "test_functions", "etkin"}
        ``"routh"``: first column of `routh_array` all positive (any degree);
        ``"test_functions"``: Etkin's division-free `routh_test_functions` all positive;
        ``"etkin"``: Etkin's printed conditions (`etkin_conditions`, degree 3-5 only).

    Examples
    --------
    >>> is_stable_polynomial([1.0, 6.0, 11.0, 6.0]), is_stable_polynomial([1.0, 1.0, 1.0, 6.0])
    (True, False)
    """
    method = as_choice(method, "method", ("routh", "test_functions", "etkin"))
    if method == "etkin":
        return all(v > 0 for v in etkin_conditions(coefficients).values())
    if method == "test_functions":
        return bool(np.all(routh_test_functions(coefficients) > 0))
    col = routh_array(coefficients)[:, 0]
    return bool(np.all(col > 0))  # nan (after a zero pivot) compares False


def right_half_plane_count(coefficients, *, epsilon: float = 1e-9) -> int:
    """Number of roots with positive real part, from the sign changes of the Routh column.

    A zero leading element is replaced by ``epsilon`` times the row's scale (the epsilon
    method); a row that vanishes entirely is replaced by the derivative of the auxiliary
    polynomial formed from the row above. The count is right when no root lies on the
    imaginary axis.

    Examples
    --------
    >>> right_half_plane_count([1.0, -1.0, 2.0, 8.0])   # (s + 1.32)(s^2 - 2.32 s + 6.05)
    2
    """
    c = _coefficients(coefficients).astype(float)
    epsilon = as_scalar(epsilon, "epsilon", positive=True)
    n = c.size - 1
    width = (n + 2) // 2
    R = np.zeros((n + 1, width + 1))
    R[0, : len(c[0::2])] = c[0::2]
    R[1, : len(c[1::2])] = c[1::2]
    scale = float(np.max(np.abs(c)))
    for i in range(1, n + 1):
        if i >= 2:
            R[i, :-1] = (R[i - 1, 0] * R[i - 2, 1:] - R[i - 2, 0] * R[i - 1, 1:]) / R[i - 1, 0]
        row_scale = max(float(np.max(np.abs(R[i - 1]))), 1e-300)
        if np.all(np.abs(R[i]) <= 1e-12 * row_scale):
            # auxiliary polynomial of row i-1 has degree n-i+1 in s, even/odd powers only
            deg = n - i + 1
            powers = deg - 2 * np.arange(width + 1)
            R[i] = np.where(powers > 0, R[i - 1] * powers, 0.0)
        if R[i, 0] == 0 or abs(R[i, 0]) <= 1e-14 * max(float(np.max(np.abs(R[i]))), 0.0):
            R[i, 0] = epsilon * max(scale, float(np.max(np.abs(R[i]))))
    col = R[:, 0]
    return int(np.sum(np.sign(col[1:]) != np.sign(col[:-1])))
