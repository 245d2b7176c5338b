"""The cost of starting one (empty) Numba parallel region after a gap, under the wait policy in effect.

    PYTHONPATH=. python bench/region_wake.py                      # sphrun's start-up default
    OMP_WAIT_POLICY=PASSIVE PYTHONPATH=. python bench/region_wake.py
    GOMP_SPINCOUNT=100000 PYTHONPATH=. python bench/region_wake.py

Prints one line of JSON: the threading variables in effect (sphrun.parallel.in_effect) and, per gap
since the last region (0, 50 µs, 200 µs, 1 ms, 3 ms, the gap spent busy in Python), the median
wall time of 200 region starts in µs. A thread that sleeps between regions costs the wake-up in every
region that follows a longer gap than its spin (bench/README.md, "A short spin before the sleep").
"""

import json
import time

import numpy as np

import sphrun  # noqa: F401  (sets the start-up threading defaults before Numba loads its layer)
from sphrun import parallel

import numba  # noqa: E402
from numba import njit, prange  # noqa: E402

GAPS = (0.0, 50e-6, 200e-6, 1e-3, 3e-3)


@njit(parallel=True)
def _empty(a):
    for i in prange(2):
        a[i] += 1.0


def main() -> None:
    a = np.zeros(2)
    for _ in range(100):
        _empty(a)
    out = {}
    for gap in GAPS:
        ts = []
        for _ in range(200):
            t = time.perf_counter()
            while time.perf_counter() - t < gap:
                pass
            t0 = time.perf_counter()
            _empty(a)
            ts.append(time.perf_counter() - t0)
        out[f"{gap * 1e6:.0f}us"] = round(1e6 * float(np.median(ts)), 1)
    eff = parallel.in_effect()
    print(json.dumps({"threads": numba.get_num_threads(), "threading_layer": eff["threading_layer"],
                      "threading_env": eff["threading_env"], "region_us_after_gap": out}))


if __name__ == "__main__":
    main()
