"""Tests of flightlib.propeller: Barlow (1970) §6-§7, eqs. (30)-(75), and the spectra beyond."""

import math

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from flightlib.propeller import (
    Propeller,
    azimuth_harmonics,
    blade_state,
    blade_sum,
    generic_three_blade,
    lines_from_simulation,
    load_spectrum,
    perturbation_matrix,
    point_lines,
    propeller_transfer_lines,
    simulate_gust_response,
    steady_loads,
    transform_T,
)
from flightlib.propeller import _element_forces as element_forces
from flightlib.turbulence import energy_spectrum, random_fourier_modes

PROP = generic_three_blade()


def _compare_series_with_simulation(prop, k, f_i, n_theta=64, n_samples=256):
    """Max relative error of eq. (75) lines against the time-domain FFT, and the largest line
    at a harmonic that is not a multiple of B (relative)."""
    lines = propeller_transfer_lines(prop, k, f_i, n_theta=n_theta)
    p, A = lines_from_simulation(prop, k, f_i, n_samples=n_samples)
    scale = np.abs(lines.amplitude).max()
    index = {int(q): i for i, q in enumerate(p)}
    inside = [q for q in lines.p if abs(q) < n_samples // 2]
    sim = np.stack([A[..., index[int(q)]] for q in inside], axis=-1)
    ser = lines.amplitude[..., [list(lines.p).index(q) for q in inside]]
    outside = np.abs(lines.amplitude[..., [abs(q) >= n_samples // 2 for q in lines.p]])
    assert outside.size == 0 or outside.max() < 1e-13 * scale       # grid covers every line
    off = np.abs(A[..., p % prop.blades != 0]).max() / scale
    return np.abs(sim - ser).max() / scale, off


# -- validation -------------------------------------------------------------------------------

@pytest.mark.parametrize("change, exc, name", [
    (dict(blades=0), ValueError, "blades"),
    (dict(blades=2.5), TypeError, "blades"),
    (dict(radius=0.0), ValueError, "radius"),
    (dict(radius=-1.0), ValueError, "radius"),
    (dict(chord=[0.08] * 32 + [np.nan]), ValueError, "chord"),
    (dict(twist=[0.3] * 32 + [np.inf]), ValueError, "twist"),
    (dict(chord=[0.08] * 5), ValueError, "chord"),
    (dict(eta=np.linspace(0.2, 0.9, 33)), ValueError, "eta"),
    (dict(advance_ratio=-0.1), ValueError, "advance_ratio"),
    (dict(advance_ratio=1.5), ValueError, "advance_ratio"),
    (dict(advance_ratio=np.nan), ValueError, "advance_ratio"),
    (dict(alpha_T=2.0), ValueError, "alpha_T"),
    (dict(sears="theodorsen"), ValueError, "sears"),
    (dict(lift_slope=0.0), ValueError, "lift_slope"),
])
def test_bad_geometry_and_operating_state(change, exc, name):
    with pytest.raises(exc, match=name):
        generic_three_blade(**change)


def test_windmilling_far_beyond_design_is_refused():
    # blades pitched to -0.6 rad at lambda = 0.3: the annuli would need lambda_0 < lambda / 2
    # (the vortex-ring state), where simple momentum theory has no solution
    prop = generic_three_blade(advance_ratio=0.3, twist=np.full(33, -0.6))
    with pytest.raises(ValueError, match="advance_ratio"):
        blade_state(prop)
    assert blade_state(generic_three_blade(advance_ratio=0.9)).lam0.min() > 0.45


def test_bad_call_arguments():
    with pytest.raises(ValueError, match="wavenumber"):
        propeller_transfer_lines(PROP, [0.1, 0.2])
    with pytest.raises(ValueError, match="frame"):
        perturbation_matrix(PROP, [0.0], frame="body")
    with pytest.raises(ValueError, match="alpha_T"):
        load_spectrum(PROP.replace(alpha_T=0.1), [1.0], sigma=1.0, scale=100.0)
    with pytest.raises(ValueError, match="harmonics"):
        propeller_transfer_lines(PROP.replace(sears="per-line"), [0.1, 0.2, 0.0],
                                 harmonics=azimuth_harmonics(PROP))
    with pytest.raises(ValueError, match="advance_ratio"):
        load_spectrum(PROP.replace(advance_ratio=0.0), [1.0], sigma=1.0, scale=100.0,
                      point=True)
    with pytest.raises(ValueError, match="sigma"):
        load_spectrum(PROP, [1.0], sigma=-1.0, scale=100.0, point=True)
    with pytest.raises(ValueError, match="scale"):
        load_spectrum(PROP, [1.0], sigma=1.0, scale=0.0, point=True)
    with pytest.raises(ValueError, match="model"):
        load_spectrum(PROP, [1.0], sigma=1.0, scale=10.0, model="kolmogorov", point=True)


# -- blade-sum factor, eqs. (72)-(74) -----------------------------------------------------------

def test_blade_sum_selection_rule():
    p = np.arange(-20, 21)
    for B in range(2, 7):
        numeric = np.exp(2j * np.pi * np.outer(p, np.arange(B)) / B).sum(axis=1)
        np.testing.assert_allclose(numeric, blade_sum(p, B), atol=1e-12)
    with pytest.raises(ValueError, match="blades"):
        blade_sum([1], 0)


@settings(deadline=None, max_examples=50)
@given(B=st.integers(1, 12), p=st.integers(-200, 200))
def test_blade_sum_is_B_on_multiples_only(B, p):
    assert blade_sum(p, B)[()] == (B if p % B == 0 else 0)


# -- blade-element model, eqs. (35)-(58) --------------------------------------------------------

def test_derivatives_against_sympy():
    lam, nu, beta, a, cd, sig = sp.symbols("lambda nu beta a c_D sigma", positive=True)
    V = sp.sqrt(lam**2 + nu**2)
    alpha = beta - sp.atan(lam / nu)
    X = sig / 2 * V * (a * alpha * nu - cd * lam)
    F = sig / 2 * V * (a * alpha * lam + cd * nu)
    # the one legible expression, eq. (35): -dF'/dlambda * 2 V / sigma (OCR numerator)
    legible = a * (lam * nu - 2 * alpha * lam**2 - alpha * nu**2) - cd * lam * nu
    assert sp.simplify(-sp.diff(F, lam) * 2 * V / sig - legible) == 0
    point = {lam: 0.3, nu: 0.8, beta: 0.45, a: 5.7, cd: 0.01, sig: 0.08}
    # our kernel at a station where lambda_0 = 0.3, nu_0 = 0.8: build a one-station propeller
    prop = Propeller(blades=1, radius=1.0, eta=[0.8 - 1e-9, 1.0], chord=[0.08, 0.08],
                     twist=[0.45, 0.45], lift_slope=5.7, drag=0.01, advance_ratio=0.3,
                     sears="none", n_radial=2)
    st_ = blade_state(prop)
    # replace the solved inflow by exactly 0.3, the point of the symbolic derivatives
    st_ = type(st_)(st_.eta * 0 + 0.8, st_.weight, st_.sigma, st_.beta, st_.lam0 * 0 + 0.3,
                    st_.u_i)
    theta = np.array([0.0, 1.0])
    h = perturbation_matrix(prop, theta, frame="hub", state=st_)[..., 0, :]   # (6, 3, 2)
    Fu = float(-sp.diff(F, lam).subs(point))
    Fn = float(sp.diff(F, nu).subs(point))
    Xu = float(-sp.diff(X, lam).subs(point))
    Xn = float(sp.diff(X, nu).subs(point))
    # the symbolic derivative against a central difference of F in lambda, step d: the
    # difference's error is d^2 |F'| / 6 to leading order, plus rounding eps |F| / d
    d = 1e-4
    F_of = sp.lambdify(lam, F.subs({k: v for k, v in point.items() if k is not lam}))
    Fu_cd = -(F_of(0.3 + d) - F_of(0.3 - d)) / (2 * d)
    bound = (d**2 * abs(float(sp.diff(F, lam, 3).subs(point))) / 6
             + np.finfo(float).eps * abs(float(F.subs(point))) / d)
    assert abs(Fu - Fu_cd) <= 2 * bound      # 2: the next term of the error series, at most
    s, c = np.sin(theta), np.cos(theta)
    np.testing.assert_allclose(h[0], [[Xu] * 2, Xn * s, -Xn * c], rtol=1e-12)    # (38)-(40)
    np.testing.assert_allclose(h[1], [Fu * s, Fn * s * s, -Fn * c * s], rtol=1e-12, atol=1e-16)
    np.testing.assert_allclose(h[2], [-Fu * c, -Fn * s * c, Fn * c * c], rtol=1e-12, atol=1e-16)


def test_derivatives_against_central_differences():
    # every column of the hub kernel against differences of the nonlinear element forces
    st_ = blade_state(PROP)
    theta = np.linspace(0, 2 * np.pi, 7, endpoint=False)
    h = perturbation_matrix(PROP.replace(sears="none"), theta, frame="hub", state=st_)
    eta = st_.eta[:, None]
    d = 1e-6

    def loads(du, dv, dw):
        lam = st_.lam0[:, None] - du
        nu = eta + dv * np.sin(theta) - dw * np.cos(theta)
        X, F = element_forces(PROP.lift_slope, PROP.drag, st_.sigma[:, None],
                              st_.beta[:, None], lam, nu)
        s, c = np.sin(theta), np.cos(theta)
        return np.stack([X, F * s, -F * c, -eta * F, eta * X * s, -eta * X * c])

    for j, e in enumerate(np.eye(3)):
        fd = (loads(*(d * e)) - loads(*(-d * e))) / (2 * d)
        # central difference error ~ d^2 f''' ~ 1e-12; rounding eps / d ~ 1e-10
        np.testing.assert_allclose(h[:, j], fd, rtol=1e-7, atol=1e-9)


def test_moments_are_r_cross_f():
    # eqs. (47)-(55) from r x F with r = eta (0, cos, sin), F = (X', F' sin, -F' cos)
    theta = np.linspace(0, 2 * np.pi, 9)
    h = perturbation_matrix(PROP, theta, frame="hub")
    eta = PROP.nodes[0][:, None]
    r = np.stack(np.broadcast_arrays(0 * eta * theta, eta * np.cos(theta), eta * np.sin(theta)))
    for j in range(3):
        moment = np.cross(r, h[:3, j], axis=0)
        np.testing.assert_allclose(h[3:, j], moment, rtol=1e-13, atol=1e-17)


def test_transform_T():
    # eq. (58): orthogonal with det 1, third row gives k_x sin(alpha) + k_z cos(alpha) of (61)
    for a in (0.0, 0.3, -1.0):
        T = transform_T(a)
        np.testing.assert_allclose(T @ T.T, np.eye(3), atol=1e-15)
        assert np.linalg.det(T) == pytest.approx(1.0, abs=1e-15)
        k = np.array([0.3, -0.2, 0.7])
        assert T[2] @ k == pytest.approx(k[0] * math.sin(a) + k[2] * math.cos(a), abs=1e-15)


def test_momentum_theory_is_satisfied():
    st_ = blade_state(PROP)
    X, _ = element_forces(PROP.lift_slope, PROP.drag, st_.sigma, st_.beta, st_.lam0, st_.eta)
    lam = PROP.advance_ratio
    # bisection to 2^-60 of the bracket: residual at rounding level
    np.testing.assert_allclose(PROP.blades * X, 4 * np.pi * st_.eta * st_.lam0 * (st_.lam0 - lam),
                               rtol=1e-12)
    # at a thrust-axis angle: Glauert's mass flux, axial and edgewise parts of the velocity
    prop = PROP.replace(alpha_T=0.4)
    st_ = blade_state(prop)
    X, _ = element_forces(prop.lift_slope, prop.drag, st_.sigma, st_.beta, st_.lam0, st_.eta)
    flux = np.hypot(st_.lam0, lam * math.sin(0.4))
    np.testing.assert_allclose(prop.blades * X, 4 * np.pi * st_.eta * flux * st_.u_i, rtol=1e-12)


# -- transfer lines, eq. (75), against the time-domain sweep -----------------------------------

@pytest.mark.parametrize("B", [2, 3, 4])
@pytest.mark.parametrize("alpha_deg", [0.0, 10.0])
@pytest.mark.parametrize("mode", ["none", "modulus"])
def test_series_agrees_with_time_domain_simulation(B, alpha_deg, mode):
    prop = PROP.replace(blades=B, alpha_T=math.radians(alpha_deg), sears=mode)
    # with alpha_T != 0 the kernel has all azimuth harmonics; 128 samples resolve them to 1e-15
    err, off = _compare_series_with_simulation(prop, [0.05, 0.4, 0.2], 0.3, n_theta=128)
    assert err < 1e-8            # the required accuracy; we get ~1e-15
    assert off < 1e-12           # B(p): nothing at harmonics that are not multiples of B


@settings(deadline=None, max_examples=10)
@given(kx=st.floats(-0.5, 0.5), ky=st.floats(-2.0, 2.0), kz=st.floats(-2.0, 2.0),
       f_i=st.floats(-2.0, 2.0))
def test_series_agrees_with_simulation_for_any_wave(kx, ky, kz, f_i):
    err, off = _compare_series_with_simulation(PROP, [kx, ky, kz], f_i)
    assert err < 1e-8 and off < 1e-12


def test_fig3_periodicity_of_the_propeller():
    # a frozen pattern with k_x = 0 and f_i = 0: loads repeat every 2 pi / B
    t = np.linspace(0, 2 * np.pi, 50)
    z0 = simulate_gust_response(PROP, [0.0, 0.3, 0.2], 0.0, t)
    z1 = simulate_gust_response(PROP, [0.0, 0.3, 0.2], 0.0, t + 2 * np.pi / PROP.blades)
    np.testing.assert_allclose(z1, z0, rtol=0, atol=1e-14 * np.abs(z0).max())


def test_stacked_wave_vectors_give_the_responses_one_by_one():
    # a stack of wave vectors is one call (the kernel evaluated once); each row must be the
    # response to its own wave vector alone, to rounding (einsum may order a sum by size)
    rng = np.random.default_rng(5)
    k = rng.normal(scale=[0.3, 2.0, 2.0], size=(7, 3))
    t = np.linspace(0, 2 * np.pi, 40)
    for prop in (PROP, generic_three_blade(alpha_T=0.2)):
        stacked = simulate_gust_response(prop, k, 0.4, t)
        single = np.array([simulate_gust_response(prop, kn, 0.4, t) for kn in k])
        assert stacked.shape == (7, 6, 3, t.size)
        np.testing.assert_allclose(stacked, single, rtol=0, atol=1e-14 * np.abs(single).max())
    with pytest.raises(ValueError, match="wavenumber"):
        simulate_gust_response(PROP, np.zeros((2, 4)), 0.0, t)


def test_small_in_plane_wavenumber_reduces_to_point_approximation():
    # k_a = 0: only n = 0 survives (J_n(0) = delta_n0), so the lines are the point matrix
    lines = propeller_transfer_lines(PROP, [0.2, 0.0, 0.0])
    p, A = point_lines(PROP)
    assert p.tolist() == [0]
    i0 = list(lines.p).index(0)
    np.testing.assert_allclose(lines.amplitude[..., i0], A[..., 0], atol=1e-15)
    others = np.delete(lines.amplitude, i0, axis=-1)
    assert np.abs(others).max() < 1e-15
    assert lines.f_eff == pytest.approx(2 * np.pi * 0.2 * PROP.advance_ratio)


def test_point_matrix_structure_and_two_blade_lines():
    _, A = point_lines(PROP)
    A = A[..., 0]
    # symmetry in axial flight: Y_v = Z_w, M_v = N_w; the cross terms average out
    assert A[1, 1] == pytest.approx(A[2, 2], rel=1e-13)
    assert A[4, 1] == pytest.approx(A[5, 2], rel=1e-13)
    mask = np.zeros((6, 3), bool)
    mask[[0, 1, 2, 3, 4, 5], [0, 1, 2, 0, 1, 2]] = True
    assert np.abs(A[~mask]).max() < 1e-15 * np.abs(A).max()
    # the per-line Sears factor keeps the rotational symmetry; at f_eff = 0 it leaves the axial
    # input quasi-static (X_u, L_u: the upwash -u is steady), not the in-plane one
    _, Ac = point_lines(PROP.replace(sears="per-line"), f_eff=0.7)
    assert Ac[2, 2, 0] == pytest.approx(Ac[1, 1, 0], rel=1e-13)
    _, A0 = point_lines(PROP.replace(sears="per-line"))
    _, Aq = point_lines(PROP.replace(sears="none"))
    np.testing.assert_allclose(A0[[0, 3], 0], Aq[[0, 3], 0], rtol=1e-14)
    assert abs(A0[2, 2, 0]) < 0.95 * abs(Aq[2, 2, 0])
    # B = 2: the l = +-2 harmonics survive as 2P lines for a uniform in-plane gust
    p2, A2 = point_lines(PROP.replace(blades=2))
    assert p2.tolist() == [-2, 0, 2]
    assert abs(A2[2, 2, 0]) > 0.1 * abs(A2[2, 2, 1])


def test_zero_frequency_normal_force_is_linear_in_thrust_axis_angle():
    # §7.2.5 (lost): a gust w at alpha_T = 0 is the flow at alpha_T = -w/U, so
    # dZ/dalpha_T = -lambda Z_w and dN/dalpha_T = -lambda N_w (quasi-static)
    prop = PROP.replace(sears="none")
    _, A = point_lines(prop)
    d = 1e-3
    slope = (steady_loads(prop.replace(alpha_T=d)) - steady_loads(prop.replace(alpha_T=-d))) / (
        2 * d)
    lam = prop.advance_ratio
    # central difference: O(d^2) = 1e-6 relative
    assert slope[2] == pytest.approx(-lam * A[2, 2, 0], rel=1e-5)
    assert slope[5] == pytest.approx(-lam * A[5, 2, 0], rel=1e-5)


# -- turbulence and spectra (the extension beyond eq. (75)) -------------------------------------

def test_point_spectrum_integrates_to_its_variance():
    f = np.concatenate([-np.geomspace(1e3, 1e-6, 6000), np.geomspace(1e-6, 1e3, 6000)])
    S = load_spectrum(PROP, f, sigma=2.0, scale=300.0, model="dryden", point=True)
    area = np.trapezoid(S.psd, f, axis=-1)
    # Dryden tails ~ f^-2: the truncation at |f| = 1e3 leaves ~1e-5 of the variance
    np.testing.assert_allclose(area, S.variance, rtol=1e-3)
    _, A = point_lines(PROP)
    np.testing.assert_allclose(S.rms[2], abs(A[2, 2, 0]) * 2.0 / PROP.tip_speed, rtol=1e-12)


def test_spectra_scale_with_gust_intensity_squared():
    f = np.linspace(0, 7, 15)
    S1 = load_spectrum(PROP, f, sigma=1.0, scale=30.0)
    S3 = load_spectrum(PROP, f, sigma=3.0, scale=30.0)
    np.testing.assert_allclose(S3.psd, 9 * S1.psd, rtol=1e-10)
    np.testing.assert_allclose(S3.rms, 3 * S1.rms, rtol=1e-10)
    np.testing.assert_allclose(S3.rms_fraction, 3 * S1.rms_fraction, rtol=1e-10)


def test_full_spectrum_tends_to_point_approximation_for_large_scale():
    # as L/R grows the variance goes over to the point value
    point = load_spectrum(PROP, [0.0], sigma=1.0, scale=30.0, point=True).variance
    gaps = []
    for scale in (3.0, 30.0, 300.0, 3000.0):
        full = load_spectrum(PROP, [0.0], sigma=1.0, scale=scale).variance
        gaps.append(np.abs(full[[2, 5]] / point[[2, 5]] - 1).max())
    assert all(b < a for a, b in zip(gaps, gaps[1:], strict=False))
    assert gaps[-1] < 0.02
    # the share of the variance at wavelengths below the disk size falls as (R/L)^(2/3) in the
    # von Karman inertial range: a factor 10^(2/3) = 4.6 per decade of L (3.5 to 6 allowed,
    # the first decade is not yet asymptotic)
    for a, b in zip(gaps[1:], gaps[2:], strict=False):
        assert 3.5 < a / b < 6.0


def test_full_spectrum_peaks_at_blade_frequencies_and_is_even():
    f = np.linspace(-7.5, 7.5, 301)               # step 0.05 shaft orders
    S = load_spectrum(PROP, f, sigma=1.0, scale=10.0)
    np.testing.assert_allclose(S.psd, S.psd[:, ::-1], rtol=1e-9)    # real system: even in f
    # Peaks at f = qB within one bin. The first (q = 1) is a cusp
    # exactly there; the second is broad (its lines need J_4 and higher, i.e. k_a ~ 0.6/R, so
    # they spread over ~1 shaft order) and its maximum sits 0.2 above 6, pushed by the tail of
    # the q = 1 peak and by the u-(v, w) coupling term (odd in k_x). Assert 0.25 for q = 2.
    for q, tol in ((1, 0.05 + 1e-9), (2, 0.25)):
        window = np.abs(f - 3 * q) < 1.0
        psd = S.psd[2, window]
        i = np.argmax(psd)
        assert abs(f[window][i] - 3 * q) <= tol
        assert psd[i] > 1.05 * psd.min()                     # a real local maximum
    df = f[1] - f[0]
    # the grid sum misses the tails beyond |f| = 7.5: it must stay below the variance
    assert np.sum(S.psd[2]) * df < S.variance[2]


@pytest.mark.slow
@pytest.mark.parametrize("mode", ["modulus", "per-line"])
def test_full_spectrum_against_brute_force_wavenumber_integral(mode):
    # independent route: eq. (75) lines from propeller_transfer_lines (scipy Bessel functions,
    # and for "per-line" its own Sears factor term by term) at each wave vector, the tensor
    # Phi_ij = E/(4 pi k^2)(delta_ij - k_i k_j/k^2) written out, and
    # S(f) = sum_p int A_p Phi A_p^H dk_y dk_z / (2 pi lambda) at k_x = (f - p)/(2 pi lambda)
    prop = PROP.replace(n_radial=48, sears=mode)
    f0, scale, sigma = 3.3, 10.0, 1.0
    S = load_spectrum(prop, [f0], sigma=sigma, scale=scale, p_max=6)
    harmonics = None if mode == "per-line" else azimuth_harmonics(prop)
    sig, ell = sigma / prop.tip_speed, scale / prop.radius
    lam = prop.advance_ratio
    edges = np.geomspace(1e-5, 20.0, 25)
    x, w = np.polynomial.legendre.leggauss(4)
    ka = (0.5 * (edges[1:, None] - edges[:-1, None]) * (x + 1) + edges[:-1, None]).ravel()
    wk = (0.5 * (edges[1:, None] - edges[:-1, None]) * w).ravel()
    th = 2 * np.pi * np.arange(8) / 8        # exact: the integrand has degree <= 6 in angle
    total = np.zeros(6)
    for kai, wki in zip(ka, wk, strict=True):
        for t in th:
            ky, kz = kai * math.cos(t), kai * math.sin(t)
            lines = None
            for p in range(-6, 7, 3):
                kx = (f0 - p) / (2 * np.pi * lam)
                kvec = np.array([kx, ky, kz])
                if lines is None or lines.f_eff != 2 * np.pi * kx * lam:
                    lines = propeller_transfer_lines(prop, kvec, 0.0, p_max=6,
                                                     harmonics=harmonics)
                A = lines.amplitude[..., list(lines.p).index(p)]
                K = 2 * np.pi * kvec                                   # rad per R
                Kn = np.linalg.norm(K)
                E = energy_spectrum(Kn, sig, ell)[()]
                Phi = (2 * np.pi) ** 3 * E / (4 * np.pi * Kn**2) * (
                    np.eye(3) - np.outer(K, K) / Kn**2)
                total += np.real(np.einsum("ri,ij,rj->r", A, Phi, A.conj())) * kai * wki \
                    * (2 * np.pi / th.size)
    brute = total / (2 * np.pi * lam)
    # two quadratures of different design; agreement to 1e-3 (the k_a rules differ)
    np.testing.assert_allclose(S.psd[:, 0], brute, rtol=2e-3, atol=1e-6 * brute.max())


@pytest.mark.slow
def test_variance_against_monte_carlo_random_fourier_modes():
    # a seeded Monte Carlo of the time-domain route, independent of the
    # series, the polar k-integral and the tensor algebra. The isotropic field is a sum of N
    # random Fourier modes: |k| drawn from E(k), direction uniform on the sphere, velocity
    # direction uniform in the plane normal to k (incompressible), amplitude^2 = 6 sigma^2 / N
    # (so each component has variance sigma^2). Each mode is swept by the blades with
    # simulate_gust_response (eq. (57)); over one revolution on a periodic grid the mean square
    # of its response is exactly sum_p |A_p e|^2, and the sum over modes estimates the variance.
    prop = generic_three_blade()
    sigma, scale = 1.0, 15.0
    sig, ell = sigma / prop.tip_speed, scale / prop.radius
    full = load_spectrum(prop, [0.0], sigma=sigma, scale=scale).variance
    point = load_spectrum(prop, [0.0], sigma=sigma, scale=scale, point=True).variance
    rng = np.random.default_rng(2026)
    k_max = 10.0                        # cycles/R; 98.4 % of the energy lies below it at L/R = 10
    n_modes = 600
    modes = random_fourier_modes(n_modes, sig, ell, k_max, rng)
    fraction = modes.energy_fraction
    theta = 2 * np.pi * np.arange(192) / 192      # > 2 (2 pi k_max + 25): no line aliases
    z = np.einsum("nrjt,nj->nrt", simulate_gust_response(prop, modes.wavevector, 0.0, theta),
                  modes.direction)
    terms = 0.5 * 6 * sig**2 * fraction * np.mean(np.abs(z) ** 2, axis=-1)
    mc, err = terms.mean(axis=0), terms.std(axis=0) / np.sqrt(n_modes)
    for r in (0, 2, 3, 5):                       # X, Z, L, N
        # 3 standard errors; the small scales beyond k_max bias the estimate low by much less
        assert abs(mc[r] - full[r]) < 3 * err[r]
    # and the Monte Carlo sees the three-dimensional effect the point approximation misses
    assert abs(mc[5] - point[5]) > 5 * err[5]


# -- the per-line Sears factor ------------------------------------------------------------------

def test_disk_spectrum_with_per_line_factor():
    prop = PROP.replace(sears="per-line")
    quasi = PROP.replace(sears="none")
    # a chord 1e-6 of the standard one: every reduced frequency -> 0, S -> 1 and the spectrum
    # is the quasi-static one, to S = 1 - O(k log k) with k ~ 1e-6 x (f + 2) x 0.1
    # (the lines to |p| = 6 on both sides: the limit holds line by line)
    tiny = prop.replace(chord=prop.chord * 1e-6)
    a = load_spectrum(tiny, [0.0, 3.0], sigma=1.0, scale=15.0, p_max=6)
    b = load_spectrum(tiny.replace(sears="none"), [0.0, 3.0], sigma=1.0, scale=15.0, p_max=6)
    np.testing.assert_allclose(a.psd, b.psd, rtol=1e-5)
    np.testing.assert_allclose(a.variance, b.variance, rtol=1e-5)
    # the variance (a k_x integral on one side, doubled by that symmetry) against the f
    # integral of the spectrum on Gauss-Legendre panels broken at the blade-frequency cusps; the
    # same panels applied to the quasi-static spectrum, whose variance the two-sided k_x
    # integral gives, measure the panel rule's error, and the smooth bounded factor S cannot
    # make it more than a few times larger. One call per factor: the variance does not depend
    # on the output frequencies asked for, and four more of them, in +-pairs, serve the
    # evenness check. Both sides keep the lines to |p| = 18 (six blade orders): the variance
    # and the f integral are compared for one set of lines, and the panels reach 18 orders
    # beyond the last of them (the default, lines to |p| = 42 for f up to 36, would end the
    # panels before its last lines and cost twice as much)
    edges = np.array([0, 0.003, 0.01, 0.03, 0.1, 0.3, 1, 2, 3, 4.5, 6, 7.5, 9, 12, 15, 18, 24,
                      36])
    x, w = np.polynomial.legendre.leggauss(8)
    nodes = (0.5 * np.diff(edges)[:, None] * (x + 1) + edges[:-1, None]).ravel()
    weights = (0.5 * np.diff(edges)[:, None] * w).ravel()
    pairs = np.array([-4.2, -0.7, 0.7, 4.2])
    S_q = load_spectrum(quasi, nodes, sigma=1.0, scale=15.0, p_max=18)
    S_p = load_spectrum(prop, np.concatenate([nodes, pairs]), sigma=1.0, scale=15.0, p_max=18)
    # real loads: the spectrum is even in f (H(-f) = H*(f) is kept line by line)
    even = S_p.psd[:, nodes.size:]
    np.testing.assert_allclose(even, even[:, ::-1], rtol=1e-12)
    errors = [np.abs(2 * S.psd[[0, 2, 5], :nodes.size] @ weights / S.variance[[0, 2, 5]] - 1)
              for S in (S_q, S_p)]
    assert np.all(errors[1] < 3 * errors[0] + 1e-6)
    # and the factor lowers every load's variance (|S| < 1 away from f = 0)
    assert np.all(S_p.variance[[0, 2, 3, 5]] < S_q.variance[[0, 2, 3, 5]])


def test_per_line_sears_keeps_conjugate_symmetry_and_tends_to_quasi_static():
    # real kernel: the wave (-k, -f_i) must give the conjugate lines, p -> -p (H(-f) = H*(f))
    prop = PROP.replace(sears="per-line")
    k = np.array([0.05, 0.4, 0.2])
    one = propeller_transfer_lines(prop, k, 0.3)
    other = propeller_transfer_lines(prop, -k, -0.3)
    assert one.p.tolist() == (-other.p[::-1]).tolist()
    scale = np.abs(one.amplitude).max()
    np.testing.assert_allclose(other.amplitude[..., ::-1], np.conj(one.amplitude),
                               atol=1e-14 * scale)
    # a chord 1e-6 of the standard one: every reduced frequency -> 0 and S -> 1
    tiny = prop.replace(chord=prop.chord * 1e-6)
    ref = tiny.replace(sears="none")
    a, b = (propeller_transfer_lines(x, k, 0.3).amplitude for x in (tiny, ref))
    np.testing.assert_allclose(a, b, atol=1e-5 * np.abs(b).max())      # S = 1 - O(k log k)


def test_per_line_sears_uses_each_lines_frequency():
    # lift only: with k_a = 0 (n = 0) the axial gust u is met at f_eff, so X_u carries
    # S(f_eff sigma / 2 V0) exactly, station by station
    prop = PROP.replace(sears="per-line", drag=0.0, n_radial=2)
    st_ = blade_state(prop)
    f_eff = 1.7
    _, A = point_lines(prop, f_eff=f_eff)
    _, Aq = point_lines(prop.replace(sears="none"))
    from flightlib.aerodynamics import sears
    S = sears(f_eff * st_.sigma / (2 * np.hypot(st_.lam0, st_.eta)))
    h = azimuth_harmonics(prop.replace(sears="none"))[1][0, 0, 2]      # X_u, l = 0
    expected = prop.blades * np.sum(h * S * prop.nodes[1])
    assert A[0, 0, 0] == pytest.approx(expected, rel=1e-12)
    assert abs(A[0, 0, 0]) < abs(Aq[0, 0, 0])


def test_per_line_sears_meets_the_in_plane_gust_at_one_cycle_per_revolution():
    # a steady uniform cross-flow w (f_eff = 0, k = 0): each section's upwash -w cos(theta)
    # varies once per revolution, so the lift part of Z_w is scaled by Re S(k_r), k_r =
    # sigma / 2 V0, station by station (the harmonics at +-1 carry S(k_r) and its conjugate),
    # while the drag part stays quasi-static; the same holds for the disk series at k = 0
    prop = PROP.replace(sears="per-line")
    quasi = prop.replace(sears="none")
    st_ = blade_state(quasi)
    from flightlib.aerodynamics import sears
    S = sears(st_.sigma / (2 * np.hypot(st_.lam0, st_.eta)))
    lift = azimuth_harmonics(quasi, part="lift")[1][2, 2, 2]             # Z_w, l = 0
    drag = azimuth_harmonics(quasi, part="drag")[1]
    l_d = azimuth_harmonics(quasi, part="drag")[0].tolist()
    expected = prop.blades * np.sum((lift * S.real + drag[2, 2, l_d.index(0)]) * prop.nodes[1])
    _, A = point_lines(prop)
    assert A[2, 2, 0] == pytest.approx(expected, rel=1e-12)
    lines = propeller_transfer_lines(prop, [0.0, 0.0, 0.0], 0.0)
    assert lines.amplitude[2, 2, lines.p == 0][0] == pytest.approx(expected, rel=1e-12)
    # and the lift pieces add up to the lift part of the kernel
    from flightlib.propeller import _split_harmonics
    l, _, h_lift, _ = _split_harmonics(prop)
    np.testing.assert_allclose(h_lift.sum(axis=0), azimuth_harmonics(quasi, part="lift")[1],
                               atol=1e-15)


def test_point_spectrum_with_per_line_factor_integrates_to_its_variance():
    f = np.concatenate([-np.geomspace(1e4, 1e-6, 6000), np.geomspace(1e-6, 1e4, 6000)])
    S = load_spectrum(PROP.replace(sears="per-line"), f, sigma=2.0, scale=30.0, model="dryden",
                      point=True)
    area = np.trapezoid(S.psd, f, axis=-1)
    # Dryden tails ~ f^-2: the truncation at |f| = 1e4 leaves ~1e-5 of the variance;
    # the trapezoid on 6000 geometric points per side errs by ~1e-5 too
    np.testing.assert_allclose(area, S.variance, rtol=1e-3)
    quasi = load_spectrum(PROP.replace(sears="none"), [0.0], sigma=2.0, scale=30.0, point=True)
    assert np.all(S.variance[[0, 2]] < quasi.variance[[0, 2]])


def test_kernel_parts_add_up_and_lift_part_is_linear_in_the_lift_slope():
    theta = np.linspace(0, 2 * np.pi, 7)
    prop = PROP.replace(sears="none", alpha_T=0.2)
    total = perturbation_matrix(prop, theta)
    lift = perturbation_matrix(prop, theta, part="lift")
    drag = perturbation_matrix(prop, theta, part="drag")
    np.testing.assert_allclose(lift + drag, total, atol=1e-15)
    # the drag part does not depend on the lift slope at a fixed reference flow
    st_ = blade_state(prop)
    other = perturbation_matrix(prop.replace(lift_slope=2 * prop.lift_slope), theta, state=st_,
                                part="drag")
    np.testing.assert_allclose(other, drag, atol=1e-15)
    # and with the 1/rev modulus only the lift part changes
    mod = perturbation_matrix(prop.replace(sears="modulus"), theta, part="drag")
    np.testing.assert_allclose(mod, drag, atol=1e-15)


def test_one_blade_sweep_sums_to_the_propeller_and_obeys_the_blade_sum():
    # blade=m sweeps blade m alone; the B blades add up to the full sweep, and blade 1's lines
    # times B(p) are the full lines (eq. (74)), at a thrust-axis angle (every harmonic present)
    prop = generic_three_blade(sears="none", alpha_T=math.radians(10))
    wave, t1 = [0.05, 0.4, 0.2], 2 * np.pi * np.arange(64) / 64
    parts = [simulate_gust_response(prop, wave, 0.3, t1, blade=m) for m in (1, 2, 3)]
    whole = simulate_gust_response(prop, wave, 0.3, t1)
    np.testing.assert_allclose(sum(parts), whole, rtol=0, atol=1e-14 * np.abs(whole).max())
    p, one = lines_from_simulation(prop, wave, 0.3, n_samples=64, blade=1)
    _, full = lines_from_simulation(prop, wave, 0.3, n_samples=64)
    np.testing.assert_allclose(full, one * blade_sum(p, 3), rtol=0,
                               atol=1e-12 * np.abs(full).max())
    with pytest.raises(ValueError, match="blade"):
        simulate_gust_response(prop, wave, 0.3, t1, blade=4)


@pytest.mark.parametrize("gamma", [0.02, 0.1])
def test_decorrelated_point_spectrum_is_the_lorentzian_of_the_summed_width(gamma):
    # Dryden thrust in the point approximation: the frozen spectrum is the Lorentzian of
    # half-width c = lambda R / L; convolved with the Lorentzian of gamma it has c + gamma
    from flightlib.propeller import point_load_spectrum
    prop = generic_three_blade(sears="none")
    f = np.geomspace(1e-3, 10, 40)
    S = point_load_spectrum(prop, f, sigma=3.0, scale=100.0, model="dryden",
                            decorrelation=gamma)
    c = prop.advance_ratio * prop.radius / 100.0 + gamma
    X_u, sig = point_lines(prop)[1][0, 0, 0], 3.0 / prop.tip_speed
    np.testing.assert_allclose(S.psd[0], X_u**2 * sig**2 * (c / np.pi) / (c**2 + f**2),
                               rtol=1e-6)
    frozen = point_load_spectrum(prop, f, sigma=3.0, scale=100.0, model="dryden")
    np.testing.assert_allclose(S.variance, frozen.variance)     # the variance is unchanged


def test_decorrelation_spreads_every_line_of_a_two_blade_propeller():
    # lines at p = 0, +-2 and both signs of f: a vanishing rate returns the frozen spectrum
    from flightlib.propeller import point_load_spectrum
    prop = generic_three_blade(sears="none", blades=2)
    f = np.array([-2.5, -1.0, 0.5, 2.5])
    frozen = point_load_spectrum(prop, f, sigma=3.0, scale=100.0, model="dryden")
    # far from a line the convolved tail grows by about gamma / c (c = 0.00375 here): 0.3 %
    slow = point_load_spectrum(prop, f, sigma=3.0, scale=100.0, model="dryden",
                               decorrelation=1e-5, nodes=400)
    np.testing.assert_allclose(slow.psd[2], frozen.psd[2], rtol=4e-3)
    with pytest.raises(ValueError, match="decorrelation"):
        point_load_spectrum(prop, f, sigma=3.0, scale=100.0, decorrelation=-1.0)


def test_point_spectrum_refuses_p_max():
    with pytest.raises(ValueError, match="p_max"):
        load_spectrum(PROP, [0.0], sigma=1.0, scale=30.0, point=True, p_max=6)
