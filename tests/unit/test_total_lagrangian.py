"""Total-Lagrangian SPH (CONTROL_SPH FORM 7 and 8): patch tests, objectivity, conservation, the solver path.

Independent answers: the affine field's exact gradient; the interior lattice moment M_xx = 0.98169 of
the cubic spline at h = 1.2 pitch (sph-theory §2.3, direct summation); zero interior force of a uniform
stress by lattice symmetry; Newton's third law pair by pair; the Cayley property of the mid-point
velocity gradient under a rigid rotation (L = Ḟ F_½⁻¹ is skew, so no stress).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from sphrun import api
from sphrun.errors import DeckError
from sphrun.post import metrics
from sphrun.solver.integrator import Integrator
from sphrun.sph import forms
from sphrun.sph import total_lagrangian as tl
from sphrun.sph.tl_body import TLSPHBody

DECKS = Path(__file__).resolve().parents[2] / "decks"

BLOCK = """\
TITLE: TL block
CONTROL_TERMINATION: {{ENDTIM: 1.0e-6}}
CONTROL_SPH: {{FORM: {form}}}
SECTION_SPH: {{SECID: 1, CSLH: 1.2}}
MAT_ELASTIC: {{MID: 1, RO: 7.87e-9, E: 2.0e5, PR: 0.3}}
PART: {{HEADING: block, PID: 1, SECID: 1, MID: 1}}
DEFINE_SPH_MESH_BOX: {{XMIN: 0.0, YMIN: 0.0, ZMIN: 0.0, XLEN: {L}, YLEN: {L}, ZLEN: {L}, IPID: 1, NX: {n}, NY: {n},
                      NZ: {n}}}
"""


def _body(tmp_path, form, n=9, extra=""):
    deck = tmp_path / f"block{form}.yaml"
    deck.write_text(BLOCK.format(form=form, L=float(n), n=n) + extra)
    model = api.build(deck)[1]
    run = Integrator(model)
    run.start()
    body = run.sph
    assert isinstance(body, TLSPHBody)
    return run, body


def _interior(X, lo, hi, margin):
    return np.all((X > lo + margin) & (X < hi - margin), axis=1)


A = np.array([[0.012, -0.004, 0.003], [0.007, -0.009, 0.002], [-0.005, 0.006, 0.011]])


def test_form_7_and_8_are_total_lagrangian_specs():
    for f in (7, 8):
        s = forms.spec(f)
        assert s.total_lagrangian and s.renormalise == (f == 8)
    assert not any(forms.spec(f).total_lagrangian for f in (0, 1, 2, 3, 5, 6))


def test_form_8_patch_test_affine_displacement_gives_F_exactly(tmp_path):
    run, b = _body(tmp_path, 8)
    X = b.passes.X.copy()
    inter = b.interacting(0.0)
    b.state.x[:] = X + X @ A.T
    b.vh[:] = X @ (2.0 * A).T
    b.passes.deformation(inter)
    F = b.passes.F[:b.n]
    assert np.abs(F - (np.eye(3) + A)).max() < 1e-13  # every particle: interior, faces, edges, corners
    assert np.abs(b.passes.Fd[:b.n] - 2.0 * A).max() < 1e-12


def test_form_7_patch_test_interior_is_A_times_the_lattice_moment(tmp_path):
    run, b = _body(tmp_path, 7)
    X = b.passes.X.copy()
    inter = b.interacting(0.0)
    b.state.x[:] = X + X @ A.T
    b.passes.deformation(inter)
    F = b.passes.F[:b.n]
    inner = _interior(X, 0.0, 9.0, 2.5)  # more than one support (2.4 pitch) from every face
    assert inner.sum() >= 27
    # sph-theory §2.3: interior M = 0.98169 I (cubic, h = 1.2 pitch), by direct summation
    err = np.abs(F[inner] - (np.eye(3) + 0.98169 * A)).max()
    assert err < 2e-7, err
    # at a free surface the uncorrected sum misses neighbours: F - I is far from A there
    assert np.abs(F[~inner] - (np.eye(3) + A)).max() > 1e-3


@pytest.mark.parametrize("form", [7, 8])
def test_uniform_stress_gives_zero_interior_force(tmp_path, form):
    n = 13  # FORM 8: the particle's neighbours must be interior too (B_j = B_i): two supports from a face
    run, b = _body(tmp_path, form, n=n)
    st = b.state
    st.s[:] = np.array([[10.0, 3.0, -2.0], [3.0, -4.0, 1.0], [-2.0, 1.0, -6.0]])
    st.p[:] = 25.0
    inter = b.interacting(0.0)
    b.passes.deformation(inter)
    b.force_pass(0.0, 0.0)
    X = b.passes.X
    inner = _interior(X, 0.0, float(n), 4.9)
    assert inner.sum() == 27
    a = st.a
    scale = np.abs(a[~inner]).max()
    assert scale > 0
    assert np.abs(a[inner]).max() < 1e-12 * scale


@pytest.mark.parametrize("form", [7, 8])
def test_pair_forces_conserve_linear_momentum_to_round_off(tmp_path, form):
    run, b = _body(tmp_path, form)
    rng = np.random.default_rng(3)
    st = b.state
    X = b.passes.X
    st.x[:] = X + rng.uniform(-0.05, 0.05, X.shape)  # non-affine: the hourglass term acts
    b.vh[:] = rng.uniform(-1e3, 1e3, X.shape)
    s = rng.uniform(-50, 50, (b.n, 3, 3))
    st.s[:] = 0.5 * (s + s.transpose(0, 2, 1))
    st.p[:] = rng.uniform(-20, 20, b.n)
    inter = b.interacting(0.0)
    b.passes.deformation(inter)
    b.force_pass(0.0, 0.0)
    f = b.mass[:, None] * st.a
    assert np.abs(b.passes.fhg).max() > 0  # the hourglass control is part of the balance
    assert np.abs(f.sum(axis=0)).max() < 1e-12 * np.abs(f).sum(axis=0).max()


def test_form_8_rigid_rotation_by_90_degrees_produces_no_stress(tmp_path):
    run, b = _body(tmp_path, 8, n=6)
    st = b.state
    X = b.passes.X.copy()
    c = X.mean(axis=0)
    omega = 1.0e4  # rad/s
    steps = 1571
    dt = 0.5 * math.pi / (omega * steps)  # about 1e-7 s, omega dt = 1e-3

    def R(t):
        a = omega * t
        return np.array([[math.cos(a), -math.sin(a), 0.0], [math.sin(a), math.cos(a), 0.0], [0.0, 0.0, 1.0]])

    x_old = X.copy()
    for k in range(1, steps + 1):
        x_new = c + (X - c) @ R(k * dt).T
        b.vh[:] = (x_new - x_old) / dt  # the leapfrog's drift velocity of this step
        st.x[:] = x_new
        b.rate_pass(k * dt, dt)
        x_old = x_new
    F = b.passes.F[:b.n]
    assert np.abs(F - R(steps * dt)).max() < 1e-10  # F is the rotation
    E = 2.0e5
    # stated tolerance: |sigma| <= 1e-6 (omega dt) E; measured about 1e-10 E (round-off of the skew L)
    sig = np.abs(st.s).max() + np.abs(st.p).max()
    assert sig < 1e-6 * omega * dt * E, sig
    assert np.allclose(st.rho, b.rho0, rtol=1e-12)


@pytest.mark.parametrize("form", [7, 8])
def test_short_elastic_bar_runs_with_symmetry_planes_and_the_wall(tmp_path, form):
    out = tmp_path / f"eb{form}"
    res = api.run(DECKS / "elastic_bar.yaml", out, [f"CONTROL_SPH.FORM={form}", "CONTROL_TERMINATION.ENDTIM=3e-6"],
                  fields=False, overwrite=True)
    assert res.stop_reason == "endtim"
    b = res.state
    # the wave runs into the bar at c: the head has stopped, the tail still flies at 1 m/s
    h = metrics.history(out, "head")
    t = metrics.history(out, "tail")
    assert abs(h["x-vel"][-1]) < 0.1 * 1000.0
    assert abs(t["x-vel"][-1] + 1000.0) < 1.0
    e = metrics.energy(out)
    assert abs(e["ratio_max"] - 1) < 0.01 and abs(e["ratio_min"] - 1) < 0.01
    assert np.isfinite(b.x).all()


def test_check_reports_the_total_lagrangian_form(tmp_path):
    deck = tmp_path / "b.yaml"
    deck.write_text(BLOCK.format(form=8, L=6.0, n=6))
    rep = api.check(deck)
    assert rep["form"] == 8
    assert "total Lagrangian" in rep["form_name"]
    # 6^3 lattice, cubic spline, h = 1.2 pitch: 56 neighbours inside (sph-theory §2.3), fewer at faces/corners
    rn = rep["reference_neighbours"]
    assert rn["max"] == 56 and rn["min"] < 56
    deck.write_text(BLOCK.format(form=0, L=6.0, n=6))
    assert api.check(deck)["reference_neighbours"] is None


def test_reference_update_composes_the_deformation(tmp_path):
    """TLUPD = 2: the second rate pass makes x the new reference. With affine motions the new reference is
    an affine image of the lattice, so FORM 8 still gives F of the later motion exactly, and the density
    is rho0 over the product of the determinants (volume is carried across the update)."""
    run, b = _body(tmp_path, 8, extra="SPHRUN_CONTROL_SPH: {TLUPD: 2}\n")
    st = b.state
    I = np.eye(3)
    A1, A2, A3 = 0.5 * A, -0.3 * A.T, 0.4 * A @ A + 0.002 * I
    X = b.passes.X.copy()
    dt = 1e-8
    x1 = X @ (I + A1).T
    x2 = x1 @ (I + A2).T
    x3 = x2 @ (I + A3).T
    h0 = b.passes.h_ref.copy()
    for k, (xa, xb) in enumerate(((X, x1), (x1, x2), (x2, x3)), start=1):
        b.vh[:] = (xb - xa) / dt
        st.x[:] = xb
        b.rate_pass(k * dt, dt)
        assert b.passes.builds == (1 if k == 1 else 2)
    assert np.array_equal(b.passes.X, x2)
    assert np.abs(b.passes.F[:b.n] - (I + A3)).max() < 1e-12
    J = np.linalg.det(I + A1) * np.linalg.det(I + A2) * np.linalg.det(I + A3)
    assert np.allclose(st.rho, b.rho0 / J, rtol=1e-12, atol=0)
    J12 = np.linalg.det(I + A1) * np.linalg.det(I + A2)
    assert np.allclose(b.passes.h_ref, h0 * np.cbrt(J12), rtol=1e-12)
    assert np.allclose(b.passes.V0, b.mass / (b.rho0 / J12), rtol=1e-12)


def test_reference_updates_keep_the_step_on_the_spacing_the_particles_have(tmp_path):
    """After a reference update the step's length scale is the new reference's nearest spacing over the
    initial one (brute force over all pairs here). The rule before, the product of the spacing ratios at
    the updates, only bounds that from below and falls with every update of a shear flow: here far
    below the spacing the particles still have."""
    run, b = _body(tmp_path, 8, n=7)
    rp = b.passes
    inter = b.interacting(0.0)
    X0 = rp.X.copy()
    product = np.ones(b.n)
    for k in range(1, 9):  # simple shear in steps of 0.06, an update after each
        b.state.x[:] = X0 + 0.06 * k * X0[:, 1:2] * np.array([1.0, 0.0, 0.0])
        rp.deformation(inter)
        product *= rp.ratio
        rp.build(inter)
        rp.deformation(inter)
        assert np.all(rp.ratio == 1.0)  # the current positions are the reference
    d = np.linalg.norm(b.state.x[:, None] - b.state.x[None], axis=2)
    np.fill_diagonal(d, np.inf)
    nearest = np.minimum(d.min(axis=1) / b.spacing, 1.0)
    assert np.allclose(rp.dt_scale, nearest, rtol=1e-12)
    assert nearest.min() > 0.95 and product.min() < 0.85  # 1.0 against 0.80


@pytest.mark.parametrize("form", [7, 8])
def test_affine_motion_has_no_hourglass_force(tmp_path, form):
    """The hourglass error uses the corrected F (FORM 7: I + (F - I) L0^-1), so an affine motion, which F
    predicts exactly, costs no hourglass force anywhere, free surfaces included; a non-affine one does."""
    run, b = _body(tmp_path, form)
    X = b.passes.X.copy()
    inter = b.interacting(0.0)
    b.state.x[:] = X + X @ A.T
    b.passes.deformation(inter)
    b.force_pass(0.0, 0.0)
    scale = b.passes.E.max() * (1.0 ** 2) * np.abs(A).max()  # E dp^2 |A|: the force of a unit error
    assert np.abs(b.passes.fhg).max() < 1e-12 * scale
    b.state.x[::7, 0] += 0.01  # a non-affine perturbation
    b.passes.deformation(inter)
    b.force_pass(0.0, 0.0)
    assert np.abs(b.passes.fhg).max() > 1e-6 * scale


@pytest.mark.parametrize("form, hgtyp", [(7, 2), (8, 2)])
def test_plastic_pairs_hourglass_force_only_dissipates(tmp_path, form, hgtyp):
    """With HGTYP 2, where a pair has yielded (effective plastic strain > HG_PLASTIC) the
    hourglass force is the viscous form: no force without relative motion however large the error (it
    stores no energy in the flowing zone, which an elastic penalty would give back at rebound), a
    non-positive power for any velocities, and momentum conserved. The elastic pairs keep the penalty,
    which acts on the error alone."""
    run, b = _body(tmp_path, form, extra=f"SPHRUN_CONTROL_SPH: {{HGTYP: {hgtyp}}}\n")
    rng = np.random.default_rng(11)
    st = b.state
    X = b.passes.X
    st.x[:] = X + rng.uniform(-0.05, 0.05, X.shape)
    inter = b.interacting(0.0)
    b.passes.deformation(inter)
    b.vh[:] = 0.0
    b.force_pass(0.0, 0.0)
    elastic = np.abs(b.passes.fhg).max()
    assert elastic > 0  # the penalty: a force from the error alone
    st.epsp[:] = 2.0 * tl.HG_PLASTIC
    b.force_pass(0.0, 0.0)
    assert np.abs(b.passes.fhg).max() == 0.0  # at rest: nothing held
    for seed in range(5):
        b.vh[:] = np.random.default_rng(seed).uniform(-1e4, 1e4, X.shape)
        b.force_pass(0.0, 0.0)
        f = b.passes.fhg
        power = float((f * b.vh).sum())
        assert np.abs(f).max() > 0
        assert power < 0.0
        assert np.abs(f.sum(axis=0)).max() < 1e-12 * np.abs(f).sum(axis=0).max()
    st.epsp[::2] = 0.0  # a pair with one plastic particle is plastic: only elastic-elastic pairs hold a force
    b.vh[:] = 0.0
    b.force_pass(0.0, 0.0)
    assert np.all(b.passes.fhg[1::2] == 0.0)  # every pair of a plastic particle
    assert np.abs(b.passes.fhg[0::2]).max() > 0.0


@pytest.mark.parametrize("form, hgtyp", [(7, 0), (7, 1), (8, 0), (8, 1)])
def test_stiffness_hourglass_holds_yielded_pairs_too(tmp_path, form, hgtyp):
    """HGTYP 1 (FORM 7's default): a yielded pair keeps the penalty, the same force as before it yielded."""
    run, b = _body(tmp_path, form, extra=f"SPHRUN_CONTROL_SPH: {{HGTYP: {hgtyp}}}\n")
    X = b.passes.X
    b.state.x[:] = X + np.random.default_rng(5).uniform(-0.05, 0.05, X.shape)
    b.passes.deformation(b.interacting(0.0))
    b.vh[:] = 0.0
    b.force_pass(0.0, 0.0)
    elastic = b.passes.fhg.copy()
    b.state.epsp[:] = 0.5
    b.force_pass(0.0, 0.0)
    assert np.abs(elastic).max() > 0 and np.array_equal(b.passes.fhg, elastic)
    assert "stiffness in every pair (HGTYP 1)" in " ".join(b.notes)


def test_hgtyp_is_noted_where_it_does_nothing_and_refused_out_of_range(tmp_path):
    deck = tmp_path / "f0.yaml"
    deck.write_text(BLOCK.format(form=0, L=4.0, n=4) + "SPHRUN_CONTROL_SPH: {HGTYP: 2}\n")
    model = api.build(deck)[1]
    assert any("HGTYP = 2: no effect" in t for t in model.interpretations)
    assert model.control.tl_hg_type == 1
    for form, typ in ((7, 0), (8, 0), (7, 3), (8, 2)):
        deck.write_text(BLOCK.format(form=form, L=4.0, n=4) + f"SPHRUN_CONTROL_SPH: {{HGTYP: {typ}}}\n")
        assert api.build(deck)[1].control.tl_hg_type == (typ or forms.HG_TYPE_DEFAULT[form])
    deck.write_text(BLOCK.format(form=8, L=4.0, n=4) + "SPHRUN_CONTROL_SPH: {HGTYP: 4}\n")
    with pytest.raises(DeckError) as e:  # file, line, keyword, field and what is allowed
        api.build(deck)
    assert str(e.value).endswith("*SPHRUN_CONTROL_SPH: field HGTYP: value 4 is not allowed (expected one of 0, 1, 2, 3)")


def _loop_work(b, P, steps=40):
    """Work done by the hourglass forces over the closed path x = X + s P, s: 0 → 1 → 0 (trapezoids)."""
    X = b.passes.X.copy()
    inter = b.interacting(0.0)
    work, f_prev, x_prev, loading = 0.0, None, None, 0.0
    for n, s_ in enumerate(np.concatenate([np.linspace(0, 1, steps + 1), np.linspace(1, 0, steps + 1)[1:]])):
        b.state.x[:] = X + s_ * P
        b.passes.deformation(inter)
        b.force_pass(0.0, 0.0)
        f = b.passes.fhg.copy()
        if f_prev is not None:
            work += 0.5 * float(((f_prev + f) * (b.state.x - x_prev)).sum())
        if n == steps:
            loading = work
        f_prev, x_prev = f, b.state.x.copy()
    return work, loading


@pytest.mark.parametrize("form", [7, 8])
def test_yielding_hourglass_spring_gives_back_no_more_than_its_yield(tmp_path, form):
    """HGTYP 3: in yielded pairs the spring carries at most the pair's yield strain. Over a closed loop of
    a non-affine motion the stiffness (HGTYP 1) gives back what it took (an elastic spring), the yielding
    spring dissipates most of it; with a yield stress far above the errors it is the stiffness exactly."""
    P = np.random.default_rng(8).uniform(-0.05, 0.05, (9 ** 3, 3))  # errors of about 5 % of the pitch
    out = {}
    for typ, ys in ((1, 0.0), (3, 1.0e3), (3, 1.0e12)):
        run, b = _body(tmp_path, form, extra=f"SPHRUN_CONTROL_SPH: {{HGTYP: {typ}}}\n")
        b.state.epsp[:] = 0.1
        b.state.yield_stress[:] = ys  # E = 2e5: a yield strain of 0.5 %, then of 5e6
        b.vh[:] = 0.0
        out[typ, ys] = _loop_work(b, P)
    (w1, load1), (w3, load3), (w_inf, load_inf) = out[1, 0.0], out[3, 1.0e3], out[3, 1.0e12]
    assert load1 < 0 and abs(w1) < 1e-3 * abs(load1)  # loading costs work, all of it comes back
    assert (w_inf, load_inf) == (w1, load1)
    assert abs(load3) < 0.5 * abs(load1)  # the capped spring takes less work to load
    assert w3 < 0 and abs(w3) > 0.5 * abs(load3)  # and keeps most of it: dissipated, not given back


# -- the exact elastic bars (validation: about a minute each on 2 quiet cores) ------------------------------
C_PLANE = 5842.5e3  # plane-wave speed of decks/elastic_bar.yaml [mm/s] (validation-data.md section 2)
C_BAR = math.sqrt(2.05e5 / 7.87e-9)  # bar speed of decks/elastic_bar_round.yaml (nu = 0)


@pytest.mark.validation
@pytest.mark.parametrize("form", [7, 8])
def test_confined_elastic_bar_contact_time_and_rebound_within_3_percent(tmp_path, form):
    """decks/elastic_bar.yaml (four symmetry planes, viscosity off): exact contact 2L/c and rebound v0.
    Recorded (HGTL 1): FORM 7 contact +1.7 % rebound -2.1 %; FORM 8 -0.2 % / -2.3 %; FORM 0 +1.8 % / -2.1 %."""
    out = tmp_path / f"eb{form}"
    api.run(DECKS / "elastic_bar.yaml", out, [f"CONTROL_SPH.FORM={form}", "CONTROL_BULK_VISCOSITY.Q1=0",
                                              "CONTROL_BULK_VISCOSITY.Q2=0"], fields=False, overwrite=True)
    m = metrics.run_metrics(out)
    assert abs(m["contact_duration"] / (100.0 / C_PLANE) - 1) < 0.03
    assert abs(m["rebound_velocity"] / 1000.0 - 1) < 0.03
    e = metrics.energy(out)
    assert abs(e["ratio_max"] - 1) < 0.01


@pytest.mark.validation
def test_free_round_elastic_bar_form_8_contact_time_within_3_percent(tmp_path):
    """decks/elastic_bar_round.yaml (free lateral surface, nu = 0): FORM 8 corrects the surface deficit
    (contact 0.985 of 2L/c; FORM 0 and 7 1.13). Its rebound, 0.951 v0 (FORM 0: 0.959), misses the
    issue's 0.97: 2 % of the energy goes to the stonewall as the first layer, on the wall at t = 0, is
    stopped (docs/formulations.md)."""
    out = tmp_path / "round8"
    api.run(DECKS / "elastic_bar_round.yaml", out, ["CONTROL_SPH.FORM=8"], fields=False, overwrite=True)
    m = metrics.run_metrics(out)
    assert abs(m["contact_duration"] / (100.0 / C_BAR) - 1) < 0.03
    assert m["rebound_velocity"] > 0.94 * 1000.0


SPC_DECK = """
CONTROL_TERMINATION: {ENDTIM: 1.0e-6}
CONTROL_SPH: {FORM: %d}
SECTION_SPH: {SECID: 1}
MAT_ELASTIC: {MID: 1, RO: 7.85e-9, E: 2.0e5, PR: 0.3}
PART: {PID: 1, SECID: 1, MID: 1}
DEFINE_SPH_MESH_BOX: {XMIN: 0.0, YMIN: 0.0, ZMIN: 0.0, XLEN: 4.0, YLEN: 4.0, ZLEN: 4.0, IPID: 1, NX: 4, NY: 4, NZ: 4}
INITIAL_VELOCITY_GENERATION: {ID: 1, STYP: 2, VX: 1.0e4, OMEGA: 2.0e4, NX: 0.0, NY: 0.0, NZ: 1.0, XC: 2.0, YC: 2.0}
BOUNDARY_SPC_NODE: [[1, 0, 1, 1, 1]]
"""


@pytest.mark.parametrize("form", [7, 8])
def test_spc_and_initial_velocity_generation_act_on_the_total_lagrangian_body(tmp_path, form):
    from sphrun.deck.yamlfile import read_yaml_string
    from sphrun.model.build import build_model

    model = build_model(read_yaml_string(SPC_DECK % form))
    v0 = model.particles.v.copy()
    assert np.abs(v0[:, 1]).max() > 0  # the rotation part of the generated velocity
    res = Integrator(model).run()
    st = res.state
    assert res.stop_reason == "endtim"
    assert np.array_equal(st.x[0], model.particles.x[0]) and np.all(st.v[0] == 0)  # particle id 1 fixed
    assert not np.array_equal(st.x[1], model.particles.x[1])
    assert np.isfinite(st.v).all() and np.abs(st.v).max() < 2 * np.abs(v0).max()


@pytest.mark.validation
@pytest.mark.parametrize("form", [7, 8])
def test_paper_taylor_bar_energy_ratio_within_1_percent(tmp_path, form):
    """The paper's Taylor bar to 3 ms (16-22 thousand cycles): the energy ratio, hourglass energy included,
    stays within 1 % (validation/report.md, taylor_bar_tl)."""
    out = tmp_path / f"tb{form}"
    res = api.run(DECKS / "taylor_bar.yaml", out, [f"CONTROL_SPH.FORM={form}"], fields=False, overwrite=True)
    assert res.stop_reason == "endtim"
    g = metrics.glstat(out)
    r = g["total energy / initial energy"]
    assert np.abs(r - 1).max() < 0.01
    assert g["hourglass energy"][-1] > 0  # booked, and part of the balance
