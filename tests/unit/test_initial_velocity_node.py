"""*INITIAL_VELOCITY_NODE: one card per node, over the set-wide initial velocities; errors name NID/ICID."""

import numpy as np
import pytest

from sphrun.cli import main
from sphrun.deck import load_deck, save_deck
from sphrun.deck.kfile import read_k_string
from sphrun.deck.yamlfile import read_yaml_string
from sphrun.errors import DeckError, ModelError
from sphrun.model.build import build_model

# 12 particles (ids 1-12) of a 3 x 2 x 2 box of 1 mm; every node gets -100 from *INITIAL_VELOCITY,
# nodes 3 and 12 their own velocities (node 12 also an angular velocity, which has no effect).
K_DECK = """*KEYWORD
*CONTROL_TERMINATION
    1.0E-5
*SECTION_SPH
         1       1.2
*MAT_ELASTIC
         1   7.85E-9    2.0E+5       0.3
*PART
box
         1         1         1
*NODE
       1             0.5             0.5             0.5
       2             0.5             0.5             1.5
       3             0.5             1.5             0.5
       4             0.5             1.5             1.5
       5             1.5             0.5             0.5
       6             1.5             0.5             1.5
       7             1.5             1.5             0.5
       8             1.5             1.5             1.5
       9             2.5             0.5             0.5
      10             2.5             0.5             1.5
      11             2.5             1.5             0.5
      12             2.5             1.5             1.5
*ELEMENT_SPH
       1       1            -1.0      12
*INITIAL_VELOCITY
         0
    -100.0
*INITIAL_VELOCITY_NODE
$#   nid        vx        vy        vz       vxr       vyr       vzr      icid
         3      10.0      20.0      30.0
        12       0.0    -250.0       0.0       5.0
*END
"""

Y_HEAD = """CONTROL_TERMINATION: {ENDTIM: 1.0e-5}
SECTION_SPH: {SECID: 1, CSLH: 1.2}
MAT_ELASTIC: {MID: 1, RO: 7.85e-9, E: 2.0e5, PR: 0.3}
PART: {HEADING: box, PID: 1, SECID: 1, MID: 1}
DEFINE_SPH_MESH_BOX: {XMIN: 0.0, YMIN: 0.0, ZMIN: 0.0, XLEN: 3.0, YLEN: 2.0, ZLEN: 2.0, IPID: 1, NX: 3, NY: 2, NZ: 2}
"""

Y_DECK = Y_HEAD + """INITIAL_VELOCITY: {NSID: 0, VX: -100.0}
INITIAL_VELOCITY_NODE:
  - [3, 10.0, 20.0, 30.0]
  - {NID: 12, VY: -250.0, VXR: 5.0}
"""


def _expected(ids):
    v = np.tile([-100.0, 0.0, 0.0], (len(ids), 1))
    v[list(ids).index(3)] = (10.0, 20.0, 30.0)
    v[list(ids).index(12)] = (0.0, -250.0, 0.0)
    return v


def test_k_deck_node_velocities_override_initial_velocity():
    m = build_model(read_k_string(K_DECK, name="box.k"))
    assert np.array_equal(m.particles.ids, np.arange(1, 13))
    assert np.array_equal(m.particles.v, _expected(m.particles.ids))
    notes = "\n".join(m.interpretations)
    assert "INITIAL_VELOCITY_NODE" in notes and "2 particles and 0 nodes" in notes
    assert "VXR, VYR, VZR given for 1 node(s): accepted, no effect" in notes


def test_yaml_deck_same_model_and_round_trip(tmp_path):
    ym = build_model(read_yaml_string(Y_DECK, name="box.yaml"))
    km = build_model(read_k_string(K_DECK, name="box.k"))
    assert np.array_equal(ym.particles.v, km.particles.v)
    d = read_yaml_string(Y_DECK, name="box.yaml")
    for suffix in (".k", ".yaml"):
        p = tmp_path / f"out{suffix}"
        save_deck(d, p)
        back = load_deck(p)
        assert back.canonical() == d.canonical()
        assert np.array_equal(build_model(back).particles.v, km.particles.v)


def test_node_wins_over_generation_in_either_deck_order():
    gen = "INITIAL_VELOCITY_GENERATION: {ID: 1, STYP: 2, VZ: 7.0}\n"
    node = "INITIAL_VELOCITY_NODE: [[5, 1.0, 2.0, 3.0]]\n"
    for text in (Y_HEAD + gen + node, Y_HEAD + node + gen):
        v = build_model(read_yaml_string(text)).particles.v
        assert np.array_equal(v[4], [1.0, 2.0, 3.0])
        assert np.all(v[np.arange(12) != 4] == [0.0, 0.0, 7.0])


def test_fem_nodes():
    text = """CONTROL_TERMINATION: {ENDTIM: 1.0e-5}
SECTION_SOLID: {SECID: 1, ELFORM: 1}
MAT_ELASTIC: {MID: 1, RO: 7.85e-9, E: 2.0e5, PR: 0.3}
PART: {PID: 1, SECID: 1, MID: 1}
NODE:
  - [1, 0.0, 0.0, 0.0]
  - [2, 1.0, 0.0, 0.0]
  - [3, 1.0, 1.0, 0.0]
  - [4, 0.0, 1.0, 0.0]
  - [5, 0.0, 0.0, 1.0]
  - [6, 1.0, 0.0, 1.0]
  - [7, 1.0, 1.0, 1.0]
  - [8, 0.0, 1.0, 1.0]
ELEMENT_SOLID: [[1, 1, 1, 2, 3, 4, 5, 6, 7, 8]]
INITIAL_VELOCITY_NODE:
  - [7, 1.0, -2.0, 3.0]
"""
    m = build_model(read_yaml_string(text))
    assert np.array_equal(m.nodes.v[list(m.nodes.ids).index(7)], [1.0, -2.0, 3.0])
    assert np.count_nonzero(np.any(m.nodes.v != 0.0, axis=1)) == 1
    assert any("0 particles and 1 nodes" in n for n in m.interpretations)


def test_unknown_node_id_names_nid_and_row():
    text = K_DECK.replace("        12       0.0    -250.0", "        99       0.0    -250.0")
    with pytest.raises(ModelError) as exc:
        build_model(read_k_string(text, name="box.k"))
    e = exc.value
    assert "node 99" in e.message and e.field == "NID" and e.keyword == "INITIAL_VELOCITY_NODE"
    assert (e.where.file, e.where.line) == ("box.k", 32)


def test_unknown_node_id_cli_exit_2(tmp_path, capsys):
    p = tmp_path / "bad.yaml"
    p.write_text(Y_HEAD + "INITIAL_VELOCITY_NODE:\n  - [1, 1.0]\n  - [77, 1.0]\n")
    assert main(["check", str(p)]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert "bad.yaml:8" in err and "*INITIAL_VELOCITY_NODE" in err and "field NID" in err and "node 77" in err


def test_icid_refused_or_ignored_with_lenient():
    text = Y_HEAD + "INITIAL_VELOCITY_NODE:\n  - {NID: 2, VX: 1.0, ICID: 4}\n"
    with pytest.raises(ModelError) as exc:
        build_model(read_yaml_string(text, name="c.yaml"))
    e = exc.value
    assert e.field == "ICID" and "ICID 4" in e.message and "not implemented" in e.message and e.where.line == 7
    m = build_model(read_yaml_string(text, name="c.yaml"), lenient=True)
    assert np.array_equal(m.particles.v[1], [1.0, 0.0, 0.0])
    assert any("ICID 4" in n and "--lenient" in n for n in m.interpretations)


def test_node_listed_twice_is_a_deck_error():
    with pytest.raises(DeckError) as exc:
        read_yaml_string(Y_HEAD + "INITIAL_VELOCITY_NODE:\n  - [2, 1.0]\n  - [2, 3.0]\n", name="d.yaml")
    assert "duplicate NID 2" in exc.value.message and exc.value.where.line == 8


def test_bad_value_located():
    with pytest.raises(DeckError) as exc:
        read_k_string(K_DECK.replace("      20.0      30.0", "      2x.0      30.0"), name="box.k")
    e = exc.value
    assert (e.where.line, e.keyword, e.field) == (31, "INITIAL_VELOCITY_NODE", "VY")
