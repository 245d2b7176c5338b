"""Issue #18, the remaining tracebacks and the runs that did not finish:

* a lone surrogate in a YAML deck, E 1e300 with RO 1e-300: exit 2 at the field;
* a full disk (ENOSPC) or a folder turned read-only (EROFS) while running: exit 3 with the reason,
  every record written before kept whole, the stop in run.json; a read-only folder at the start: exit 2;
* ``sphrun compare`` on garbled inputs (a nodout.csv cut mid-line, binary garbage, empty files, a
  run.json that is no JSON, a JSON reference of another shape): exit 2 naming the file, no traceback;
* a run that did not finish (run.json ``termination`` null, or a stop reason other than
  endtim/endcyc) is refused by compare (``--partial`` compares it with a warning) and reported by
  ``sphrun validate`` as stopped early, with exit code 3."""

import csv
import errno
import json
import shutil
from pathlib import Path

import pytest

from sphrun import api
from sphrun.cli import main
from sphrun.output import history
from sphrun.study import validate as V

ROOT = Path(__file__).resolve().parents[2]
DECK = ROOT / "decks" / "taylor_bar.yaml"
SMALL = ["SPHRUN_SPH_CYLINDER.PITCH=2.0", "CONTROL_TERMINATION.ENDCYC=30", "DATABASE_GLSTAT.DT=1e-9"]


def _cli(capsys, *args):
    code = main([str(a) for a in args])
    out = capsys.readouterr()
    assert "Traceback" not in out.err
    return code, out.err


# -- input -------------------------------------------------------------------------------------------
def test_lone_surrogate_in_a_yaml_deck(tmp_path, capsys):
    deck = tmp_path / "s.yaml"
    lines = [ln for ln in DECK.read_text().replace("materials/", str(ROOT / "decks" / "materials") + "/").splitlines()
             if not ln.startswith("TITLE:")]
    deck.write_text('TITLE: "bar \\ud800"\n' + "\n".join(lines) + "\n")
    for cmd in (["check", deck], ["run", deck, "-o", tmp_path / "o", "--quiet"], ["convert", deck, tmp_path / "x.k"]):
        code, err = _cli(capsys, *cmd)
        assert code == 2 and "lone surrogate" in err and "s.yaml:1" in err
    assert not (tmp_path / "o").exists() and not (tmp_path / "x.k").exists()


def test_surrogate_bytes_in_a_k_deck_do_not_crash(tmp_path, capsys):
    k = (ROOT / "decks" / "taylor_bar.k").read_bytes()
    deck = tmp_path / "s.k"
    deck.write_bytes(k.replace(b"*TITLE\n", b"*TITLE\n\xed\xa0\x80 ", 1).replace(
        b"materials/", (str(ROOT / "decks" / "materials") + "/").encode()))
    code, err = _cli(capsys, "check", deck)
    assert code in (0, 2)


def test_overflowing_wave_speed_is_refused_at_the_material(tmp_path, capsys):
    deck = tmp_path / "big.yaml"
    deck.write_text("""CONTROL_TERMINATION: {ENDTIM: 1.0e-6}
SECTION_SPH: {SECID: 1, CSLH: 1.2}
MAT_ELASTIC: {MID: 1, RO: 1.0e-300, E: 1.0e300, PR: 0.3}
PART: {PID: 1, SECID: 1, MID: 1}
SPHRUN_SPH_CYLINDER: {PID: 1, R: 2.0, L: 4.0, PITCH: 1.0}
""")
    for cmd in (["check", deck], ["run", deck, "-o", tmp_path / "o", "--quiet"]):
        code, err = _cli(capsys, *cmd)
        assert code == 2 and "big.yaml:3" in err and "field RO" in err and "wave speed" in err


# -- output ------------------------------------------------------------------------------------------
@pytest.mark.parametrize("err", [errno.ENOSPC, errno.EROFS])
def test_a_full_disk_stops_the_run_cleanly(tmp_path, capsys, monkeypatch, err):
    """From the 9th on (after the start's first flush), appends fail after writing half their text, as
    on a full disk: each file is cut back to whole records, the run stops with 'error' and exit 3
    (during the run, or at close when it reached its end first), run.json says why."""
    import builtins
    import os

    calls = {"n": 0}

    class Full:
        """A file whose write puts half the text on disk and then fails, as a disk filling up does."""

        def __init__(self, fh):
            self.fh = fh

        def write(self, text):
            self.fh.write(text[: len(text) // 2])
            self.fh.flush()
            raise OSError(err, os.strerror(err), self.fh.name)

        def __enter__(self):
            return self

        def __exit__(self, *exc):
            self.fh.close()

    def fake_open(path, mode="r", *a, **kw):
        fh = builtins.open(path, mode, *a, **kw)
        if "a" in mode:
            calls["n"] += 1
            if calls["n"] >= 9:
                return Full(fh)
        return fh

    monkeypatch.setattr(history, "open", fake_open, raising=False)
    out = tmp_path / "o"
    args = ["run", DECK, "-o", out, "--quiet", "--no-fields"]
    for s in SMALL:
        args += ["--set", s]
    code, text = _cli(capsys, *args)
    assert code == 3
    doc = json.loads((out / "run.json").read_text())
    assert doc["stop_reason"] == "error" and "writing the outputs failed" in doc["message"], doc["message"]
    assert os.strerror(err) in doc["message"]
    assert doc["termination"]["normal"] is False
    for name in ("glstat.csv", "nodout.csv", "glstat", "nodout"):
        data = (out / name).read_text()
        assert data.endswith("\n"), name  # no partial record
    with open(out / "glstat.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert all(float(r["time"]) >= 0 for r in rows)


def test_a_read_only_output_folder_is_exit_2(tmp_path, capsys, monkeypatch):
    import os

    real = os.open

    def ro(path, *a, **kw):
        if str(path).endswith(".lock"):
            raise PermissionError(errno.EACCES, "Permission denied", str(path))
        return real(path, *a, **kw)

    monkeypatch.setattr(os, "open", ro)
    code, err = _cli(capsys, "run", DECK, "-o", tmp_path / "o", "--quiet", "--set", SMALL[0])
    assert code == 2 and "cannot write in the output directory" in err and "Permission denied" in err


# -- compare: garbled and unfinished runs --------------------------------------------------------------
@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    out = tmp_path_factory.mktemp("runs") / "done"
    res = api.run(DECK, out, SMALL, threads=2, fields=False)
    assert res.stop_reason == "endcyc"
    return out


def _copy(finished, tmp_path, name="copy") -> Path:
    dst = tmp_path / name
    shutil.copytree(finished, dst)
    return dst


def test_compare_of_two_finished_runs_works(finished, tmp_path, capsys):
    code, err = _cli(capsys, "compare", finished, "--ref", _copy(finished, tmp_path), "--format", "json")
    assert code == 0


@pytest.mark.parametrize("garble,expect", [
    ("cut", "truncated"), ("binary", "not text"), ("empty", "is empty"), ("header_only", "no data rows"),
    ("short_row", "fields, the header"), ("not_a_number", "is not a number")])
def test_compare_on_a_garbled_nodout_csv(finished, tmp_path, capsys, garble, expect):
    run = _copy(finished, tmp_path)
    p = run / "nodout.csv"
    text = p.read_text()
    p.write_bytes({"cut": text[: len(text) - 7].encode(), "binary": b"\x00\xff\xfe garbage \x00" * 30,
                   "empty": b"", "header_only": text.splitlines(True)[0].encode(),
                   "short_row": (text + "0.5,1,head\n").encode(),
                   "not_a_number": text.replace("\n", "\nabc,1,head" + ",0" * 12 + "\n", 1).encode()}[garble])
    code, err = _cli(capsys, "compare", run, "--ref", finished)
    assert code == 2 and expect in err and "nodout.csv" in err


@pytest.mark.parametrize("content", [b"{not json", b"", b"\x89PNG\x00\x01", b"[1, 2, 3]"])
def test_compare_on_a_garbled_run_json(finished, tmp_path, capsys, content):
    run = _copy(finished, tmp_path)
    (run / "run.json").write_bytes(content)
    code, err = _cli(capsys, "compare", run, "--ref", finished)
    assert code == 2 and "run.json" in err


@pytest.mark.parametrize("content,expect", [(b"[1, 2]", "no 'values' mapping"), (b'{"values": {"head_ux_max": "x"}}',
                                                                                 "is not a number"),
                                            (b"{truncated", "not readable JSON"), (b"", "not readable JSON")])
def test_compare_on_a_json_reference_of_another_shape(finished, tmp_path, capsys, content, expect):
    ref = tmp_path / "ref.json"
    ref.write_bytes(content)
    code, err = _cli(capsys, "compare", finished, "--ref", ref)
    assert code == 2 and expect in err


def test_compare_that_can_compare_nothing_says_so(finished, tmp_path, capsys):
    ref = tmp_path / "ref.json"
    ref.write_text(json.dumps({"values": {"something_else": 1.0}}))
    code, err = _cli(capsys, "compare", finished, "--ref", ref)
    assert code == 2 and "nothing to compare" in err


@pytest.mark.parametrize("how", ["killed", "interrupted"])
def test_compare_refuses_a_run_that_did_not_finish(finished, tmp_path, capsys, how):
    run = _copy(finished, tmp_path)
    doc = json.loads((run / "run.json").read_text())
    if how == "killed":  # what kill -9 leaves: the last progress update
        doc.update(stop_reason="running", termination=None, ended=None)
    else:
        doc.update(stop_reason="interrupted", termination={**doc["termination"], "normal": False,
                                                          "reason": "interrupted", "signal": "SIGTERM"})
    (run / "run.json").write_text(json.dumps(doc))
    for a, b in ((run, finished), (finished, run)):  # as a run and as the reference
        code, err = _cli(capsys, "compare", a, "--ref", b)
        assert code == 2 and "did not finish" in err or "stopped early" in err
    code, err = _cli(capsys, "compare", run, "--ref", finished, "--partial", "--format", "json")
    assert code == 0 and "compared anyway (--partial)" in err


# -- validate ----------------------------------------------------------------------------------------
def test_validate_reports_a_run_that_stopped_early(tmp_path, monkeypatch, capsys):
    case = tmp_path / "tiny.yaml"
    case.write_text(json.dumps({
        "name": "tiny", "title": "tiny bar",
        "runs": {"ok": {"deck": "decks/taylor_bar.yaml", "set": SMALL, "fields": False},
                 "unstable": {"deck": "decks/taylor_bar.yaml", "set": SMALL + ["CONTROL_TIMESTEP.TSSFAC=5"],
                              "fields": False}},
        "reference": "ok", "quantities": ["energy_ratio"], "tolerances": {"energy_ratio": 1}}))
    run_case, report = V.run_case, V.report
    monkeypatch.setattr(V, "CASES", tmp_path)
    monkeypatch.setattr(V, "run_case", lambda c, reuse=False, log=print: run_case(c, tmp_path / "runs", reuse, log))
    monkeypatch.setattr(V, "report", lambda *a, **kw: report(*a, **{**kw, "path": tmp_path / "report.md"}))
    code, err = _cli(capsys, "validate", "tiny")
    assert code == 3 and "stopped early" in err and "tiny/unstable" in err
    text = (tmp_path / "report.md").read_text()
    assert "Run unstable stopped early: no result.** the run stopped early: energy at" in text
    assert "[STOPPED EARLY]" in text and "energy_ratio: FAIL (the run stopped early)" in text
