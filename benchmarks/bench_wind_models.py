"""Chapter 6 benchmark: the report's computational claim, measured.

Time to obtain the variance of the bending moment at one instant to 1 % accuracy by the
adjoint method, by forward covariance propagation and by Monte Carlo (1 % standard error needs
n = 1 + 2/0.01^2 = 20 001 paths), and the cost of one method-1 synthesis. Prints figures and
ratios; asserts nothing about speed.
"""

from __future__ import annotations

import numpy as np
from _timing import best_of

from flightlib import adjoint as ad
from flightlib import wind_models as wm
from flightlib import wind_synthesis as ws


def main():
    system = ad.combined_system(ad.LaunchVehicle(), wm.truth_filter())
    t1 = 80.0
    reference = ad.variance_adjoint(system, t1, rtol=1e-11)
    # loosest tolerance whose error is below 1 % (checked against the reference)
    for rtol in (1e-2, 1e-3, 1e-4, 1e-5, 1e-6):
        if abs(ad.variance_adjoint(system, t1, rtol=rtol) / reference - 1) < 0.01:
            break
    t_adj, v_adj = best_of(lambda: ad.variance_adjoint(system, t1, rtol=rtol))
    for rtol_f in (1e-2, 1e-3, 1e-4, 1e-5, 1e-6):
        if abs(ad.variance_forward(system, [t1], rtol=rtol_f)[0] / reference - 1) < 0.01:
            break
    t_fwd, v_fwd = best_of(lambda: ad.variance_forward(system, [t1], rtol=rtol_f)[0])
    n_paths = int(np.ceil(1 + 2 / 0.01**2))
    t_mc, mc = best_of(lambda: ad.variance_monte_carlo(system, t1, n_paths, rng=1, dt=0.1),
                     repeat=1)
    v_mc = mc.variance[-1]
    print("Chapter 6: bending-moment variance at t = 80 s, 1 % accuracy")
    print(f"  reference (adjoint, rtol 1e-11): {reference:.5g} (MN m)^2")
    print(f"  adjoint   rtol {rtol:.0e}: {t_adj * 1e3:8.1f} ms, error "
          f"{abs(v_adj / reference - 1):.2e}")
    print(f"  forward   rtol {rtol_f:.0e}: {t_fwd * 1e3:8.1f} ms, error "
          f"{abs(v_fwd / reference - 1):.2e}")
    print(f"  Monte Carlo {n_paths} paths: {t_mc * 1e3:8.1f} ms, error "
          f"{abs(v_mc / reference - 1):.2e} (standard error {mc.standard_error[-1] / v_mc:.2%})")
    print(f"  ratio Monte Carlo / adjoint: {t_mc / t_adj:.0f}")
    print(f"  ratio Monte Carlo / forward: {t_mc / t_fwd:.0f}")
    h = np.linspace(0.0, 20.0, 201)
    y = wm.simulate_profiles(wm.truth_filter(), h, 600, rng=1)
    t_syn, _ = best_of(lambda: ws.synthesize_shaping_filter(y, h), repeat=3)
    print(f"  one method-1 synthesis (600 soundings, 201 altitudes): {t_syn * 1e3:.0f} ms")


if __name__ == "__main__":
    main()
