"""``sphrun bench``: throughput and scaling of the SPH solver, printed as JSON (never asserted).

Cases: the seed paper's Taylor bar (decks/taylor_bar.yaml: 4000 particles at 1 mm) and the same
physics at pitch 0.5 mm (32 000 particles) and 0.25 mm (256 000), and the paper case with FORM 7
(total Lagrangian: reference pairs, no search), each run for a fixed number of cycles from the impact (all FORM 0 physics on: neighbour search with skin, force and rate passes,
MAT_003 with rate effects, rigid wall, viscosity). ``--quick`` runs the paper case for a few
cycles only (a smoke run).

Per case (conventions page): ``case, particles, neighbours_per_particle, steps,
particle_steps_per_s, pair_interactions_per_s`` (neighbour pairs inside the support, counted once
per ordered pair, times cycles / wall time), ``bytes_per_particle`` (sum of the solver's state
arrays / N), ``rss_mb`` (peak resident memory of the process), ``compile_s`` (a fresh process with
an empty Numba cache: import to the end of the first cycle) and ``startup_s`` (a fresh process
with a warm cache: import to the end of the first cycle). Also ``threads`` and ``wall_s``, and the
machine (:func:`machine`): ``cpu`` (model name), ``simd`` (the vector extensions the CPU reports,
e.g. "avx2 fma"), ``threading_layer`` (Numba's), ``threads``, ``max_threads``, ``threading_env``
(the layer and OpenMP wait-policy variables in effect, each with who set it: sphrun's start-up
default or the user, :mod:`sphrun.parallel`), ``commit`` (git HEAD of the source tree, with
"+dirty" for local changes; null outside a git checkout or without git), ``sphrun_version``, and
``load_average_start`` / ``load_average_end`` (1, 5, 15 minutes, before and after the case), so
every number names where it came from.

``--loaded`` (:func:`loaded_case`) runs the case again beside two CPU-bound helper processes that
it starts and always stops itself (:func:`busy_helpers`), with ``sphrun run``'s default threads
(all cores, or one while one measures faster: :class:`sphrun.parallel.ThreadChooser`), all cores
fixed and one thread, alternated: ``loaded_default_particle_steps_per_s``,
``loaded_single_thread_particle_steps_per_s``, ``loaded_all_threads_particle_steps_per_s`` and
the details under ``loaded``; a loaded run is longer than an idle one (:data:`LOADED_CYCLES`), so that
it measures the default's choice rather than its first second. The idle numbers run all cores, fixed. Without ``--case``
it runs the paper case; ``--loaded-only`` leaves the idle numbers out.
"""

from __future__ import annotations

import json
import os
import resource
import signal
import subprocess
import sys
import tempfile
import time
from contextlib import contextmanager
from pathlib import Path

DECK = Path(__file__).resolve().parents[2] / "decks" / "taylor_bar.yaml"

CASES = {
    "taylor_bar_4k": [],
    "taylor_bar_32k": ["SPHRUN_SPH_CYLINDER.PITCH=0.5"],
    "taylor_bar_256k": ["SPHRUN_SPH_CYLINDER.PITCH=0.25"],
    "taylor_bar_4k_form7": ["CONTROL_SPH.FORM=7"],  # total Lagrangian: no search, stored pair gradients
}

_FIRST_CYCLE = """
import time, sys
t0 = time.perf_counter()
from sphrun import api
from sphrun.solver.integrator import Integrator
model = api.build(sys.argv[1], ["CONTROL_TERMINATION.ENDCYC=1"])[1]
Integrator(model).run()
print(time.perf_counter() - t0)
"""


# a CPU-bound helper: spins until its parent (the bench, whose pid it is given: a parent that died
# before the helper started is seen too) is gone, so even a bench killed with SIGKILL leaves no
# helper running for long
_HELPER = """
import os, sys
parent = int(sys.argv[1])
while os.getppid() == parent:
    for _ in range(200000):
        pass
"""


@contextmanager
def busy_helpers(n: int = 2):
    """``n`` CPU-bound helper processes (plain Python loops), each in a process group of its own,
    running while the block runs; always stopped (SIGKILL to each group, then reaped) when it ends,
    by an exception or Ctrl-C too. Yields their process ids."""
    procs = []
    try:
        for _ in range(n):
            procs.append(subprocess.Popen([sys.executable, "-c", _HELPER, str(os.getpid())], stdin=subprocess.DEVNULL,
                                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                          start_new_session=True))
        yield [p.pid for p in procs]
    finally:
        for p in procs:
            try:
                os.killpg(p.pid, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                pass
        for p in procs:
            p.wait()


def _first_cycle_seconds(env: dict) -> float:
    out = subprocess.run([sys.executable, "-c", _FIRST_CYCLE, str(DECK)], env=env, capture_output=True,
                         text=True, check=True)
    return float(out.stdout.strip().splitlines()[-1])


def compile_and_startup() -> tuple[float, float]:
    """(cold compile, warm start-up) seconds to the end of the first cycle, in fresh processes."""
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        cold = _first_cycle_seconds(env)
        warm = _first_cycle_seconds(env)
    return cold, warm


def state_bytes(run) -> int:
    """Bytes of the solver's per-particle arrays: state, scratch, the neighbour lists (all their
    entries), the skin cache and the packed tables of the pair passes."""
    import numpy as np

    body = run.sph
    passes = body.passes
    n = body.n
    total = 0
    seen = set()
    for obj in (body, passes, run.state, passes.lists, passes.cache):
        if obj is None:
            continue
        for v in vars(obj).values():
            if isinstance(v, np.ndarray) and id(v) not in seen and v.ndim >= 1 and (
                    len(v) in (n, n + 1) or obj is passes.lists):
                seen.add(id(v))
                total += v.nbytes
    return total + sum(t.nbytes for t in passes._tables.values())


def run_case(name: str, sets: list[str], cycles: int, observer=None) -> dict:
    import numba
    import numpy as np

    from .. import api
    from ..solver.integrator import Integrator

    model = api.build(DECK, sets + [f"CONTROL_TERMINATION.ENDCYC={cycles}"])[1]
    run = Integrator(model)
    t0 = time.perf_counter()
    res = run.run(observer=observer)
    wall = time.perf_counter() - t0
    n = len(model.particles)
    pairs = float(np.asarray(res.state.nneigh).mean())
    return {"case": name, "particles": n, "neighbours_per_particle": pairs, "steps": res.cycles,
            "particle_steps_per_s": n * res.cycles / wall, "pair_interactions_per_s": n * pairs * res.cycles / wall,
            "bytes_per_particle": state_bytes(run) / n, "wall_s": wall, "threads": numba.get_num_threads(),
            "neighbour_builds": res.neighbour_builds}


def profile_case(sets: list[str], cycles: int) -> dict:
    """Milliseconds per cycle of each stage of the paper case, with its outputs written (histories
    and d3plot fields to a temporary directory), from the integrator's stage timer
    (:class:`sphrun.solver.body.StageTimer`): search (neighbour lists), rates (velocity-gradient
    pass), material, state (density, energy, h), forces (force pass incl. artificial stress and
    viscosity), constraints (SPC, walls), output (writers), integration (the rest: kick, drift, time
    step, sums, start-up)."""
    import numpy as np

    from .. import api
    from ..output import Writers
    from ..solver.body import StageTimer
    from ..solver.integrator import Integrator

    model = api.build(DECK, sets + [f"CONTROL_TERMINATION.ENDCYC={cycles}"])[1]
    timer = StageTimer()
    run = Integrator(model, timer=timer)
    with tempfile.TemporaryDirectory() as out:
        writers = Writers(model, api.prepare_outdir(Path(out) / "run", True), {"deck": str(DECK)}, fields=True)
        timer.reset()
        t0 = time.perf_counter()
        res = run.run(writers)
        wall = time.perf_counter() - t0
    c = max(res.cycles, 1)
    keys = ("search", "rates", "material", "state", "forces", "constraints", "output", "integration")
    prof = {k: timer.seconds.get(k, 0.0) for k in keys}
    out = {k: round(1e3 * v / c, 4) for k, v in prof.items()}
    out["total"] = round(1e3 * wall / c, 4)
    # the two pair passes per neighbour pair (ordered pairs inside the support, as pair_interactions)
    pairs_per_cycle = float(len(model.particles)) * float(np.asarray(res.state.nneigh).mean())
    out["pair_passes_ns_per_pair"] = round(1e9 * (prof["rates"] + prof["forces"]) / c / max(pairs_per_cycle, 1.0), 3)
    return out


_SIMD_FLAGS = ("sse4_2", "avx", "avx2", "fma", "avx512f", "avx512dq", "avx512bw", "avx512vl", "neon", "asimd", "sve")


def _load_average() -> list[float] | None:
    """The 1-, 5- and 15-minute load averages, or None where the system has none."""
    try:
        return [round(x, 2) for x in os.getloadavg()]
    except (AttributeError, OSError):
        return None


def _cpu() -> tuple[str, set]:
    """The CPU's model name and the feature flags it reports (/proc/cpuinfo; elsewhere platform's
    words and no flags)."""
    import platform

    cpu, flags = platform.processor() or platform.machine(), set()
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                key, _, val = line.partition(":")
                key = key.strip().lower()
                if key == "model name" and cpu in ("", platform.machine(), platform.processor()):
                    cpu = val.strip()
                elif key in ("flags", "features"):
                    flags |= set(val.split())
    except OSError:
        pass
    return cpu, flags


def _commit() -> str | None:
    """git HEAD of the source tree (+"dirty" for local changes), None outside a git checkout or
    without git."""
    root = DECK.parents[1]
    try:
        commit = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True, text=True,
                                check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, check=True).stdout.strip()
        return commit + ("+dirty" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return None


def machine() -> dict:
    """Where a number came from (conventions page): ``cpu`` (model name), ``simd`` (the vector
    extensions the CPU reports), ``threading_layer`` (Numba's), ``threads`` (Numba's count now),
    ``max_threads``, ``threading_env`` (the layer and wait-policy variables in effect and who set
    them, :func:`sphrun.parallel.in_effect`), ``commit`` (null outside a git checkout),
    ``sphrun_version`` and ``load_average`` (1, 5, 15 minutes, now; null where unknown)."""
    from .. import __version__
    from ..parallel import in_effect

    cpu, flags = _cpu()
    return {"cpu": cpu, "simd": " ".join(f for f in _SIMD_FLAGS if f in flags), **in_effect(),
            "commit": _commit(), "sphrun_version": __version__, "load_average": _load_average()}


CYCLES = {"taylor_bar_4k": 400, "taylor_bar_32k": 200, "taylor_bar_256k": 100, "taylor_bar_4k_form7": 400}
#: cycles of a loaded run: long enough that the default's choice, not its start (all cores for the first
#: ``ThreadChooser.warmup_s``, then a probe), sets the number; the paper run itself is about 16 000 cycles,
#: 400 loaded cycles took 4 s, a quarter of it spent before the first choice
LOADED_CYCLES = {"taylor_bar_4k": 2000, "taylor_bar_32k": 400, "taylor_bar_256k": 100, "taylor_bar_4k_form7": 2000}
QUICK_CYCLES = 20
HELPERS = 2


def _timed(name: str, cycles: int, threads: int, auto: bool = False) -> dict:
    """One run of the case with ``threads`` threads; ``auto``: sphrun run's default, all cores or one
    thread as measured at run time (:class:`sphrun.parallel.ThreadChooser`, its record kept)."""
    import numba

    from ..parallel import ThreadChooser

    numba.set_num_threads(threads)
    chooser = ThreadChooser(threads) if auto else None
    before = _load_average()
    r = run_case(name, CASES[name], cycles, chooser.observe() if chooser else None)
    out = {"particle_steps_per_s": r["particle_steps_per_s"], "threads": threads, "wall_s": r["wall_s"],
           "load_average_start": before, "load_average_end": _load_average()}
    if chooser is not None:
        out["thread_choice"] = chooser.record
    return out


LOADED = {"default_threads": (None, True), "all_threads": (None, False), "one_thread": (1, False)}


def loaded_case(name: str, cycles: int, rounds: int = 2) -> dict:
    """The case beside :data:`HELPERS` CPU-bound helper processes (:func:`busy_helpers`, started and
    stopped here), alternated ``rounds`` times after a warm-up: ``default_threads`` (``sphrun run``'s
    default: all cores, or one thread while one measures faster), ``all_threads`` (fixed) and
    ``one_thread``; per setting the median particle-steps/s, the thread count, every round's number
    and the load averages around it."""
    import statistics

    import numba

    most = numba.config.NUMBA_NUM_THREADS
    before = numba.get_num_threads()
    runs: dict[str, list[dict]] = {k: [] for k in LOADED}
    try:
        with busy_helpers(HELPERS):
            run_case(name, CASES[name], min(cycles, QUICK_CYCLES))  # warm-up beside the helpers
            for _ in range(rounds):
                for key, (threads, auto) in LOADED.items():
                    runs[key].append(_timed(name, cycles, threads or most, auto))
    finally:
        numba.set_num_threads(before)
    out: dict = {"helpers": HELPERS, "cycles": cycles}
    for key, rs in runs.items():
        out[key] = {"particle_steps_per_s": statistics.median(r["particle_steps_per_s"] for r in rs),
                    "threads": rs[0]["threads"], "rounds": rs}
    return out


def bench(quick: bool = False, cases: list[str] | None = None, loaded: bool = False,
          idle: bool = True) -> list[dict]:
    """One record per case: the idle numbers (``idle``) and, with ``loaded``, :func:`loaded_case`
    under ``loaded`` plus its two medians as ``loaded_default_particle_steps_per_s`` and
    ``loaded_single_thread_particle_steps_per_s`` (conventions page); then :func:`machine` and
    ``load_average_start`` / ``load_average_end`` around the whole record. ``--loaded`` without
    ``--case`` runs the paper case."""
    names = cases or (["taylor_bar_4k"] if quick or loaded else list(CASES))
    cycles = {k: QUICK_CYCLES if quick else v for k, v in CYCLES.items()}
    cold, warm = compile_and_startup() if idle else (None, None)
    out = []
    for name in names:
        start = _load_average()
        r: dict = {"case": name}
        if idle:
            r.update(run_case(name, CASES[name], cycles[name]))
            r["rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
            r["compile_s"] = cold
            r["startup_s"] = warm
            # where the time goes (a separate run of the same cycles, with its outputs)
            r["profile_ms_per_cycle"] = profile_case(CASES[name], cycles[name])
        if loaded:
            ld = loaded_case(name, QUICK_CYCLES if quick else LOADED_CYCLES[name], rounds=1 if quick else 2)
            r["loaded"] = ld
            r["loaded_default_particle_steps_per_s"] = ld["default_threads"]["particle_steps_per_s"]
            r["loaded_single_thread_particle_steps_per_s"] = ld["one_thread"]["particle_steps_per_s"]
            r["loaded_all_threads_particle_steps_per_s"] = ld["all_threads"]["particle_steps_per_s"]
        r.update(machine())
        r["load_average_start"], r["load_average_end"] = start, r.pop("load_average")
        out.append(r)
    return out


def main(quick: bool = False, cases: list[str] | None = None, loaded: bool = False, idle: bool = True) -> str:
    return json.dumps(bench(quick, cases, loaded, idle), indent=2)
