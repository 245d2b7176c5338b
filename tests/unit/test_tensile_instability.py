"""SPH tensile instability (Swegle, Hicks & Attaway 1995) in the bar of validation/cases/tensile_block.py.

A 100 x 4 x 4 mm elastic steel bar (1600 particles, pitch 1 mm, cubic spline, h = 1.2 mm, FORM 0),
symmetry planes at x = 0 and on the side faces (uniaxial strain), free end at x = 100 mm, initial
velocity v = (RATE x, 0, 0), RATE = +-5e2/s, positions perturbed by +-1e-3 mm, 30 us: less than 2L/c =
34 us, so the part near the symmetry plane is in tension (compression) throughout. Without artificial
stress the tension run pairs from about 12 us (axial stress M RATE t = 1.7 GPa); with the Gray et al.
(2001) artificial stress (SPHRUN_CONTROL_SPH ASEPS 0.3, ASN 4) it stays as regular as the compression
run. At twice the rate (1e3/s, 2.8 GPa at 10 us) the artificial stress only delays the pairing (from
about 10 to about 20 us): asserted too, as the limit of the remedy.

Thresholds, from the physics rather than from a run:

* Lattice and smooth deformation: r = nearest-neighbour distance / initial spacing is 1 on the
  lattice (0.998 with the perturbation). In uniaxial tension the lateral spacings stay 1 (symmetry
  planes) and the axial ones grow, so no smooth motion brings r below 1; in uniaxial compression
  r = 1 - |RATE| t >= 0.97 over 30 us, and the spacings stay uniform (coefficient of variation of r
  well below 1 %).
* Pairing: for the cubic spline at h = 1.2 dp the nearest neighbours sit at q = 0.83 > 2/3, where
  W'' > 0, so tension is Swegle-unstable; an unstable pair closes towards the kernel's inflection
  q = 2/3, r = 0.8. Hence "paired" is asserted as: at least 1 % of the particles with r < 0.9
  (``nn_p01 < 0.9``) and a spread of r of several % (``nn_cov > 0.03``), both impossible for the
  smooth tensile motion. Clear of pairing ("as regular as the compression run"): ``nn_p01 > 0.95``
  and ``nn_cov < 0.01``.
* The set-up: before any pairing the axial stress is uniform behind the release wave from the free
  end, the pressure p = -K RATE t (uniaxial strain: p = -(M + 2 lambda) eps / 3 = -K eps).
"""

import importlib.util
from pathlib import Path

import meshio
import numpy as np
import pytest

from sphrun import api
from sphrun.deck import load_deck
from sphrun.model.build import build_model
from sphrun.post import metrics

ROOT = Path(__file__).resolve().parents[2]
E, NU, RATE, LEN = 2.05e5, 0.29, 5.0e2, 100.0
K = E / (3 * (1 - 2 * NU))
C_P = np.sqrt((K + 4 * E / (2 * (1 + NU)) / 3) / 7.87e-9)


def _generator():
    spec = importlib.util.spec_from_file_location("tensile_block", ROOT / "validation" / "cases" / "tensile_block.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    """Run one deck of the generator (keyword arguments of ``write_deck``); cached per arguments."""
    gen, base, done = _generator(), tmp_path_factory.mktemp("tensile"), {}

    def _run(**kw):
        key = tuple(sorted(kw.items()))
        if key not in done:
            name = f"run{len(done)}"
            deck = gen.write_deck(base / f"{name}.k", **kw)
            res = api.run(deck, base / name, overwrite=True)
            assert res.stop_reason == "endtim"
            done[key] = base / name
        return done[key]

    return _run


def _states(out):
    return [(t, meshio.read(f)) for t, f in metrics.field_states(out)]


def _pressure_behind(mesh, x0_max):
    x0 = mesh.points - mesh.point_data["displacement"]
    sel = x0[:, 0] < x0_max
    return float(np.mean(mesh.point_data["pressure"][sel]))


def test_generated_deck_is_the_described_bar(tmp_path):
    deck = _generator().write_deck(tmp_path / "bar.k", rate=RATE)
    m = build_model(load_deck(deck))
    x, v = m.particles.x, m.particles.v
    assert len(x) == 1600 and m.control.as_eps == 0.0 and m.control.form == 0
    assert np.all(np.abs(x - (np.round(x - 0.5) + 0.5)) <= 1.0e-3 + 1e-12)  # lattice +- 1e-3 dp
    assert np.allclose(v[:, 0], RATE * x[:, 0], rtol=1e-15, atol=0) and np.all(v[:, 1:] == 0.0)
    assert m.parts[0].h0 == pytest.approx(1.2, rel=2e-3)
    normals = sorted(tuple(p.normal) for p in m.symmetry)
    assert normals == sorted([(1.0, 0, 0), (0, 1.0, 0), (0, -1.0, 0), (0, 0, 1.0), (0, 0, -1.0)])
    # with artificial stress the deck differs by SPHRUN_CONTROL_SPH only
    deck_as = _generator().write_deck(tmp_path / "bar_as.k", aseps=0.3, asn=4.0)
    e = load_deck(deck_as).first("SPHRUN_CONTROL_SPH")
    assert (e["ASEPS"], e["ASN"]) == (0.3, 4.0)


def test_tension_pairs_particles_without_artificial_stress(run_dir):
    states = _states(run_dir(rate=RATE))
    t_end, last = states[-1]
    assert t_end == pytest.approx(3.0e-5)
    # the set-up: at ~8 us the part not yet reached by the release wave is in uniform tension
    t8, m8 = min(states, key=lambda s: abs(s[0] - 8.0e-6))
    behind = LEN - C_P * t8 - 5.0
    assert behind > 20.0
    assert _pressure_behind(m8, behind) == pytest.approx(-K * RATE * t8, rel=0.03)
    early = metrics.mesh_clumping(m8)
    assert early["nn_p01"] > 0.99 and early["nn_cov"] < 0.01  # still a lattice
    c = metrics.mesh_clumping(last)
    assert c["count"] == 1600
    assert c["nn_p01"] < 0.9, c  # >= 1 % of the particles paired against the tensile strain
    assert c["nn_cov"] > 0.03, c


def test_compression_control_stays_regular(run_dir):
    states = _states(run_dir(rate=-RATE))
    t8, m8 = min(states, key=lambda s: abs(s[0] - 8.0e-6))
    assert _pressure_behind(m8, LEN - C_P * t8 - 5.0) == pytest.approx(K * RATE * t8, rel=0.03)
    for t, m in states:
        c = metrics.mesh_clumping(m)
        assert c["nn_p01"] > 0.95 and c["nn_cov"] < 0.01, (t, c)


def test_artificial_stress_removes_pairing(run_dir):
    states = _states(run_dir(rate=RATE, aseps=0.3, asn=4.0))
    assert states[-1][0] == pytest.approx(3.0e-5)
    for t, m in states:
        c = metrics.mesh_clumping(m)
        assert c["nn_p01"] > 0.95 and c["nn_cov"] < 0.01, (t, c)
    # the energy balance, broken by the spurious fracture of the plain run, holds with it
    e_plain = metrics.glstat(run_dir(rate=RATE))["total energy / initial energy"][-1]
    e_as = metrics.glstat(run_dir(rate=RATE, aseps=0.3, asn=4.0))["total energy / initial energy"][-1]
    assert abs(e_as - 1.0) < 0.01 < abs(e_plain - 1.0)


def test_artificial_stress_only_delays_pairing_at_twice_the_tension(run_dir):
    """The limit of the remedy (documented in docs/verification.md): at RATE = 1e3/s the plain run is
    paired at 12 us, the artificial-stress run is still regular at 16 us but paired by 30 us."""
    plain = dict(_states(run_dir(rate=2 * RATE)))
    remedied = dict(_states(run_dir(rate=2 * RATE, aseps=0.3, asn=4.0)))

    def at(states, t):
        return metrics.mesh_clumping(states[min(states, key=lambda s: abs(s - t))])

    assert at(plain, 12e-6)["nn_p01"] < 0.9
    assert at(remedied, 16e-6)["nn_p01"] > 0.95 and at(remedied, 16e-6)["nn_cov"] < 0.01
    assert at(remedied, 30e-6)["nn_p01"] < 0.9


@pytest.mark.parametrize("form", [7, 8])
def test_total_lagrangian_forms_stay_regular_in_tension_without_artificial_stress(run_dir, form):
    """Issue 14: at the rate where FORM 0 pairs, FORM 7/8 (kernel fixed in the reference configuration, no
    Swegle instability) stay regular with no artificial stress: 1 % quantile of r >= 0.97 throughout."""
    states = _states(run_dir(rate=RATE, form=form))
    assert states[-1][0] == pytest.approx(3.0e-5)
    t8, m8 = min(states, key=lambda s: abs(s[0] - 8.0e-6))
    assert _pressure_behind(m8, LEN - C_P * t8 - 5.0) == pytest.approx(-K * RATE * t8, rel=0.03)  # same tension
    for t, m in states:
        c = metrics.mesh_clumping(m)
        assert c["nn_p01"] >= 0.97 and c["nn_cov"] < 0.01, (t, c)
    e = metrics.glstat(run_dir(rate=RATE, form=form))["total energy / initial energy"][-1]
    assert abs(e - 1.0) < 0.01
