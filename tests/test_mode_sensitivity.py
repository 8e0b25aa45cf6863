"""Tests of flightlib.mode_sensitivity: eigenvalue sensitivity and root loci (McLean 3.2.4)."""

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st

from flightlib import mode_sensitivity as MS
from flightlib import modes as M
from flightlib.aircraft import third_oscillatory_example

# the conventional constructed set of tests/test_modes.py (at M_w = -0.05)
CONV = third_oscillatory_example(M_w=-0.05)


def test_eigenvalue_sensitivity_against_finite_differences():
    # first-order eigenvalue sensitivity: d lambda_i/d a_jk = (w_i^H e_j)(e_k^T v_i)/(w_i^H v_i)
    A = M.longitudinal_matrix(CONV)
    s = MS.eigenvalue_sensitivity(A)
    for j in range(4):
        for k in range(4):
            h = 1e-7 * max(1.0, abs(A[j, k]))
            Ap, Am = A.copy(), A.copy()
            Ap[j, k] += h
            Am[j, k] -= h
            lp, lm = np.linalg.eigvals(Ap), np.linalg.eigvals(Am)
            lp = np.array([lp[np.argmin(abs(lp - x))] for x in s.eigenvalues])
            lm = np.array([lm[np.argmin(abs(lm - x))] for x in s.eigenvalues])
            fd = (lp - lm) / (2 * h)
            # central difference: O(h^2) truncation, O(eps/h) round-off ~ 1e-9 absolute
            np.testing.assert_allclose(s.sensitivity[:, j, k], fd, rtol=1e-5, atol=1e-7)


@settings(deadline=None, max_examples=20)
@given(st.integers(0, 2**32 - 1))
def test_sensitivity_sums(seed):
    # adding eps I moves every eigenvalue by eps: sum_j S[i, j, j] = 1; and sum_i S[i] = I
    # because sum of eigenvalues = trace
    rng = np.random.default_rng(seed)
    # eigenvalues -1, -2.5, -4 +/- 1j in a real block form, similarity by a random V
    J = scipy.linalg.block_diag(-1.0, -2.5, [[-4.0, 1.0], [-1.0, -4.0]])
    V = rng.normal(size=(4, 4)) + np.eye(4) * 3
    A = V @ J @ np.linalg.inv(V)
    S = MS.eigenvalue_sensitivity(A).sensitivity
    np.testing.assert_allclose(np.einsum("ijj->i", S), np.ones(4), atol=1e-8)
    np.testing.assert_allclose(S.sum(axis=0), np.eye(4), atol=1e-8)


def test_derivative_sensitivity_against_finite_differences():
    lam, dl = MS.derivative_sensitivity(CONV, "M_w")
    h = 1e-7
    lp = np.linalg.eigvals(M.longitudinal_matrix(CONV.replace(M_w=CONV.M_w + h)))
    lm = np.linalg.eigvals(M.longitudinal_matrix(CONV.replace(M_w=CONV.M_w - h)))
    lp = np.array([lp[np.argmin(abs(lp - x))] for x in lam])
    lm = np.array([lm[np.argmin(abs(lm - x))] for x in lam])
    np.testing.assert_allclose(dl, (lp - lm) / (2 * h), rtol=1e-5)  # O(h^2) truncation


def test_sensitivity_refuses_defective_matrix():
    with pytest.raises(ValueError, match="repeated"):
        MS.eigenvalue_sensitivity([[1.0, 1.0], [0.0, 1.0]])


def test_root_sweep_is_continuous():
    sweep = MS.root_sweep(CONV, "M_q", np.linspace(-3.0, -1.0, 50))
    steps = np.abs(np.diff(sweep.roots, axis=0))
    assert steps.max() < 0.1  # each root moves little per step when tracked


def test_root_coalescences_are_double_roots_where_the_pair_count_changes():
    # the constructed aft-c.g. set: short period turns real, phugoid turns real, then a
    # short-period and a phugoid real root merge into the third oscillatory pair
    third = CONV.replace(M_w=0.0048)
    found = MS.root_coalescences(third, "M_w", np.linspace(-0.05, 0.0055, 600))
    assert found.size == 3

    def pairs(v):
        lam = np.linalg.eigvals(M.longitudinal_matrix(third.replace(M_w=v)))
        return int(np.sum(lam.imag > 1e-9))

    assert [pairs(v - 1e-6) for v in found] == [2, 1, 0]
    assert [pairs(v + 1e-6) for v in found] == [1, 0, 1]
    for v in found:   # a double root: the two nearest eigenvalues coincide to sqrt(eps)
        lam = np.sort(np.linalg.eigvals(M.longitudinal_matrix(third.replace(M_w=v))).real)
        assert np.min(np.diff(lam)) < 1e-5 * np.max(np.abs(lam))


def test_state_matrix_dispatches_and_refuses_other_types():
    lat = M.LateralDerivatives(-0.1, -5.0, -1.0, 0.3, 1.0, -0.05, -0.2, U0=100.0)
    np.testing.assert_array_equal(M.state_matrix(CONV), M.longitudinal_matrix(CONV))
    np.testing.assert_array_equal(M.state_matrix(lat), M.lateral_matrix(lat))
    with pytest.raises(TypeError, match="derivatives"):
        M.state_matrix({"X_u": 1.0})
