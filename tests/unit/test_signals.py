"""Signals that end a run (issue #18): SIGTERM, SIGHUP and a second Ctrl-C lost the buffered histories
(headers only, run.json still "running"); Ctrl-C while starting gave a traceback; a run killed with -9
left a run.json at cycle 0. Now every signal that ends a run flushes every writer and records
``interrupted`` with the time and cycle reached (exit code 130), nothing can interrupt the flush, and
run.json is kept up to date while the run goes on.

The subprocess tests run ``python -m sphrun run`` (the console script's entry) on the Taylor bar at
a 2 mm pitch (500 particles; the numba cache is warmed in-process first), each in well under 20 s."""

import csv
import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from sphrun import api, signals
from sphrun.cli import main
from sphrun.output import Writers
from sphrun.output.outdir import LOCK_NAME

ROOT = Path(__file__).resolve().parents[2]
DECK = ROOT / "decks" / "taylor_bar.yaml"
GLSTAT_DT = 1.0e-7
SETS = ["SPHRUN_SPH_CYLINDER.PITCH=2.0", f"DATABASE_GLSTAT.DT={GLSTAT_DT}"]  # ENDTIM 3 ms: thousands of cycles
POSIX = pytest.mark.skipif(not hasattr(signal, "SIGHUP"), reason="POSIX signals")


@pytest.fixture(scope="module")
def warm(tmp_path_factory):
    """Compile (or load) the jitted code once in-process, so the subprocesses start from the warm cache."""
    api.run(DECK, tmp_path_factory.mktemp("warm") / "out", SETS + ["CONTROL_TERMINATION.ENDCYC=2"], fields=False)


def _default_signals():
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.signal(signal.SIGHUP, signal.SIG_DFL)


def start(out: Path, *extra) -> subprocess.Popen:
    args = [sys.executable, "-m", "sphrun", "run", str(DECK), "-o", str(out), "--no-fields", "--quiet"]
    for s in SETS:
        args += ["--set", s]
    # the child must start with SIGINT/SIGHUP at their defaults: not so when pytest itself runs with
    # them ignored (a background job, nohup), which the child would inherit (and sphrun respects)
    ignored = any(signal.getsignal(s) is signal.SIG_IGN for s in (signal.SIGINT, signal.SIGHUP))
    return subprocess.Popen(args + list(extra), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=_default_signals if ignored else None)


def glstat_rows(out: Path) -> list[dict]:
    p = out / "glstat.csv"
    if not p.exists():
        return []
    with open(p, newline="") as fh:
        return list(csv.DictReader(fh))


def wait_for(cond, proc, timeout=15.0, what=""):
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if cond():
            return
        if proc.poll() is not None:
            pytest.fail(f"sphrun ended early ({proc.returncode}) waiting for {what}: {proc.stderr.read()[-2000:]}")
        time.sleep(0.05)
    proc.kill()
    pytest.fail(f"timed out waiting for {what}")


def check_histories(out: Path, doc: dict) -> list[dict]:
    """glstat.csv holds every sample the cadence implies up to run.json's time, parseable, none later."""
    rows = glstat_rows(out)
    times = [float(r["time"]) for r in rows]  # every row parses
    assert all(math.isfinite(float(r["kinetic energy"])) for r in rows)
    t, cycles = doc["time"], doc["cycles"]
    assert len(rows) >= min(cycles, math.floor(t / GLSTAT_DT)) + 1  # t = 0 and one per output time or cycle
    assert times == sorted(times) and times[-1] <= t
    assert (out / "glstat.csv").read_text().endswith("\n")
    return rows


@POSIX
@pytest.mark.parametrize("sig,count", [("SIGTERM", 1), ("SIGHUP", 1), ("SIGINT", 2)])
def test_a_signal_ends_the_run_with_every_output_written(warm, tmp_path, sig, count, capsys):
    out = tmp_path / "out"
    proc = start(out)
    wait_for(lambda: len(glstat_rows(out)) >= 3, proc, what="glstat data rows")
    if sig == "SIGTERM":  # meanwhile a second run into the same folder is refused, naming this one
        capsys.readouterr()
        assert main(["run", str(DECK), "-o", str(out), "--overwrite", "--quiet", "--no-fields",
                     "--set", "SPHRUN_SPH_CYLINDER.PITCH=2.0", "--set", "CONTROL_TERMINATION.ENDCYC=1"]) == 2
        err = capsys.readouterr().err
        assert f"pid {proc.pid}" in err and "in use" in err
    for _ in range(count):
        proc.send_signal(getattr(signal, sig))
        time.sleep(0.05)
    stdout, stderr = proc.communicate(timeout=20)
    assert proc.returncode == 130, stderr
    assert "Traceback" not in stderr and "Exception ignored" not in stderr
    doc = json.loads((out / "run.json").read_text())
    assert doc["stop_reason"] == "interrupted" and doc["time"] > 0 and doc["cycles"] > 0
    assert doc["ended"] is not None
    assert doc["termination"] == {"normal": False, "reason": "interrupted", "time": doc["time"],
                                  "cycle": doc["cycles"], "message": doc["message"], "signal": sig}
    rows = check_histories(out, doc)
    assert float(rows[-1]["time"]) == doc["time"]  # close took the last sample at the state reached
    for name in ("nodout.csv", "matsum.csv", "rwforc.csv"):
        with open(out / name, newline="") as fh:
            data = list(csv.DictReader(fh))
        assert data and float(data[-1]["time"]) == doc["time"]
    log = (out / "run.log").read_text().splitlines()
    assert log[-1].startswith(f" E r r o r   t e r m i n a t i o n    interrupted ({sig}) at t = ")
    assert not (out / LOCK_NAME).exists()


@POSIX
def test_kill_9_leaves_a_run_json_that_says_how_far_the_run_got(warm, tmp_path, capsys):
    out = tmp_path / "out"
    proc = start(out)

    def progressed():
        try:
            return json.loads((out / "run.json").read_text())["cycles"] > 0
        except (OSError, ValueError, KeyError):
            return False

    wait_for(progressed, proc, what="run.json updated while running")
    proc.kill()
    proc.communicate(timeout=20)
    doc = json.loads((out / "run.json").read_text())
    assert doc["stop_reason"] == "running" and doc["termination"] is None and doc["ended"] is None
    assert doc["cycles"] > 0 and doc["time"] > 0
    check_histories(out, doc)  # the histories reach as far as run.json says
    assert (out / LOCK_NAME).exists()  # left behind by kill -9 ...
    capsys.readouterr()
    # ... and stale for the next run, which takes it over and replaces the killed run's files
    assert main(["run", str(DECK), "-o", str(out), "--overwrite", "--quiet", "--no-fields",
                 "--set", "SPHRUN_SPH_CYLINDER.PITCH=2.0", "--set", "CONTROL_TERMINATION.ENDCYC=1"]) == 0
    assert f"stale lock of pid {proc.pid}" in capsys.readouterr().err
    assert json.loads((out / "run.json").read_text())["cycles"] == 1 and not (out / LOCK_NAME).exists()


@POSIX
@pytest.mark.parametrize("sig", ["SIGINT", "SIGTERM"])
def test_a_signal_while_starting_gives_one_line_and_exit_130(warm, tmp_path, sig):
    out = tmp_path / "out"
    proc = start(out)
    maps = Path(f"/proc/{proc.pid}/maps")
    if not maps.exists():
        proc.kill()
        proc.communicate()
        pytest.skip("needs /proc")
    cmdline = Path(f"/proc/{proc.pid}/cmdline")
    # the exec'd sphrun importing numba: between fork and exec the child is a copy of this pytest process,
    # whose maps hold llvmlite too, and a signal it gets then is lost in the exec (seen once on a loaded
    # machine: the run went on to the end, exit 0), so its command line must be sphrun's first
    wait_for(lambda: b"\0sphrun\0run\0" in cmdline.read_bytes() and "llvmlite" in maps.read_text(), proc,
             what="numba being imported")
    proc.send_signal(getattr(signal, sig))
    stdout, stderr = proc.communicate(timeout=20)
    lines = [ln for ln in stderr.splitlines() if ln.strip()]
    assert proc.returncode == 130, stderr
    assert len(lines) == 1 and "interrupted" in lines[0] and sig in lines[0], stderr
    assert not out.exists()  # nothing was run


# ------------------------------------------------------------------------------------------------
# in-process: the handlers and the sections they may not interrupt
# ------------------------------------------------------------------------------------------------
@pytest.fixture
def handlers():
    restore = signals.install()
    try:
        yield
    finally:
        restore()


@POSIX
def test_sigterm_and_sighup_raise_keyboardinterrupt_and_later_signals_are_ignored(handlers):
    with pytest.raises(KeyboardInterrupt):
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(1)
    assert signals.received() == "SIGTERM"
    os.kill(os.getpid(), signal.SIGHUP)  # the run is stopping already: noted, not raised
    os.kill(os.getpid(), signal.SIGINT)
    time.sleep(0.05)


def test_a_wrapped_keyboardinterrupt_is_still_the_signals_stop(monkeypatch):
    """Seen once (1 in ~80 starts): SIGINT landed in a class's __set_name__ while numba was imported, and Python
    3.11 turned the KeyboardInterrupt into "RuntimeError: Error calling __set_name__ ...": a traceback and exit
    1 instead of one line and 130. The start-up and the command line now ask signals.interrupted."""

    class Probe:
        def __set_name__(self, owner, name):
            raise KeyboardInterrupt("SIGINT")

    monkeypatch.setattr(signals._G, "fired", None)  # no signal has fired (an earlier test's stays recorded)
    with pytest.raises(BaseException) as info:
        type("Holder", (), {"probe": Probe()})
    exc = info.value
    assert signals.interrupted(exc)
    assert signals.interrupted(KeyboardInterrupt())
    assert not signals.interrupted(RuntimeError("a real error"))  # no signal fired in this process
    try:
        raise ValueError("outer") from OSError("inner")
    except ValueError as plain:
        assert not signals.interrupted(plain)


@POSIX
def test_a_signal_inside_a_critical_section_waits_for_its_end(handlers):
    done = []
    with pytest.raises(KeyboardInterrupt):
        with signals.critical():
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(0.05)
            done.append("the whole block ran")
    assert done


@POSIX
def test_ctrl_c_during_close_cannot_cut_the_flush_short(handlers, tmp_path):
    """close flushes every history and writes run.json even when a second Ctrl-C arrives in the middle."""
    model = api.build(DECK, SETS)[1]
    from sphrun.solver.integrator import Integrator

    it = Integrator(model)
    w = Writers(model, tmp_path, {"deck": str(DECK)}, fields=False)
    it.start(w)
    for _ in range(3):
        it.cycle(w)
    first = w.histories[0]
    flush = first.flush

    def flush_then_ctrl_c():
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(0.05)
        flush()

    first.flush = flush_then_ctrl_c
    doc = w.close(it.state, "interrupted", "Ctrl-C")  # no KeyboardInterrupt escapes
    assert doc["stop_reason"] == "interrupted"
    assert json.loads((tmp_path / "run.json").read_text())["stop_reason"] == "interrupted"
    for h in w.histories:
        with open(h.csv_path, newline="") as fh:
            assert float(list(csv.DictReader(fh))[-1]["time"]) == it.state.t
    assert (tmp_path / "run.log").read_text().splitlines()[-1].startswith(" E r r o r   t e r m i n a t i o n")


def test_run_json_follows_the_run(tmp_path):
    """run.json is rewritten while the run goes on (progress_s = 0: at every step), after the histories
    were flushed, and lists a field state before it is written."""
    model = api.build(DECK, SETS + ["DATABASE_BINARY_D3PLOT.DT=1.0e-6"])[1]
    from sphrun.solver.integrator import Integrator

    it = Integrator(model)
    w = Writers(model, tmp_path, {"deck": str(DECK)}, fields=True, progress_s=0.0)
    it.start(w)
    for _ in range(4):
        assert it.cycle(w) is None
        doc = json.loads((tmp_path / "run.json").read_text())
        assert doc["stop_reason"] == "running" and doc["termination"] is None
        assert doc["cycles"] == it.state.cycle and doc["time"] == it.state.t
        rows = glstat_rows(tmp_path)
        assert float(rows[-1]["time"]) == it.state.t  # flushed before run.json says so
    states = sorted(f for f in doc["files"] if f.startswith("fields/"))
    assert states and all((tmp_path / f).exists() for f in states)
    w.close(it.state, "endtim")
