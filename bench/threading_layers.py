"""Threading layer and wait policy of Numba's threads on the paper case, idle and beside busy processes.

    PYTHONPATH=. python bench/threading_layers.py [--cycles 200] [--repeats 2] [--rounds 2] [--helpers 2]
        [--configs spin,passive,...] [-o out.json]

Each configuration runs in a fresh process (the layer and the OpenMP wait policy are fixed when the
layer loads), `--repeats` runs of `--cycles` cycles of taylor_bar_4k after a 20-cycle warm-up, first
on the machine as it is ("idle"), then beside `--helpers` (default two) CPU-bound helper processes
(:func:`sphrun.study.bench.busy_helpers`, "loaded"); the configurations alternate within a round so
that neighbouring numbers saw the same load. Every run records the load average before and after
(the machine is shared: compare only numbers of one round). Configurations:

* ``spin``: GNU OpenMP with its own default spin (``GOMP_SPINCOUNT=300000``, what libgomp does when
  no wait policy is set; sphrun's start-up leaves a user's setting alone), 2 threads;
* ``passive``: ``OMP_WAIT_POLICY=PASSIVE`` (sphrun's start-up default until 2026-12-25), 2 threads;
* ``spin10k``, ``spin30k``, ``spin100k``: ``GOMP_SPINCOUNT`` 10 000, 30 000, 100 000 (short spins), 2 threads;
* ``passive_spin30k``: ``OMP_WAIT_POLICY=PASSIVE`` and ``GOMP_SPINCOUNT=30000`` (sphrun's start-up default
  since 2026-12-25), 2 threads;
* ``active``: ``OMP_WAIT_POLICY=ACTIVE`` (spin for good), 2 threads;
* ``workqueue``: ``NUMBA_THREADING_LAYER=workqueue`` (Numba's own pool: waits by sleeping), 2 threads;
* ``tbb``: ``NUMBA_THREADING_LAYER=tbb`` (work stealing; needs libtbb.so.12: ``pip install tbb``, or
  the tbb wheel unpacked and ``--tbb-lib`` naming its lib/ folder, put on ``LD_LIBRARY_PATH`` for
  this configuration only, as with libtbb found Numba's default layer would be TBB for every
  configuration; not run by default), 2 threads;
* ``one_thread``: 1 thread (sphrun's default policy);
* ``sphrun_default``: nothing set: sphrun's start-up choice (:mod:`sphrun.parallel`), 2 threads;
* ``auto``: as ``sphrun_default``, with ``sphrun run``'s default thread count: all cores, or one
  thread while one measures faster (:class:`sphrun.parallel.ThreadChooser`); ``auto_spin30k``,
  ``auto_spin100k`` the same with ``GOMP_SPINCOUNT`` set (and so no policy set by sphrun).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time

CONFIGS = {
    "spin": ({"GOMP_SPINCOUNT": "300000"}, 2),
    "passive": ({"OMP_WAIT_POLICY": "PASSIVE"}, 2),
    "spin10k": ({"GOMP_SPINCOUNT": "10000"}, 2),
    "active": ({"OMP_WAIT_POLICY": "ACTIVE"}, 2),
    "spin30k": ({"GOMP_SPINCOUNT": "30000"}, 2),
    "spin100k": ({"GOMP_SPINCOUNT": "100000"}, 2),
    "passive_spin30k": ({"OMP_WAIT_POLICY": "PASSIVE", "GOMP_SPINCOUNT": "30000"}, 2),
    "workqueue": ({"NUMBA_THREADING_LAYER": "workqueue"}, 2),
    "tbb": ({"NUMBA_THREADING_LAYER": "tbb"}, 2),
    "one_thread": ({}, 1),
    "sphrun_default": ({}, 2),
    "auto": ({}, 0),
    "auto_spin30k": ({"GOMP_SPINCOUNT": "30000"}, 0),
    "auto_spin100k": ({"GOMP_SPINCOUNT": "100000"}, 0),
}
CLEARED = ("OMP_WAIT_POLICY", "GOMP_SPINCOUNT", "KMP_BLOCKTIME", "NUMBA_THREADING_LAYER", "SPHRUN_THREADING_SET")


def child(threads: int, cycles: int, repeats: int) -> dict:
    import numba

    from sphrun import parallel
    from sphrun.study import bench

    auto = threads == 0  # the "auto" configuration
    numba.set_num_threads(threads or numba.config.NUMBA_NUM_THREADS)
    bench.run_case("taylor_bar_4k", [], 20)
    runs = []
    for _ in range(repeats):
        before = os.getloadavg()[0]
        chooser = parallel.ThreadChooser(numba.get_num_threads()) if auto else None
        r = bench.run_case("taylor_bar_4k", [], cycles, chooser.observe() if chooser else None)
        runs.append({"particle_steps_per_s": r["particle_steps_per_s"], "load_before": before,
                     "load_after": os.getloadavg()[0], **({"thread_choice": chooser.record} if chooser else {})})
        if chooser:
            numba.set_num_threads(chooser.most)
    return {"runs": runs, **parallel.in_effect()}


def measure(name: str, cycles: int, repeats: int, tbb_lib: str | None = None) -> dict:
    env_add, threads = CONFIGS[name]
    env = {k: v for k, v in os.environ.items() if k not in CLEARED}
    env.update(env_add)
    if name == "tbb" and tbb_lib:
        env["LD_LIBRARY_PATH"] = os.pathsep.join(p for p in (tbb_lib, env.get("LD_LIBRARY_PATH")) if p)
    out = subprocess.run([sys.executable, __file__, "--child", str(threads), "--cycles", str(cycles),
                          "--repeats", str(repeats)], env=env, capture_output=True, text=True, check=True)
    return {"config": name, **json.loads(out.stdout.strip().splitlines()[-1])}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--child", type=int, default=None)
    ap.add_argument("--cycles", type=int, default=200)
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--configs", default=",".join(c for c in CONFIGS if c != "tbb"))
    ap.add_argument("--helpers", type=int, default=2, help="CPU-bound helper processes of the loaded runs")
    ap.add_argument("--tbb-lib", default=None, help="folder with libtbb.so.12 for the tbb configuration")
    ap.add_argument("-o", "--output", default=None)
    a = ap.parse_args()
    if a.child is not None:
        print(json.dumps(child(a.child, a.cycles, a.repeats)))
        return
    from sphrun.study.bench import busy_helpers, machine

    rows = []
    for rnd in range(a.rounds):
        for loaded in (False, True):
            for name in a.configs.split(","):
                if loaded:
                    with busy_helpers(a.helpers):
                        time.sleep(0.5)
                        r = measure(name, a.cycles, a.repeats, a.tbb_lib)
                else:
                    r = measure(name, a.cycles, a.repeats, a.tbb_lib)
                r.update(round=rnd, loaded=loaded, helpers=a.helpers if loaded else 0)
                rows.append(r)
                rates = " ".join(f"{x['particle_steps_per_s']:.3g}(load {x['load_before']:.1f})" for x in r["runs"])
                print(f"round {rnd} {'loaded' if loaded else 'idle  '} {name:10s} {r['threading_layer']:9s} "
                      f"{r['threads']} {rates}", file=sys.stderr, flush=True)
    doc = {"machine": machine(), "cycles": a.cycles, "repeats": a.repeats, "helpers": a.helpers, "rows": rows}
    text = json.dumps(doc, indent=1)
    if a.output:
        with open(a.output, "w") as f:
            f.write(text + "\n")
    print(text)


if __name__ == "__main__":
    main()
