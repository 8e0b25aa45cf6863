"""Benchmark of chapter 2: chapter execution, the crossing explorer's update, library calls.

Prints medians and ratios to the targets (chapter under 20 s, explorer update under 100 ms);
never asserts speed (performance is measured, not tested). The machine is
shared, so the load average is printed with the figures.
"""

from __future__ import annotations

import os
from pathlib import Path

from _timing import chapter_seconds, explorer_updates, median_ms

ROOT = Path(__file__).resolve().parent.parent
CHAPTER = ROOT / "chapters" / "02-random-processes.md"
CHAPTER_TARGET_S = 20.0
EXPLORER_TARGET_MS = 100.0


def main(*, chapter: bool = False) -> None:
    import numpy as np

    from flightlib import random_processes as rp
    from flightlib import turbulence as tb
    from flightlib.explorers.random_processes import CrossingExplorer

    load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    print(f"load average {load} on {os.cpu_count()} cores")

    if chapter:
        seconds = chapter_seconds(CHAPTER)
        print(f"chapter 02-random-processes: {seconds:.1f} s in a fresh kernel (target "
              f"{CHAPTER_TARGET_S:.0f} s), ratio {seconds / CHAPTER_TARGET_S:.2f}")

    explorer = CrossingExplorer()
    # corners(3) is timed for every explorer by benchmarks/run.py; here, a drag of the level
    drag = [{"level": float(v)} for v in np.linspace(0.0, 3.0, 31)]
    print(explorer_updates(explorer, drag).line(
        "CrossingExplorer update (compute + redraw), a drag of the level slider",
        EXPLORER_TARGET_MS))
    compute = median_ms(lambda: explorer.compute(**explorer.defaults), 20)
    print(f"  of which compute at the defaults: {compute:.1f} ms")

    spec = lambda w: rp.gaussian_spectrum(w, 1.0, 2.0)  # noqa: E731
    print(f"gaussian_process, 2**16 samples: "
          f"{median_ms(lambda: rp.gaussian_process(spec, 3276.8, 0.05, rng=0), 10):.1f} ms")
    x = rp.gaussian_process(spec, 3276.8, 0.05, rng=0).x
    print(f"spectrum_function (Welch, 2**16 samples, 1024-point segments): "
          f"{median_ms(lambda: rp.spectrum_function(x, 0.05, nperseg=1024), 10):.1f} ms")
    print(f"autocorrelation (2**16 samples, 200 lags): "
          f"{median_ms(lambda: rp.autocorrelation(x, 0.05, 10.0), 10):.1f} ms")
    H = tb.dryden_filter(2.0, 266.7, 150.0, component="w", noise="unit")
    print(f"simulate_filter (Dryden w, 10**5 samples): "
          f"{median_ms(lambda: tb.simulate_filter(H, 5000.0, 0.05, rng=0, noise='unit'), 5):.1f}"
          " ms")
    omega = np.logspace(-3, 2, 10**5)
    print(f"von_karman_spectrum at 10**5 frequencies: "
          f"{median_ms(lambda: tb.von_karman_spectrum(omega, 2.0, 266.7, V=150.0), 20):.2f} ms")


if __name__ == "__main__":
    main(chapter=True)  # run alone, it also times the chapter (run.py times all chapters)
