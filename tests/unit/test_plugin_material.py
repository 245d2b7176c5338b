"""Adding a material is one model object, one registry line and its keyword table: shown here by a
test-only material (a linear viscous fluid) registered from this module and run on a small deck.

The material: deviatoric stress s = 2 MU D' (Newtonian, instantaneous), pressure by the hypo-elastic
rate p <- p - K tr(D) dt. The deck stretches a block uniformly, v = EDOT (x - x_c) e_x, with no
artificial viscosity, so the acceleration at t = 0 is zero and v^(1/2) = v^0. The rate pass of the
first cycle is at x^1 = x^0 + dt v^0, where the velocity field is still linear with
dv_x/dx = EDOT / (1 + EDOT dt); the renormalised FORM 1 reproduces a linear field's gradient exactly,
at the free surfaces too. Hence after one cycle every particle has, by hand,
    s_xx = 4/3 MU D, s_yy = s_zz = -2/3 MU D, p = -K D dt,   D = EDOT / (1 + EDOT dt).
"""

from __future__ import annotations

import numpy as np
import pytest
from numba import njit, prange

from sphrun.deck import REGISTRY as KEYWORDS
from sphrun.deck.schema import TITLE_OPTION, F, I, Keyword, card
from sphrun.deck.yamlfile import read_yaml_string
from sphrun.materials import registry
from sphrun.materials.base import MaterialModel, common_props, value
from sphrun.materials.layout import P_K, P_MAT_FIRST
from sphrun.model.build import build_model
from sphrun.solver.integrator import Integrator

KIND = 9001  # not an LS-DYNA material number
P_MU = P_MAT_FIRST
# MU far below the explicit viscous limit rho h^2 / (2 dt) ~ 1e-3 here (a larger MU dissipates more than
# the kinetic energy in one step: the energy guard then stops the run, as it should)
RO, MU, K, EDOT = 1.0e-9, 1.0e-5, 2.0e3, 1.0e3


@njit(parallel=True)  # a test's jitted code may compile uncached
def _viscous_update(props, dt, L, s, p, start, stop):
    mu, k = props[P_MU], props[P_K]
    for i in prange(start, stop):
        tr = L[i, 0, 0] + L[i, 1, 1] + L[i, 2, 2]
        for a in range(3):
            for b in range(3):
                d = 0.5 * (L[i, a, b] + L[i, b, a]) - (tr / 3.0 if a == b else 0.0)
                s[i, a, b] = 2.0 * mu * d
        p[i] -= k * tr * dt


class LinearViscous(MaterialModel):
    kind = KIND
    keyword = "MAT_TEST_VISCOUS"
    label = "linear viscous (test only)"

    def moduli(self, params, eos=None):
        return value(params, "RO"), 0.0, value(params, "K")

    def pack(self, params, eos, rho, shear_modulus, bulk_modulus):
        props = common_props(params, rho, shear_modulus, bulk_modulus)
        props[P_MU] = value(params, "MU")
        return props

    def update(self, props, dt, L, s, p, epsp, back, eps, yield_stress, failed, start, stop,
               rho=None, rho0=None, e=None, temp=None, damage=None):
        _viscous_update(props, dt, L, s, p, start, stop)

    def sound_speeds(self, props, rho, rho0, e, p, c, start, stop):
        c[start:stop] = np.sqrt(props[P_K] / rho[start:stop])


@pytest.fixture
def viscous(monkeypatch):
    kw = Keyword("MAT_TEST_VISCOUS", (card(I("MID", None, "material id", required=True),
                                           F("RO", None, "mass density", required=True, gt=0.0),
                                           F("MU", None, "dynamic viscosity", required=True, ge=0.0),
                                           F("K", None, "bulk modulus", required=True, gt=0.0)),),
                 "Linear viscous fluid (test only).", "material", options=(TITLE_OPTION,), repeat=False,
                 id_field="MID", id_space="MAT")
    monkeypatch.setitem(KEYWORDS.keywords, kw.name, kw)  # its keyword table
    monkeypatch.setitem(registry.REGISTRY, KIND, LinearViscous())  # its registry line


DECK = f"""TITLE: stretched viscous block
CONTROL_TERMINATION: {{ENDCYC: 1, ENDTIM: 1.0}}
CONTROL_SPH: {{FORM: 1}}
CONTROL_BULK_VISCOSITY: {{Q1: 0.0, Q2: 0.0}}
SECTION_SPH: {{SECID: 1, CSLH: 1.2}}
MAT_TEST_VISCOUS: {{MID: 1, RO: {RO!r}, MU: {MU!r}, K: {K!r}}}
PART: {{PID: 1, SECID: 1, MID: 1}}
DEFINE_SPH_MESH_BOX: {{XMIN: 0.0, YMIN: 0.0, ZMIN: 0.0, XLEN: 6.0, YLEN: 4.0, ZLEN: 4.0, IPID: 1, NX: 6, NY: 4, NZ: 4}}
"""


def test_a_registered_material_runs_and_gives_the_hand_stress(viscous):
    model = build_model(read_yaml_string(DECK, name="viscous.yaml"))
    assert model.parts[0].material.kind == KIND
    x0 = model.particles.x
    model.particles.v[:] = 0.0
    model.particles.v[:, 0] = EDOT * (x0[:, 0] - x0[:, 0].mean())  # uniform stretching along x
    run = Integrator(model)
    res = run.run()
    assert res.stop_reason == "endcyc" and res.cycles == 1
    st = res.state
    dt = st.dt
    d = EDOT / (1.0 + EDOT * dt)  # dv_x/dx at x^1 (hand, module docstring)
    n = len(x0)
    assert np.allclose(st.s[:, 0, 0], 4.0 / 3.0 * MU * d, rtol=1e-9, atol=0)
    assert np.allclose(st.s[:, 1, 1], -2.0 / 3.0 * MU * d, rtol=1e-9, atol=0)
    assert np.allclose(st.s[:, 2, 2], -2.0 / 3.0 * MU * d, rtol=1e-9, atol=0)
    assert np.abs(st.s[:, 0, 1]).max() < 1e-9 * MU * d  # no shear in a pure stretch
    assert np.allclose(st.p, np.full(n, -K * d * dt), rtol=1e-9, atol=0)
    # the step came from the model's own wave speed: c = sqrt(K / rho) (sph-theory §13.1, h/(c + |v|))
    c = np.sqrt(K / RO)
    h0 = model.particles.h0
    assert st.dt_controlled_by.kind == "sph"
    assert dt == pytest.approx(0.9 * float(np.min(h0 / (c + np.abs(model.particles.v[:, 0])))), rel=1e-12)  # TSSFAC 0.9
