"""Sense switches (issue #18): a ``d3kil`` file in the output directory, as LS-DYNA reads one in its run
folder: sw1 dump and stop, sw2 status line, sw3 dump and go on, sw4 a field state, swa flush; the file
is consumed (removed) only when it is a small regular file written during the run."""

import json
from pathlib import Path

import pytest

from sphrun import api, log
from sphrun.output import d3dump, switches

DECK = Path(__file__).resolve().parents[2] / "decks" / "taylor_bar.yaml"
SETS = ["SPHRUN_SPH_CYLINDER.PITCH=2.0", "CONTROL_TERMINATION.ENDCYC=12"]


@pytest.fixture(autouse=True)
def poll_every_cycle(monkeypatch):
    monkeypatch.setattr(switches, "POLL_S", 0.0)
    yield
    log.reset()  # the tests that collect warnings silently must not silence the next tests


def _run(out: Path, content, at=5, sets=(), **kw):
    def observer(st):
        if st.cycle == at:
            p = out / "d3kil"
            if isinstance(content, bytes):
                p.write_bytes(content)
            elif content == "DIR":
                p.mkdir()
            else:
                p.write_text(content)
    return api.run(DECK, out, SETS + list(sets), threads=2, observer=observer, **kw)


def test_sw1_dumps_and_stops(tmp_path):
    out = tmp_path / "o"
    res = _run(out, "sw1\n")
    assert res.stop_reason == "interrupted" and res.cycles == 6 and "sense switch sw1" in res.message
    assert not (out / "d3kil").exists()
    assert d3dump.read_dump(out / "d3dump" / "d3dump01")[0]["cycle"] == 6
    doc = json.loads((out / "run.json").read_text())
    assert doc["termination"]["normal"] is False and doc["termination"]["reason"] == "interrupted"


def test_sw2_reports_time_and_cycle_and_goes_on(tmp_path, capsys):
    out = tmp_path / "o"
    res = _run(out, "SW2")
    assert res.stop_reason == "endcyc" and res.cycles == 12
    err = capsys.readouterr().err
    assert "sphrun status (d3kil sw2): t = " in err and "cycle 6" in err
    assert "sphrun status (d3kil sw2)" in (out / "run.log").read_text()
    assert not (out / "d3kil").exists() and not (out / "d3dump").exists()


def test_sw3_dumps_and_goes_on(tmp_path):
    out = tmp_path / "o"
    res = _run(out, "sw3")
    assert res.stop_reason == "endcyc" and res.cycles == 12
    assert [p.name for p in (out / "d3dump").iterdir()] == ["d3dump01"]  # no final dump without D3DUMP
    assert d3dump.read_dump(out / "d3dump" / "d3dump01")[0]["cycle"] == 6


def test_sw4_writes_a_field_state(tmp_path):
    plain = api.run(DECK, tmp_path / "plain", SETS, threads=2)
    out = tmp_path / "o"
    res = _run(out, "sw4")
    assert res.stop_reason == "endcyc"
    n_plain = len(list((tmp_path / "plain" / "fields").glob("*.vtu")))
    assert len(list((out / "fields").glob("*.vtu"))) == n_plain + 1
    assert f'timestep="{plain.state.t!r}"' in (out / "fields.pvd").read_text()


def test_swa_flushes_the_histories(tmp_path):
    out = tmp_path / "o"
    seen = {}

    def observer(st):
        if st.cycle == 5:
            (out / "d3kil").write_text("swa")
        if st.cycle == 7:
            seen["rows"] = len((out / "glstat.csv").read_text().splitlines())
    api.run(DECK, out, SETS + ["DATABASE_GLSTAT.DT=1e-9"], threads=2, observer=observer)
    assert seen["rows"] >= 1 + 7  # header + samples of cycles 0..6, although CHUNK is 200


def test_unknown_switch_is_warned_and_consumed(tmp_path):
    log.reset(echo=False)
    out = tmp_path / "o"
    res = _run(out, "sw9 please")
    assert res.stop_reason == "endcyc"
    assert any("unknown sense switch 'sw9'" in m for m in log.messages())
    assert not (out / "d3kil").exists()


@pytest.mark.parametrize("what", ["DIR", b"sw1" + b" " * 5000])
def test_a_d3kil_that_is_no_small_file_is_left_alone(tmp_path, what):
    out = tmp_path / "o"
    res = _run(out, what)
    assert res.stop_reason == "endcyc"
    assert (out / "d3kil").exists()


def test_a_d3kil_there_before_the_run_is_ignored_until_rewritten(tmp_path):
    """A leftover d3kil (here in the folder a restart continues in) does not stop the run at once."""
    out = tmp_path / "o"
    api.run(DECK, out, SETS + ["DATABASE_BINARY_D3DUMP.DT=4"], threads=2)
    (out / "d3kil").write_text("sw1")
    log.reset(echo=False)
    res = api.run(DECK, out, SETS + ["DATABASE_BINARY_D3DUMP.DT=4"], threads=2,
                  restart=out / "d3dump" / "d3dump02")  # cycle 8
    assert res.stop_reason == "endcyc" and res.cycles == 12
    assert (out / "d3kil").exists()
    assert any("was there before the run started" in m for m in log.messages())
