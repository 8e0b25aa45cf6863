"""Tests of flightlib.routh: Etkin's test functions and the Routh-Hurwitz array (Etkin 3.3)."""

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from flightlib.routh import (
    etkin_conditions,
    hurwitz_determinants,
    is_stable_polynomial,
    right_half_plane_count,
    routh_array,
    routh_discriminant,
    routh_test_functions,
)

# Near-marginal polynomials are excluded: a root with |Re| below this fraction of the largest
# root modulus (or of 1) is too close to the imaginary axis for a float decision to be
# compared with numpy.roots, whose error for the degrees here (<= 10, separated roots) is
# far below it.
MARGIN = 1e-3


def _clear_of_axis(c) -> bool:
    r = np.roots(c)
    return bool(np.min(np.abs(r.real)) >= MARGIN * max(1.0, np.max(np.abs(r))))


def _roots_stable(c) -> bool:
    return bool(np.all(np.roots(c).real < 0))


# -- Etkin's printed forms ----------------------------------------------------------------
def test_cubic_test_functions_match_etkin_forms():
    # Etkin "Test functions for a cubic": F = (A, B, BC - AD, D F2)
    A, B, C, D = 2.0, 3.0, 5.0, 7.0
    F2 = B * C - A * D
    assert routh_test_functions([A, B, C, D]).tolist() == [A, B, F2, D * F2]


def test_quartic_test_functions_match_etkin_forms():
    # Etkin "Test functions for a quartic": F3 = F2 D - B^2 E, F4 = F3 E; R = F3
    A, B, C, D, E = 1.0, 4.0, 8.0, 6.0, 2.0
    F2 = B * C - A * D
    F3 = F2 * D - B * B * E
    assert routh_test_functions([A, B, C, D, E]).tolist() == [A, B, F2, F3, F3 * E]
    assert routh_discriminant([A, B, C, D, E]) == F3


def test_quintic_test_functions_match_etkin_forms():
    # Etkin "Test functions for a quintic": F3 = F2 D - B(BE - AF), F4 = F3(BE - AF) - F2^2 F,
    # and F5 = F F4 (the last test function is c0 F_{n-1}).
    A, B, C, D, E, F = 1.0, 3.0, 7.0, 5.0, 4.0, 1.5
    F2 = B * C - A * D
    F3 = F2 * D - B * (B * E - A * F)
    F4 = F3 * (B * E - A * F) - F2**2 * F
    assert np.allclose(routh_test_functions([A, B, C, D, E, F]), [A, B, F2, F3, F4, F * F4],
                       rtol=1e-15)  # same arithmetic, at most rounding order differs


def test_test_functions_are_hurwitz_determinants():
    # F2 = Delta2, F3 = Delta3 (cubic, quartic), quintic F4 = B Delta4
    quartic = [1.0, 4.0, 8.0, 6.0, 2.0]
    F, H = routh_test_functions(quartic), hurwitz_determinants(quartic)
    assert np.allclose(F[2:4], H[1:3], rtol=1e-12)  # determinants by LU: rounding only
    quintic = [1.0, 3.0, 7.0, 5.0, 4.0, 1.5]
    F, H = routh_test_functions(quintic), hurwitz_determinants(quintic)
    assert np.isclose(F[4], quintic[1] * H[3], rtol=1e-12)


def test_known_stable_cubic():
    c = np.poly([-1.0, -2.0, -3.0])  # (s+1)(s+2)(s+3) = s^3 + 6 s^2 + 11 s + 6
    assert is_stable_polynomial(c)
    assert routh_array(c)[:, 0].tolist() == [1.0, 6.0, 10.0, 6.0]  # hand-computed array


def test_boundaries_of_stability():
    # cubic with BC = AD has roots +-i (C/A)^(1/2); quartic with R = 0 has +-i (D/B)^(1/2)
    A, B, C = 1.0, 2.0, 3.0
    cubic = [A, B, C, B * C / A]
    assert etkin_conditions(cubic)["BC - AD"] == 0.0
    assert not is_stable_polynomial(cubic)
    assert np.min(np.abs(np.roots(cubic) - 1j * np.sqrt(C / A))) < 1e-8  # roots: float error
    A, B, C, D = 1.0, 2.0, 5.0, 4.0
    E = D * (B * C - A * D) / B**2  # makes R = 0
    quartic = [A, B, C, D, E]
    assert abs(routh_discriminant(quartic)) < 1e-12
    assert np.min(np.abs(np.roots(quartic) - 1j * np.sqrt(D / B))) < 1e-6


def test_small_negative_constant_term_gives_positive_real_root():
    # Duncan's case (a): only c0 changes sign -> one real root crosses zero
    c = [1.0, 3.0, 3.0, -1e-4]
    assert not is_stable_polynomial(c)
    assert right_half_plane_count(c) == 1
    r = np.roots(c)
    assert np.sum((r.real > 0) & (np.abs(r.imag) < 1e-12)) == 1


def test_negative_leading_coefficient_flips_signs():
    assert is_stable_polynomial([-1.0, -6.0, -11.0, -6.0])


def test_zero_pivot_is_unstable():
    # s^3 + s^2 + s + 1 = (s + 1)(s^2 + 1): zero in the first column, roots on the axis
    assert not is_stable_polynomial([1.0, 1.0, 1.0, 1.0])
    assert np.isnan(routh_array([1.0, 1.0, 1.0, 1.0])[-1, 0])


def test_vanishing_row_uses_auxiliary_polynomial():
    # s^4 - 5 s^2 + 4 = (s^2 - 1)(s^2 - 4): roots +-1, +-2
    assert right_half_plane_count([1.0, 0.0, -5.0, 0.0, 4.0]) == 2


# -- property tests against numpy.roots ------------------------------------------------
coefficient = st.floats(-10.0, 10.0, allow_nan=False).filter(lambda v: abs(v) > 1e-3)


@settings(max_examples=1500, deadline=None)
@given(st.integers(1, 10).flatmap(lambda n: st.lists(coefficient, min_size=n + 1,
                                                     max_size=n + 1)))
def test_routh_agrees_with_roots_random_coefficients(c):
    assume(_clear_of_axis(c))
    stable = _roots_stable(c)
    assert is_stable_polynomial(c) == stable
    assert is_stable_polynomial(c, method="test_functions") == stable
    assert right_half_plane_count(c) == int(np.sum(np.roots(c).real > 0))
    if 3 <= len(c) - 1 <= 5:
        assert is_stable_polynomial(c, method="etkin") == stable


# Polynomials with all coefficients positive are the interesting ones (the necessary
# condition holds, so only the full test decides); roots drawn in the left or right half
# plane make about half of them stable.
root_pair = st.tuples(st.floats(-3.0, 3.0), st.floats(0.0, 3.0))


@settings(max_examples=800, deadline=None)
@given(st.lists(root_pair, min_size=1, max_size=5), st.booleans())
def test_routh_agrees_with_roots_from_roots(pairs, extra_real):
    roots = []
    for re, im in pairs:
        roots += [complex(re, im), complex(re, -im)] if im > 0.05 else [complex(re, 0.0)]
    if extra_real:
        roots.append(complex(-abs(pairs[0][0]) - 0.1, 0.0))
    c = np.real(np.poly(roots))
    assume(_clear_of_axis(c))
    stable = _roots_stable(c)
    assert is_stable_polynomial(c) == stable
    assert is_stable_polynomial(c, method="test_functions") == stable
    if 3 <= len(c) - 1 <= 5:
        assert is_stable_polynomial(c, method="etkin") == stable


def test_routh_agrees_with_roots_seeded_batch():
    # 5,000 random positive-coefficient polynomials of degree 3-10 (seeded): the criterion
    # and the roots agree on every one that is clear of the axis.
    rng = np.random.default_rng(20240603)
    checked = mismatches = stable_count = 0
    for _ in range(5000):
        n = int(rng.integers(3, 11))
        c = rng.uniform(0.05, 5.0, n + 1)
        if not _clear_of_axis(c):
            continue
        checked += 1
        stable = _roots_stable(c)
        stable_count += stable
        mismatches += is_stable_polynomial(c) != stable
    assert checked > 4500  # the margin excludes only a few
    assert stable_count > 200  # the batch exercises both outcomes
    assert mismatches == 0


# -- bad input ---------------------------------------------------------------------------
@pytest.mark.parametrize("bad, err", [
    ([0.0, 1.0, 2.0], ValueError),  # leading coefficient zero
    ([1.0, np.nan, 2.0], ValueError),
    ([1.0], ValueError),  # degree 0
    ([[1.0, 2.0]], ValueError),
    ([1.0, 2.0 + 1j], TypeError),  # complex coefficients: Morris, not provided
    ("s^2+1", TypeError),
])
def test_bad_coefficients(bad, err):
    with pytest.raises(err, match="coefficients"):
        is_stable_polynomial(bad)
    with pytest.raises(err, match="coefficients"):
        routh_test_functions(bad)


def test_etkin_conditions_degree_and_method_checked():
    with pytest.raises(ValueError, match="coefficients"):
        etkin_conditions([1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="method"):
        is_stable_polynomial([1.0, 2.0], method="roots")
    with pytest.raises(ValueError, match="coefficients"):
        routh_discriminant([1.0, 2.0, 3.0, 4.0])


def test_division_free_overflow_is_reported():
    c = np.linspace(1.0, 2.0, 41) * 1e6  # degree 40: F_k grow like 1e6^Fib(k)
    with pytest.raises(ValueError, match="routh_array"):
        routh_test_functions(c)
    assert isinstance(is_stable_polynomial(c), bool)  # the divided array still decides
