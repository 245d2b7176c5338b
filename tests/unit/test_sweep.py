"""sphrun sweep on a real dask.distributed cluster (issue 17): a local cluster of two worker processes,
the --scheduler path with a scheduler and a worker started here, resume, failures alone, and the
variant grammar. Every process started here listens on 127.0.0.1 only.

The deck is the paper's Taylor bar at a 2.5 mm pitch (240 particles) to 30 us: about 70 cycles."""

from __future__ import annotations

import importlib.util
import json
import math
import os
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from sphrun import api
from sphrun.cli import main
from sphrun.errors import DeckError
from sphrun.post.metrics import run_metrics

needs_dist = pytest.mark.skipif(importlib.util.find_spec("distributed") is None or importlib.util.find_spec("scipy") is None,
                                reason="the dist extra is not installed (pip install -e '.[dist]')")

ROOT = Path(__file__).resolve().parents[2]
DECK = str(ROOT / "decks" / "taylor_bar.yaml")
SMALL = ["--set", "SPHRUN_SPH_CYLINDER.PITCH=2.5", "--endtim", "3e-5", "--no-fields"]
LOCAL = ["--workers", "2", "--dashboard-address", "127.0.0.1:0", "--quiet"]
VARY = ["--vary", "SECTION_SPH.CSLH=1.1,1.2", "--vary", "INITIAL_VELOCITY_GENERATION.VX=-2e5,-1.5e5"]


def same(a, b) -> bool:
    """Exactly equal metric dicts (NaN equal to NaN)."""
    if a.keys() != b.keys():
        return False
    return all(x == y or (isinstance(x, float) and isinstance(y, float) and math.isnan(x) and math.isnan(y))
               for x, y in ((a[k], b[k]) for k in a))


def listening(pids: list[int]) -> list[str]:
    import psutil

    out = []
    for pid in pids:
        try:
            procs = [psutil.Process(pid)] + psutil.Process(pid).children(recursive=True)
        except psutil.NoSuchProcess:
            continue
        for p in procs:
            try:
                out += [c.laddr.ip for c in (getattr(p, "net_connections", None) or p.connections)(kind="inet") if c.status == psutil.CONN_LISTEN]
            except psutil.NoSuchProcess:
                pass
    return out


@pytest.fixture(scope="module")
def warm(tmp_path_factory):
    """Compile (or load) the FORM 0 passes once before worker processes need them."""
    d = tmp_path_factory.mktemp("warm")
    assert main(["run", DECK, "-o", str(d / "w"), *SMALL, "--threads", "1", "--quiet"]) == 0


@needs_dist
def test_local_sweep_equals_serial_runs_and_resumes(tmp_path, warm):
    out = tmp_path / "sw"
    assert main(["sweep", DECK, *VARY, *SMALL, "-o", str(out), *LOCAL]) == 0
    doc = json.loads((out / "sweep.json").read_text())
    names = [v["name"] for v in doc["variants"]]
    assert names == ["CSLH=1.1_VX=-200000", "CSLH=1.1_VX=-150000", "CSLH=1.2_VX=-200000", "CSLH=1.2_VX=-150000"]
    assert {v["status"] for v in doc["variants"]} == {"finished"}
    serial = tmp_path / "serial"
    for v in doc["variants"]:
        sets = [a for s in v["sets"] for a in ("--set", s)]
        assert main(["run", DECK, "-o", str(serial / v["name"]), *sets, "--endtim", "3e-5", "--no-fields",
                     "--threads", "1", "--quiet"]) == 0
        ref = run_metrics(serial / v["name"])
        assert ref["head_ux_max"] > 0 and ref["tail_vx_max"] < 0
        assert same(v["metrics"], ref), v["name"]
        a = json.loads((out / v["name"] / "run.json").read_text())
        b = json.loads((serial / v["name"] / "run.json").read_text())
        assert (a["threads"], a["cycles"], a["files"]) == (b["threads"], b["cycles"], b["files"])
        assert [r["set"] for r in a["overrides"]] == [r["set"] for r in b["overrides"]]
    rows = (out / "sweep.csv").read_text().splitlines()
    assert len(rows) == 5 and rows[0].startswith("variant,SECTION_SPH.CSLH,INITIAL_VELOCITY_GENERATION.VX,status")
    assert "| CSLH=1.2_VX=-150000 | 1.2 | -1.5e5 | finished |" in (out / "sweep.md").read_text()

    stamps = {n: (out / n / "run.json").stat().st_mtime_ns for n in names}
    assert main(["sweep", DECK, *VARY, *SMALL, "-o", str(out), *LOCAL]) == 0
    again = json.loads((out / "sweep.json").read_text())
    assert all(v["reused"] for v in again["variants"])
    assert again["timing"]["variants_run"] == 0
    assert {n: (out / n / "run.json").stat().st_mtime_ns for n in names} == stamps
    assert [v["metrics"] for v in again["variants"]] == [v["metrics"] for v in doc["variants"]]


@needs_dist
def test_bad_override_fails_alone_and_cluster_is_local(tmp_path, warm):
    from sphrun.study import cluster, variants
    from sphrun.study import sweep as S

    dims = variants.parse_dimensions(["SECTION_SPH.CSLH=1.2,abc"], [])
    fixed = ["SPHRUN_SPH_CYLINDER.PITCH=2.5"]
    study = S.Study(Path(DECK), tmp_path / "bad", variants.expand(dims, False, fixed, {}), [d.key for d in dims],
                    endtim=3e-5, fields=False)
    events = []
    with cluster.connect(2, None, 1, "127.0.0.1:0") as (client, desc):
        assert "2 worker processes on 127.0.0.1, 1 Dask thread" in desc
        ips = listening([os.getpid()])
        assert ips and set(ips) == {"127.0.0.1"}
        doc = S.run_sweep(study, client, lambda k, i: events.append((k, i)))

        def ctrl_c(kind, info):
            if kind == "tick":
                raise KeyboardInterrupt

        stopped = S.Study(Path(DECK), tmp_path / "stop", variants.expand(
            variants.parse_dimensions(["SECTION_SPH.CSLH=1.15,1.25,1.35,1.45"], []), False, fixed, {}), endtim=3e-5)
        with pytest.raises(KeyboardInterrupt):
            S.run_sweep(stopped, client, ctrl_c)
        halted = json.loads((tmp_path / "stop" / "sweep.json").read_text())
        assert halted["status"] == "interrupted" and len(halted["variants"]) == 4
        assert {v["status"] for v in halted["variants"]} <= {"finished", "failed", "not run"}
        assert "not run" in {v["status"] for v in halted["variants"]}
    with pytest.raises(DeckError) as exc:
        api.build(DECK, fixed + ["SECTION_SPH.CSLH=abc"])
    ok, bad = doc["variants"]
    assert (ok["name"], ok["status"], ok["stop_reason"]) == ("CSLH=1.2", "finished", "endtim")
    assert (bad["name"], bad["status"], bad["stop_reason"], bad["exit_code"]) == ("CSLH=abc", "failed", "input error", 2)
    assert bad["message"] == str(exc.value) and "CSLH" in bad["message"]
    assert not (tmp_path / "bad" / "CSLH=abc" / "run.json").exists()
    assert [k for k, _ in events if k == "done"] == ["done", "done"]
    assert "CSLH=abc: input error" in (tmp_path / "bad" / "sweep.md").read_text()


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@needs_dist
def test_scheduler_started_separately(tmp_path, warm):
    dask = str(Path(sys.executable).parent / "dask")
    port = _free_port()
    addr = f"tcp://127.0.0.1:{port}"
    log = open(tmp_path / "dask.log", "w")
    sched = subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port", str(port),
                              "--dashboard-address", "127.0.0.1:0"], stdout=log, stderr=log)
    worker = None
    try:
        worker = subprocess.Popen([dask, "worker", addr, "--host", "127.0.0.1", "--nthreads", "1", "--nworkers", "1",
                                   # not --no-dashboard: the worker's HTTP server would then bind 0.0.0.0
                                   "--dashboard-address", "127.0.0.1:0"], stdout=log, stderr=log, cwd=tmp_path)
        from distributed import Client

        deadline = time.time() + 60
        while True:
            try:
                with Client(addr, timeout="5s") as c:
                    if c.nthreads():
                        break
            except OSError:
                pass
            assert time.time() < deadline, (tmp_path / "dask.log").read_text()
            time.sleep(0.5)
        out = tmp_path / "remote"
        assert main(["sweep", DECK, "--vary", "SECTION_SPH.CSLH=1.1,1.2", *SMALL, "-o", str(out),
                     "--scheduler", addr, "--quiet"]) == 0
        doc = json.loads((out / "sweep.json").read_text())
        assert [(v["name"], v["status"]) for v in doc["variants"]] == [("CSLH=1.1", "finished"), ("CSLH=1.2", "finished")]
        for v in doc["variants"]:
            assert same(v["metrics"], run_metrics(out / v["name"]))
        ips = listening([sched.pid, worker.pid])
        assert ips and set(ips) == {"127.0.0.1"}
    finally:
        for p in (worker, sched):
            if p is not None:
                p.terminate()
        for p in (worker, sched):
            if p is not None:
                try:
                    p.wait(30)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait()
        log.close()


def test_without_dist_extra_exit_2_with_install_command(monkeypatch, capsys, tmp_path):
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed -> ImportError
    assert main(["sweep", DECK, "--vary", "SECTION_SPH.CSLH=1.1,1.2", "-o", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert "pip install 'sphrun[dist]'" in err and "Traceback" not in err
    assert not (tmp_path / "x").exists()


def test_variant_grammar():
    from sphrun.study import variants

    (d,) = variants.parse_dimensions(["SECTION_SPH.CSLH=1.05:1.3:6"], [])
    assert d.values == ("1.05", "1.1", "1.15", "1.2", "1.25", "1.3")
    (p,) = variants.parse_dimensions([], ["VEL=-2e5,1e-4"])
    vs = variants.expand([p], False, [], {})
    assert [v.name for v in vs] == ["VEL=-200000", "VEL=0.0001"] and vs[0].params == {"VEL": -2e5}
    dims = variants.parse_dimensions(["CONTROL_SPH.FORM=0,1", "SECTION_SPH[1].CSLH=1.1,1.2"], [])
    assert [v.sets for v in variants.expand(dims, True, ["A.B=1"], {})] == [
        ["A.B=1", "CONTROL_SPH.FORM=0", "SECTION_SPH[1].CSLH=1.1"], ["A.B=1", "CONTROL_SPH.FORM=1", "SECTION_SPH[1].CSLH=1.2"]]
    assert len(variants.expand(dims, False, [], {})) == 4
    with pytest.raises(DeckError, match="--zip needs lists of one length"):
        variants.expand(variants.parse_dimensions(["CONTROL_SPH.FORM=0,1,2", "SECTION_SPH.CSLH=1.1,1.2"], []),
                        True, [], {})
    with pytest.raises(DeckError, match="have the folder name"):
        variants.expand(variants.parse_dimensions(["SECTION_SPH.CSLH=1.2,1.2000001"], []), False, [], {})
    with pytest.raises(DeckError, match="range count"):
        variants.parse_dimensions(["SECTION_SPH.CSLH=1:2:x"], [])
    with pytest.raises(DeckError, match="calibrate dimension"):
        variants.expand(variants.parse_dimensions(["SECTION_SPH.CSLH=1:2"], [], continuous_ok=True), False, [], {})


def test_bad_vary_is_exit_2_before_anything_runs(tmp_path, capsys):
    assert main(["sweep", DECK, "--vary", "SECTION_SPH-CSLH=1", "-o", str(tmp_path / "y")]) == 2
    err = capsys.readouterr().err
    assert "bad --set 'SECTION_SPH-CSLH=1'" in err and "CARD.FIELD=VALUE" in err
    assert main(["sweep", DECK, "--vary", "SECTION_SPH.CSLH=1.1:1.3", "-o", str(tmp_path / "y")]) == 2
    assert "START:STOP:COUNT" in capsys.readouterr().err
    assert not (tmp_path / "y").exists()


def test_foreign_outdir_refused_untouched(tmp_path):
    from sphrun.study import variants
    from sphrun.study import sweep as S

    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep")
    study = S.Study(Path(DECK), mine, variants.expand(variants.parse_dimensions(["SECTION_SPH.CSLH=1.1,1.2"], []),
                                                      False, [], {}))
    with pytest.raises(DeckError, match="holds no sweep.json"):
        S.run_sweep(study, client=None)
    assert [p.name for p in mine.iterdir()] == ["notes.txt"] and (mine / "notes.txt").read_text() == "keep"


@needs_dist
def test_lost_worker_is_a_failed_row():
    from distributed.scheduler import KilledWorker

    from sphrun.study.sweep import _result

    class Lost:
        def result(self):
            from types import SimpleNamespace

            raise KilledWorker("sphrun-x", SimpleNamespace(address="tcp://127.0.0.1:1"), 3)

    rec = _result(Lost(), {"name": "x", "outdir": "/nowhere/x"})
    assert (rec["status"], rec["stop_reason"], rec["exit_code"]) == ("failed", "worker lost", 3)
    assert rec["message"].startswith("KilledWorker")


# ------------------------------------------------------------------------------------------------
# sphrun calibrate

CAL = ["--vary", "CONTROL_SPH.FORM=0,2", "--vary", "SECTION_SPH.CSLH=1.1:1.3",
       "--objective", "head_vx_max,tail_vx_max:2", "--rounds", "3", "--population", "6", "--seed", "3"]


@needs_dist
def test_calibrate_search_ranking_best_deck_and_resume(tmp_path, warm):
    from sphrun.deck import load_deck

    ref = tmp_path / "ref"
    assert main(["run", DECK, "-o", str(ref), "--set", "SPHRUN_SPH_CYLINDER.PITCH=2.5", "--set", "SECTION_SPH.CSLH=1.2",
                 "--endtim", "3e-5", "--no-fields", "--threads", "1", "--quiet"]) == 0
    out = tmp_path / "cal"
    cmd = ["calibrate", DECK, "--ref", str(ref), *CAL, *SMALL, "-o", str(out), *LOCAL]
    assert main(cmd) == 0
    doc = json.loads((out / "calibrate.json").read_text())
    assert doc["optimiser"]["method"] == "scipy.optimize.differential_evolution"
    assert 1 <= len(doc["rounds"]) <= 3 and all(len(r["members"]) == 6 for r in doc["rounds"])
    ref_m = run_metrics(ref)
    for r in doc["rounds"]:
        for m in r["members"]:
            form, cslh = m["values"]["CONTROL_SPH.FORM"], m["values"]["SECTION_SPH.CSLH"]
            assert form in ("0", "2") and 1.1 <= float(cslh) <= 1.3 and cslh == f"{float(cslh):.6g}"
            got = run_metrics(out / m["name"])
            e = {k: 100.0 * (got[k] - ref_m[k]) / ref_m[k] for k in ("head_vx_max", "tail_vx_max")}
            assert m["objective"] == abs(e["head_vx_max"]) + 2 * abs(e["tail_vx_max"])
    best_so_far = [r["best"] for r in doc["rounds"]]
    assert best_so_far == sorted(best_so_far, reverse=True)
    objs = [m["objective"] for m in doc["ranking"]]
    assert objs == sorted(objs) and doc["best"]["name"] == doc["ranking"][0]["name"]
    assert doc["best"]["objective"] == min(m["objective"] for r in doc["rounds"] for m in r["members"])
    k, y = load_deck(out / "best.k"), load_deck(out / "best.yaml")
    assert k.canonical() == y.canonical()
    sec = next(e for e in k.entries if e.keyword == "SECTION_SPH")
    assert sec["CSLH"] == float(doc["best"]["values"]["SECTION_SPH.CSLH"])
    assert api.check(out / "best.k")["form"] == int(doc["best"]["values"]["CONTROL_SPH.FORM"])
    assert (out / "convergence.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "| 1 | " + doc["best"]["name"] in (out / "calibrate.md").read_text()

    assert main(cmd) == 0  # resumed: every variant's folder is finished, nothing runs again
    again = json.loads((out / "calibrate.json").read_text())
    assert again["runs"] == 0 and again["ranking"] == doc["ranking"]


@needs_dist
def test_calibrate_refuses_before_any_cluster(tmp_path, capsys, warm):
    ref = tmp_path / "ref"
    assert main(["run", DECK, "-o", str(ref), *SMALL, "--threads", "1", "--quiet"]) == 0
    base = ["calibrate", DECK, "--ref", str(ref), "--vary", "SECTION_SPH.CSLH=1.1:1.3", "-o", str(tmp_path / "c")]
    assert main(base + ["--objective", "head_vx_max,nonsense_metric"]) == 2
    err = capsys.readouterr().err
    assert "has no (non-zero) nonsense_metric" in err and "head_ux_max" in err
    assert main(base + ["--objective", "head_vx_max:-1"]) == 2
    assert "positive weights" in capsys.readouterr().err
    assert not (tmp_path / "c").exists()


def test_calibrate_without_dist_extra(monkeypatch, capsys, tmp_path):
    monkeypatch.setitem(sys.modules, "scipy", None)
    assert main(["calibrate", DECK, "--ref", "x", "--vary", "SECTION_SPH.CSLH=1:2", "--objective", "head_ux_max"]) == 2
    assert "pip install 'sphrun[dist]'" in capsys.readouterr().err


def test_best_deck_inlines_an_overridden_include(tmp_path):
    from sphrun.deck import load_deck
    from sphrun.study.calibrate import write_best

    write_best(Path(DECK), ["MAT_PLASTIC_KINEMATIC.SIGY=300.0", "SECTION_SPH.CSLH=1.3"], {}, tmp_path)
    text = (tmp_path / "best.k").read_text()
    assert "*INCLUDE" not in text and "*MAT_PLASTIC_KINEMATIC" in text
    d = load_deck(tmp_path / "best.yaml")
    assert next(e for e in d.entries if e.keyword == "MAT_PLASTIC_KINEMATIC")["SIGY"] == 300.0
    write_best(Path(DECK), ["SECTION_SPH.CSLH=1.3"], {}, tmp_path)
    assert "*INCLUDE" in (tmp_path / "best.k").read_text()
