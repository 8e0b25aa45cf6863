"""Why the kernels and test processes run with one BLAS thread (``OPENBLAS_NUM_THREADS=1``).

The library's linear algebra is on small matrices: a batch of 2 x 2 matrix exponentials (the
shaping filters' transition matrices) and matrix-vector products of a few thousand elements
(an explorer's per-frame sums). Each is timed in a fresh process with one and with two
OpenBLAS threads, on the machine as it is and with a busy process beside it (as ``make test``
runs a kernel beside pytest). Prints the medians and the two-thread/one-thread ratios; asserts
nothing.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time

PROBE = r"""
import json, statistics, time
import numpy as np, scipy.linalg
rng = np.random.default_rng(0)
A = rng.normal(size=(3001, 2, 2)) * 0.1
M, v = rng.normal(size=(361, 19)), rng.normal(size=19)
def med(fn, n):
    t = []
    for _ in range(n):
        t0 = time.perf_counter(); fn(); t.append(time.perf_counter() - t0)
    return 1e3 * statistics.median(t)
print(json.dumps({"expm": med(lambda: scipy.linalg.expm(A), 15),
                  "matvec": med(lambda: [M @ v for _ in range(200)], 15) / 200}))
"""


def probe(threads: int) -> dict:
    env = {**os.environ, "OPENBLAS_NUM_THREADS": str(threads)}
    out = subprocess.run([sys.executable, "-c", PROBE], env=env, capture_output=True,
                         text=True, check=True).stdout
    return json.loads(out)


def main() -> None:
    print("OpenBLAS threads: median ms of a batch of 3001 2x2 expm, and of one 361x19 "
          "matrix-vector product")
    for busy in (False, True):
        load = None
        if busy:  # one CPU-bound process beside the probe, as a kernel beside pytest
            load = subprocess.Popen([sys.executable, "-c", "while True: pass"])
            time.sleep(0.5)
        try:
            one, two = probe(1), probe(2)
        finally:
            if load is not None:
                load.kill()
                load.wait()
        what = "with a busy process beside it" if busy else "machine as it is"
        print(f"  {what}: expm {one['expm']:.2f} ms (1 thread), {two['expm']:.2f} ms "
              f"(2 threads), ratio {two['expm'] / one['expm']:.1f}; matvec "
              f"{one['matvec'] * 1e3:.1f} us, {two['matvec'] * 1e3:.1f} us, ratio "
              f"{two['matvec'] / one['matvec']:.1f}")
    print(f"  load average {', '.join(f'{x:.2f}' for x in os.getloadavg())}")


if __name__ == "__main__":
    main()
