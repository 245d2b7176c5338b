"""Deck -> Model: the paper's decks, equivalence of syntaxes, cross-reference errors."""

import json
import math

import numpy as np
import pytest
from click.testing import CliRunner

from sphrun import api
from sphrun.cli import cli
from sphrun.deck import load_deck, save_deck
from sphrun.deck.yamlfile import read_yaml_string
from sphrun.errors import DeckError, ModelError
from sphrun.geometry import nearest_distance, nearest_distance_brute
from sphrun.model.build import build_model

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

DECKS = ROOT / "decks"
RHO = 7.87e-9  # decks/materials/steel_1018.k
BAR_MASS = RHO * math.pi * 5.0**2 * 50.0


def _lattice_ids():
    """Independent enumeration of the paper's lattice in the conventions' id order."""
    pts = []
    for k in range(50):
        layer = [(k + 0.5, y + 0.5, z + 0.5) for y in range(-5, 5) for z in range(-5, 5)
                 if (y + 0.5) ** 2 + (z + 0.5) ** 2 <= 25.0]
        pts += sorted(layer, key=lambda p: (p[1], p[2]))
    return pts


def test_check_taylor_bar_json():
    res = CliRunner().invoke(cli, ["check", str(DECKS / "taylor_bar.yaml"), "--json"])
    assert res.exit_code == 0, res.output
    rep = json.loads(res.stdout)
    assert rep["particles"] == 4000 and rep["nodes"] == 0 and rep["elements"] == 0
    assert len(rep["parts"]) == 1
    p = rep["parts"][0]
    assert (p["pid"], p["kind"], p["count"]) == (1, "sph", 4000)
    assert p["h0"] == pytest.approx(1.2, rel=1e-12)
    assert p["mass"] == pytest.approx(BAR_MASS, rel=1e-12)
    assert p["volume"] == pytest.approx(math.pi * 25 * 50, rel=1e-12)
    assert rep["form"] == 0 and rep["kernel"] == "cubic_spline"
    pts = _lattice_ids()
    # head: nearest to (0,0,0); four particles tie at sqrt(0.75) -> the lowest id
    d = [math.dist(q, (0, 0, 0)) for q in pts]
    head = 1 + min(range(len(pts)), key=lambda i: (round(d[i], 12), i))
    d = [math.dist(q, (50, 0, 0)) for q in pts]
    tail = 1 + min(range(len(pts)), key=lambda i: (round(d[i], 12), i))
    hp = {h["name"]: h["id"] for h in rep["history_points"]}
    assert hp == {"head": head, "tail": tail}
    # the time step from the documented rule: 0.9 * h0 / (c + |v|), c plane-wave
    E, nu = 2.05e5, 0.29
    K, G = E / (3 * (1 - 2 * nu)), E / (2 * (1 + nu))
    c = math.sqrt((K + 4 * G / 3) / RHO)
    assert rep["dt_estimate"] == pytest.approx(0.9 * 1.2 / (c + 2.0e5), rel=1e-12)
    assert rep["steps_estimate"] == math.ceil(3.0e-3 / rep["dt_estimate"])


def test_generated_positions_match_independent_lattice():
    m = api.build(DECKS / "taylor_bar.yaml")[1]
    assert np.array_equal(m.particles.ids, np.arange(1, 4001))
    assert np.allclose(m.particles.x, np.array(_lattice_ids()), atol=1e-12)
    assert np.all(m.particles.v == np.array([-2.0e5, 0, 0]))


def test_check_fem_deck():
    rep = api.check(DECKS / "taylor_bar_fem.yaml")
    assert (rep["particles"], rep["nodes"], rep["elements"]) == (0, 2993, 2560)
    p = rep["parts"][0]
    assert p["kind"] == "solid" and p["count"] == 2560
    assert p["mass"] == pytest.approx(BAR_MASS, rel=1e-9)
    hp = {h["name"]: (h["kind"], h["distance"]) for h in rep["history_points"]}
    assert hp["head"] == ("node", 0.0) and hp["tail"] == ("node", 0.0)


def test_elastic_bar_deck():
    m = api.build(DECKS / "elastic_bar.yaml")[1]
    assert len(m.particles) == 100 * 8 * 8 and len(m.symmetry) == 4
    assert m.parts[0].mass == pytest.approx(RHO * 4 * 4 * 50, rel=1e-12)
    for s in m.symmetry:  # normals point into the body (towards the bar axis)
        assert np.dot(s.normal, np.array(s.point)) < 0


def _same_model(a, b, mass_rtol=0.0):
    """Equal Models; ``mass_rtol``: particle masses (and the volumes derived from them) may differ by
    that much (an LS-DYNA deck's *ELEMENT_SPH MASS is E16: 10 significant digits, sphrun.deck.kfile)."""
    assert len(a.parts) == len(b.parts)
    for pa, pb in zip(a.parts, b.parts):
        assert (pa.pid, pa.kind, pa.start, pa.stop, pa.material.kind, pa.section) == \
               (pb.pid, pb.kind, pb.start, pb.stop, pb.material.kind, pb.section)
        assert np.array_equal(pa.material.props, pb.material.props) and pa.h0 == pb.h0
    exact = ("ids", "x", "v", "h0", "part") + (("mass", "volume") if not mass_rtol else ())
    for name in exact:
        assert np.array_equal(getattr(a.particles, name), getattr(b.particles, name)), name
    if mass_rtol:
        for name in ("mass", "volume"):
            np.testing.assert_allclose(getattr(b.particles, name), getattr(a.particles, name), rtol=mass_rtol, atol=0)
    for name in ("ids", "x", "v"):
        assert np.array_equal(getattr(a.nodes, name), getattr(b.nodes, name)), name
    assert np.array_equal(a.hexes.nodes, b.hexes.nodes) and np.array_equal(a.hexes.ids, b.hexes.ids)
    assert a.control == b.control
    assert [(w.point, w.normal, w.fric) for w in a.walls] == [(w.point, w.normal, w.fric) for w in b.walls]
    assert [h.id for h in a.outputs.history] == [h.id for h in b.outputs.history]


@pytest.mark.parametrize("deck", ["taylor_bar.yaml", "taylor_bar_fem.yaml", "elastic_bar.yaml"])
def test_convert_to_k_and_back_same_model(tmp_path, deck):
    d = load_deck(DECKS / deck)
    k = tmp_path / "deck.k"
    save_deck(d, k)
    back = tmp_path / "back.yaml"
    save_deck(load_deck(k), back)
    m0, m1, m2 = build_model(d), build_model(load_deck(k)), build_model(load_deck(back))
    _same_model(m0, m1)
    _same_model(m0, m2)


@pytest.mark.parametrize("deck", ["taylor_bar.yaml", "taylor_bar_fem.yaml"])
def test_convert_lsdyna_expands_generators_same_model(tmp_path, deck):
    out = tmp_path / "lsdyna.k"
    api.convert(DECKS / deck, out, lsdyna=True)
    text = out.read_text()
    assert "*SPHRUN_" not in text and "*NODE" in text and "*DATABASE_HISTORY_NODE" in text
    _same_model(build_model(load_deck(DECKS / deck)), build_model(load_deck(out)), mass_rtol=5e-10)


def test_committed_taylor_bar_k_matches_yaml():
    _same_model(build_model(load_deck(DECKS / "taylor_bar.yaml")), build_model(load_deck(DECKS / "taylor_bar.k")))


def test_hand_written_k_deck_builds_same_model(data_dir):
    a = build_model(load_deck(data_dir / "decks" / "small" / "box.yaml"))
    b = build_model(load_deck(data_dir / "decks" / "small" / "box_hand.k"))
    _same_model(a, b)
    assert a.parts[0].mass == pytest.approx(12 * 7.85e-9, rel=1e-15)


def test_nearest_distance_matches_brute_force():
    rng = np.random.default_rng(3)
    for n, scale in ((1, 1.0), (2, 1.0), (500, 1.0), (3000, 20.0)):
        x = rng.random((n, 3)) * [scale, 1.0, 0.3]
        if n > 10:
            x[0] = [50.0, 50.0, 50.0]  # an isolated point forces the cell size to grow
        assert np.array_equal(nearest_distance(x), nearest_distance_brute(x))


BASE = """
CONTROL_TERMINATION: {ENDTIM: 1.0e-5}
SECTION_SPH: {SECID: 1}
MAT_ELASTIC: {MID: 1, RO: 7.85e-9, E: 2.0e5, PR: 0.3}
"""


def _build(extra: str):
    return build_model(read_yaml_string(BASE + extra, name="m.yaml"))


def test_part_with_missing_section_or_material():
    with pytest.raises(ModelError) as e:
        _build("PART: {PID: 1, SECID: 2, MID: 1}\n")
    assert e.value.field == "SECID" and "section 2 is not defined" in e.value.message and e.value.where.line
    with pytest.raises(ModelError) as e:
        _build("PART: {PID: 1, SECID: 1, MID: 7}\n")
    assert e.value.field == "MID" and e.value.keyword == "PART"


def test_history_id_that_does_not_exist():
    with pytest.raises(ModelError) as e:
        _build("PART: {PID: 1, SECID: 1, MID: 1}\n"
               "SPHRUN_SPH_CYLINDER: {PID: 1, R: 1.0, L: 2.0, PITCH: 0.5}\n"
               "DATABASE_HISTORY_NODE: {IDS: [1, 99999]}\n")
    assert "99999" in e.value.message and e.value.field == "ID2"


def test_negative_density_and_pitch():
    with pytest.raises(DeckError) as e:
        read_yaml_string("MAT_ELASTIC: {MID: 1, RO: -1.0, E: 2.0e5, PR: 0.3}\n")
    assert e.value.field == "RO"
    with pytest.raises(DeckError) as e:
        _build("PART: {PID: 1, SECID: 1, MID: 1}\nSPHRUN_SPH_CYLINDER: {PID: 1, R: 1.0, L: 2.0, PITCH: -0.5}\n")
    assert e.value.field == "PITCH"


def test_generator_too_large_for_memory_is_refused():
    with pytest.raises(ModelError) as e:
        _build("PART: {PID: 1, SECID: 1, MID: 1}\nSPHRUN_SPH_CYLINDER: {PID: 1, R: 1000.0, L: 2000.0, PITCH: 0.1}\n")
    msg = e.value.message
    assert "GiB" in msg and "particles" in msg and e.value.keyword == "SPHRUN_SPH_CYLINDER"
    need = float(msg.split("needing about ")[1].split(" GiB")[0].replace(",", ""))
    n = math.pi * 1000**2 / 0.01 * 2000 / 0.1  # ~ particles
    assert need == pytest.approx(n * 1024 / 2**30, rel=0.01)


def test_idim_2_and_unsupported_forms_refused():
    with pytest.raises(ModelError, match="IDIM"):
        _build("PART: {PID: 1, SECID: 1, MID: 1}\nCONTROL_SPH: {IDIM: 2}\n")
    with pytest.raises(ModelError, match="ASPH"):
        _build("PART: {PID: 1, SECID: 1, MID: 1}\nCONTROL_SPH: {FORM: 9}\n")


def test_element_sph_mass_zero_and_missing_node():
    k = ("*KEYWORD\n*CONTROL_TERMINATION\n1e-5\n*SECTION_SPH\n1\n*MAT_ELASTIC\n1,7.85e-9,2e5,0.3\n*PART\np\n1,1,1\n"
         "*NODE\n1,0,0,0\n*ELEMENT_SPH\n{}\n*END\n")
    from sphrun.deck.kfile import read_k_string

    with pytest.raises(ModelError, match="MASS = 0"):
        build_model(read_k_string(k.format("1,1,0.0")))
    with pytest.raises(ModelError) as e:
        build_model(read_k_string(k.format("1,1,1e-9,3")))
    assert "node 2" in e.value.message and e.value.where.line == 14


def test_initial_velocity_generation_with_rotation():
    m = _build("PART: {PID: 1, SECID: 1, MID: 1}\nSPHRUN_SPH_CYLINDER: {PID: 1, R: 1.0, L: 1.0, PITCH: 0.5}\n"
               "INITIAL_VELOCITY_GENERATION: {ID: 1, STYP: 2, OMEGA: 10.0, VX: 1.0, NX: 1.0}\n")
    x = m.particles.x
    expect = np.array([1.0, 0, 0]) + 10.0 * np.cross([1.0, 0, 0], x)
    assert np.allclose(m.particles.v, expect, rtol=0, atol=1e-12)


def test_overrides_set_and_create(tmp_path):
    deck, m, rec = api.build(DECKS / "taylor_bar.yaml", ["CONTROL_SPH.FORM=1", "SECTION_SPH[1].CSLH=1.3",
                                                        "SPHRUN_CONTROL_SPH.ALPHA=0.5"])
    assert m.control.form == 1 and m.parts[0].h0 == pytest.approx(1.3) and m.control.av_alpha == 0.5
    assert [r["field"] for r in rec] == ["FORM", "CSLH", "ALPHA"]
    with pytest.raises(DeckError, match="no field"):
        api.build(DECKS / "taylor_bar.yaml", ["CONTROL_SPH.FROM=1"])
    with pytest.raises(DeckError, match="not allowed"):
        api.build(DECKS / "taylor_bar.yaml", ["CONTROL_SPH.FORM=11"])
    with pytest.raises(DeckError, match="no \\*SECTION_SPH with SECID = 4"):
        api.build(DECKS / "taylor_bar.yaml", ["SECTION_SPH[4].CSLH=1.3"])


def test_check_human_output_and_bad_deck_exit_code(write):
    res = CliRunner().invoke(cli, ["check", str(DECKS / "taylor_bar.yaml")])
    assert res.exit_code == 0 and "interpretations" in res.output and "h0 = 1.2" in res.output
    from sphrun.cli import main

    p = write("bad.yaml", BASE + "PART: {PID: 1, SECID: 3, MID: 1}\n")
    assert main(["check", str(p)]) == 2


def test_features_not_implemented_are_refused_not_ignored():
    base = "PART: {PID: 1, SECID: 1, MID: 1}\n"
    with pytest.raises(ModelError, match="IAVIS"):
        _build(base + "CONTROL_SPH: {IAVIS: 1}\n")
    m = build_model(read_yaml_string(BASE + base + "CONTROL_SPH: {IAVIS: 1}\n", name="m.yaml"), lenient=True)
    assert any("IAVIS" in n for n in m.interpretations)
    # RIGIDWALL_PLANAR_FORCES SOFT > 0 changes LS-DYNA's contact (velocity zeroed over SOFT cycles)
    with pytest.raises(ModelError, match="SOFT") as err:
        _build(base + "RIGIDWALL_PLANAR_FORCES: {XH: 1.0, SOFT: 5}\n")
    assert err.value.field == "SOFT"


def test_wall_settings_without_effect_are_recorded():
    base = "PART: {PID: 1, SECID: 1, MID: 1}\n"
    m = _build(base + "RIGIDWALL_PLANAR_FORCES: {XH: 1.0, RWKSF: 2.0, N1: 3, SSID: 2}\n")
    assert m.walls[0].forces
    assert any("RWKSF 2 has no effect" in n for n in m.interpretations)
    assert any("SSID, N1" in n and "no effect" in n for n in m.interpretations)


def test_artificial_stress_and_xsph_are_read_and_recorded():
    base = "PART: {PID: 1, SECID: 1, MID: 1}\n"
    m = _build(base + "SPHRUN_CONTROL_SPH: {ASEPS: 0.3, ASN: 4, XSPH: 0.5}\n")
    assert (m.control.as_eps, m.control.as_n, m.control.xsph) == (0.3, 4.0, 0.5)
    assert any("artificial stress" in n and "epsilon = 0.3" in n for n in m.interpretations)
    assert any("XSPH" in n for n in m.interpretations)
    m = _build(base)
    assert (m.control.as_eps, m.control.xsph) == (0.0, 0.0)
