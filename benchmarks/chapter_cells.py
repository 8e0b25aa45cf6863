"""Where a chapter's execution time goes, cell by cell. Prints; never asserts.

The chapter is executed exactly as the book build and ``make bench`` execute it
(``book.tooling.execute``: jupytext's conversion, a fresh ipykernel with the inline backend,
no ``MPLBACKEND``), and each code cell's time is read from the timestamps nbclient records in
the cell's ``metadata.execution`` (from the kernel's ``execute_input`` to its
``execute_reply``). What the cells do not account for of the whole wall time is the kernel's
start and shutdown and nbclient's own work. The kernel's CPU time (user + system, all its
threads, read once it has exited) is printed too: on a shared machine it is the steadier
figure.

Usage: ``python benchmarks/chapter_cells.py [--top N] [--repeat R] chapters/NN-name.md ...``
(with ``--repeat``, each cell's best time over R executions; the total is the best total).
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from datetime import datetime
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


def _stamp(value: str) -> datetime:
    return datetime.fromisoformat(value.replace("Z", "+00:00"))


def cell_times(chapter: Path, out: Path | None = None
               ) -> tuple[float, float, list[tuple[int, int, float, str]]]:
    """Wall seconds of the whole execution, the kernel's CPU seconds, and (index, source line,
    seconds, first line) per code cell in order; the line is where the cell starts in the
    MyST file (0 if unknown). The executed notebook is written to ``out`` if given."""
    from book import tooling

    saved = os.environ.pop("MPLBACKEND", None)
    try:
        before = os.times()
        t0 = time.perf_counter()
        nb = tooling.execute(Path(chapter).resolve(), out)
        wall = time.perf_counter() - t0
        after = os.times()   # the kernel is a child process, reaped at its shutdown
        cpu = (after.children_user - before.children_user
               + after.children_system - before.children_system)
    finally:
        if saved is not None:
            os.environ["MPLBACKEND"] = saved
    lines = _cell_lines(Path(chapter))
    rows = []
    for index, cell in enumerate(c for c in nb.cells if c.cell_type == "code"):
        stamps = cell.metadata.get("execution", {})
        start = stamps.get("iopub.execute_input")
        end = stamps.get("shell.execute_reply")
        seconds = (_stamp(end) - _stamp(start)).total_seconds() if start and end else float("nan")
        head = next((line for line in cell.source.splitlines()
                     if line.strip() and not line.startswith("#")), "")
        rows.append((index, lines[index] if index < len(lines) else 0, seconds, head[:60]))
    return wall, cpu, rows


def _cell_lines(chapter: Path) -> list[int]:
    """Line numbers (1-based) of the ``{code-cell}`` fences of a MyST chapter, in order."""
    return [n for n, line in enumerate(chapter.read_text().splitlines(), 1)
            if line.startswith("```{code-cell}")]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("chapters", nargs="+", type=Path)
    parser.add_argument("--top", type=int, default=10, help="how many of the slowest cells")
    parser.add_argument("--repeat", type=int, default=1, help="executions; best time is kept")
    parser.add_argument("--save", type=Path, default=None,
                        help="folder for the executed notebooks (SAVE/<stem>-<run>.ipynb)")
    args = parser.parse_args(argv)
    for chapter in args.chapters:
        best_wall, best_cpu, best = float("inf"), float("inf"), None
        for run in range(args.repeat):
            out = None if args.save is None else args.save / f"{chapter.stem}-{run}.ipynb"
            wall, cpu, rows = cell_times(chapter, out)
            best_wall, best_cpu = min(best_wall, wall), min(best_cpu, cpu)
            best = rows if best is None else [
                (i, line, min(s, b[2]), head)
                for (i, line, s, head), b in zip(rows, best, strict=True)]
        cells = sum(r[2] for r in best)
        load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
        print(f"\n{chapter.stem}: {best_wall:.1f} s wall (best of {args.repeat}), "
              f"{cells:.1f} s in {len(best)} code cells, "
              f"{best_wall - cells:.1f} s kernel start/shutdown and client; kernel CPU "
              f"{best_cpu:.1f} s; load {load}")
        print(f"{'cell':>4s} {'line':>5s} {'seconds':>8s}  first line")
        for index, line, seconds, head in sorted(best, key=lambda r: -r[2])[:args.top]:
            print(f"{index:4d} {line:5d} {seconds:8.2f}  {head}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
