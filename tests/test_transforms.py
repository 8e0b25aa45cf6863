"""Tests of flightlib.transforms against closed forms, Etkin's tables and python-control."""

from math import factorial

import control
import numpy as np
import pytest
import scipy.signal
from hypothesis import given, settings
from hypothesis import strategies as st

from flightlib import transforms as tr

# ---------------------------------------------------------------------------------------
# Fourier series (Etkin (2.3,1), (2.3,2), (2.3,12))
# ---------------------------------------------------------------------------------------


def test_series_of_trigonometric_polynomial_is_exact():
    # x = 1 + 3 cos(2 t) - 4 sin(5 t) on [-pi, pi]: C_0 = 1, C_{+-2} = 3/2, C_{+-5} = +-2i.
    # The trapezoidal rule is exact for a trigonometric polynomial sampled over a period
    # (aliasing starts at n = N), so the tolerance is rounding only.
    t = np.linspace(-np.pi, np.pi, 65)
    fs = tr.fourier_series_coefficients(1 + 3 * np.cos(2 * t) - 4 * np.sin(5 * t), t, 8)
    expected = np.zeros(17, complex)
    expected[8] = 1
    expected[8 + 2] = expected[8 - 2] = 1.5
    expected[8 + 5], expected[8 - 5] = 2j, -2j
    np.testing.assert_allclose(fs.C, expected, atol=1e-13)
    np.testing.assert_allclose(fs.omega, np.arange(-8, 9))  # omega_n = n pi/T with T = pi


def test_series_line_frequencies_use_half_interval():
    # Etkin: the fundamental is omega_0 = pi/T for the interval 2T.
    t = np.linspace(-2.5, 2.5, 101)
    fs = tr.fourier_series_coefficients(np.ones_like(t), t, 3)
    np.testing.assert_allclose(fs.omega, np.arange(-3, 4) * np.pi / 2.5)
    assert fs.T == pytest.approx(2.5)


def test_square_wave_coefficients_and_real_form():
    # Square wave sgn(t) on (-pi, pi): B_n = 4/(n pi) for odd n, A_n = 0 (2.3,12c-d).
    # The jump at t = 0 falls on a sample where sgn is 0, the mean of its two sides, and the
    # rule averages the ends, so the error is second order: Euler-Maclaurin at the kinks of
    # sgn(t) sin(nt) gives B_n an error -n h^2 / (3 pi) for odd n, none for even n. Allowed:
    # the next term, n^3 h^4 / (180 pi) < 1e-14, and rounding (eps log2(N) 2 < 1e-14).
    t = np.linspace(-np.pi, np.pi, 20001)
    h = t[1] - t[0]
    fs = tr.fourier_series_coefficients(np.sign(t), t, 7)
    A, B = fs.real_coefficients()
    n = np.arange(8)
    expected_B = np.where(n % 2 == 1, 4 / (np.pi * np.maximum(n, 1)), 0.0)
    np.testing.assert_allclose(B - expected_B, np.where(n % 2 == 1, -n * h**2 / (3 * np.pi), 0.0),
                               rtol=0, atol=2e-14)
    np.testing.assert_allclose(A, 0.0, atol=2e-14)
    # (2.3,12b): C_{-n} = conj(C_n) for a real record, and amplitude 2|C_n| (2.3,12e).
    np.testing.assert_allclose(fs.C, np.conj(fs.C[::-1]), atol=1e-12)
    np.testing.assert_allclose(2 * np.abs(fs.C[8:]), np.hypot(A, B)[1:], atol=1e-12)


def test_series_jump_on_a_sample_without_the_mean_is_first_order():
    # The unit step 1(t) sampled with 1 at t = 0 (not the mean 1/2): the rule gives that sample
    # weight h, so C_0 is off by (h/2)/(2T) = h/(4 pi), first order in the step, on top of
    # rounding. The ends (0 and 1) are averaged to the mean and cost nothing.
    for size in (2001, 4001):
        t = np.linspace(-np.pi, np.pi, size)
        fs = tr.fourier_series_coefficients((t >= 0).astype(float), t, 1)
        h = t[1] - t[0]
        assert fs.C[1].real - 0.5 == pytest.approx(h / (4 * np.pi), rel=1e-9)


def test_series_synthesis_round_trip():
    t = np.linspace(-1, 1, 201)
    x = np.exp(np.cos(np.pi * t))  # smooth and periodic: spectral convergence
    fs = tr.fourier_series_coefficients(x, t, 30)
    np.testing.assert_allclose(fs.evaluate(t), x, atol=1e-12)


def test_series_handles_stacked_records():
    t = np.linspace(-np.pi, np.pi, 65)
    x = np.stack([np.cos(t), np.sin(2 * t)])
    fs = tr.fourier_series_coefficients(x, t, 3)
    assert fs.C.shape == (2, 7)
    np.testing.assert_allclose(fs.C[1, 3 + 2], -0.5j, atol=1e-13)
    assert fs.evaluate(t).shape == (2, 65)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"x": np.ones(10), "t": np.linspace(0, 1, 11), "n_max": 2}, "x must have"),
        ({"x": np.ones(3), "t": [0.0, 0.1, 0.3], "n_max": 1}, "uniformly spaced"),
        ({"x": np.ones(2), "t": [0.0, 1.0], "n_max": 0}, "at least 3"),
        ({"x": np.ones(11), "t": np.linspace(0, 1, 11), "n_max": 6}, "n_max must be at most 5"),
        ({"x": [1.0, np.nan, 1.0], "t": [0.0, 0.5, 1.0], "n_max": 1}, "x must be finite"),
    ],
)
def test_series_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        tr.fourier_series_coefficients(**kwargs)


def test_series_n_max_type():
    with pytest.raises(TypeError, match="n_max"):
        tr.fourier_series_coefficients(np.ones(5), np.linspace(0, 1, 5), 1.5)


# ---------------------------------------------------------------------------------------
# Fourier transform and its inverse (Etkin (2.3,5)-(2.3,6)); Table 2.1 factors
# ---------------------------------------------------------------------------------------


def test_transform_of_two_sided_exponential():
    # x = exp(-a|t|)  ->  X = 2a/(a^2 + w^2) (closed form). Trapezoid on a 1e-3 grid with a
    # kink at t = 0: error O(h^2) ~ 1e-6.
    a = 0.7
    t = np.linspace(-60, 60, 120001)
    w = np.array([0.0, 0.5, 2.0, 7.0])
    X = tr.fourier_transform(np.exp(-a * np.abs(t)), t, w)
    np.testing.assert_allclose(X, 2 * a / (a**2 + w**2), atol=2e-6)


def test_transform_round_trip_gaussian():
    # A Gaussian is its own shape under the transform: exp(-t^2/2) <-> sqrt(2 pi) exp(-w^2/2).
    t = np.linspace(-12, 12, 2401)
    x = np.exp(-t**2 / 2)
    w = np.linspace(-12, 12, 2401)
    X = tr.fourier_transform(x, t, w)
    np.testing.assert_allclose(X, np.sqrt(2 * np.pi) * np.exp(-w**2 / 2), atol=1e-12)
    back = tr.inverse_fourier_transform(X, w, t[::100])
    np.testing.assert_allclose(back.real, x[::100], atol=1e-12)
    np.testing.assert_allclose(back.imag, 0.0, atol=1e-12)


def test_transform_equals_laplace_on_imaginary_axis():
    # Etkin's remark (iii): for x = 0 at t < 0, X(w) = xbar(i w); x = e^{-2t} 1(t).
    t = np.linspace(0, 40, 400001)
    w = np.array([0.0, 1.0, 3.0])
    X = tr.fourier_transform(np.exp(-2 * t), t, w)
    # one-sided record starts with a jump: trapezoid error ~ h/2 * x(0) h ~ 1e-10
    np.testing.assert_allclose(X, 1 / (1j * w + 2), atol=1e-8)
    np.testing.assert_allclose(tr.laplace_transform(np.exp(-2 * t), t, 1j * w), X, atol=1e-12)


def test_laplace_transform_numeric_rows():
    # Table 2.3 items 13 and 14 at s = 2, 3.5 with a = -0.7, b = 1.3.
    a, b = -0.7, 1.3
    t = np.linspace(0, 80, 160001)
    s = np.array([2.0, 3.5])
    # Trapezoid error is -h^2/12 [g'(inf) - g'(0)] with g = x e^{-st}: |g'(0)| < 5 and
    # h = 5e-4 give under 1.1e-7.
    got = tr.laplace_transform(np.exp(a * t) * np.sin(b * t), t, s)
    np.testing.assert_allclose(got, b / ((s - a) ** 2 + b**2), atol=1.1e-7)
    got = tr.laplace_transform(np.exp(a * t) * np.cos(b * t), t, s)
    np.testing.assert_allclose(got, (s - a) / ((s - a) ** 2 + b**2), atol=1.1e-7)


def test_transform_bad_input():
    with pytest.raises(ValueError, match="t must be strictly increasing"):
        tr.fourier_transform([1.0, 2.0, 3.0], [0.0, 0.0, 1.0], 1.0)
    with pytest.raises(ValueError, match="x must have"):
        tr.fourier_transform([1.0, 2.0], [0.0, 0.5, 1.0], 1.0)
    with pytest.raises(ValueError, match="omega must be finite"):
        tr.fourier_transform([1.0, 2.0], [0.0, 1.0], [np.inf])
    with pytest.raises(TypeError, match="X must be"):
        tr.inverse_fourier_transform("abc", [0.0, 1.0], 0.0)
    with pytest.raises(ValueError, match="t must contain at least two times"):
        tr.laplace_transform([1.0, 2.0], [-2.0, -1.0], 1.0)


# ---------------------------------------------------------------------------------------
# Partial fractions and Heaviside (Etkin (2.5,3)-(2.5,7))
# ---------------------------------------------------------------------------------------


def test_heaviside_reproduces_etkin_2_5_5():
    # (2.5,5) for zeta = 2, omega_n = 3 (the aperiodic case the text works).
    zeta, wn = 2.0, 3.0
    a2 = wn * (-zeta + np.sqrt(zeta**2 - 1))
    a3 = wn * (-zeta - np.sqrt(zeta**2 - 1))
    t = np.linspace(0, 5, 51)
    expected = 1 / wn**2 + np.exp(a2 * t) / (a2 * (a2 - a3)) + np.exp(a3 * t) / (a3 * (a3 - a2))
    got = tr.heaviside_inverse([1.0], [1.0, 2 * zeta * wn, wn**2, 0.0], t)
    np.testing.assert_allclose(got, expected, atol=1e-14)


@pytest.mark.parametrize(
    ("den_roots", "closed_form"),
    [
        ([0, 0, -1], lambda t: t - 1 + np.exp(-t)),  # verified by hand
        ([-1, -1, -1], lambda t: t**2 * np.exp(-t) / 2),  # Table 2.3 item 12, n = 3
        ([-0.5] * 4, lambda t: t**3 * np.exp(-0.5 * t) / 6),  # item 12, n = 4
        ([0, 0, 0, 0], lambda t: t**3 / 6),  # item 7, n = 4
    ],
)
def test_heaviside_repeated_roots(den_roots, closed_form):
    # numpy.roots splits an m-fold root by eps**(1/m); the clustering must recover it, so the
    # tolerance is rounding of the polynomial arithmetic, not the split.
    t = np.linspace(0, 8, 33)
    got = tr.heaviside_inverse([1.0], np.poly(den_roots), t)
    np.testing.assert_allclose(got, closed_form(t), atol=1e-11)


def test_partial_fractions_agree_with_scipy_residue():
    num = [1.0, 2.0, 3.0]
    den = np.poly([-1, -1, -2, -3 + 1j, -3 - 1j]).real
    pf = tr.partial_fractions(num, den)
    r, p, k = scipy.signal.residue(num, den)
    # scipy lists a double root's terms in increasing power; match root by root.
    for a, m, cs in zip(pf.roots, pf.multiplicity, pf.residues, strict=True):
        at = np.flatnonzero(np.abs(p - a) < 1e-6)
        assert at.size == m
        np.testing.assert_allclose(cs, r[at], atol=1e-9)
    assert k.size == 0


def test_heaviside_against_control_impulse_response():
    # A random-looking proper function with distinct complex roots, against python-control.
    num = [0.5, -1.0, 2.0]
    den = np.poly([-0.4 + 1.5j, -0.4 - 1.5j, -1.2, -3.0]).real
    t = np.linspace(0, 12, 601)
    _, y = control.impulse_response(control.tf(num, den), T=t)
    np.testing.assert_allclose(tr.heaviside_inverse(num, den, t), y, atol=1e-10)


def test_heaviside_output_is_real_and_zero_before_origin():
    t = np.linspace(-1, 3, 41)
    x = tr.heaviside_inverse([1.0], [1.0, 0.4, 4.0], t)
    assert x.dtype == float
    assert np.all(x[t < 0] == 0.0)


def test_real_terms_sum_to_response():
    num, den = [1.0, 1.0], np.poly([-1 + 2j, -1 - 2j, -0.5, -0.5, 0.0]).real
    t = np.linspace(0, 6, 61)
    terms = tr.partial_fractions(num, den).real_terms(t)
    assert len(terms) == 3  # one pair, one double real root, one root at the origin
    np.testing.assert_allclose(sum(x for _, x in terms), tr.heaviside_inverse(num, den, t),
                               atol=1e-12)


@settings(max_examples=40, deadline=None)
@given(
    roots=st.lists(st.floats(-4, -0.2), min_size=1, max_size=5, unique=True).filter(
        lambda r: min(np.diff(sorted(r)), default=1) > 0.25),
    zero=st.floats(-3, 3),
)
def test_heaviside_property_initial_slope_and_dc(roots, zero):
    # For a stable, strictly proper G: integral of the impulse response = G(0) (DC gain), and
    # the initial value theorem: x(0+) = lim s G(s). Distinct roots >= 0.25 apart keep the
    # expansion well conditioned (its coefficients grow like 1/separation^(n-1)). The
    # trapezoid error of the integral, h^2/12 |x'(0)| with h <= 0.015 and |x'(0)| <= 10,
    # is below 2e-4 in absolute terms.
    den = np.poly(roots)
    num = [1.0, -zero] if len(roots) >= 2 else [1.0]
    t = np.linspace(0, 60 / min(abs(r) for r in roots), 20001)
    x = tr.heaviside_inverse(num, den, t)
    # Rounding: x(t) is a sum of terms whose coefficients can be large and cancel, so its
    # absolute error is a few eps times the sum of |coefficients| (times 1/|a| when integrated).
    pf = tr.partial_fractions(num, den)
    size = sum(abs(c) for cs in pf.residues for c in cs)
    size_int = sum(abs(c) / abs(a) for a, cs in zip(pf.roots, pf.residues, strict=True)
                   for c in cs)
    eps = np.finfo(float).eps
    dc = np.polyval(num, 0) / np.polyval(den, 0)
    h = t[1] - t[0]
    bound = h**2 / 12 * (abs(np.gradient(x, t)[0]) + 1e-3)
    assert np.trapezoid(x, t) == pytest.approx(
        dc, abs=2 * bound + 1e-6 * abs(dc) + 1e-10 + 1000 * eps * size_int)
    assert x[0] == pytest.approx(tr.initial_value(num, den), abs=1e-12 + 1000 * eps * size)


@pytest.mark.parametrize(
    ("num", "den", "match"),
    [
        ([1.0, 2.0], [1.0, 3.0], "proper rational function"),
        ([1.0, 0.0, 0.0], [1.0, 3.0], "proper rational function"),
        ([1.0], [0.0, 1.0, 3.0], "den must have a nonzero leading coefficient"),
        ([1.0], [1.0], "den must have at least 2"),
        ([np.nan], [1.0, 1.0], "num must be finite"),
        ([1.0], [[1.0, 2.0]], "den must have 1 dimension"),
    ],
)
def test_heaviside_bad_input(num, den, match):
    with pytest.raises(ValueError, match=match):
        tr.heaviside_inverse(num, den, [0.0, 1.0])


# ---------------------------------------------------------------------------------------
# Final and initial value theorems (Etkin (2.3,17)-(2.3,18))
# ---------------------------------------------------------------------------------------


def test_final_value_static_deflection():
    # final-value theorem (2.3,17): 1/(s (s^2 + 2 zeta wn s + wn^2)) -> 1/wn^2.
    zeta, wn = 0.3, 2.5
    assert tr.final_value([1.0], [1.0, 2 * zeta * wn, wn**2, 0.0]) == pytest.approx(1 / wn**2)


def test_final_value_decaying_and_cancelled_origin():
    assert tr.final_value([1.0], [1.0, 3.0, 2.0]) == 0.0
    # s/(s (s + 2)) = 1/(s + 2): the common factor s cancels, final value 0.
    assert tr.final_value([1.0, 0.0], [1.0, 2.0, 0.0]) == 0.0


@pytest.mark.parametrize(
    ("den", "match"),
    [
        ([1.0, 0.0, 1.0], "imaginary axis"),  # sin t: s xbar -> 0 but x(t) never settles
        ([1.0, -1.0], "right half plane"),  # e^t
        ([1.0, 0.0, 0.0], "2-fold pole at s = 0"),  # t
        ([1.0, 1.0, 4.0, 0.0, 0.0], "2-fold pole"),
    ],
)
def test_final_value_refuses_where_theorem_fails(den, match):
    with pytest.raises(ValueError, match=match):
        tr.final_value([1.0], den)


def test_initial_value():
    assert tr.initial_value([1.0, 2.0], [1.0, 4.0, 3.0]) == 1.0  # (2.3,18)
    assert tr.initial_value([1.0], [1.0, 4.0, 3.0]) == 0.0
    assert tr.initial_value([3.0, 1.0], [2.0, 4.0, 3.0]) == 1.5
    with pytest.raises(ValueError, match="impulse"):
        tr.initial_value([1.0, 1.0], [1.0, 3.0])


# ---------------------------------------------------------------------------------------
# Spring-mass-damper step response (Etkin (2.5,1)-(2.5,5))
# ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("zeta", [0.0, 0.05, 0.5, 0.999999, 1.0, 1.000001, 2.0, 40.0])
def test_step_response_against_python_control(zeta):
    # python-control integrates the state equations exactly (matrix exponential), so the
    # agreement is to rounding; wn = 3 keeps the case away from the value 1.
    wn = 3.0
    t = np.linspace(0, 10, 401)
    _, y = control.step_response(control.tf([1.0], [1.0, 2 * zeta * wn, wn**2]), T=t)
    np.testing.assert_allclose(tr.spring_mass_damper_step(zeta, wn, t), y, atol=1e-12)


def test_step_response_is_continuous_across_critical_damping():
    t = np.linspace(0, 6, 61)
    below = tr.spring_mass_damper_step(1 - 1e-12, 2.0, t)
    at = tr.spring_mass_damper_step(1.0, 2.0, t)
    above = tr.spring_mass_damper_step(1 + 1e-12, 2.0, t)
    np.testing.assert_allclose(below, at, atol=1e-12)
    np.testing.assert_allclose(above, at, atol=1e-12)


def test_step_response_overdamped_long_time_no_overflow():
    x = tr.spring_mass_damper_step(500.0, 1.0, [0.0, 1e5, 1e7])
    assert np.all(np.isfinite(x))
    assert x[-1] == pytest.approx(1.0, rel=1e-6)


def test_step_response_zero_before_start_and_static_value():
    x = tr.spring_mass_damper_step(0.7, 1.5, [-1.0, 0.0, 200.0])
    np.testing.assert_allclose(x, [0.0, 0.0, 1 / 1.5**2], atol=1e-15)


@pytest.mark.parametrize(
    ("zeta", "omega_n", "t", "exc", "match"),
    [
        (-0.1, 1.0, [0.0], ValueError, "zeta must be zero or positive"),
        (0.5, 0.0, [0.0], ValueError, "omega_n must be positive"),
        (0.5, -2.0, [0.0], ValueError, "omega_n must be positive"),
        (np.nan, 1.0, [0.0], ValueError, "zeta must be a finite"),
        (0.5, 1.0, [np.nan], ValueError, "t must be finite"),
        ("0.5", 1.0, [0.0], TypeError, "zeta must be a real number"),
    ],
)
def test_step_response_bad_input(zeta, omega_n, t, exc, match):
    with pytest.raises(exc, match=match):
        tr.spring_mass_damper_step(zeta, omega_n, t)


# ---------------------------------------------------------------------------------------
# Table 2.3 (sympy) and the derivative and integral theorems
# ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("row", tr.laplace_table(), ids=lambda r: f"item{r[0]}")
def test_laplace_table_row_numerically(row):
    # Each legible row of Table 2.3 by quadrature at two values of s, with a = -0.7, b = 1.3,
    # T = 0.8 (a < s so the integrals converge). Rows with delta functions are applied by
    # sifting; the others are integrated on a fine grid (error ~1e-9 from the step 2e-4).
    import sympy as sp

    item, x_expr, X_expr = row
    syms = {str(v): v for v in (x_expr.free_symbols | X_expr.free_symbols)}
    syms.setdefault("t", sp.Symbol("t", real=True))
    values = {"a": -0.7, "b": 1.3, "T": 0.8}
    subs = {syms[k]: v for k, v in values.items() if k in syms}
    for s_val in (2.0, 3.5):
        expected = float(X_expr.subs(subs).subs(syms.get("s", sp.Symbol("s")), s_val))
        if x_expr.has(sp.DiracDelta):
            T = values["T"] if item == 2 else 0.0
            got = np.exp(-s_val * T)  # sifting: int delta(t - T) e^{-st} dt
        else:
            f = sp.lambdify(syms["t"], x_expr.subs(subs), "numpy")
            t = np.linspace(0, 60, 300001)
            x = np.broadcast_to(np.asarray(f(t), float), t.shape)
            got = tr.laplace_transform(x, t, s_val).real
        assert got == pytest.approx(expected, rel=1e-6), f"item {item} at s = {s_val}"


@pytest.mark.parametrize("item", [r[0] for r in tr.laplace_table()])
def test_laplace_table_row_symbolically(item):
    # sympy's own transform of x(t) simplifies to the table's entry.
    import sympy as sp

    row = {r[0]: r for r in tr.laplace_table()}[item]
    _, x_expr, X_expr = row
    t = sp.Symbol("t", real=True)
    s = sp.Symbol("s", positive=True)
    got = sp.laplace_transform(x_expr, t, s, noconds=True)
    assert sp.simplify(got - X_expr) == 0


def test_derivative_theorem_second_order():
    # (2.3,15): x = e^{-t} cos 2t; L[x''] = s^2 xbar - s x(0) - x'(0).
    import sympy as sp

    t, s = sp.symbols("t s", positive=True)
    x = sp.exp(-t) * sp.cos(2 * t)
    X = sp.laplace_transform(x, t, s, noconds=True)
    lhs = sp.laplace_transform(sp.diff(x, t, 2), t, s, noconds=True)
    rhs = s**2 * X - s * x.subs(t, 0) - sp.diff(x, t).subs(t, 0)
    assert sp.simplify(lhs - rhs) == 0


def test_integral_theorem():
    # (2.3,16): y = int_0^t sin = 1 - cos t, ybar = xbar / s = 1/(s (s^2 + 1)).
    t = np.linspace(0, 30, 3001)
    y = tr.heaviside_inverse([1.0], [1.0, 0.0, 1.0, 0.0], t)
    np.testing.assert_allclose(y, 1 - np.cos(t), atol=1e-13)


def test_general_power_rows():
    # Table 2.3 items 7 and 12 for n = 1..5 by the Heaviside route (repeated roots).
    t = np.linspace(0, 5, 21)
    for n in range(1, 6):
        for a in (0.0, -0.8):
            got = tr.heaviside_inverse([1.0], np.poly([a] * n), t)
            expected = t ** (n - 1) * np.exp(a * t) / factorial(n - 1)
            np.testing.assert_allclose(got, expected, atol=1e-10)


@settings(max_examples=40, deadline=None)
@given(coeffs=st.lists(st.tuples(st.floats(-3, 3), st.floats(-3, 3)), min_size=1, max_size=6),
       T=st.floats(0.3, 30.0))
def test_series_round_trip_property(coeffs, T):
    # Any real trigonometric polynomial on (-T, T) with harmonics n <= 6, sampled at 65 points,
    # is recovered exactly (to rounding) by analysis (2.3,1) and synthesis (2.3,2); the
    # coefficients obey C_-n = conj(C_n) (2.3,12b). The scale is the largest coefficient.
    t = np.linspace(-T, T, 65)
    w0 = np.pi / T
    x = sum(a * np.cos(n * w0 * t) + b * np.sin(n * w0 * t)
            for n, (a, b) in enumerate(coeffs, start=1))
    fs = tr.fourier_series_coefficients(x, t, 8)
    scale = 1.0 + max(abs(a) + abs(b) for a, b in coeffs)
    np.testing.assert_allclose(fs.evaluate(t), x, atol=1e-12 * scale)
    np.testing.assert_allclose(fs.C, np.conj(fs.C[::-1]), atol=1e-13 * scale)
    A, B = fs.real_coefficients()
    expected_A = np.zeros(9)
    expected_B = np.zeros(9)
    for n, (a, b) in enumerate(coeffs, start=1):
        expected_A[n], expected_B[n] = a, b
    np.testing.assert_allclose(A, expected_A, atol=1e-12 * scale)
    np.testing.assert_allclose(B, expected_B, atol=1e-12 * scale)


@pytest.mark.parametrize("shape", ["rectangle", "triangle"])
def test_unit_pulse_has_unit_area_and_sifts(shape):
    # (2.3,10)-(2.3,11): unit area for any width; the sifting error of a smooth x is O(eps)
    # (first-order Taylor term x'(T) times the pulse's mean offset eps/2).
    for eps in (1.0, 0.1, 0.01):
        t = np.linspace(0.3, 0.3 + eps, 4001)
        pulse = tr.unit_pulse(t, 0.3, eps, shape)
        assert np.trapezoid(pulse, t) == pytest.approx(1.0, rel=1e-6)
        sifted = np.trapezoid(np.cos(t) * pulse, t)
        assert abs(sifted - np.cos(0.3)) <= 0.5 * eps * abs(np.sin(0.3)) + eps**2
    assert np.all(tr.unit_pulse([0.0, 0.29, 1.5], 0.3, 1.0, shape) == 0.0)


def test_unit_pulse_bad_input():
    with pytest.raises(ValueError, match="eps must be positive"):
        tr.unit_pulse([0.0], 0.0, 0.0)
    with pytest.raises(ValueError, match="shape must be one of"):
        tr.unit_pulse([0.0], 0.0, 1.0, "gaussian")
