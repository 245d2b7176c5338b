"""Restart dumps and ``--restart`` (issue #18): a run stopped (sense switch sw1, SIGINT) and continued
from its dump writes, in the same output directory, exactly what one uninterrupted run writes: every
history (ASCII and CSV), every field state, the .pvd, and run.json up to wall-clock keys. Dumps of
another deck, other overrides or another sphrun are refused (exit 2) naming what differs.

Compared byte for byte: glstat.csv, nodout(.csv), rwforc(.csv), matsum(.csv), every VTU and the .pvd;
glstat (ASCII) except its "time per zone cycle" lines (wall-clock nanoseconds, different between any
two runs); run.json except the wall-clock keys, the command and the restart record."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from sphrun import api
from sphrun.cli import main
from sphrun.output import d3dump, switches

ROOT = Path(__file__).resolve().parents[2]
DECKS = ROOT / "decks"
CLOCK_KEYS = {"wall_s", "particle_steps_per_s", "started", "ended", "updated", "command", "restarts"}

_MIXED = """TITLE: SPH and hexahedra side by side onto one wall
CONTROL_TERMINATION: {ENDTIM: 1.0e-4}
SECTION_SPH: {SECID: 1, CSLH: 1.2}
SECTION_SOLID: {SECID: 2, ELFORM: 1}
MAT_PLASTIC_KINEMATIC: {MID: 1, RO: 7.85e-9, E: 2.0e5, PR: 0.3, SIGY: 300.0, ETAN: 1000.0}
PART:
  - {PID: 1, SECID: 1, MID: 1}
  - {PID: 2, SECID: 2, MID: 1}
SPHRUN_SPH_CYLINDER: {PID: 1, XO: 0.0, YO: 0.0, ZO: 0.0, AX: 1.0, AY: 0.0, AZ: 0.0, R: 3.0, L: 12.0, PITCH: 1.0}
SPHRUN_SOLID_CYLINDER:
  {PID: 2, XO: 0.0, YO: 10.0, ZO: 0.0, AX: 1.0, AY: 0.0, AZ: 0.0, R: 3.0, L: 12.0,
   NCORE: 2, MRING: 1, KLAYER: 8, CORE: 2.4}
INITIAL_VELOCITY_GENERATION:
  - {ID: 1, STYP: 2, VX: -1.0e5}
  - {ID: 2, STYP: 2, VX: -1.0e5}
RIGIDWALL_PLANAR_ID: {ID: 1, TITLE: wall, XH: 1.0}
SPHRUN_HISTORY_POINT:
  - [head, 0.0, 0.0, 0.0]
  - [fem_tail, 12.0, 10.0, 0.0]
DATABASE_GLSTAT: {DT: 2.0e-7}
DATABASE_MATSUM: {DT: 2.0e-7}
DATABASE_RWFORC: {DT: 2.0e-7}
DATABASE_NODOUT: {DT: 2.0e-7}
DATABASE_BINARY_D3PLOT: {DT: 1.0e-6}
"""

# (deck, sets): small and quick; D3PLOT every few cycles so field states fall before and after the dump
CASES = {
    "sph": ("taylor_bar.yaml", ["SPHRUN_SPH_CYLINDER.PITCH=2.0", "DATABASE_BINARY_D3PLOT.DT=1.0e-6"]),
    "fem": ("taylor_bar_fem.yaml", ["SPHRUN_SOLID_CYLINDER.NCORE=2", "SPHRUN_SOLID_CYLINDER.MRING=1",
                                    "SPHRUN_SOLID_CYLINDER.KLAYER=10", "DATABASE_BINARY_D3PLOT.DT=1.0e-6"]),
    "mixed": ("mixed.yaml", []),
    "tl": ("taylor_bar.yaml", ["SPHRUN_SPH_CYLINDER.PITCH=2.0", "CONTROL_SPH.FORM=8",
                               "DATABASE_BINARY_D3PLOT.DT=1.0e-6"]),  # total-Lagrangian body, its own state
}


def _deck(tmp_path, name):
    if name == "mixed.yaml":
        p = tmp_path / name
        p.write_text(_MIXED)
        return p
    return DECKS / name


def _sets(case, cycles, dump_every=15):
    return CASES[case][1] + [f"CONTROL_TERMINATION.ENDCYC={cycles}", f"DATABASE_BINARY_D3DUMP.DT={dump_every}"]


def _sw1_at(out: Path, cycle: int):
    def observer(st):
        if st.cycle == cycle:
            (out / "d3kil").write_text("sw1\n")
    return observer


def assert_same_outputs(a: Path, b: Path) -> None:
    """Every output file of run a equals that of run b (see the module docstring for the two exceptions)."""
    names = sorted(p.relative_to(a).as_posix() for p in a.rglob("*")
                   if p.is_file() and not p.relative_to(a).as_posix().startswith("d3dump/"))
    other = sorted(p.relative_to(b).as_posix() for p in b.rglob("*")
                   if p.is_file() and not p.relative_to(b).as_posix().startswith("d3dump/"))
    assert names == other
    compared = 0
    for rel in names:
        if rel in ("run.log", "run.json"):
            continue
        x, y = (a / rel).read_bytes(), (b / rel).read_bytes()
        if rel == "glstat":
            def keep(t):
                return [ln for ln in t.splitlines() if b"time per zone cycle" not in ln]
            x, y = keep(x), keep(y)
        assert x == y, rel
        compared += 1
    assert compared >= 5
    ja, jb = (json.loads((d / "run.json").read_text()) for d in (a, b))
    fa = [f for f in ja.pop("files") if not f.startswith("d3dump/")]
    fb = [f for f in jb.pop("files") if not f.startswith("d3dump/")]
    assert fa == fb
    for k in CLOCK_KEYS:
        ja.pop(k, None), jb.pop(k, None)
    assert ja == jb


@pytest.mark.parametrize("case", ["sph", "fem", "mixed", "tl"])
def test_stopped_by_sw1_and_restarted_equals_one_straight_run(tmp_path, monkeypatch, case):
    monkeypatch.setattr(switches, "POLL_S", 0.0)
    deck = _deck(tmp_path, CASES[case][0])
    straight = api.run(deck, tmp_path / "straight", _sets(case, 40, 10), threads=2)
    assert straight.stop_reason == "endcyc"
    out = tmp_path / "part"
    first = api.run(deck, out, _sets(case, 40, 10), threads=2, observer=_sw1_at(out, 24))
    assert first.stop_reason == "interrupted" and first.cycles == 25 and "sw1" in first.message
    assert not (out / "d3kil").exists()  # consumed
    # cycles 10, 20 and the final dump at 25
    assert sorted(p.name for p in (out / "d3dump").iterdir()) == ["d3dump01", "d3dump02", "d3dump03"]
    doc = json.loads((out / "run.json").read_text())
    assert doc["stop_reason"] == "interrupted" and "d3dump/d3dump03" in doc["files"]
    header, _ = d3dump.read_dump(out / "d3dump" / "d3dump03")
    assert header["cycle"] == 25 and header["time"] == first.state.t
    res = api.run(deck, None, _sets(case, 40, 10), threads=2, restart=out / "d3dump" / "d3dump03")
    assert res.stop_reason == "endcyc" and res.cycles == 40 and Path(res.outdir) == out
    assert_same_outputs(tmp_path / "straight", out)
    log = (out / "run.log").read_text()
    assert "continuing from" in log and log.count("t e r m i n a t i o n") == 2


def test_restart_from_an_earlier_dump_truncates_only_the_later_rows(tmp_path):
    """The run went on past the dump (to cycle 40); restarting from the cycle-20 dump cuts each
    history back to what it held then and rewrites the rest: the result is the straight run's."""
    deck = _deck(tmp_path, "taylor_bar.yaml")
    api.run(deck, tmp_path / "straight", _sets("sph", 45, 10), threads=2)
    out = tmp_path / "part"
    api.run(deck, out, _sets("sph", 40, 10), threads=2)  # dumps at 10, 20, 30, 40 (the final one is 40's)
    assert sorted(p.name for p in (out / "d3dump").iterdir()) == ["d3dump02", "d3dump03", "d3dump04"]  # KEEP 3
    with open(out / "nodout.csv") as fh:
        rows_before = fh.read()
    assert d3dump.read_dump(out / "d3dump" / "d3dump02")[0]["cycle"] == 20
    res = api.run(deck, out, _sets("sph", 45, 10), threads=2, restart=out / "d3dump" / "d3dump02")
    assert res.stop_reason == "endcyc"
    assert_same_outputs(tmp_path / "straight", out)
    with open(out / "nodout.csv") as fh:
        assert fh.read().startswith(rows_before[: len(rows_before) // 2])


def test_keep_policy_and_numbering(tmp_path):
    deck = _deck(tmp_path, "taylor_bar.yaml")
    api.run(deck, tmp_path / "p", _sets("sph", 12, dump_every=2), threads=2, fields=False)
    names = sorted(p.name for p in (tmp_path / "p" / "d3dump").iterdir())
    assert names == ["d3dump04", "d3dump05", "d3dump06"]  # cycles 8, 10, 12; at most KEEP = 3
    assert d3dump.read_dump(tmp_path / "p" / "d3dump" / "d3dump06")[0]["cycle"] == 12


@pytest.fixture()
def dumped(tmp_path):
    deck = tmp_path / "bar.yaml"
    deck.write_text((DECKS / "taylor_bar.yaml").read_text().replace("materials/", str(DECKS / "materials") + "/"))
    out = tmp_path / "run"
    api.run(deck, out, _sets("sph", 10, dump_every=5), threads=2, fields=False)
    return deck, out, out / "d3dump" / "d3dump01"


def _cli_restart(deck, dump, sets, capsys, *extra):
    args = ["run", str(deck), "--restart", str(dump), "--quiet", "--threads", "2", "--no-fields"]
    for s in sets:
        args += ["--set", s]
    code = main(args + list(extra))
    return code, capsys.readouterr().err


def test_restart_refuses_another_deck_naming_the_file(dumped, capsys):
    deck, out, dump = dumped
    deck.write_text(deck.read_text().replace("VX: -2.0e5", "VX: -1.9e5"))
    code, err = _cli_restart(deck, dump, _sets("sph", 15, dump_every=5), capsys)
    assert code == 2 and "Traceback" not in err
    assert "does not belong to this run" in err and f"{deck} changed" in err


def test_restart_refuses_other_overrides_but_accepts_a_new_endcyc(dumped, capsys):
    deck, out, dump = dumped
    code, err = _cli_restart(deck, dump, _sets("sph", 15, dump_every=5) + ["CONTROL_SPH.FORM=1"], capsys)
    assert code == 2 and "--set overrides differ" in err and "CONTROL_SPH.FORM=1" in err
    code, err = _cli_restart(deck, dump, _sets("sph", 15, dump_every=5), capsys)
    assert code == 0, err
    assert json.loads((out / "run.json").read_text())["cycles"] == 15


def test_restart_refuses_another_sphrun_version(dumped, capsys, monkeypatch):
    deck, out, dump = dumped
    monkeypatch.setattr(d3dump, "__version__", "0.0.0-other")
    code, err = _cli_restart(deck, dump, _sets("sph", 15, dump_every=5), capsys)
    assert code == 2 and "this is sphrun 0.0.0-other" in err


@pytest.mark.parametrize("garble", ["empty", "text", "truncated"])
def test_restart_refuses_a_file_that_is_not_a_dump(dumped, capsys, garble):
    deck, out, dump = dumped
    data = dump.read_bytes()
    dump.write_bytes({"empty": b"", "text": b"sw1\n", "truncated": data[: len(data) // 2]}[garble])
    code, err = _cli_restart(deck, dump, _sets("sph", 15, dump_every=5), capsys)
    assert code == 2 and "not a readable sphrun restart dump" in err and "Traceback" not in err


def test_restart_refuses_changed_histories_and_overwrite(dumped, capsys):
    deck, out, dump = dumped
    code, err = _cli_restart(deck, dump, _sets("sph", 15, dump_every=5), capsys, "--overwrite")
    assert code == 2 and "--overwrite" in err
    text = (out / "glstat.csv").read_text()
    (out / "glstat.csv").write_text(text.replace("0.", "1.", 1))
    before = (out / "nodout.csv").read_text()
    code, err = _cli_restart(deck, dump, _sets("sph", 15, dump_every=5), capsys)
    assert code == 2 and "glstat.csv no longer holds what it held at the dump" in err
    assert (out / "nodout.csv").read_text() == before  # nothing truncated before the refusal


def test_d3dump_interval_must_be_whole_cycles(tmp_path, capsys):
    code = main(["check", str(DECKS / "taylor_bar.yaml"), "--set", "DATABASE_BINARY_D3DUMP.DT=2.5e-6"])
    err = capsys.readouterr().err
    assert code == 2 and "DT" in err and "whole number of cycles" in err


def _progressed(out: Path) -> bool:
    """The child is in its time loop: run.json's progress shows a cycle, or glstat.csv got its first rows."""
    try:
        if json.loads((out / "run.json").read_text()).get("cycles", 0) > 0:
            return True
    except (OSError, ValueError):
        pass
    try:
        return len((out / "glstat.csv").read_text().splitlines()) > 2
    except OSError:
        return False


def test_sigint_then_restart_equals_the_straight_run(tmp_path):
    """A real SIGINT at an arbitrary cycle c of a subprocess leaves a final dump; continuing from it to
    cycle c + 15 gives, byte for byte, the outputs of one straight run to c + 15."""
    deck = DECKS / "taylor_bar.yaml"
    sets = CASES["sph"][1] + ["DATABASE_GLSTAT.DT=1.0e-7"]
    api.run(deck, tmp_path / "warm", sets + ["CONTROL_TERMINATION.ENDCYC=2"], threads=2)  # warm cache
    out = tmp_path / "part"
    args = [sys.executable, "-m", "sphrun", "run", str(deck), "-o", str(out), "--quiet", "--threads", "2"]
    for s in sets + ["CONTROL_TERMINATION.ENDCYC=100000"]:
        args += ["--set", s]
    p = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and p.poll() is None and not _progressed(out):
        time.sleep(0.05)
    os.kill(p.pid, signal.SIGINT)
    _, err = p.communicate(timeout=120)
    assert p.returncode == 130, err
    dumps = sorted((out / "d3dump").iterdir())
    assert len(dumps) == 1
    stopped = d3dump.read_dump(dumps[0])[0]["cycle"]
    assert stopped > 0
    end = [f"CONTROL_TERMINATION.ENDCYC={stopped + 15}"]
    api.run(deck, tmp_path / "straight", sets + end, threads=2)
    res = api.run(deck, None, sets + end, threads=2, restart=dumps[0])
    assert res.stop_reason == "endcyc" and res.cycles == stopped + 15
    assert_same_outputs(tmp_path / "straight", out)


def test_a_guard_stop_leaves_a_dump_without_d3dump(tmp_path):
    """TSSFAC 5 blows up: the energy guard stops the run and, with no D3DUMP card, a final dump is
    still written (a state to inspect or continue with other settings is not lost)."""
    res = api.run(DECKS / "taylor_bar.yaml", tmp_path / "o", CASES["sph"][1][:1] + ["CONTROL_TIMESTEP.TSSFAC=5"],
                  threads=2, fields=False)
    assert res.stop_reason == "energy"
    (dump,) = (tmp_path / "o" / "d3dump").iterdir()
    header, _ = d3dump.read_dump(dump)
    assert header["cycle"] == res.cycles and header["why"] == "final dump: energy"
    assert "d3dump/d3dump01" in json.loads((tmp_path / "o" / "run.json").read_text())["files"]


def test_a_dump_naming_a_foreign_class_is_refused_without_running_it(tmp_path, capsys):
    """A dump is read without pickles; one whose tree names a class outside sphrun (here os.system) is
    refused as not a sphrun dump, nothing of it is called."""
    import io

    import numpy as np

    bad = tmp_path / "d3dump01"
    header = json.dumps({"format": d3dump.FORMAT, "sphrun_version": "x"}).encode()
    tree = json.dumps({"__o": ["os", "system"], "fields": {}}).encode()
    buf = io.BytesIO()
    np.savez(buf, header=np.frombuffer(header, np.uint8), tree=np.frombuffer(tree, np.uint8))
    bad.write_bytes(buf.getvalue())
    code, err = _cli_restart(DECKS / "taylor_bar.yaml", bad, [], capsys, "-o", str(tmp_path / "o"))
    assert code == 2 and "not sphrun's" in err and "Traceback" not in err
