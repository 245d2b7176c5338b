"""The output directory (issue #18, conventions page "Output directory"): ``--overwrite`` removes only
what a previous run listed in its run.json and refuses a folder holding anything else, deleting
nothing; ``<OUTDIR>/.lock`` refuses a second run into a folder in use, naming the process, and a
stale lock is taken over; the termination record in run.json and run.log."""

import json
import os
import socket
import subprocess
import sys
from pathlib import Path

import pytest

from sphrun import api
from sphrun.cli import main
from sphrun.errors import DeckError
from sphrun.output.outdir import LOCK_NAME, pid_alive, prepare

# a small self-contained SPH deck (the elastic bar's constants, 160 particles): runs in well under a second
BOX = """\
TITLE: small elastic box onto a rigid wall
CONTROL_TERMINATION: {ENDTIM: 1.0e-3, ENDCYC: 3}
CONTROL_TIMESTEP: {TSSFAC: 0.9}
CONTROL_SPH: {NCBS: 1, FORM: 0}
SECTION_SPH: {SECID: 1, CSLH: 1.2}
MAT_ELASTIC_TITLE: {TITLE: steel (elastic), MID: 1, RO: 7.87e-9, E: 2.05e5, PR: 0.29}
PART: {HEADING: box, PID: 1, SECID: 1, MID: 1}
DEFINE_SPH_MESH_BOX:
  {XMIN: 0.0, YMIN: -1.0, ZMIN: -1.0, XLEN: 5.0, YLEN: 2.0, ZLEN: 2.0, IPID: 1, NX: 10, NY: 4, NZ: 4}
INITIAL_VELOCITY_GENERATION: {ID: 1, STYP: 2, VX: -1000.0}
RIGIDWALL_PLANAR_ID: {ID: 1, TITLE: rigid wall x = 0, XH: 1.0}
SPHRUN_HISTORY_POINT:
  - [head, 0.0, 0.0, 0.0]
DATABASE_GLSTAT: {DT: 1.0e-9}
DATABASE_NODOUT: {DT: 1.0e-9}
DATABASE_BINARY_D3PLOT: {DT: 1.0e-9}
"""


@pytest.fixture
def box(tmp_path) -> Path:
    p = tmp_path / "box.yaml"
    p.write_text(BOX)
    return p


def tree(folder: Path) -> dict[str, bytes | None]:
    """Every entry under ``folder`` (relative path -> file bytes, None for a folder)."""
    out = {}
    for p in sorted(folder.rglob("*")):
        out[p.relative_to(folder).as_posix()] = None if p.is_dir() else p.read_bytes()
    return out


def dead_pid() -> int:
    p = subprocess.Popen([sys.executable, "-c", "pass"])
    p.wait()
    assert not pid_alive(p.pid)
    return p.pid


def run_cli(*args) -> int:
    return main(["run", *map(str, args), "--quiet"])


# ------------------------------------------------------------------------------------------------
# --overwrite
# ------------------------------------------------------------------------------------------------
def test_overwrite_into_the_deck_folder_is_refused_and_deletes_nothing(box, tmp_path, monkeypatch, capsys):
    """The reported case: ``sphrun run box.yaml -o . --overwrite`` in a folder with the deck and an
    unrelated subfolder deleted both (and failed with a traceback)."""
    (tmp_path / "notes").mkdir()
    (tmp_path / "notes" / "a.txt").write_text("mine\n")
    before = tree(tmp_path)
    monkeypatch.chdir(tmp_path)
    rc = run_cli("box.yaml", "-o", ".", "--overwrite")
    err = capsys.readouterr().err
    assert rc == 2
    assert tree(tmp_path) == before  # nothing deleted, nothing written (no lock left either)
    assert "box.yaml" in err and "notes/" in err and "nothing was deleted" in err
    assert "Traceback" not in err


def test_overwrite_replaces_a_previous_run_cleanly(box, tmp_path):
    out = tmp_path / "out"
    assert run_cli(box, "-o", out) == 0
    first = json.loads((out / "run.json").read_text())
    assert "fields/state_0000.vtu" in first["files"] and (out / "fields").is_dir()
    (out / ".run.json.k2x9q0ab.tmp").write_text("{")  # what a kill -9 during an atomic write leaves
    assert run_cli(box, "-o", out, "--overwrite", "--no-fields", "--set", "CONTROL_TERMINATION.ENDCYC=1") == 0
    doc = json.loads((out / "run.json").read_text())
    assert doc["cycles"] == 1
    # exactly the new run's files: the old field states, their folder and the temporary file are gone
    assert sorted(tree(out)) == doc["files"]
    assert not (out / "fields").exists() and not (out / LOCK_NAME).exists()


def test_overwrite_refuses_a_previous_run_plus_a_foreign_file(box, tmp_path, capsys):
    out = tmp_path / "out"
    assert run_cli(box, "-o", out) == 0
    (out / "notes.txt").write_text("my notes\n")
    (out / "fields" / "mine.vtu").write_text("not sphrun's\n")
    before = tree(out)
    capsys.readouterr()
    assert run_cli(box, "-o", out, "--overwrite") == 2
    err = capsys.readouterr().err
    assert tree(out) == before  # the previous run's files are not touched either
    assert "notes.txt" in err and "fields/mine.vtu" in err and "Traceback" not in err


def test_overwrite_refuses_a_non_empty_folder_without_run_json(box, tmp_path, capsys):
    out = tmp_path / "results"
    out.mkdir()
    (out / "measured.csv").write_text("t,x\n0,1\n")
    (out / "glstat").write_text("a file named like sphrun's, but no run.json lists it\n")
    before = tree(out)
    assert run_cli(box, "-o", out, "--overwrite") == 2
    err = capsys.readouterr().err
    assert tree(out) == before
    assert "no readable run.json" in err and "measured.csv" in err


def test_overwrite_never_follows_a_link_or_leaves_the_folder(tmp_path):
    """A run.json naming a path outside the folder, or a link inside it: nothing outside is touched."""
    victim = tmp_path / "victim"
    victim.mkdir()
    (victim / "keep.txt").write_text("keep\n")
    out = tmp_path / "out"
    out.mkdir()
    (out / "glstat").write_text("x\n")
    (out / "run.json").write_text(json.dumps({"files": ["glstat", "run.json", "../victim/keep.txt", "/etc/hosts"]}))
    prepare(out, overwrite=True)  # removes glstat and run.json only
    assert list(out.iterdir()) == [] and (victim / "keep.txt").read_text() == "keep\n"

    (out / "run.json").write_text(json.dumps({"files": ["run.json", "data/keep.txt"]}))
    (out / "data").symlink_to(victim, target_is_directory=True)
    with pytest.raises(DeckError, match="data"):
        prepare(out, overwrite=True)
    assert (victim / "keep.txt").exists() and (out / "run.json").exists()


# ------------------------------------------------------------------------------------------------
# lock
# ------------------------------------------------------------------------------------------------
def write_lock(out: Path, pid: int, host: str | None = None) -> str:
    out.mkdir(parents=True, exist_ok=True)
    text = json.dumps({"pid": pid, "host": host or socket.gethostname(), "started": "2026-01-02T03:04:05+00:00",
                       "proc_start": None, "command": "sphrun run other.yaml"}) + "\n"
    (out / LOCK_NAME).write_text(text)
    return text


def test_a_folder_in_use_is_refused_naming_the_process(box, tmp_path, capsys):
    """Two runs into one folder both exited 0 with their histories interleaved."""
    out = tmp_path / "out"
    sleeper = subprocess.Popen(["sleep", "60"])
    try:
        text = write_lock(out, sleeper.pid)
        with pytest.raises(DeckError) as exc:
            api.run(box, out, fields=False)
        msg = str(exc.value)
        assert f"pid {sleeper.pid}" in msg and socket.gethostname() in msg and "2026-01-02T03:04:05" in msg
        assert "in use" in msg
        assert run_cli(box, "-o", out, "--overwrite") == 2  # --overwrite does not break a lock either
        assert f"pid {sleeper.pid}" in capsys.readouterr().err
        assert sorted(p.name for p in out.iterdir()) == [LOCK_NAME] and (out / LOCK_NAME).read_text() == text
    finally:
        sleeper.kill()
        sleeper.wait()
    own = write_lock(tmp_path / "own", os.getpid())  # this very process counts as a live one
    with pytest.raises(DeckError, match=f"pid {os.getpid()}"):
        api.run(box, tmp_path / "own", fields=False)
    assert (tmp_path / "own" / LOCK_NAME).read_text() == own


def test_a_lock_of_another_host_is_not_taken_over(box, tmp_path):
    out = tmp_path / "out"
    write_lock(out, dead_pid(), host="some-other-host.example")
    with pytest.raises(DeckError, match="another host"):
        api.run(box, out, fields=False)


def test_a_stale_lock_is_taken_over_with_a_warning(box, tmp_path, capsys):
    out = tmp_path / "out"
    pid = dead_pid()
    write_lock(out, pid)
    assert run_cli(box, "-o", out) == 0  # the stale lock alone does not make the folder "not empty"
    err = capsys.readouterr().err
    assert f"stale lock of pid {pid}" in err
    assert f"stale lock of pid {pid}" in (out / "run.log").read_text()
    assert not (out / LOCK_NAME).exists()


def test_the_lock_is_held_during_the_run_and_removed_after_it_and_after_an_error(box, tmp_path):
    out = tmp_path / "out"
    seen = []

    def observer(st):
        seen.append(json.loads((out / LOCK_NAME).read_text()))

    api.run(box, out, fields=False, observer=observer)
    assert seen and all(h["pid"] == os.getpid() and h["host"] == socket.gethostname() for h in seen)
    assert "started" in seen[0] and not (out / LOCK_NAME).exists()

    def boom(st):
        raise RuntimeError("a bug in an observer")

    with pytest.raises(RuntimeError):
        api.run(box, out, fields=False, overwrite=True, observer=boom)
    assert not (out / LOCK_NAME).exists()
    doc = json.loads((out / "run.json").read_text())
    assert doc["stop_reason"] == "error" and doc["termination"]["normal"] is False


def test_a_refused_folder_keeps_no_lock_and_a_missing_folder_is_created(box, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "other.txt").write_text("x")
    with pytest.raises(DeckError, match="not empty"):
        api.run(box, out, fields=False)
    assert sorted(p.name for p in out.iterdir()) == ["other.txt"]
    deep = tmp_path / "a" / "b" / "c"
    api.run(box, deep, fields=False)
    assert (deep / "run.json").exists() and not (deep / LOCK_NAME).exists()


# ------------------------------------------------------------------------------------------------
# termination record
# ------------------------------------------------------------------------------------------------
def test_termination_line_and_record(box, tmp_path):
    out = tmp_path / "out"
    assert run_cli(box, "-o", out, "--no-fields") == 0
    doc = json.loads((out / "run.json").read_text())
    term = doc["termination"]
    assert term == {"normal": True, "reason": "endcyc", "time": doc["time"], "cycle": 3, "message": doc["message"],
                    "signal": None}
    last = (out / "run.log").read_text().splitlines()[-1]
    assert last.startswith(" N o r m a l    t e r m i n a t i o n    endcyc at t = ")
    assert last.endswith(f"cycle 3: {doc['message']}")

    # DTMIN larger than 1 stops before the first step: an error termination with its reason
    assert run_cli(box, "-o", out, "--overwrite", "--no-fields", "--set", "CONTROL_TERMINATION.DTMIN=1.5") == 3
    doc = json.loads((out / "run.json").read_text())
    assert doc["termination"]["normal"] is False and doc["termination"]["reason"] == "dtmin"
    assert doc["termination"]["cycle"] == 0 and doc["termination"]["time"] == 0.0
    last = (out / "run.log").read_text().splitlines()[-1]
    assert last.startswith(" E r r o r   t e r m i n a t i o n    dtmin at t = 0.000000e+00, cycle 0: ")
    assert "DTMIN" in last
