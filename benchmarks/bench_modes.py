"""Benchmark of chapter 4: the modes explorer's update (compute + redraw) and the library calls.

Prints medians; never asserts speed (performance is measured, not tested).
"""

from __future__ import annotations

import numpy as np
from _timing import explorer_updates, median_ms


def main() -> None:
    from flightlib import aircraft, mode_sensitivity, modes
    from flightlib.explorers.modes import ModesExplorer

    explorer = ModesExplorer()
    # corners(3) is timed for every explorer by benchmarks/run.py; here, a slider drag
    drag = [{"M_u": float(v)} for v in np.linspace(3.5e-4, -1.5e-3, 27)]
    print(explorer_updates(explorer, drag).line(
        "ModesExplorer update (compute + redraw), a drag of the M_u slider through the tuck"))
    compute_only = median_ms(lambda: explorer.compute(**explorer.defaults), 30)
    print(f"  of which compute: median {compute_only:.2f} ms")

    d = aircraft.b747_longitudinal()
    A = modes.longitudinal_matrix(d)
    classify = median_ms(lambda: modes.classify_longitudinal_modes(A), 200)
    sensitivity = median_ms(lambda: mode_sensitivity.eigenvalue_sensitivity(A), 200)
    print(f"classify_longitudinal_modes: {classify:.3f} ms")
    print(f"eigenvalue_sensitivity: {sensitivity:.3f} ms")
    values = np.linspace(-0.01, 0.003, 200)
    print(f"root_sweep over 200 values of M_w: "
          f"{median_ms(lambda: mode_sensitivity.root_sweep(d, 'M_w', values), 5):.1f} ms")


if __name__ == "__main__":
    main()
