"""Run guards (SPHRUN_CONTROL_GUARDS, docs/stops.md): a blown-up run stops with `energy`, a collapsed
time step with `dtmin`, TSSFAC > 1 is warned about at start; the guards are off only on request."""

from pathlib import Path

import pytest

from sphrun import api, log
from sphrun.cli import main
from sphrun.deck.yamlfile import read_yaml_string
from sphrun.errors import ModelError
from sphrun.model.build import build_model
from sphrun.solver.integrator import Integrator

DECKS = Path(__file__).resolve().parents[2] / "decks"
TAYLOR = str(DECKS / "taylor_bar.yaml")


def _run(sets):
    return Integrator(api.build(TAYLOR, sets)[1]).run()


def test_tssfac_5_blows_up_and_stops_with_energy_not_endtim():
    # TSSFAC 5 is five times the explicit stability limit: the energy ratio explodes within a few cycles
    # (an earlier sphrun ran such a deck to "reached ENDTIM" with an energy ratio of 1.1e13)
    res = _run(["CONTROL_TIMESTEP.TSSFAC=5", "CONTROL_TERMINATION.ENDTIM=3e-5"])
    assert res.stop_reason == "energy"
    assert res.state.energy_ratio > 2.0  # outside the default band [0.5, 2]
    assert "guard band [0.5, 2]" in res.message and "SPHRUN_CONTROL_GUARDS" in res.message
    assert res.state.t < 3e-5  # it stopped early


def test_tssfac_above_1_is_warned_at_start():
    n0 = len(log.messages())
    api.build(TAYLOR, ["CONTROL_TIMESTEP.TSSFAC=1.5"])
    new = log.messages()[n0:]
    assert any("TSSFAC = 1.5 > 1" in m for m in new)
    n1 = len(log.messages())
    api.build(TAYLOR, ["CONTROL_TIMESTEP.TSSFAC=0.9"])
    assert not any("TSSFAC" in m for m in log.messages()[n1:])


def test_a_collapsed_time_step_stops_with_dtmin_instead_of_running_forever():
    # TSSFAC 1e-30: ENDTIM 3 ms would need ~1.5e34 cycles; the guard MAXCYC (default 1e8) stops at once
    res = _run(["CONTROL_TIMESTEP.TSSFAC=1e-30"])
    assert res.stop_reason == "dtmin" and res.cycles == 0
    assert "MAXCYC 1e+08" in res.message
    # a lower MAXCYC stops a normal run whose ENDTIM needs more cycles (the paper bar: ~16,300)
    res = _run(["SPHRUN_CONTROL_GUARDS.MAXCYC=1000"])
    assert res.stop_reason == "dtmin" and res.cycles == 0


def test_guards_off_only_on_request():
    sets = ["CONTROL_TIMESTEP.TSSFAC=5", "CONTROL_TERMINATION.ENDCYC=6", "SPHRUN_CONTROL_GUARDS.ERMIN=0",
            "SPHRUN_CONTROL_GUARDS.ERMAX=0", "SPHRUN_CONTROL_GUARDS.MAXCYC=0"]
    res = _run(sets)
    assert res.stop_reason == "endcyc" and res.cycles == 6  # ran on, as asked
    assert res.state.energy_ratio > 2.0  # the same blow-up the default band stops


def test_guard_band_that_excludes_1_is_a_deck_error(tmp_path, capsys):
    with pytest.raises(ModelError) as e:
        api.build(TAYLOR, ["SPHRUN_CONTROL_GUARDS.ERMIN=1.5"])
    assert e.value.keyword == "SPHRUN_CONTROL_GUARDS" and e.value.field == "ERMIN"
    rc = main(["check", TAYLOR, "--set", "SPHRUN_CONTROL_GUARDS.ERMAX=0.9"])
    assert rc == 2
    err = capsys.readouterr().err
    assert "SPHRUN_CONTROL_GUARDS" in err and "ERMAX" in err and "Traceback" not in err


def test_normal_runs_record_the_guards_in_the_interpretations():
    m = build_model(read_yaml_string(Path(TAYLOR).read_text(), name=TAYLOR))
    assert any(n.startswith("run guards: the energy ratio must stay [0.5, 2]") for n in m.interpretations)


def test_the_step_cut_to_reach_endtim_is_no_dtmin_stop():
    """The last step is cut to land on ENDTIM; DTMIN (and MAXCYC) judge the stable step, so a short last step
    ends the run with 'endtim', not 'dtmin' (it did: the Wilkins FORM 8 run stopped at t = 0.99993 ENDTIM)."""
    from pathlib import Path

    from sphrun import api
    from sphrun.solver.integrator import Integrator

    deck = Path(__file__).resolve().parents[2] / "decks" / "elastic_bar.yaml"
    dt0 = Integrator(api.build(deck, ["CONTROL_TERMINATION.ENDCYC=1"])[1]).run().state.dt
    res = Integrator(api.build(deck, [f"CONTROL_TERMINATION.ENDTIM={1.5 * dt0!r}",
                                      "CONTROL_TERMINATION.DTMIN=0.9"])[1]).run()
    assert res.stop_reason == "endtim" and res.cycles == 2
    assert res.state.t == 1.5 * dt0
