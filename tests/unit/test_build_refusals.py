"""Settings sphrun cannot run are refused once, by the model builder, and ``check`` and ``run`` agree.

End to end through the real command line (a subprocess, so an escaping exception would show as a
Python traceback): an ``*EOS_GRUNEISEN`` with V0 = 0.9 (it used to pass ``check --lenient`` and crash
``run --lenient``), CONTROL_SPH FORM 4, 7 and 8 (``check`` used to exit 0 and ``run`` 3), and what FORM
means for a deck without SPH parts. Plus the registry's single validation, pointing at the right card.
"""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import sphrun.materials as mats
from sphrun.deck.yamlfile import read_yaml_string
from sphrun.errors import ModelError
from sphrun.model.build import build_model
from sphrun.model.model import Eos
from sphrun.sph import forms

# OFHC copper, Johnson-Cook + Gruneisen (the reference constants of decks/materials/copper_jc.k), a coarse
# SPH bar; %(eos)s is the EOS card, %(control)s extra control cards, %(mat)s the material card.
JC = ("MAT_JOHNSON_COOK: {MID: 1, RO: 8.96e-9, G: 46000.0, A: 90.0, B: 292.0, N: 0.31, C: 0.025, M: 1.09, "
      "TM: 1356.0, TR: 294.0, EPSO: 1.0, PC: -1.0e20, SPALL: 1.0}")
SPH_DECK = """\
TITLE: copper JC bar, refusal test
CONTROL_TERMINATION: {ENDTIM: 1.0e-6}
%(control)s
SECTION_SPH: {SECID: 1, CSLH: 1.2}
%(mat)s
%(eos)s
PART: {PID: 1, SECID: 1, MID: 1, EOSID: 1}
SPHRUN_SPH_CYLINDER: {PID: 1, R: 3.2, L: 6.4, PITCH: 1.6}
INITIAL_VELOCITY_GENERATION: {ID: 1, STYP: 2, VX: -2.27e5}
RIGIDWALL_PLANAR: {XH: 1.0}
"""
GRUNEISEN_V0 = ("EOS_GRUNEISEN: {EOSID: 1, C: 3.94e6, S1: 1.49, GAMMA0: 2.02,\n"
                "                V0: %s}")


def sph_deck(eos: str, control: str = "", mat: str = JC) -> str:
    return SPH_DECK % dict(eos=eos, control=control, mat=mat)


# the same bar as one-point hexahedra, no SPH part at all
FEM_DECK = """\
TITLE: elastic FEM bar, CONTROL_SPH in a deck without SPH parts
CONTROL_TERMINATION: {ENDTIM: 2.0e-7}
%(control)s
SECTION_SOLID: {SECID: 1, ELFORM: 1}
MAT_ELASTIC: {MID: 1, RO: 7.85e-9, E: 2.0e5, PR: 0.3}
PART: {PID: 1, SECID: 1, MID: 1}
SPHRUN_SOLID_CYLINDER: {PID: 1, R: 3.2, L: 6.4, NCORE: 2, MRING: 1, KLAYER: 2, CORE: 2.2}
INITIAL_VELOCITY_GENERATION: {ID: 1, STYP: 2, VX: -1.0e4}
RIGIDWALL_PLANAR: {XH: 1.0}
"""

ENTRY = "import sys; from sphrun.cli.commands import _entry; _entry()"


def sphrun(*args, cwd=None) -> subprocess.CompletedProcess:
    """The sphrun command line in a fresh interpreter (exit code, stdout, stderr)."""
    return subprocess.run([sys.executable, "-c", ENTRY, *map(str, args)], capture_output=True, text=True,
                          cwd=cwd, timeout=300)


def _line_of(text: str, needle: str) -> int:
    return next(k for k, ln in enumerate(text.splitlines(), 1) if needle in ln)


# --- EOS V0 ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize("command,lenient", [("check", False), ("check", True), ("run", False), ("run", True)])
def test_gruneisen_v0_refused_by_check_and_run_with_and_without_lenient(command, lenient, tmp_path):
    text = sph_deck(GRUNEISEN_V0 % "0.9")
    deck = tmp_path / "v0.yaml"
    deck.write_text(text)
    args = [command, deck] + (["-o", tmp_path / "out"] if command == "run" else []) + (["--lenient"] if lenient else [])
    r = sphrun(*args)
    assert r.returncode == 2, r.stderr
    assert "Traceback" not in r.stderr + r.stdout
    err = r.stderr
    # the message names the file and line of the field, the keyword, the field and what would be accepted
    assert f"v0.yaml:{_line_of(text, 'V0: 0.9')}" in err
    assert "*EOS_GRUNEISEN" in err and "field V0" in err and "V0 = 0.9" in err and "V0 = 1" in err
    assert not (tmp_path / "out" / "glstat").exists()  # nothing ran


def test_gruneisen_v0_of_one_runs(tmp_path):
    """The same deck with V0 = 1 (and blank, the default) passes check: the refusal is V0's alone."""
    for v0 in ("1.0", "0.0"):
        deck = tmp_path / f"ok{v0}.yaml"
        deck.write_text(sph_deck(GRUNEISEN_V0 % v0))
        r = sphrun("check", deck)
        assert r.returncode == 0, r.stderr


def test_gruneisen_lcid_is_ignorable_with_lenient_and_what_runs_is_what_check_said():
    """LCID (energy deposition) is an add-on: strict refuses it at the EOS card, --lenient warns and packs
    the EOS without it (the packed EOS is the one of the same card with LCID = 0)."""
    eos = "EOS_GRUNEISEN: {EOSID: 1, C: 3.94e6, S1: 1.49, GAMMA0: 2.02, V0: 1.0, LCID: 7}"
    text = sph_deck(eos)
    with pytest.raises(ModelError) as e:
        build_model(read_yaml_string(text, name="lcid.yaml"))
    assert (e.value.keyword, e.value.field) == ("EOS_GRUNEISEN", "LCID") and "--lenient" in e.value.expected
    model = build_model(read_yaml_string(text, name="lcid.yaml"), lenient=True)
    ref = build_model(read_yaml_string(text.replace("LCID: 7", "LCID: 0"), name="lcid.yaml"))
    assert np.array_equal(model.parts[0].material.props, ref.parts[0].material.props)
    assert any("LCID" in t and "ignored (--lenient)" in t for t in model.interpretations)
    # the solver's pack gives the builder's vector back, whatever EOS object it is handed
    assert np.array_equal(mats.pack(model.parts[0].material, model.parts[0].eos), ref.parts[0].material.props)


# --- FORM -----------------------------------------------------------------------------------------------
@pytest.mark.parametrize("form", [4, 9])
@pytest.mark.parametrize("command", ["check", "run"])
def test_unimplemented_form_refused_by_check_and_run(form, command, tmp_path):
    deck = tmp_path / "form.yaml"
    deck.write_text(sph_deck(GRUNEISEN_V0 % "1.0"))
    args = [command, deck, "--set", f"CONTROL_SPH.FORM={form}"] + (["-o", tmp_path / "out"] if command == "run" else [])
    r = sphrun(*args)
    assert r.returncode == 2, r.stderr
    assert "Traceback" not in r.stderr + r.stdout
    assert "*CONTROL_SPH" in r.stderr and "field FORM" in r.stderr and f"FORM {form}" in r.stderr
    assert "FORM 0, 1, 2, 3, 5, 6, 7 or 8" in r.stderr  # what would be accepted
    assert {4: "not supported", 9: "out of sphrun's scope"}[form] in r.stderr


@pytest.mark.parametrize("form", [4, 9])
def test_form_refusal_is_not_lenient(form):
    text = sph_deck(GRUNEISEN_V0 % "1.0", f"CONTROL_SPH: {{FORM: {form}}}")
    with pytest.raises(ModelError) as e:
        build_model(read_yaml_string(text, name="f.yaml"), lenient=True)
    assert (e.value.keyword, e.value.field, e.value.where.line) == ("CONTROL_SPH", "FORM", 3)


def test_formulation_is_resolved_once_on_the_model():
    for form in forms.RUNNING:
        text = sph_deck(GRUNEISEN_V0 % "1.0", f"CONTROL_SPH: {{FORM: {form}}}")
        model = build_model(read_yaml_string(text, name="f.yaml"))
        assert model.formulation is forms.SPECS[form] and model.formulation.form == form == model.control.form
    # no CONTROL_SPH: LS-DYNA's default FORM 0
    model = build_model(read_yaml_string(sph_deck(GRUNEISEN_V0 % "1.0"), name="f.yaml"))
    assert model.formulation.form == 0 and not model.formulation.renormalise


@pytest.mark.parametrize("form", [4, 9, 10])
def test_form_has_no_effect_without_sph_parts(form, tmp_path):
    """A pure-FEM deck runs in LS-DYNA whatever CONTROL_SPH says; sphrun accepts it too, notes that FORM has
    no effect, and the model has no formulation."""
    text = FEM_DECK % dict(control=f"CONTROL_SPH: {{FORM: {form}}}")
    model = build_model(read_yaml_string(text, name="fem.yaml"))
    assert model.formulation is None and not model.sph_parts and model.control.form == form
    assert any(t.startswith(f"CONTROL_SPH FORM {form}: no effect, the model has no SPH parts")
               for t in model.interpretations)
    deck = tmp_path / "fem.yaml"
    deck.write_text(text)
    r = sphrun("check", deck)
    assert r.returncode == 0, r.stderr
    assert "no effect, the model has no SPH parts" in r.stdout + r.stderr


def test_pure_fem_deck_with_form_7_runs(tmp_path):
    deck = tmp_path / "fem.yaml"
    deck.write_text(FEM_DECK % dict(control="CONTROL_SPH: {FORM: 7}"))
    r = sphrun("run", deck, "-o", tmp_path / "out", "--no-fields")
    assert r.returncode == 0, r.stderr


# --- the material registry's single validation ------------------------------------------------------------
def test_registry_maps_material_numbers_to_their_keyword_models():
    assert {k: m.keyword for k, m in mats.registry.REGISTRY.items()} == {
        1: "MAT_ELASTIC", 3: "MAT_PLASTIC_KINEMATIC", 9: "MAT_NULL", 15: "MAT_JOHNSON_COOK"}
    assert mats.IMPLEMENTED == {1, 3, 9, 15} and mats.EOS_KINDS == {9, 15}
    assert [f.name for f in mats.registry.get(3).state_fields] == ["back"]
    assert [(f.name, f.shape) for f in mats.registry.get(15).state_fields] == [("temp", ()), ("damage", ())]
    assert mats.registry.get(1).state_fields == () and mats.registry.get(9).state_fields == ()
    with pytest.raises(ValueError, match="not implemented"):
        mats.registry.get(24)
    # every registered model has its keyword table, and the table's id field is the MID the builder reads
    from sphrun.deck import REGISTRY as KEYWORDS

    for m in mats.registry.models():
        kw = KEYWORDS.resolve(m.keyword)[0]
        assert kw.name == m.keyword and kw.id_field == "MID" and kw.group == "material"


def test_resolve_derives_moduli_and_initial_state():
    jc = dict(MID=1, RO=8.96e-9, G=46000.0, A=90.0, B=292.0, N=0.31, C=0.025, M=1.09, TM=1356.0, TR=294.0,
              CP=3.83e8, PC=-1.0e20)
    r = mats.registry.get(15).resolve(jc, Eos(1, 4, dict(C=3.94e6, S1=1.49, GAMMA0=2.02, A=0.47, E0=0.0)))
    # K of the Gruneisen EOS at the reference state: rho0 C^2 (E0 = 0)
    assert r.shear_modulus == 46000.0 and r.bulk_modulus == pytest.approx(8.96e-9 * 3.94e6**2, rel=1e-15)
    assert mats.registry.get(15).initial_state(r.props) == {"temp": 294.0, "damage": 0.0}
    assert mats.initial_temperature(15, r.props) == 294.0
    el = mats.registry.get(1).resolve(dict(MID=2, RO=7.85e-9, E=2.0e5, PR=0.25))
    assert (el.shear_modulus, el.bulk_modulus) == (8.0e4, pytest.approx(2.0e5 / 1.5, rel=1e-15))


@pytest.mark.parametrize("card,keyword,field", [
    ("MAT_JOHNSON_COOK: {MID: 1, RO: 8.96e-9, G: 46000.0, A: 90.0, RATEOP: 3.0}", "MAT_JOHNSON_COOK", "RATEOP"),
    ("MAT_JOHNSON_COOK: {MID: 1, RO: 8.96e-9, G: 46000.0, A: -1.0}", "MAT_JOHNSON_COOK", "A"),
    ("MAT_NULL: {MID: 1, RO: 8.96e-9, PC: 5.0}", "MAT_NULL", "PC"),
    ("MAT_NULL: {MID: 1, RO: 8.96e-9, CEROD: 1.5}", "MAT_NULL", "CEROD"),
])
def test_material_refusal_points_at_the_material_card(card, keyword, field):
    text = sph_deck(GRUNEISEN_V0 % "1.0", mat=card)
    with pytest.raises(ModelError) as e:
        build_model(read_yaml_string(text, name="m.yaml"), lenient=True)
    assert (e.value.keyword, e.value.field, e.value.where.line) == (keyword, field, _line_of(text, card))


def test_missing_eos_points_at_the_part():
    text = sph_deck(GRUNEISEN_V0 % "1.0").replace("MID: 1, EOSID: 1}", "MID: 1}")
    with pytest.raises(ModelError) as e:
        build_model(read_yaml_string(text, name="m.yaml"))
    assert (e.value.keyword, e.value.field) == ("PART", "EOSID") and "equation of state" in e.value.message
