"""Artificial stress and XSPH in full runs: a free spinning elastic block (centrifugal tension, no
wall, no constraint) keeps its linear momentum to round-off with both switched on, the artificial
stress does nothing where no principal stress is tensile, and XSPH moves the particles by the
smoothed velocity (positions differ, velocities/momentum stay those of the equations of motion)."""

import numpy as np
import pytest

from sphrun.deck.yamlfile import read_yaml_string
from sphrun.model.build import build_model
from sphrun.solver.integrator import Integrator

BLOCK = """
CONTROL_TERMINATION: {ENDTIM: 1.0, ENDCYC: %(cyc)d}
CONTROL_SPH: {FORM: %(form)d}
SECTION_SPH: {SECID: 1, CSLH: 1.2}
MAT_ELASTIC: {MID: 1, RO: 7.85e-9, E: 2.0e5, PR: 0.3}
PART: {PID: 1, SECID: 1, MID: 1}
DEFINE_SPH_MESH_BOX: {XMIN: -4.0, YMIN: -4.0, ZMIN: -2.0, XLEN: 8.0, YLEN: 8.0, ZLEN: 4.0, IPID: 1, NX: 8, NY: 8, NZ: 4}
INITIAL_VELOCITY_GENERATION: {ID: 1, STYP: 2, OMEGA: %(omega)g, VX: 3000.0, VY: -1000.0, NZ: 1.0}
SPHRUN_CONTROL_SPH: {ASEPS: %(aseps)g, ASN: 4, XSPH: %(xsph)g}
"""


def _run(cyc=150, form=0, omega=5.0e3, aseps=0.3, xsph=0.0):
    m = build_model(read_yaml_string(BLOCK % dict(cyc=cyc, form=form, omega=omega, aseps=aseps, xsph=xsph),
                                     name="block.yaml"))
    r = Integrator(m)
    res = r.run()
    assert res.stop_reason == "endcyc"
    return m, r


@pytest.mark.parametrize("form", [0, 1])
def test_free_spinning_block_keeps_its_momentum_with_artificial_stress_and_xsph(form):
    m, r = _run(form=form, aseps=0.3, xsph=0.5, cyc=300)
    st = r.state
    mass = m.particles.mass
    p0 = (mass[:, None] * m.particles.v).sum(axis=0)
    p1 = (mass[:, None] * st.v).sum(axis=0)
    scale = (mass[:, None] * np.abs(st.v)).sum(axis=0).max()
    assert np.abs(p1 - p0).max() <= 1e-12 * scale
    # the spin put the block in tension: the artificial stress was active somewhere
    sig = st.s - st.p[:, None, None] * np.eye(3)
    assert np.linalg.eigvalsh(sig).max() > 1.0  # MPa
    assert np.isfinite(st.x).all()


def test_artificial_stress_keeps_the_energy_balance():
    """Its work is booked as internal energy (sph.pairs; exact per pass, test_pairs). Over a run the
    heating lags by half a step (it uses v^(n+1/2), as the viscous heating), so the energy ratio
    drifts: measured -0.33 % over 300 cycles of this FORM 0 block, whose uncorrected free-surface
    gradients turn the spin into strong spurious deformation and tension (KE 274 -> 221, IE up to
    250); without artificial stress the same run keeps 1.0001. Bound: 1 %, the level at which an
    analyst would distrust a run's energy balance."""
    m, r = _run(form=0, aseps=0.0, cyc=300)
    assert r.state.energy_ratio == pytest.approx(1.0, abs=1e-3)
    assert r.state.internal_energy > 0.1 * r.state.kinetic_energy  # the block is strongly deformed
    m, r = _run(form=0, aseps=0.3, cyc=300)
    assert r.state.energy_ratio == pytest.approx(1.0, abs=1e-2)


def test_renormalised_form_spins_rigidly():
    """FORM 1 (linear-exact gradients) turns a rigid spin into no spurious deformation."""
    m, r = _run(form=1, aseps=0.3, cyc=300)
    st = r.state
    assert abs(st.internal_energy) < 1e-4 * st.kinetic_energy
    assert st.energy_ratio == pytest.approx(1.0, abs=1e-3)


def test_artificial_stress_is_inactive_without_tension():
    # a block translating rigidly: no stress at all, so epsilon changes nothing (bit for bit)
    _, a = _run(cyc=30, omega=0.0, aseps=0.0)
    _, b = _run(cyc=30, omega=0.0, aseps=0.5)
    assert np.array_equal(a.state.x, b.state.x) and np.array_equal(a.state.v, b.state.v)


def test_artificial_stress_changes_a_tensile_run():
    _, a = _run(cyc=150, aseps=0.0)
    _, b = _run(cyc=150, aseps=0.3)
    assert not np.array_equal(a.state.v, b.state.v)


def test_xsph_moves_particles_with_the_smoothed_velocity():
    _, a = _run(cyc=40, aseps=0.0, xsph=0.0)
    _, b = _run(cyc=40, aseps=0.0, xsph=0.5)
    d = np.abs(a.state.x - b.state.x).max()
    assert d > 0.0
    # the correction is a small fraction of the motion over 40 cycles
    assert d < 0.2 * np.abs(a.state.x - a.state.x0).max()
