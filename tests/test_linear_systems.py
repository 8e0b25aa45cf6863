"""Tests of flightlib.linear_systems (Etkin ch. 3: transfer matrix, modes, random input)."""

import control
import numpy as np
import pytest
import scipy.integrate
import scipy.linalg
import scipy.signal
from hypothesis import given, settings
from hypothesis import strategies as st

from flightlib.linear_systems import (
    adjugate,
    adjugate_eigenvectors,
    adjugate_polynomial,
    autonomous_solution,
    chain_factors,
    characteristic_adjugate,
    characteristic_polynomial,
    eigensystem,
    modal_properties,
    modal_residues,
    mode_time_history,
    natural_characteristic_matrix,
    output_spectrum,
    reciprocal_basis,
    second_order_system,
    spectral_mean_square,
    state_space,
    transfer_matrix,
    white_noise_covariance,
)


def _random_stable(rng, n, r=2):
    """A random n x n matrix shifted to be stable, and an n x r input matrix."""
    A = rng.normal(size=(n, n))
    A -= (np.max(np.linalg.eigvals(A).real) + rng.uniform(0.2, 1.0)) * np.eye(n)
    return A, rng.normal(size=(n, r))


# -- transfer matrix (3.2,23) -------------------------------------------------------------
def test_transfer_matrix_matches_ss2tf():
    rng = np.random.default_rng(3)
    A, C = _random_stable(rng, 4)
    s = np.array([0.3 + 1.1j, -0.2 + 0.0j, 2.0 - 0.5j])
    G = transfer_matrix(A, C, s)
    assert G.shape == (4, 2, 3)
    for j in range(2):
        tf = control.ss2tf(A, C[:, [j]], np.eye(4), np.zeros((4, 1)))
        for i in range(4):
            num, den = tf.num[i][0], tf.den[i][0]
            ref = np.polyval(num, s) / np.polyval(den, s)
            # ss2tf goes through polynomial coefficients: agreement to ~1e-10 relative
            assert np.allclose(G[i, j], ref, rtol=1e-9)


def test_transfer_matrix_scalar_s_and_static_gain():
    # (3.2,5)-(3.2,6): G = 1/(s^2 + 2 zeta omega_n s + omega_n^2), K = G(0) = 1/omega_n^2
    A, C = second_order_system([[1.0]], [[2 * 0.3 * 2.0]], [[4.0]], [[1.0]])
    G0 = transfer_matrix(A, C, 0.0)
    assert G0.shape == (2, 1)
    assert np.isclose(G0[1, 0], 0.25, rtol=1e-15) and abs(G0[0, 0]) < 1e-15


def test_transfer_matrix_equals_python_control_frequency_response():
    rng = np.random.default_rng(4)
    A, C = _random_stable(rng, 3, r=1)
    omega = np.geomspace(0.1, 10.0, 7)
    resp = control.frequency_response(state_space(A, C), omega)
    G = transfer_matrix(A, C, 1j * omega)
    assert np.allclose(G[:, 0, :], resp.complex[:, 0, :], rtol=1e-12)


def test_natural_form_matches_canonical_form():
    # (3.2,13)-(3.2,19): rows (x, y) of (sI - A)^{-1} C are B(s)^{-1}, rows (u, v) are s B^{-1};
    # |sI - A| = |B(s)| for M = I
    M = np.eye(2)
    D = np.array([[0.4, 0.1], [0.2, 0.3]])
    K = np.array([[3.0, -1.0], [-0.5, 2.0]])
    F = np.eye(2)
    A, C = second_order_system(M, D, K, F)
    for s in (0.7j, 0.3 + 1.2j, -0.1 + 2.0j):
        G = transfer_matrix(A, C, s)
        Binv = np.linalg.inv(natural_characteristic_matrix(M, D, K, s))
        assert np.allclose(G[2:], Binv, rtol=1e-12)
        assert np.allclose(G[:2], s * Binv, rtol=1e-12)
        f = np.polyval(characteristic_polynomial(A), s)
        assert np.isclose(f, np.linalg.det(natural_characteristic_matrix(M, D, K, s)),
                          rtol=1e-12)


def test_characteristic_polynomial_matches_np_poly():
    # (3.3,6): companion of (s+1)(s+2)(s+3)
    A = np.array([[0, 1, 0], [0, 0, 1], [-6, -11, -6]], float)
    assert np.allclose(characteristic_polynomial(A), [1, 6, 11, 6], rtol=1e-13)


# -- adjugate and eigenvectors (3.3,15)-(3.3,20) ----------------------------------------
@settings(max_examples=60, deadline=None)
@given(st.integers(1, 6), st.integers(0, 2**32 - 1))
def test_adjugate_identity(n, seed):
    # B adj B = |B| I (3.3,17)-(3.3,18), for complex B
    rng = np.random.default_rng(seed)
    B = rng.normal(size=(n, n)) + 1j * rng.normal(size=(n, n))
    adj = adjugate(B)
    assert np.allclose(B @ adj, np.linalg.det(B) * np.eye(n), atol=1e-10 * max(1, abs(
        np.linalg.det(B))) * n)


def test_adjugate_of_singular_and_cofactors():
    M = np.array([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0]])  # rank 2
    # hand cofactors: adj M = [[-3, 6, -3], [6, -12, 6], [-3, 6, -3]]
    assert np.allclose(adjugate(M), [[-3, 6, -3], [6, -12, 6], [-3, 6, -3]], atol=1e-12)


def test_adjugate_polynomial_reproduces_adjugate():
    rng = np.random.default_rng(5)
    A = rng.normal(size=(4, 4))
    P = adjugate_polynomial(A)
    s = 0.4 - 0.9j
    direct = characteristic_adjugate(A, s)
    poly = sum(P[k] * s ** (3 - k) for k in range(4))
    assert np.allclose(direct, poly, rtol=1e-11)


@settings(max_examples=60, deadline=None)
@given(st.integers(2, 6), st.integers(0, 2**32 - 1))
def test_adjugate_eigenvectors_parallel_to_numpy(n, seed):
    # (3.3,19): each nonzero column of adj(lambda I - A) is an eigenvector
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(n, n))
    lam, W = np.linalg.eig(A)
    gaps = np.abs(lam[:, None] - lam[None, :]) + np.eye(n)
    if np.min(gaps) < 1e-3:  # near-repeated roots: eigenvectors ill-conditioned
        return
    for k in range(n):
        u = adjugate_eigenvectors(A, lam[k])[:, 0]
        cos = abs(np.vdot(u, W[:, k])) / np.linalg.norm(W[:, k])
        # eigenvector error ~ eps * cond / gap; 1e-7 is generous for gaps >= 1e-3
        assert cos > 1 - 1e-7
        assert np.allclose(A @ u, lam[k] * u, atol=1e-7 * max(1, np.linalg.norm(A)))


def test_repeated_roots_cases():
    # case (i): Jordan block, adj B(lambda) = [[0, 1], [0, 0]] != 0, one eigenvector (1, 0)
    u = adjugate_eigenvectors([[2.0, 1.0], [0.0, 2.0]], 2.0)
    assert u.shape == (2, 1) and np.allclose(u[:, 0], [1, 0])
    # case (ii): A = lambda I, adj B(lambda) = 0, d/ds adj = I gives two eigenvectors
    u = adjugate_eigenvectors(3.0 * np.eye(2), 3.0)
    assert u.shape == (2, 2) and abs(np.linalg.det(u)) > 0.99
    # case (iii): A = lambda I (3x3), adj = (s - lambda)^2 I: the second derivative
    u = adjugate_eigenvectors(-1.0 * np.eye(3), -1.0)
    assert u.shape == (3, 3)
    with pytest.raises(ValueError, match="diagonalisable"):
        eigensystem([[2.0, 1.0], [0.0, 2.0]])


def test_adjugate_rule_fails_for_two_jordan_blocks():
    # blockdiag(J2, J2) at -1: adj B and d/ds adj B are both null, g = 2; Etkin's rule
    # ("higher derivatives for more") would return NaN columns: a clear error instead
    J2 = np.array([[-1.0, 1.0], [0.0, -1.0]])
    A = scipy.linalg.block_diag(J2, J2)
    with pytest.raises(ValueError, match="A has 2 independent eigenvectors"):
        adjugate_eigenvectors(A, -1.0)
    # a single Jordan block beside a simple root still works (case i)
    u = adjugate_eigenvectors(scipy.linalg.block_diag(J2, [[-2.0]]), -1.0)
    assert u.shape == (3, 1) and np.allclose(np.abs(u[:, 0]), [1, 0, 0])


def test_reciprocal_basis_is_adjoint_eigenvectors():
    # V^T U = I and A^T v_i = lambda_i v_i (adjoint system, section 3.3)
    rng = np.random.default_rng(6)
    A = rng.normal(size=(5, 5))
    es = eigensystem(A)
    assert np.allclose(es.V.T @ es.U, np.eye(5), atol=1e-10)
    for i in range(5):
        assert np.allclose(A.T @ es.V[:, i], es.eigenvalues[i] * es.V[:, i], atol=1e-9)
    assert np.allclose(es.diagonalised(A), np.diag(es.eigenvalues), atol=1e-9)  # (3.3,45)


def test_symmetric_matrix_has_orthogonal_eigenvectors():
    # (3.3,20): self-adjoint system
    rng = np.random.default_rng(7)
    X = rng.normal(size=(4, 4))
    es = eigensystem(X + X.T)
    G = es.U.conj().T @ es.U
    assert np.allclose(G, np.diag(np.diag(G)), atol=1e-10)


# -- autonomous solution (3.3,9)-(3.3,13), (3.3,49)-(3.3,50) ------------------------------
def test_residues_sum_to_identity():
    A = np.array([[0, 1, 0], [0, 0, 1], [-6, -11, -6]], float)
    _, R = modal_residues(A)
    assert np.allclose(R.sum(axis=0), np.eye(3), atol=1e-12)


@settings(max_examples=40, deadline=None)
@given(st.integers(1, 6), st.integers(0, 2**32 - 1))
def test_three_solutions_agree(n, seed):
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(n, n))
    lam = np.linalg.eigvals(A)
    if n > 1 and np.min(np.abs(lam[:, None] - lam[None, :]) + np.eye(n)) < 1e-2:
        return  # the modal sum divides by f'(lambda), ill-conditioned near repeated roots
    y0 = rng.normal(size=n)
    t = np.linspace(0.0, 2.0, 9)
    ref = autonomous_solution(A, y0, t, method="expm")
    scale = np.max(np.abs(ref)) + 1
    for method in ("modes", "eigenbasis"):
        y = autonomous_solution(A, y0, t, method=method)
        assert np.allclose(y, ref, atol=1e-8 * scale)  # conditioning of U, eps * cond(U)


def test_double_root_solution():
    # (3.3,34): y = [I - B(lambda) t] u e^{lambda t}, with B^2(lambda) = 0 (3.3,35)
    A = np.array([[-1.0, 1.0], [0.0, -1.0]])
    B = -np.eye(2) - A
    assert np.allclose(B @ B, 0)
    y0 = np.array([0.5, 2.0])
    t = np.linspace(0, 3, 7)
    ref = autonomous_solution(A, y0, t, method="expm")
    hand = np.stack([(np.eye(2) - B * ti) @ y0 * np.exp(-ti) for ti in t], axis=-1)
    assert np.allclose(ref, hand, rtol=1e-13)
    with pytest.raises(ValueError, match="distinct"):
        autonomous_solution(A, y0, t, method="modes")


# -- modal measures (3.3,25)-(3.3,29) -----------------------------------------------------
def test_modal_properties_hand_values():
    # lambda = -0.2 +- 1.5 i: t_half = ln2/0.2, T = 2 pi/1.5, N = 0.110 * 1.5/0.2,
    # delta = 2 pi 0.2/1.5, omega_n = sqrt(2.29), zeta = 0.2/omega_n
    p = modal_properties(-0.2 + 1.5j)
    assert np.isclose(p.time_to_half_or_double, 3.4657359, rtol=1e-7)
    assert np.isclose(p.period, 4.1887902, rtol=1e-7)
    assert np.isclose(p.cycles_to_half_or_double, 0.8274, rtol=1e-3)  # 0.110*7.5 = 0.825
    assert np.isclose(p.log_decrement, 0.8377580, rtol=1e-7)
    assert np.isclose(p.omega_n, 1.5132746, rtol=1e-7)
    assert np.isclose(p.zeta, 0.1321637, rtol=1e-6)
    assert p.oscillatory and not p.grows
    # delta = 2 pi zeta / sqrt(1 - zeta^2)
    assert np.isclose(p.log_decrement, 2 * np.pi * p.zeta / np.sqrt(1 - p.zeta**2))
    # real divergence: t_double = 0.693/lambda
    q = modal_properties(0.5)
    assert q.grows and not q.oscillatory and np.isclose(q.time_to_half_or_double, 1.386294)
    assert np.isnan(q.period) and np.isnan(q.zeta)
    # neutral oscillation: never halves
    z = modal_properties(2j)
    assert np.isinf(z.time_to_half_or_double) and z.log_decrement == 0.0


def test_modal_measures_from_simulation():
    # simulate a damped mode: peak ratio = e^{2 pi |n|/omega}, envelope halves in ln2/|n|
    lam = -0.15 + 2.0j
    A = np.array([[lam.real, -lam.imag], [lam.imag, lam.real]])  # real form (3.3,53)
    t = np.linspace(0.0, 12.0, 12001)
    y = autonomous_solution(A, [1.0, 0.0], t, method="expm")[0]
    peaks = np.flatnonzero((y[1:-1] > y[:-2]) & (y[1:-1] > y[2:])) + 1
    ratio = y[peaks[0]] / y[peaks[1]]
    p = modal_properties(lam)
    # peaks on a 1e-3 s grid: sampled peak low by <= omega^2 (5e-4)^2 / 2 = 5e-7 relative
    assert np.isclose(np.log(ratio), p.log_decrement, atol=2e-6)
    assert np.isclose(t[peaks[1]] - t[peaks[0]], p.period, atol=2e-3)


def test_mode_time_history_is_a_solution():
    # (3.3,14): started at its eigenvector a mode is a solution of y' = A y
    A = np.array([[-0.1, 2.0], [-1.0, -0.3]])
    es = eigensystem(A)
    t = np.linspace(0.0, 5.0, 11)
    y = mode_time_history(es.eigenvalues[0], es.U[:, 0], t)
    ref = autonomous_solution(A, y[:, 0], t, method="expm")
    assert np.allclose(y, ref, atol=1e-12)


# -- chain (3.4,3) and Fig. 3.8 ------------------------------------------------------------
def test_chain_factors_reproduce_polynomial_and_step():
    f = np.polymul(np.polymul([1, 0.5], [1, 0.4, 4.0]), np.polymul([1, 2.0], [1, 1.0, 1.0]))
    cf = chain_factors(f)
    prod = np.array([cf.leading])
    for lam in cf.real_roots:
        prod = np.polymul(prod, [1, -lam])
    for a, b in cf.quadratics:
        prod = np.polymul(prod, [1, a, b])
    assert np.allclose(prod, f, rtol=1e-10)
    # the chain of first- and second-order blocks has the step response of the whole G
    N = [1.0, 3.0]
    chain = control.tf(N, [1.0])
    for lam in cf.real_roots:
        chain = chain * control.tf([1.0], [1.0, -lam])
    for a, b in cf.quadratics:
        chain = chain * control.tf([1.0], [1.0, a, b])
    t = np.linspace(0, 20, 401)
    y1 = control.step_response(control.tf(N, f), timepts=t).outputs
    y2 = control.step_response(chain, timepts=t).outputs
    assert np.allclose(y1, y2, atol=1e-8)


# -- response to random input --------------------------------------------------------------
def test_lyapunov_matches_integrated_spectrum():
    # mean square of each state under white input: Lyapunov P_ii = int |G_i|^2 Phi0 d omega
    rng = np.random.default_rng(8)
    A, C = _random_stable(rng, 3, r=1)
    Phi0 = 0.7
    P = white_noise_covariance(A, C, Phi0)
    for i in range(3):
        def integrand(w, i=i):
            return float(np.abs(transfer_matrix(A, C, 1j * w)[i, 0]) ** 2 * Phi0)
        val, err = scipy.integrate.quad(integrand, -np.inf, np.inf, limit=400)
        assert np.isclose(P[i, i], val, rtol=1e-7)  # quad's own error estimate is smaller


def test_first_order_white_noise_closed_form():
    # y' = -y/T + x with Phi_x = Phi0: Phi_y = Phi0/(omega^2 + 1/T^2), <y^2> = pi Phi0 T
    T, Phi0 = 0.8, 2.0
    P = white_noise_covariance([[-1 / T]], [[1.0]], Phi0)
    assert np.isclose(P[0, 0], np.pi * Phi0 * T, rtol=1e-13)


def test_output_spectrum_mimo_and_grid_integral():
    rng = np.random.default_rng(9)
    A, C = _random_stable(rng, 3, r=2)
    Phi0 = np.array([[1.0, 0.3], [0.3, 0.5]])
    omega = np.concatenate(([0.0], np.geomspace(1e-4, 1e4, 20001)))
    G = transfer_matrix(A, C, 1j * omega)
    Phi_in = np.broadcast_to(Phi0[..., None], (2, 2, omega.size))
    Phi_y = output_spectrum(G, Phi_in)
    assert np.allclose(Phi_y, np.conj(np.swapaxes(Phi_y, 0, 1)), atol=1e-14)  # Hermitian
    ms = spectral_mean_square(omega, Phi_y)  # grid from 0: the even half doubled
    P = white_noise_covariance(A, C, Phi0)
    # diagonal: the tail beyond 1e4 rad/s is ~ |C|^2 Phi0 * 2/1e4 and the trapezoid error on
    # the log grid is far smaller; 1e-3 relative covers both for these unit-scale matrices
    assert np.allclose(np.real(np.diag(ms)), np.diag(P), rtol=1e-3)
    # SISO form is |G|^2 Phi
    g = G[0, 0]
    assert np.allclose(output_spectrum(g, np.full(omega.size, 2.0)), 2 * np.abs(g) ** 2)


def test_white_noise_simulation_matches_lyapunov():
    # seeded simulation: a discretised white noise of two-sided level Phi0 has variance
    # 2 pi Phi0 / dt per sample; the sample variance of y over N_eff independent blocks has
    # relative standard error sqrt(2/N_eff); allow 4 standard errors.
    rng = np.random.default_rng(10)
    a, Phi0, dt, n = 2.0, 0.5, 0.01, 400_000
    x = rng.normal(0.0, np.sqrt(2 * np.pi * Phi0 / dt), n)
    ad = np.exp(-a * dt)  # zero-order-hold step of y' = -a y + x
    y = scipy.signal.lfilter([(1 - ad) / a], [1.0, -ad], x)[1000:]
    P = white_noise_covariance([[-a]], [[1.0]], Phi0)[0, 0]
    # AR(1) with rho = ad: var of the sample variance is (2/N)(1 + rho^2)/(1 - rho^2) ~ 2/(N a dt)
    n_eff = y.size * dt * a
    assert abs(np.var(y) / P - 1) < 4 * np.sqrt(2 / n_eff)


# -- bad input -------------------------------------------------------------------------------
def test_bad_input_messages():
    with pytest.raises(ValueError, match="A must be a square"):
        transfer_matrix(np.ones((2, 3)), np.ones((2, 1)), 1j)
    with pytest.raises(ValueError, match="C must have 2 rows"):
        transfer_matrix(np.eye(2), np.ones((3, 1)), 1j)
    with pytest.raises(ValueError, match="A must be finite"):
        transfer_matrix([[np.nan]], [[1.0]], 1j)
    with pytest.raises(ValueError, match="eigenvalue"):
        transfer_matrix([[-1.0]], [[1.0]], -1.0)
    with pytest.raises(ValueError, match="y0"):
        autonomous_solution(np.eye(2), [1.0, 2.0, 3.0], [0.0])
    with pytest.raises(ValueError, match="method"):
        autonomous_solution(np.eye(2), [1.0, 2.0], [0.0], method="euler")
    with pytest.raises(ValueError, match="A must be stable"):
        white_noise_covariance([[0.5]], [[1.0]], 1.0)
    with pytest.raises(ValueError, match="Phi0"):
        white_noise_covariance(-np.eye(2), np.eye(2), 1.0)
    with pytest.raises(ValueError, match="D must have shape"):
        second_order_system(np.eye(2), np.eye(3), np.eye(2), np.eye(2))
    with pytest.raises(ValueError, match="F must have 2 rows"):
        second_order_system(np.eye(2), np.eye(2), np.eye(2), np.ones((3, 1)))
    with pytest.raises(ValueError, match="M must be invertible"):
        second_order_system(np.zeros((2, 2)), np.eye(2), np.eye(2), np.eye(2))
    with pytest.raises(ValueError, match="U must have independent"):
        reciprocal_basis(np.ones((2, 2)))
    with pytest.raises(ValueError, match="Phi_in"):
        output_spectrum(np.ones(3), np.ones(4))
    with pytest.raises(ValueError, match="omega must be strictly"):
        spectral_mean_square([0.0, 0.0, 1.0], np.ones(3))
    with pytest.raises(TypeError, match="eigenvalue"):
        modal_properties("1+2j")
    with pytest.raises(ValueError, match="coefficients"):
        chain_factors([0.0, 1.0, 2.0])
    with pytest.raises(ValueError, match="output"):
        state_space(np.eye(2), np.ones((2, 1)), output=np.ones((1, 3)))
