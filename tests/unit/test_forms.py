"""CONTROL_SPH FORM 0-6 (sphrun.sph.forms): linear consistency of the renormalised forms at free
surfaces, exact momentum conservation of every form, the guarded inverse, the free round elastic bar
(contact time against 2L/c), a short Taylor bar for every form, and what check / the run log say."""

import json
import math
from pathlib import Path

import numba
import numpy as np
import pytest
from click.testing import CliRunner

from sphrun import api
from sphrun.cli import cli, main
from sphrun.errors import ModelError
from sphrun.kernels import CUBIC, QUINTIC, support
from sphrun.post import metrics
from sphrun.sph import forms
from sphrun.sph.neighbours import search
from sphrun.sph.rates import pair_forces, pair_velocity_gradient, renormalisation

ROOT = Path(__file__).resolve().parents[2]
DECKS = ROOT / "decks"
RUNNING = [0, 1, 2, 3, 5, 6]
RENORMALISED = [1, 3, 6]


def _cloud(n=8, jitter=0.25, seed=0, mixed_kernels=False):
    """A jittered cubic lattice (a cube with faces, edges and corners), mixed h, m, rho."""
    rng = np.random.default_rng(seed)
    g = np.arange(n) + 0.5
    x = np.stack(np.meshgrid(g, g, g, indexing="ij"), -1).reshape(-1, 3)
    x = x + rng.uniform(-jitter, jitter, x.shape)
    N = len(x)
    h = rng.uniform(1.1, 1.4, N)
    kid = (np.where(rng.random(N) < 0.5, CUBIC, QUINTIC) if mixed_kernels else np.full(N, CUBIC)).astype(np.int64)
    reach = np.array([support(k) for k in kid]) * h
    nbr, cnt = search(x, reach, np.ones(N, dtype=np.int64), np.ones(N, dtype=bool), N, 0, 0.0, 64)
    m = rng.uniform(0.8, 1.2, N) * 7.85e-9
    rho = rng.uniform(0.9, 1.1, N) * 7.85e-9
    return x, h, kid, nbr, cnt, m, rho, rng


def _B(F, x, m, rho, h, kid, nbr, cnt):
    n = len(x)
    B = np.zeros((n, 3, 3))
    status = np.zeros(n, dtype=np.int64)
    renormalisation(n, x, m, rho, h, kid, np.ones(n, dtype=bool), nbr, cnt, F.symmetric_h, F.fluid,
                    forms.MIN_NEIGHBOURS, forms.COND_MAX, B, status)
    return B, status


def test_spec_is_three_switches():
    assert [(f, forms.spec(f).symmetric_h, forms.spec(f).fluid, forms.spec(f).renormalise) for f in RUNNING] == [
        (0, False, False, False), (1, False, False, True), (2, True, False, False), (3, True, False, True),
        (5, True, True, False), (6, True, True, True)]
    for f in (4, 9, 11):
        with pytest.raises(ValueError):
            forms.spec(f)
    assert forms.spec(5).interpretation and forms.spec(6).interpretation and not forms.spec(1).interpretation


def test_renormalised_gradient_of_linear_field_is_exact_at_free_surfaces():
    x, h, kid, nbr, cnt, m, rho, _ = _cloud()
    n = len(x)
    A = np.array([[0.3, -0.2, 0.1], [0.05, -0.4, 0.2], [0.0, 0.15, 0.25]])
    v = x @ A.T + np.array([1.0, 2.0, 3.0])
    surface = np.any((x < 1.0) | (x > 7.0), axis=1)
    corner = np.all((x < 1.0) | (x > 7.0), axis=1)
    assert surface.sum() > 250 and corner.sum() == 8
    err = {}
    for f in RUNNING:
        F = forms.spec(f)
        B, status = _B(F, x, m, rho, h, kid, nbr, cnt) if F.renormalise else (np.zeros((1, 3, 3)), None)
        L = np.zeros((n, 3, 3))
        pair_velocity_gradient(n, x, v, m, rho, h, kid, np.ones(n, dtype=bool), nbr, cnt, F.symmetric_h, F.fluid,
                               F.renormalise, B, L)
        e = np.abs(L - A).max(axis=(1, 2)) / np.abs(A).max()
        err[f] = (e[surface].max(), e[~surface].max())
        if F.renormalise:
            assert not status.any()  # no fallback anywhere on this cloud, corners included
            assert e.max() < 1e-12, (f, e.max())  # exact to round-off, surfaces included
    for f in (0, 2, 5):  # uncorrected forms: visibly wrong at the surface (kernel deficiency)
        assert err[f][0] > 0.3, (f, err[f])
        assert err[f][1] > 1e-3  # and not exact inside an irregular set either


def test_guarded_inverse_falls_back_on_degenerate_neighbourhoods():
    # a straight line of particles (rank-1 moment matrix) and a single-layer plate (rank 2)
    line = np.stack([np.arange(10.0), np.zeros(10), np.zeros(10)], 1)
    g = np.arange(6.0)
    plate = np.stack(np.meshgrid(g, g, [0.0], indexing="ij"), -1).reshape(-1, 3)
    for x in (line, plate):
        n = len(x)
        h = np.full(n, 1.2)
        kid = np.zeros(n, dtype=np.int64)
        nbr, cnt = search(x, 2.0 * h, np.ones(n, dtype=np.int64), np.ones(n, dtype=bool), n, 0, 0.0, 64)
        B, status = _B(forms.spec(1), x, np.ones(n), np.ones(n), h, kid, nbr, cnt)
        assert status.all()
        assert np.array_equal(B, np.broadcast_to(np.eye(3), B.shape))


@pytest.mark.parametrize("form", [1, 2, 3, 5, 6])
def test_momentum_is_conserved_to_round_off_with_mixed_h_rho_and_kernels(form):
    F = forms.spec(form)
    x, h, kid, nbr, cnt, m, rho, rng = _cloud(jitter=0.2, seed=1, mixed_kernels=True)
    n = len(x)
    s = rng.normal(size=(n, 3, 3)) * 100.0
    s = 0.5 * (s + s.transpose(0, 2, 1))
    s -= np.eye(3) * np.trace(s, axis1=1, axis2=2)[:, None, None] / 3
    p = rng.normal(size=n) * 50.0
    v = rng.normal(size=(n, 3)) * 1e3
    B = _B(F, x, m, rho, h, kid, nbr, cnt)[0] if F.renormalise else np.zeros((1, 3, 3))
    acc, heat = np.zeros((n, 3)), np.zeros(n)
    pair_forces(n, x, v, m, rho, h, kid, s, p, np.full(n, 5e6), np.ones(n, dtype=bool), nbr, cnt, 1.0, 2.0,
                F.symmetric_h, F.fluid, F.renormalise, B, acc, heat)
    total = (m[:, None] * acc).sum(axis=0)
    scale = (m[:, None] * np.abs(acc)).sum(axis=0)
    assert np.all(np.abs(total) <= 1e-12 * scale)
    assert np.all(heat >= -1e-30)


def test_renormalised_forces_independent_of_thread_count():
    F = forms.spec(6)
    x, h, kid, nbr, cnt, m, rho, rng = _cloud(seed=3)
    n = len(x)
    s = rng.normal(size=(n, 3, 3))
    s = 0.5 * (s + s.transpose(0, 2, 1))
    B = _B(F, x, m, rho, h, kid, nbr, cnt)[0]
    args = (n, x, np.sin(x), m, rho, h, kid, s, np.linspace(0, 3, n), np.ones(n), np.ones(n, dtype=bool), nbr, cnt,
            0.5, 1.0, F.symmetric_h, F.fluid, F.renormalise, B)
    old = numba.get_num_threads()
    out = []
    try:
        for t in (1, numba.config.NUMBA_NUM_THREADS):
            numba.set_num_threads(t)
            a, q = np.zeros((n, 3)), np.zeros(n)
            pair_forces(*args, a, q)
            out.append((a, q))
    finally:
        numba.set_num_threads(old)
    assert np.array_equal(out[0][0], out[1][0]) and np.array_equal(out[0][1], out[1][1])


# -- the free round elastic bar (decks/elastic_bar_round.yaml): nu = 0, so c = sqrt(E/rho) exactly --
RHO, E, V0, L, R = 7.87e-9, 2.05e5, 1000.0, 50.0, 5.0
C_BAR = math.sqrt(E / RHO)


def _round_bar(form, tmp_path):
    out = tmp_path / f"round_{form}"
    res = api.run(DECKS / "elastic_bar_round.yaml", out, [f"CONTROL_SPH.FORM={form}"], fields=False, overwrite=True)
    assert res.stop_reason == "endtim"
    return metrics.contact(out)["contact_duration"] / (2 * L / C_BAR), out


def test_round_elastic_bar_contact_time_form_1_within_3_percent_form_0_long(tmp_path):
    r1, out = _round_bar(1, tmp_path)
    r0, _ = _round_bar(0, tmp_path)
    assert abs(r1 - 1) < 0.03, r1  # recorded: 0.986
    assert r0 > 1.08, r0  # FORM 0: the deficient surface gradient makes the bar soft (recorded: 1.130)
    e = metrics.energy(out)
    assert abs(e["ratio_min"] - 1) < 0.03 and abs(e["ratio_max"] - 1) < 0.03
    assert metrics.rebound_velocity(out)[0] > 0.9 * V0


@pytest.mark.validation
@pytest.mark.parametrize("form", [2, 3, 5, 6])
def test_round_elastic_bar_contact_time_other_forms(form, tmp_path):
    r, _ = _round_bar(form, tmp_path)
    if forms.spec(form).renormalise:
        assert abs(r - 1) < 0.03, r  # recorded: 0.986 (FORM 3, 6)
    else:
        assert r > 1.08, r  # recorded: 1.130 (FORM 2, 5: h and rho stay uniform, so they equal FORM 0)


# -- every form on the Taylor bar ----------------------------------------------------------------------
@pytest.mark.parametrize("form", RUNNING)
def test_short_taylor_bar_every_form(form, tmp_path):
    out = tmp_path / f"tb{form}"
    res = api.run(DECKS / "taylor_bar.yaml", out, [f"CONTROL_SPH.FORM={form}", "CONTROL_TERMINATION.ENDCYC=30"],
                  fields=False, overwrite=True)
    st = res.state
    assert res.stop_reason == "endcyc" and res.cycles == 30
    assert np.isfinite(st.x).all() and np.isfinite(st.v).all() and np.isfinite(st.s).all()
    assert abs(st.energy_ratio - 1) < 0.02
    assert st.v[st.x[:, 0] < 1.0, 0].mean() > -1.9e5  # the impact face is being stopped
    log = (out / "run.log").read_text()
    assert f"CONTROL_SPH FORM {form}: {forms.spec(form).name}" in log
    if forms.spec(form).interpretation:
        assert "sphrun's interpretation" in log


@pytest.mark.validation
@pytest.mark.parametrize("form", RUNNING)
def test_full_taylor_bar_every_form(form, tmp_path):
    """The paper case (0.003 s, ~5-15 min each). Numbers next to the paper's Table 2: docs/formulations.md."""
    out = tmp_path / f"tb{form}"
    res = api.run(DECKS / "taylor_bar.yaml", out, [f"CONTROL_SPH.FORM={form}"], fields=False, overwrite=True)
    assert res.stop_reason == "endtim"
    assert abs(metrics.energy(out)["ratio_final"] - 1) < 0.01  # recorded: 0.9949-1.0005
    q = _taylor_quantities(out)
    # the paper gives no material constants, gap or definition of head and tail (paper-tables.yaml):
    # sanity bands only; recorded values are 50.6-51.2 / 45.7-47.0 mm and 30-33 / 31-33 m/s
    assert 30.0 < q["tail_ux_max"] < q["head_ux_max"] < 60.0
    assert 1.5e4 < q["head_vx_max"] < 5.0e4 and 1.5e4 < q["tail_vx_max"] < 5.0e4


def _taylor_quantities(out) -> dict:
    """head/tail UX_max = max over time of |x-displacement|, VX_max = max over time of the x-velocity."""
    h, t = metrics.history(out, "head"), metrics.history(out, "tail")
    return {"head_ux_max": float(np.abs(h["x-disp"]).max()), "head_vx_max": float(h["x-vel"].max()),
            "tail_ux_max": float(np.abs(t["x-disp"]).max()), "tail_vx_max": float(t["x-vel"].max())}


# -- what the user is told -------------------------------------------------------------------------------
def test_check_names_the_formulation_and_its_reference():
    deck = str(DECKS / "taylor_bar.yaml")
    for form, words in ((1, "Randles & Libersky 1996"), (2, "Hernquist & Katz 1989"), (5, "Liu & Liu 2003"),
                        (0, "Libersky & Petschek 1991")):
        res = CliRunner().invoke(cli, ["check", deck, "--set", f"CONTROL_SPH.FORM={form}", "--json"])
        assert res.exit_code == 0, res.output
        rep = json.loads(res.output[res.output.index("{"):])
        assert rep["form"] == form and words in rep["form_name"]
        assert any(i.startswith(f"CONTROL_SPH FORM {form}:") for i in rep["interpretations"])
        text = CliRunner().invoke(cli, ["check", deck, "--set", f"CONTROL_SPH.FORM={form}"]).output
        assert f"FORM {form}: {forms.spec(form).name}" in text
    rep = api.check(DECKS / "taylor_bar.yaml", ["CONTROL_SPH.FORM=6"])
    assert "sphrun's interpretation" in rep["form_name"] and "Bonet & Lok 1999" in rep["form_name"]


def test_form_4_is_refused_with_the_reason():
    with pytest.raises(ModelError) as ei:
        api.build(DECKS / "taylor_bar.yaml", ["CONTROL_SPH.FORM=4"])
    e = ei.value
    assert e.field == "FORM" and "not supported" in str(e) and "does not publish" in str(e)
    assert main(["check", str(DECKS / "taylor_bar.yaml"), "--set", "CONTROL_SPH.FORM=4"]) == 2


def test_kernel_form_combination_forbidden_by_lsdyna_warns_and_runs():
    assert forms.kernel_conflict(2, 1) and forms.kernel_conflict(5, 1) and forms.kernel_conflict(3, 2)
    assert forms.kernel_conflict(1, 1) is None and forms.kernel_conflict(6, 3) is None
    assert forms.kernel_conflict(2, 0) is None
    _, model, _ = api.build(DECKS / "taylor_bar.yaml", ["CONTROL_SPH.FORM=2", "SECTION_SPH.SPHKERN=1",
                                                         "CONTROL_TERMINATION.ENDCYC=2"])
    assert any("SPHKERN 1 (quintic spline) with FORM 2" in i for i in model.interpretations)
    from sphrun.solver.integrator import Integrator

    res = Integrator(model).run()
    assert res.stop_reason == "endcyc" and np.isfinite(res.state.v).all()
