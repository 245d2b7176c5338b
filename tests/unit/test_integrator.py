"""The integrator over its bodies (sphrun.solver.integrator): full-state save/restore, stage timing,
the step controller as data, results instead of mutations."""

from pathlib import Path

import numpy as np
import pytest

from sphrun import api
from sphrun.solver.body import StageTimer
from sphrun.solver.integrator import Integrator
from sphrun.solver.state import StepLimit

DECKS = Path(__file__).resolve().parents[2] / "decks"
ARRAYS = ("x", "v", "a", "rho", "h", "s", "p", "e", "epsp", "nx", "nv", "na", "hs", "hp", "hepsp")


def _model(deck, cycles, sets=()):
    return api.build(DECKS / deck, list(sets) + [f"CONTROL_TERMINATION.ENDCYC={cycles}"])[1]


def _same(a, b):
    for k in ARRAYS:
        x, y = getattr(a, k), getattr(b, k)
        assert (x is None) == (y is None), k
        if x is not None:
            assert np.array_equal(x, y), k  # bitwise
    for k in ("t", "cycle", "dt", "kinetic_energy", "internal_energy", "hourglass_energy", "stonewall_energy"):
        assert getattr(a, k) == getattr(b, k), k


@pytest.mark.parametrize("deck,sets", [("taylor_bar.yaml", ["CONTROL_SPH.FORM=1"]), ("taylor_bar_fem.yaml", []),
                                       ("elastic_bar.yaml", []), ("taylor_bar.yaml", ["CONTROL_SPH.FORM=8"]),
                                       ("elastic_bar.yaml", ["CONTROL_SPH.FORM=7", "SPHRUN_CONTROL_SPH.TLUPD=20"])])
def test_a_restored_run_continues_bitwise(deck, sets):
    """Save at cycle 25, restore into a fresh integrator of the same model, run on: the state at
    cycle 50 equals that of the uninterrupted run bit for bit (lists, skin cache, B, heating, sound
    speeds, wall states and the time-step history are all part of the saved state)."""
    ref = Integrator(_model(deck, 50, sets)).run().state
    saved = {}
    first = Integrator(_model(deck, 50, sets))

    def grab(st):
        if st.cycle == 25:
            saved["s"] = first.save()

    st_first = first.run(observer=grab).state
    _same(ref, st_first)  # taking a snapshot does not disturb the run
    second = Integrator(_model(deck, 50, sets))
    second.restore(saved["s"])
    assert second.state.cycle == 25
    res = second.run(resume=True)
    assert res.stop_reason == "endcyc" and res.cycles == 50
    _same(ref, res.state)


def test_stage_timer_partitions_the_run():
    """The integrator's stage hooks book every second of the loop to one stage (bench's profile)."""
    timer = StageTimer()
    run = Integrator(_model("taylor_bar.yaml", 20), timer=timer)
    timer.reset()  # from here on: the run
    res = run.run()
    assert set(timer.seconds) >= {"search", "rates", "material", "state", "forces", "constraints", "integration"}
    assert all(v >= 0 for v in timer.seconds.values())
    assert sum(timer.seconds.values()) == pytest.approx(res.wall_s, rel=0.05)


def test_step_controller_is_data_and_notes_come_back_in_the_result():
    model = _model("taylor_bar.yaml", 3, ["CONTROL_SPH.DERIV=1"])
    before = list(model.interpretations)
    res = Integrator(model).run()
    lim = res.state.dt_controlled_by
    assert isinstance(lim, StepLimit) and lim.kind == "sph" and lim.part == 1
    assert lim.id in set(int(i) for i in model.particles.ids)
    assert any(n.startswith("DERIV = 1") for n in res.notes)
    assert model.interpretations == before  # the solver does not write into the Model
