"""Timing helpers shared by the benchmark scripts (they print figures; nothing is asserted)."""

from __future__ import annotations

import statistics
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np


def median_ms(fn, repeat: int) -> float:
    """Median wall-clock time of ``fn()`` over ``repeat`` calls [ms]."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return 1e3 * statistics.median(times)


def best_of(fn, repeat: int = 5):
    """Shortest wall-clock time of ``fn()`` over ``repeat`` calls [s], and its last value."""
    best, value = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        value = fn()
        best = min(best, time.perf_counter() - t0)
    return best, value


def chapter_seconds(path: Path) -> float:
    """Seconds to execute a MyST chapter in a fresh kernel, kernel start included.

    The chapter runs through the book's own tooling (``book.tooling.execute``), the same
    conversion and kernel the Makefile uses, and with the book's kernel environment: without
    ``MPLBACKEND`` (``make bench`` sets Agg for its own process; a kernel that inherited it
    would display no figure, and its chapter would be timed without drawing them).
    """
    import os

    from book import tooling

    saved = os.environ.pop("MPLBACKEND", None)
    try:
        t0 = time.perf_counter()
        tooling.execute(Path(path).resolve())
        return time.perf_counter() - t0
    finally:
        if saved is not None:
            os.environ["MPLBACKEND"] = saved


@dataclass(frozen=True)
class UpdateTimes:
    """Explorer update times (compute + redraw) over a list of settings [ms]."""

    wall: tuple
    cpu: tuple

    @property
    def median(self) -> float:
        return statistics.median(self.wall)

    @property
    def p95(self) -> float:
        return float(np.percentile(self.wall, 95))

    @property
    def cpu_median(self) -> float:
        return statistics.median(self.cpu)

    def line(self, what: str, budget_ms: float = 100.0) -> str:
        return (f"{what}: median {self.median:.1f} ms wall, {self.cpu_median:.1f} ms CPU over "
                f"{len(self.wall)} settings (p95 {self.p95:.1f}, max {max(self.wall):.1f} ms); "
                f"budget {budget_ms:.0f} ms, ratio {self.median / budget_ms:.2f}")


def explorer_updates(explorer, settings) -> UpdateTimes:
    """Time ``explorer.timed_update`` at each of ``settings``, wall clock and CPU [ms]."""
    wall, cpu = [], []
    for values in settings:
        c0 = time.process_time()
        wall.append(1e3 * explorer.timed_update(**values))
        cpu.append(1e3 * (time.process_time() - c0))
    return UpdateTimes(tuple(wall), tuple(cpu))
