"""Benchmark of chapter 3: the second-order explorer's update and the library's hand-written parts.

Prints medians and ratios; never asserts speed (performance is measured, not tested).
"""

from __future__ import annotations

import numpy as np
from _timing import explorer_updates, median_ms


def main() -> None:
    import control
    import scipy.linalg

    from flightlib import admittances, linear_systems, routh
    from flightlib.explorers.linear_systems import SecondOrderExplorer

    explorer = SecondOrderExplorer()
    # corners(3) is timed for every explorer by benchmarks/run.py; here, a slider drag
    drag = [{"zeta": float(z)} for z in np.linspace(0, 2, 41)]
    print(explorer_updates(explorer, drag).line(
        "SecondOrderExplorer update (compute + redraw), a drag of the zeta slider 0 -> 2"))
    print(f"  of which compute: median "
          f"{median_ms(lambda: explorer.compute(**explorer.defaults), 50):.2f} ms; a full "
          f"(unblitted) redraw: {median_ms(explorer.figure.canvas.draw, 5):.0f} ms")

    # closed-form admittances against python-control's simulation of the same block
    t = np.linspace(0.0, 15.0, 1500)
    G = control.tf([1.0], [1.0, 0.6, 1.0])
    closed = median_ms(lambda: admittances.second_order_impulse(t, 0.3, 1.0), 200)
    simulated = median_ms(lambda: control.impulse_response(G, timepts=t), 20)
    print(f"second_order_impulse (1500 points): {closed:.3f} ms; control.impulse_response: "
          f"{simulated:.2f} ms; ratio {simulated / closed:.0f}")

    # Routh against the roots
    rng = np.random.default_rng(0)
    polys = [rng.uniform(0.1, 5.0, 9) for _ in range(300)]
    by_routh = median_ms(lambda: [routh.is_stable_polynomial(c) for c in polys], 5)
    by_etkin = median_ms(lambda: [routh.routh_test_functions(c) for c in polys], 5)
    by_roots = median_ms(lambda: [np.all(np.roots(c).real < 0) for c in polys], 5)
    print(f"300 degree-8 polynomials: routh_array {by_routh:.1f} ms, Etkin's test functions "
          f"{by_etkin:.1f} ms, numpy.roots {by_roots:.1f} ms")

    # autonomous solution: the three forms of Etkin section 3.3 on an 8-state system
    A = rng.normal(size=(8, 8)) - 3 * np.eye(8)
    y0 = rng.normal(size=8)
    tt = np.linspace(0.0, 5.0, 200)
    for method in ("modes", "eigenbasis", "expm"):
        ms = median_ms(lambda m=method: linear_systems.autonomous_solution(A, y0, tt, method=m),
                        5)
        print(f"autonomous_solution, 8 states, 200 times, method={method!r}: {ms:.2f} ms")
    P = median_ms(lambda: linear_systems.white_noise_covariance(A, np.eye(8)[:, :2],
                                                                  np.eye(2)), 50)
    expm_one = median_ms(lambda: scipy.linalg.expm(A), 50)
    print(f"white_noise_covariance (8 states, Lyapunov): {P:.3f} ms; one expm: {expm_one:.3f} ms")


if __name__ == "__main__":
    main()
