"""Numba's threading as sphrun starts: the wait policy of the threads, and what is in effect.

Numba's ``parallel=True`` loops run on a threading layer: GNU or Intel OpenMP (``omp``, the one
this machine's wheels load), TBB where installed, or Numba's own ``workqueue``. Between parallel
regions an OpenMP thread by default spins (GNU: ``GOMP_SPINCOUNT`` = 300 000 iterations, Intel:
``KMP_BLOCKTIME`` = 200 ms) before it sleeps. A cycle of the solver launches many regions (each
parallel stage, each colour of a pair pass), so on a machine whose cores are busy with other
processes a spinning thread burns the time slice the thread it waits for needs: the paper case
fell from 7.4e5 to 6.6-8.7e4 particle-steps/s with two threads beside two CPU-bound processes,
well below one thread (3.2-3.6e5, issue 16).

:func:`configure` (called when ``sphrun`` is imported, before Numba is) therefore sets
``OMP_WAIT_POLICY=PASSIVE`` (a thread that waits sleeps at once; both OpenMP runtimes read it
when they load) and ``GOMP_SPINCOUNT=30000`` unless the user has set one of them, or one of the
variables that name a policy of their own (``KMP_BLOCKTIME``, ``KMP_LIBRARY``), or
``NUMBA_THREADING_LAYER``: a user's explicit choice is never overridden. GNU OpenMP (libgomp, the
layer of Numba's wheels) takes its spin count from ``GOMP_SPINCOUNT`` over the policy, so its
threads spin about 0.2-1 ms before they sleep. A sleeping thread costs 30-60 µs to wake on a
virtual machine (an empty region 50 µs passive, 1.7 µs spinning; bench/README.md), and a cycle
starts a dozen regions with gaps of tens of µs between them, which this spin bridges; a spin
shorter than the scheduler's time slice stays harmless beside busy processes (100 000 spins,
1-3 ms, were not). Intel OpenMP ignores ``GOMP_SPINCOUNT`` and stays passive.

Where Numba's threads started before sphrun was imported (a notebook that ran parallel code first)
it sets nothing: the policy is fixed by then.
The measurements behind the choice are in bench/README.md ("Threading"): beside busy processes
two threads with the default spin (300 000) ran at 0.05-0.35 × one thread, two passive ones mostly
at 0.93-1.34 × (1.34 beside two busy helpers alone), in some windows at 0.51-0.63 ×: the static
split of a region still waits for the thread that shares its core. On a Zen 5 the short spin ran
the paper case 1.17-1.8 × faster than the passive policy with no other process, and as fast as
it beside busy ones.

The thread count: :class:`ThreadChooser` is ``sphrun run``'s default (no ``--threads``): all cores,
or one thread while one measures faster, probed between cycles as the run goes (the count never
changes the results).

The names it set are kept in ``SPHRUN_THREADING_SET`` (comma-separated), so a child process (a
sweep worker, ``sphrun bench``'s runs) reports them as sphrun's choice, not the user's.
:func:`in_effect` says what a run uses: layer, thread count, these variables and who set them.
"""

from __future__ import annotations

import os
import sys

DEFAULTS = {"OMP_WAIT_POLICY": "PASSIVE", "GOMP_SPINCOUNT": "30000"}
# variables that carry a user's own choice of layer or wait policy: any one of them set by the user
# leaves the environment as it is
USER_CHOICE = ("NUMBA_THREADING_LAYER", "OMP_WAIT_POLICY", "GOMP_SPINCOUNT", "KMP_BLOCKTIME", "KMP_LIBRARY")
RECORDED = ("NUMBA_THREADING_LAYER", "NUMBA_NUM_THREADS", "OMP_WAIT_POLICY", "GOMP_SPINCOUNT", "KMP_BLOCKTIME",
            "KMP_LIBRARY", "OMP_NUM_THREADS")
MARK = "SPHRUN_THREADING_SET"


def _set_by_sphrun(environ) -> list[str]:
    return [k for k in environ.get(MARK, "").split(",") if k]


def layer_loaded() -> bool:
    """Whether Numba's threading layer has loaded in this process already (a parallel call or a
    thread count ran before sphrun was imported): then its wait policy is fixed, and :func:`configure`
    sets nothing that would not take effect."""
    par = sys.modules.get("numba.np.ufunc.parallel")
    return bool(getattr(par, "_is_initialized", False))


def configure(environ=None) -> list[str]:
    """Set :data:`DEFAULTS` in ``environ`` (default ``os.environ``: then only while Numba's layer has
    not loaded, :func:`layer_loaded`) where the user chose nothing (:data:`USER_CHOICE`); returns the
    names set now or by a parent sphrun process."""
    env = os.environ if environ is None else environ
    ours = _set_by_sphrun(env)
    if any(k in env and k not in ours for k in USER_CHOICE) or (environ is None and layer_loaded()):
        return ours
    for k, v in DEFAULTS.items():
        if k not in env:
            env[k] = v
            ours.append(k)
    if ours:
        env[MARK] = ",".join(dict.fromkeys(ours))
    return ours


def in_effect() -> dict:
    """``threading_layer`` (Numba's, loaded here by asking for the thread count; should that not load it,
    the configured name, e.g. "default"), ``threads`` (Numba's current count), ``max_threads`` and
    ``threading_env``: each of :data:`RECORDED` that is set, with ``set_by`` "sphrun" or "user"."""
    import numba

    threads = numba.get_num_threads()  # launches the threads, so the layer is known (a first run said "default")
    try:
        layer = numba.threading_layer()
    except ValueError:  # no parallel region has run in this process yet
        layer = numba.config.THREADING_LAYER
    ours = _set_by_sphrun(os.environ)
    env = {k: {"value": os.environ[k], "set_by": "sphrun" if k in ours else "user"}
           for k in RECORDED if k in os.environ}
    return {"threading_layer": layer, "threads": threads,
            "max_threads": numba.config.NUMBA_NUM_THREADS, "threading_env": env}


def _numba_set(n: int) -> None:
    import numba

    numba.set_num_threads(n)


class ThreadChooser:
    """``--threads``' default: all cores, or one thread while one thread measures faster.

    Two passive threads still lose to one where another process shares a core with one of them
    (Numba's OpenMP layer splits each region statically, so the region waits for the slower thread;
    bench/README.md measured 0.5-0.63 × one thread in such windows). The thread count never changes
    the arithmetic (the slab colouring: results are bit-identical at any count), so the count may
    change between two cycles. :meth:`tick`, called after every cycle, times the run in blocks:
    ``warmup_s`` after the first cycle (which may compile) it probes, blocks of at least
    ``block_s`` and ``MIN_CYCLES`` cycles alternating one thread and all (``PLAN``); it then runs
    the faster count (the more threads unless one thread is faster by ``margin``) until the next
    probe, ``period_s`` later; the period doubles while the choice stays the same (at most
    ``max_period_s``) and falls back to ``period_s`` when it changes. A close call (the two rates
    within ``close`` of each other, where the 0.2-s blocks on a busy machine can mislead) is probed
    again ``recheck_s`` later: beside two busy processes a first probe that kept all cores left a
    run there for 10 s (bench --loaded: 1759 of 2000 cycles at two threads, 0.70 × one thread's
    pace). On an idle machine the probes
    cost about 2 % of the run at first and less later. :attr:`record` says what was done
    (run.json ``thread_choice``): ``mode`` "auto", ``max_threads``, ``cycles_at`` (cycles run at
    each count, as observed: every cycle of a run that ends at ENDTIM or ENDCYC; not the cycle that
    a mid-cycle stop such as DTMIN ends),
    ``probes``, ``switches``, ``choice`` (the count in use), ``last_rates`` (cycles per second of
    each count in the last probe) and ``rechecks`` (close calls probed again soon)."""

    MIN_CYCLES = 3

    def __init__(self, threads: int, block_s: float = 0.2, period_s: float = 10.0, max_period_s: float = 80.0,
                 warmup_s: float = 0.25, margin: float = 0.05, close: float = 0.15, recheck_s: float = 2.0,
                 clock=None, set_threads=None):
        import time

        self.most = int(threads)
        self.block_s, self.period_s, self.max_period_s = block_s, period_s, max_period_s
        self.warmup_s, self.margin = warmup_s, margin
        self.close, self.recheck_s = close, recheck_s
        self.clock = clock or time.perf_counter
        self._set = set_threads or _numba_set
        self.current = self.most
        self.period = period_s
        self._plan: list[int] = []
        self._next = None  # clock time of the next probe (set at the first tick)
        self._t0 = 0.0
        self._n = 0
        self._timed: dict[int, list[float]] = {}
        self.record = {"mode": "auto", "max_threads": self.most, "cycles_at": {str(self.most): 0, "1": 0},
                       "probes": 0, "switches": 0, "choice": self.most, "last_rates": None,
                       "rechecks": 0}

    @property
    def plan(self) -> tuple[int, ...]:
        return (1, self.most, 1, self.most)

    def _use(self, n: int) -> None:
        if n != self.current:
            self._set(n)
            self.current = n

    def tick(self) -> None:
        """After a cycle: count it, and move on the probe plan or start the next probe when due."""
        now = self.clock()
        self.record["cycles_at"][str(self.current)] += 1
        if self.most <= 1:
            return
        if self._next is None:  # the first cycle (it may have compiled): probe a little later
            self._next = now + self.warmup_s
            return
        if not self._plan:
            if now >= self._next:
                self._plan = list(self.plan)
                self._timed = {1: [0.0, 0.0], self.most: [0.0, 0.0]}
                self._start_block(now)
            return
        self._n += 1
        if self._n >= self.MIN_CYCLES and now - self._t0 >= self.block_s:
            timed = self._timed[self.current]
            timed[0] += self._n
            timed[1] += now - self._t0
            self._plan.pop(0)
            if self._plan:
                self._start_block(now)
            else:
                self._choose(now)

    def _start_block(self, now: float) -> None:
        self._use(self._plan[0])
        self._t0, self._n = now, 0

    def _choose(self, now: float) -> None:
        rate = {n: c / t if t > 0 else 0.0 for n, (c, t) in self._timed.items()}
        best = 1 if rate[1] > rate[self.most] * (1.0 + self.margin) else self.most
        before = self.record.get("choice", self.most)
        self.record["probes"] += 1
        self.record["last_rates"] = {str(n): round(r, 3) for n, r in rate.items()}  # cycles per second
        if best != before:
            self.record["switches"] += 1
            self.period = self.period_s
        else:
            self.period = min(2.0 * self.period, self.max_period_s)
        self.record["choice"] = best
        self._use(best)
        hi, lo = max(rate.values()), min(rate.values())
        if hi > 0 and (hi - lo) < self.close * hi:  # a close call (block noise on a busy machine): look again soon
            self.record["rechecks"] += 1
            self._next = now + min(self.recheck_s, self.period)
        else:
            self._next = now + self.period

    def observe(self, inner=None):
        """An observer for :meth:`sphrun.solver.integrator.Integrator.run`: :meth:`tick`, then ``inner``."""

        def observer(state):
            self.tick()
            if inner is not None:
                inner(state)

        return observer
