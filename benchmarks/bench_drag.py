"""Slider drags on the live explorers in a real JupyterLab, measured in the page: the figures.

The session is :func:`book.lab_drag.run_session` (its docstring says what is measured and
how); ``main()`` (``make bench``, or ``python benchmarks/bench_drag.py [CHAPTER ...]``) prints
one row per explorer (:func:`table`) between two readings of the load average.
``tests/test_lab_drag.py`` runs the same session and asserts only that each explorer showed a
frame and settled on the released value, with no older frame after it.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from book.lab_drag import chapters_with_explorers, run_session  # noqa: E402


def table(records: list[dict]) -> str:
    """The drag figures, one row per explorer. ``kernel ms``: wall-clock time of a draft in
    the kernel (its ``CPU ms`` and the waits for the CPU on a shared machine); ``wait ms``:
    from a draft handed to the comm to the next value's arrival (the round trip through the
    server and the page, when the kernel is free); ``settle ms``: from the release to the
    first image of the released value; ``late``: images of older values that came between
    the last input and it (at most one, the frame in flight, is within one update);
    ``upd/img/msg``: the CPU ms of a draft split into the update (compute and draw), the
    image (render and JPEG) and the message."""
    head = (f"{'explorer':24s} {'slider':10s} {'inputs':>6s} {'frames':>6s} {'fps':>5s} "
            f"{'lag ms':>6s} {'settle ms':>9s} {'CPU ms':>6s} {'upd/img/msg':>14s} "
            f"{'kernel ms':>9s} {'wait ms':>7s} {'late':>4s}  replay  verdict")
    lines = [head]
    for r in records:
        ok = r["fps"] >= 8 and r["lag_ms"] < 100
        settle = "never" if r["settle_ms"] is None else f"{r['settle_ms']:.0f}"
        split = "/".join(f"{x:.1f}" for x in r.get("split_ms", [float("nan")] * 3))
        lines.append(f"{r['explorer']:24s} {r['control']:10s} {r['inputs']:6d} "
                     f"{r['distinct']:6d} {r['fps']:5.1f} {r['lag_ms']:6.0f} {settle:>9s} "
                     f"{r['cpu_ms']:6.1f} {split:>14s} {r['kernel_ms']:9.1f} "
                     f"{r['wait_ms']:7.1f} "
                     f"{r['frames_before_release']:4d}  "
                     f"{'YES' if r['stale_replay'] else 'no':6s}  "
                     f"{'ok' if ok else 'UNDER'}")
    interval = records[0]["update_interval_ms"] if records else float("nan")
    lines.append(f"(the rest frame, a PNG, follows {interval:.0f} ms after the last change)")
    return "\n".join(lines)


def main(argv=None) -> None:
    """Print the drag table. ``argv``: command-line arguments, the chapters to drag (see
    `chapters_with_explorers`); ``None`` (as `benchmarks/run.py` calls it) drags every one,
    or those of ``DRAG_CHAPTERS``."""
    import argparse

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("chapters", nargs="*", help="chapters to drag (e.g. 03 05); default: "
                        "$DRAG_CHAPTERS, else every chapter with an explorer")
    args = parser.parse_args([] if argv is None else argv)
    chapters = chapters_with_explorers(args.chapters or None)
    print("Drags in a real JupyterLab (targets: >= 8 distinct frames/s, median lag < 100 ms)")
    timed_session(run_session, table, chapters)


def timed_session(run, tabulate, *args) -> list[dict]:
    """``run(*args, log=...)`` between two readings of the load average (these machines are
    shared), its progress lines indented; prints ``tabulate(records)`` and returns the
    records."""
    print(f"load average before: {', '.join(f'{x:.2f}' for x in os.getloadavg())}")
    t0 = time.monotonic()
    records = run(*args, log=lambda s: print("  " + s, flush=True))
    print(tabulate(records))
    print(f"load average after: {', '.join(f'{x:.2f}' for x in os.getloadavg())}; "
          f"session took {time.monotonic() - t0:.0f} s")
    return records


if __name__ == "__main__":
    main(sys.argv[1:])
