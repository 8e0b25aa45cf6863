"""Speed figures for the companion (``make bench``). Prints; never asserts.

1. The machine it ran on (these machines are shared: read the load average with the figures).
2. Execution time of each chapter in a fresh kernel (jupytext -> nbclient), against its target.
3. Each explorer's update time (compute + full redraw): median and 95th percentile over a sweep
   of settings, against the 100 ms target.
4. Each ``benchmarks/bench_*.py`` module's own figures and ratios (its ``main()``).
5. The whole book build (fresh execution cache, in a temporary folder), unless ``--no-book``.
6. ``make test`` in a fresh clone of HEAD: first from nothing (venv included), then again with
   the venv in place and ``build/`` removed (every chapter executed again), unless
   ``--no-make-test``. Wall clock and CPU time (user + sys of all its processes).

Usage: ``python benchmarks/run.py [--no-book] [--no-make-test]
[--only chapters,explorers,modules,book,make-test]``
"""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from _timing import chapter_seconds, explorer_updates  # noqa: E402

#: Execution-time targets of the chapters [s].
CHAPTER_TARGETS = {
    "01-transforms": 15.0,
    "02-random-processes": 20.0,
    "03-system-theory": 20.0,
    "04-modes": 20.0,
    "05-propeller-gusts": 30.0,
    "06-wind-model-synthesis": 30.0,
}
EXPLORER_TARGET_MS = 100.0


def machine() -> str:
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    load = ", ".join(f"{x:.2f}" for x in os.getloadavg())
    return (f"{platform.node()}: {cpu}, {os.cpu_count()} cores, Python "
            f"{platform.python_version()}, load average {load}")


def bench_chapters() -> None:
    print("\n== Chapter execution (fresh kernel, includes kernel start) ==")
    print(f"{'chapter':32s} {'seconds':>8s} {'target':>7s}  verdict")
    total = 0.0
    for path in sorted((ROOT / "chapters").glob("*.md")):
        seconds = chapter_seconds(path)
        total += seconds
        target = CHAPTER_TARGETS.get(path.stem)
        verdict = "-" if target is None else ("ok" if seconds <= target else "OVER")
        print(f"{path.stem:32s} {seconds:8.1f} {target or float('nan'):7.0f}  {verdict}",
              flush=True)
    print(f"{'all chapters, one after another':32s} {total:8.1f} {90:7.0f}  "
          f"{'ok' if total <= 90 else 'OVER'} (the nbval target)")


def bench_explorers(n_updates: int = 40) -> None:
    print("\n== Explorer update (compute + redraw), over the corners(3) settings ==")
    print("(the per-chapter benchmarks below add slider drags and compute-only times)")
    print("(wall clock is what a reader waits; CPU time is what the update itself costs, which")
    print(" is the steadier figure on a shared machine)")
    print(f"{'explorer':28s} {'median ms':>9s} {'p95 ms':>7s} {'CPU med':>7s} {'target':>6s}  "
          "verdict")
    from flightlib.explorers import all_explorers

    for cls in all_explorers():
        explorer = cls()
        rng = np.random.default_rng(0)
        settings = explorer.corners(3)
        order = rng.permutation(len(settings))
        times = explorer_updates(explorer, [settings[order[k % len(settings)]]
                                            for k in range(n_updates)])
        med, p95 = times.median, times.p95
        verdict = "ok" if med <= EXPLORER_TARGET_MS else "OVER"
        print(f"{cls.__name__:28s} {med:9.1f} {p95:7.1f} {times.cpu_median:7.1f} "
              f"{EXPLORER_TARGET_MS:6.0f}  {verdict}", flush=True)


def bench_modules() -> None:
    for path in sorted((ROOT / "benchmarks").glob("bench_*.py")):
        print(f"\n== {path.stem} ==", flush=True)
        spec = importlib.util.spec_from_file_location(path.stem, path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        module.main()


def bench_book() -> None:
    """``make book``'s build on a copy of the sources, so its execution cache starts empty."""
    import shutil

    print("\n== Whole book build (fresh execution cache) ==", flush=True)
    with tempfile.TemporaryDirectory(prefix="bench-book-") as tmp:
        src = Path(tmp)
        for part in ("book", "chapters"):
            shutil.copytree(ROOT / part, src / part)
        shutil.copy2(ROOT / "_toc.yml", src / "_toc.yml")
        subprocess.run([sys.executable, "-m", "book.tooling", "mathjax",
                        str(src / "build" / "mathjax" / "es5")], cwd=ROOT, check=True,
                       capture_output=True)
        cmd = [str(Path(sys.executable).parent / "jupyter-book"), "build", str(src),
               "--config", str(src / "book" / "_config.yml"), "--toc", str(src / "_toc.yml"),
               "--path-output", str(src / "build"), "-W", "-n", "--keep-going"]
        env = {**os.environ, "FLIGHTLIB_LEDGER_DIR": str(src / "build" / "ledger")}
        env.pop("MPLBACKEND", None)
        t0 = time.perf_counter()
        result = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=src)
        seconds = time.perf_counter() - t0
    state = "succeeded" if result.returncode == 0 else f"FAILED (exit {result.returncode})"
    print(f"book build {state} in {seconds:.1f} s (executes every chapter; target 120 s)")
    if result.returncode:
        print(result.stdout[-2000:], result.stderr[-2000:])


def _timed(cmd: list[str], cwd: Path) -> tuple[float, float, int, str]:
    """Wall seconds, CPU seconds (user + sys of the whole process tree), exit code, output tail."""
    before = os.times()
    t0 = time.perf_counter()
    done = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    after = os.times()
    cpu = (after.children_user - before.children_user) + \
        (after.children_system - before.children_system)
    return wall, cpu, done.returncode, (done.stdout + done.stderr)[-2000:]


def bench_make_test() -> None:
    """``make test`` in a fresh clone: from nothing, then with the venv and without build/."""
    import shutil

    print("\n== make test in a fresh clone of HEAD (targets: 6 min fresh, 3 min with the venv) ==",
          flush=True)
    with tempfile.TemporaryDirectory(prefix="bench-make-test-") as tmp:
        clone = Path(tmp) / "clone"
        subprocess.run(["git", "clone", "-q", str(ROOT), str(clone)], check=True)
        env_make = ["env", "-u", "MPLBACKEND", "make", "test"]
        for what, target in (("fresh clone (venv included)", 360.0),
                             ("venv in place, build/ removed", 180.0)):
            if what.startswith("venv"):
                shutil.rmtree(clone / "build", ignore_errors=True)
            wall, cpu, rc, tail = _timed(env_make, clone)
            state = "passed" if rc == 0 else f"FAILED (exit {rc})"
            verdict = "ok" if wall <= target else "OVER"
            print(f"make test, {what:30s} {wall:6.0f} s wall, {cpu:6.0f} s CPU, target "
                  f"{target:.0f} s wall: {verdict}; {state}", flush=True)
            if rc:
                print(tail)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-book", action="store_true", help="skip the whole-book build")
    parser.add_argument("--no-make-test", action="store_true",
                        help="skip the two runs of make test in a fresh clone")
    parser.add_argument("--only", default="chapters,explorers,modules,book,make-test",
                        help="comma-separated parts to run")
    args = parser.parse_args(argv)
    parts = set(args.only.split(","))
    if args.no_book:
        parts.discard("book")
    if args.no_make_test:
        parts.discard("make-test")
    print(machine())
    if "explorers" in parts:
        bench_explorers()
    if "modules" in parts:
        bench_modules()
    if "chapters" in parts:
        bench_chapters()
    if "book" in parts:
        bench_book()
    if "make-test" in parts:
        bench_make_test()
    print("\n" + machine())
    return 0


if __name__ == "__main__":
    sys.exit(main())
