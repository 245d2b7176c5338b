"""sphrun's start-up threading choice (sphrun.parallel): OMP_WAIT_POLICY=PASSIVE and GOMP_SPINCOUNT=30000 by
default, never over a user's own layer or wait policy, recorded with who set it (issue 16)."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from sphrun import parallel

ROOT = Path(__file__).resolve().parents[2]

PROBE = """
import json, os
import sphrun
from sphrun import parallel
import numba, numpy as np

@numba.njit(parallel=True)
def f(a):
    s = 0.0
    for i in numba.prange(a.size):
        s += a[i]
    return s

f(np.ones(1000))
print(json.dumps({"env": {k: os.environ.get(k) for k in parallel.USER_CHOICE + (parallel.MARK,)},
                  "effect": parallel.in_effect()}))
"""


def _probe(probe=PROBE, **env_set) -> dict:
    env = {k: v for k, v in os.environ.items() if k not in parallel.RECORDED + parallel.USER_CHOICE + (parallel.MARK,)}
    env.update(env_set)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    out = subprocess.run([sys.executable, "-c", probe], env=env, capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_the_layer_is_known_before_any_parallel_region_has_run():
    """A process's first run recorded threading_layer "default" (Numba's configured name) in run.json because no
    parallel region had run when it was written; in_effect() now launches the threads first."""
    r = _probe(PROBE.replace("f(np.ones(1000))", ""))
    assert r["effect"]["threading_layer"] in ("omp", "tbb", "workqueue")


def test_configure_sets_the_passive_policy_only_where_the_user_chose_nothing():
    env = {}
    both = ["OMP_WAIT_POLICY", "GOMP_SPINCOUNT"]
    assert parallel.configure(env) == both
    assert env == {"OMP_WAIT_POLICY": "PASSIVE", "GOMP_SPINCOUNT": "30000", parallel.MARK: "OMP_WAIT_POLICY,GOMP_SPINCOUNT"}
    assert parallel.configure(env) == both and env[parallel.MARK] == "OMP_WAIT_POLICY,GOMP_SPINCOUNT"  # idempotent
    for name, value in (("OMP_WAIT_POLICY", "ACTIVE"), ("GOMP_SPINCOUNT", "300000"), ("KMP_BLOCKTIME", "200"),
                        ("NUMBA_THREADING_LAYER", "workqueue"), ("KMP_LIBRARY", "turnaround")):
        user = {name: value}
        assert parallel.configure(user) == []
        assert user == {name: value}  # nothing added, nothing changed


def test_a_fresh_process_gets_the_passive_policy_recorded_as_sphruns():
    r = _probe()
    assert r["env"]["OMP_WAIT_POLICY"] == "PASSIVE" and r["env"]["GOMP_SPINCOUNT"] == "30000"
    assert r["env"][parallel.MARK] == "OMP_WAIT_POLICY,GOMP_SPINCOUNT"
    assert r["effect"]["threading_env"] == {"OMP_WAIT_POLICY": {"value": "PASSIVE", "set_by": "sphrun"},
                                            "GOMP_SPINCOUNT": {"value": "30000", "set_by": "sphrun"}}
    assert r["effect"]["threading_layer"] in ("omp", "tbb", "workqueue")  # loaded by the parallel call
    assert 1 <= r["effect"]["threads"] <= r["effect"]["max_threads"]


@pytest.mark.parametrize("name,value", [("OMP_WAIT_POLICY", "ACTIVE"), ("GOMP_SPINCOUNT", "300000")])
def test_a_users_wait_policy_is_kept(name, value):
    r = _probe(**{name: value})
    assert r["env"][name] == value and r["env"][parallel.MARK] is None
    other = "GOMP_SPINCOUNT" if name == "OMP_WAIT_POLICY" else "OMP_WAIT_POLICY"
    assert r["env"][other] is None  # sphrun added none beside the user's
    assert r["effect"]["threading_env"] == {name: {"value": value, "set_by": "user"}}


def test_a_users_threading_layer_is_kept_and_in_effect():
    r = _probe(NUMBA_THREADING_LAYER="workqueue")
    assert r["env"]["OMP_WAIT_POLICY"] is None and r["env"][parallel.MARK] is None
    assert r["effect"]["threading_layer"] == "workqueue"
    assert r["effect"]["threading_env"] == {"NUMBA_THREADING_LAYER": {"value": "workqueue", "set_by": "user"}}


def test_a_child_of_sphrun_reports_the_policy_as_sphruns():
    """A sweep worker or bench subprocess inherits sphrun's default: still sphrun's, not the user's."""
    r = _probe(OMP_WAIT_POLICY="PASSIVE", **{parallel.MARK: "OMP_WAIT_POLICY"})
    assert r["effect"]["threading_env"]["OMP_WAIT_POLICY"] == {"value": "PASSIVE", "set_by": "sphrun"}


def test_nothing_is_set_once_numbas_layer_has_loaded():
    """Numba's threads started before sphrun was imported: their wait policy is fixed, sphrun records
    no choice it could not make."""
    code = ("import json, os, numba\nnumba.get_num_threads()\nimport sphrun\nfrom sphrun import parallel\n"
            "print(json.dumps([parallel.layer_loaded(), os.environ.get('OMP_WAIT_POLICY'), "
            "parallel.in_effect()['threading_env']]))")
    env = {k: v for k, v in os.environ.items() if k not in parallel.RECORDED + parallel.USER_CHOICE + (parallel.MARK,)}
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert json.loads(out.stdout.strip().splitlines()[-1]) == [True, None, {}]


class _Clock:
    """A fake clock: each cycle takes ``per_cycle[threads]`` seconds."""

    def __init__(self, per_cycle):
        self.t, self.per_cycle, self.threads = 0.0, per_cycle, 2
        self.calls = []

    def __call__(self):
        return self.t

    def set(self, n):
        self.calls.append(n)
        self.threads = n

    def cycle(self, chooser):
        self.t += self.per_cycle[self.threads]
        chooser.tick()


def _chooser(per_cycle, **kw):
    clock = _Clock(per_cycle)
    return clock, parallel.ThreadChooser(2, clock=clock, set_threads=clock.set, **kw)


def test_chooser_keeps_all_cores_when_they_are_faster():
    clock, ch = _chooser({2: 0.01, 1: 0.016})
    for _ in range(1000):  # 10 s of a run
        clock.cycle(ch)
    assert ch.record["probes"] >= 1 and ch.record["choice"] == 2 and ch.record["switches"] == 0
    assert clock.threads == 2 and set(clock.calls) == {1, 2}  # probed one thread, came back
    assert ch.record["last_rates"] == {"1": pytest.approx(62.5), "2": pytest.approx(100.0)}
    c = ch.record["cycles_at"]
    assert c["1"] + c["2"] == 1000 and c["1"] < 0.05 * 1000  # the probes cost little
    assert ch.period == 2 * ch.period_s  # the same choice again: the next probe later


def test_chooser_takes_one_thread_while_it_is_faster_and_comes_back():
    clock, ch = _chooser({2: 0.02, 1: 0.01})  # a busy machine: two threads at half the pace of one
    for _ in range(300):
        clock.cycle(ch)
    assert ch.record["choice"] == 1 and ch.record["switches"] == 1 and clock.threads == 1
    clock.per_cycle = {2: 0.005, 1: 0.01}  # the machine is free again
    for _ in range(5000):
        clock.cycle(ch)
    assert ch.record["choice"] == 2 and ch.record["switches"] == 2 and clock.threads == 2


def test_chooser_ties_go_to_all_cores():
    clock, ch = _chooser({2: 0.01, 1: 0.0098})  # one thread 2 % faster: inside the margin
    for _ in range(500):
        clock.cycle(ch)
    assert ch.record["probes"] >= 1 and ch.record["choice"] == 2


def test_chooser_looks_again_soon_after_a_close_call():
    """A probe whose two rates are within ``close`` is repeated ``recheck_s`` later, not a period later, so
    one misleading probe on a busy machine costs seconds; a clear one waits the period (doubling)."""
    clock, ch = _chooser({2: 0.0100, 1: 0.0098})  # 2 % apart: a close call, all cores kept
    for _ in range(1000):  # 10 s: the probe at 1 s, then one every 2.8 s (2 s + its 0.8 s of blocks)
        clock.cycle(ch)
    assert ch.record["probes"] >= 3 and ch.record["rechecks"] == ch.record["probes"]
    assert ch.record["choice"] == 2
    clock, ch = _chooser({2: 0.01, 1: 0.016})  # clear: no recheck within the 10-s period
    for _ in range(900):
        clock.cycle(ch)
    assert ch.record["probes"] == 1 and ch.record["rechecks"] == 0


def test_chooser_with_one_core_does_nothing():
    clock = _Clock({1: 0.01})
    clock.threads = 1
    ch = parallel.ThreadChooser(1, clock=clock, set_threads=clock.set)
    for _ in range(500):
        clock.cycle(ch)
    assert clock.calls == [] and ch.record["probes"] == 0 and ch.record["cycles_at"]["1"] == 500


def test_switching_threads_between_cycles_changes_no_bit():
    """The chooser may change the count between any two cycles: the run stays bit-identical to one
    with a fixed count (slab colouring)."""
    import numba
    import numpy as np

    from sphrun import api
    from sphrun.solver.integrator import Integrator

    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("one core")
    sets = ["CONTROL_TERMINATION.ENDCYC=30"]
    old = numba.get_num_threads()
    try:
        numba.set_num_threads(2)
        a = Integrator(api.build(ROOT / "decks" / "taylor_bar.yaml", sets)[1]).run().state
        # a chooser with no warm-up and zero-length blocks: it switches every few cycles
        ch = parallel.ThreadChooser(2, block_s=0.0, period_s=0.0, max_period_s=0.0, warmup_s=0.0, margin=-1.0)
        b = Integrator(api.build(ROOT / "decks" / "taylor_bar.yaml", sets)[1]).run(observer=ch.observe()).state
    finally:
        numba.set_num_threads(old)
    assert ch.record["probes"] >= 2 and ch.record["cycles_at"]["1"] > 5 and ch.record["cycles_at"]["2"] > 5
    assert a.cycle == b.cycle == 30
    for k in ("x", "v", "s", "rho", "h"):
        if hasattr(a, k):
            assert np.array_equal(getattr(a, k), getattr(b, k)), k
