"""*CONTROL_UNITS: read as written, reported in run.log, run.json, compare tables; never converted."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from sphrun import api, units
from sphrun.cli import main
from sphrun.deck import load_deck
from sphrun.model.build import build_model

ROOT = Path(__file__).resolve().parents[2]
BOX = """TITLE: box
CONTROL_TERMINATION: {ENDTIM: 1.0e-7}
SECTION_SPH: {SECID: 1, CSLH: 1.2}
MAT_ELASTIC: {MID: 1, RO: 7.85e-9, E: 2.0e5, PR: 0.3}
PART: {HEADING: box, PID: 1, SECID: 1, MID: 1}
SPHRUN_SPH_CYLINDER: {PID: 1, R: 1.0, L: 2.0, PITCH: 1.0}
"""


def test_shipped_decks_declare_mm_s_tonne():
    for deck in sorted((ROOT / "decks").glob("*.yaml")) + [ROOT / "decks" / "taylor_bar.k"]:
        m = build_model(load_deck(deck))
        assert m.units == {"LENGTH": "mm", "TIME": "sec", "MASS": "mtrc_ton", "TEMP": "k"}, deck.name
        rec = units.record(m.units)
        assert rec["derived"]["force"] == "N" and rec["derived"]["stress"] == "MPa"
        assert rec["derived"]["energy"] == "mJ" and rec["derived"]["velocity"] == "mm/s"


def test_absent_card_means_deck_units_and_values_are_never_converted(write):
    deck = write("box.yaml", BOX)
    m = build_model(load_deck(deck))
    assert m.units is None and units.NO_CARD in m.interpretations
    assert units.record(None) == {"source": "deck", "note": units.NO_CARD}
    assert units.label("x", "length", units.record(None)) == "x [deck units]"
    with_card = write("box_si.yaml", BOX + "CONTROL_UNITS: {LENGTH: m, TIME: sec, MASS: kg}\n")
    m2 = build_model(load_deck(with_card))
    assert m2.units == {"LENGTH": "m", "TIME": "sec", "MASS": "kg", "TEMP": "k"}  # TEMP blank: LS-DYNA's default
    assert units.record(m2.units)["derived"]["stress"] == "Pa"
    # the same numbers either way: units are a label, not a conversion
    assert (m.particles.mass == m2.particles.mass).all() and m.parts[0].material.rho == m2.parts[0].material.rho


def test_bad_unit_word_is_a_user_error(write, capsys):
    deck = write("bad.k", "*KEYWORD\n*CONTROL_UNITS\n        mm       sec    tonnes\n*END\n")
    code = main(["check", str(deck)])
    err = capsys.readouterr().err
    assert code == 2 and "Traceback" not in err
    assert "CONTROL_UNITS" in err and "MASS" in err and "mtrc_ton" in err and "bad.k" in err and ":3" in err


def test_run_json_and_log_report_units(write, tmp_path):
    deck = write("box.yaml", BOX + "CONTROL_UNITS: {LENGTH: mm, TIME: ms, MASS: kg}\n")
    out = tmp_path / "out"
    api.run(deck, out, fields=False)
    doc = json.loads((out / "run.json").read_text())
    assert doc["units"]["LENGTH"] == "mm" and doc["units"]["TIME"] == "ms" and doc["units"]["MASS"] == "kg"
    assert doc["units"]["derived"]["force"] == "kN" and doc["units"]["derived"]["stress"] == "GPa"
    log = (out / "run.log").read_text()
    assert "units: *CONTROL_UNITS: LENGTH mm, TIME ms, MASS kg, TEMP k" in log
    # run.log lists the files one a line
    block = log.split("  files:\n", 1)[1].splitlines()
    listed = [ln.strip() for ln in block if ln.startswith("    ")]
    assert listed == doc["files"]
    plain = write("plain.yaml", BOX)
    api.run(plain, tmp_path / "plain", fields=False)
    doc2 = json.loads((tmp_path / "plain" / "run.json").read_text())
    assert doc2["units"] == {"source": "deck", "note": units.NO_CARD}
    assert "units: " + units.NO_CARD in (tmp_path / "plain" / "run.log").read_text()


@pytest.mark.parametrize("words,force", [(("in", "sec", "lb"), "lb·in/s²"), (("cm", "micro_s", "g"), "1e7 N")])
def test_derived_units(words, force):
    rec = units.record(dict(zip(("LENGTH", "TIME", "MASS", "TEMP"), words + ("k",))))
    assert rec["derived"]["force"] == force
