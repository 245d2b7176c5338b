"""The Model: what the solver runs, with every LS-DYNA name already turned into physics.

Frozen dataclasses for the small things (controls, parts, sections, materials, walls ...) and
structure-of-arrays NumPy containers for particles, nodes and hexahedra. After
:func:`sphrun.model.build.build_model` nothing sees a keyword name or a string switch: choices are
integers (FORM, kernel id, material and EOS type codes) and arrays.

Layout rules the solver relies on:

* particles are stored part by part (each part a contiguous slice ``Part.start:Part.stop``), in id
  order within a part; ``Particles.ids`` keeps the LS-DYNA ids (node ids of ``*ELEMENT_SPH``);
* hexahedra likewise per part; ``Hexes.nodes`` holds zero-based indices into ``Nodes``;
* lengths, masses and times are in the deck's units, never converted.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

# Material type codes are LS-DYNA's material numbers, EOS codes LS-DYNA's EOS numbers: defined once, in
# sphrun.materials (layout, registry), re-exported here.
from ..materials import registry as _materials
from ..materials.eos import EOS_NAMES  # noqa: F401  (re-exported)
from ..materials.layout import (EOS_GRUNEISEN, EOS_LINEAR_POLYNOMIAL, EOS_NONE, MAT_ELASTIC,  # noqa: F401
                                MAT_JOHNSON_COOK, MAT_NULL, MAT_PLASTIC_KINEMATIC)
from ..sph.forms import FormSpec

MATERIAL_NAMES = {m.kind: m.label for m in _materials.models()}

SPH, SOLID = "sph", "solid"


@dataclass(frozen=True)
class Control:
    """Global controls, defaults resolved (``*CONTROL_TERMINATION/TIMESTEP/SPH/BULK_VISCOSITY/...``)."""

    endtim: float
    endcyc: int = 0
    dtmin: float = 0.0
    endeng: float = 0.0
    dtinit: float = 0.0
    tssfac: float = 0.9
    erode: int = 0
    # CONTROL_SPH
    ncbs: int = 1
    sph_death: float = 1.0e20
    idim: int = 3
    nmneigh: int = 150
    form: int = 0
    sph_start: float = 0.0
    maxv: float = 1.0e15
    cont: int = 0
    deriv: int = 0
    ini: int = 0
    ierod: int = 0
    icont: int = 0
    iavis: int = 0
    isymp: int = 100
    ithk: int = 0
    # artificial viscosity (Monaghan): alpha linear, beta quadratic
    av_alpha: float = 0.06
    av_beta: float = 1.5
    # SPHRUN_CONTROL_SPH
    as_eps: float = 0.0
    as_n: float = 4.0
    xsph: float = 0.0
    tl_hg: float = 0.0  # FORM 7/8 hourglass-control coefficient (SPHRUN_CONTROL_SPH HGTL)
    tl_hg_type: int = 1  # FORM 7/8 hourglass force of yielded pairs: 1 stiffness, 2 viscous, 3 yielding (HGTYP)
    tl_update: int = 0  # FORM 7/8 reference update every N cycles (TLUPD; 0 off)
    tl_strain: float = 0.0  # FORM 7/8 reference update when |F - I| exceeds it (TLSTRN; 0 off)
    diss: int = 0  # SPH pair dissipation (DISS): 0 Monaghan viscosity, 1 Riemann limited, 2 Riemann unlimited
    rs_eta: float = 0.0  # Riemann limiter slope (RSETA for DISS 1; 0 = no limiter, DISS 2; unused for DISS 0)
    b_max: float = 0.0  # BMAX: eigenvalues of the correction B kept in [1/b_max, b_max] (0 = unbounded)
    # SPHRUN_CONTROL_GUARDS (docs/stops.md)
    er_min: float = 0.5
    er_max: float = 2.0
    max_cycles: float = 1.0e8
    # solids
    q1: float = 1.5
    q2: float = 0.06
    ihq: int = 1
    qh: float = 0.1
    hgen: int = 1
    rwen: int = 2


@dataclass(frozen=True)
class SectionSPH:
    secid: int
    cslh: float
    hmin: float
    hmax: float
    sphini: float
    death: float
    start: float
    kernel: int


@dataclass(frozen=True)
class SectionSolid:
    secid: int
    elform: int


@dataclass(frozen=True)
class Material:
    """A resolved material: its kind (LS-DYNA material number) and the packed property vector its
    material model reads (``sphrun.materials.registry.get(kind)``; slots in sphrun.materials.layout,
    the part's EOS included). LS-DYNA field names end at the builder; ``props`` is read-only."""

    mid: int
    kind: int
    rho: float
    props: np.ndarray = field(repr=False, compare=False)
    shear_modulus: float = 0.0  # G
    bulk_modulus: float = 0.0  # K (from E, nu or from the EOS)
    title: str = ""

    @property
    def name(self) -> str:
        return MATERIAL_NAMES[self.kind]

    @property
    def sound_speed(self) -> float:
        """Plane-wave (dilatational) speed sqrt((K + 4G/3)/rho), the time-step speed sphrun uses."""
        return float(np.sqrt((self.bulk_modulus + 4.0 * self.shear_modulus / 3.0) / self.rho))

    @property
    def model(self):
        """The material model (sphrun.materials.base.MaterialModel) of this kind."""
        return _materials.get(self.kind)

    def named_props(self) -> dict[str, float]:
        """The packed values by name (reports)."""
        return self.model.describe(self.props)


@dataclass(frozen=True)
class Eos:
    eosid: int
    kind: int
    params: dict


@dataclass(frozen=True)
class Part:
    pid: int
    name: str
    kind: str  # "sph" | "solid"
    material: Material
    section: SectionSPH | SectionSolid
    eos: Eos | None
    start: int  # slice of particles (sph) or hexahedra (solid)
    stop: int
    h0: float = 0.0  # sph only
    mass: float = 0.0
    volume: float = 0.0
    geometry_volume: float | None = None  # exact volume of the generating shape, when known
    hourglass: tuple[int, float] = (1, 0.1)  # (IHQ, QM) resolved
    bulk_viscosity: tuple[float, float] = (1.5, 0.06)  # (Q1, Q2) resolved

    @property
    def count(self) -> int:
        return self.stop - self.start


@dataclass
class Particles:
    """SPH particles, structure of arrays, part-contiguous."""

    ids: np.ndarray  # (N,) int64
    x: np.ndarray  # (N, 3)
    v: np.ndarray  # (N, 3)
    mass: np.ndarray  # (N,)
    volume: np.ndarray  # (N,)
    rho0: np.ndarray  # (N,)
    h0: np.ndarray  # (N,)
    part: np.ndarray  # (N,) int32 index into Model.parts
    spacing: np.ndarray = None  # (N,) lattice pitch of generated particles, else V^(1/3)

    def __post_init__(self) -> None:
        if self.spacing is None:
            self.spacing = np.cbrt(self.volume)

    def __len__(self) -> int:
        return len(self.ids)


@dataclass
class Nodes:
    ids: np.ndarray  # (M,) int64
    x: np.ndarray  # (M, 3)
    v: np.ndarray  # (M, 3)

    def __len__(self) -> int:
        return len(self.ids)


@dataclass
class Hexes:
    ids: np.ndarray  # (E,) int64
    nodes: np.ndarray  # (E, 8) int64, zero-based into Nodes
    part: np.ndarray  # (E,) int32 index into Model.parts
    volume: np.ndarray  # (E,)

    def __len__(self) -> int:
        return len(self.ids)


@dataclass(frozen=True)
class Wall:
    """``*RIGIDWALL_PLANAR``: a kinematic planar wall; ``normal`` unit, from the wall into the body."""

    wid: int
    point: tuple[float, float, float]
    normal: tuple[float, float, float]
    fric: float
    birth: float
    death: float
    particles: np.ndarray = field(repr=False, compare=False)  # tracked particle indices
    nodes: np.ndarray = field(repr=False, compare=False)  # tracked FEM node indices
    finite: tuple | None = None  # (l unit vector, m unit vector, LENL, LENM)
    moving: tuple | None = None  # (mass, v0)
    forces: bool = False
    title: str = ""
    ghost: bool = False  # *SPHRUN_RIGIDWALL_GHOST: mirror particles while in contact (contact.ghostwall)


@dataclass(frozen=True)
class SymmetryPlane:
    point: tuple[float, float, float]
    normal: tuple[float, float, float]  # unit, into the body


@dataclass(frozen=True)
class Spc:
    """Fixed translational dofs: indices into particles or nodes, and a (k, 3) bool mask."""

    particles: np.ndarray
    particle_dofs: np.ndarray
    nodes: np.ndarray
    node_dofs: np.ndarray


@dataclass(frozen=True)
class Curve:
    lcid: int
    x: np.ndarray
    y: np.ndarray


@dataclass(frozen=True)
class HistoryPoint:
    name: str
    id: int
    kind: str  # "sph" | "node"
    index: int
    distance: float = 0.0  # from the requested position (SPHRUN_HISTORY_POINT), 0 for ids


@dataclass(frozen=True)
class Outputs:
    """Output cadences from the DATABASE cards (0 = not requested)."""

    glstat: float = 0.0
    matsum: float = 0.0
    rwforc: float = 0.0
    nodout: float = 0.0
    sphout: float = 0.0
    d3plot: float = 0.0
    d3dump: int = 0  # cycles between restart dumps (*DATABASE_BINARY_D3DUMP DT, LS-DYNA's CYCL)
    history: tuple[HistoryPoint, ...] = ()
    history_sph: tuple[int, ...] = ()  # particle indices for sphout


@dataclass
class Model:
    title: str
    control: Control
    parts: list[Part]
    particles: Particles
    nodes: Nodes
    hexes: Hexes
    walls: list[Wall]
    symmetry: list[SymmetryPlane]
    spc: Spc
    curves: dict[int, Curve]
    outputs: Outputs
    interpretations: list[str]
    source: str = ""
    #: the SPH formulation (CONTROL_SPH FORM) resolved once by the builder; None when the model has no
    #: SPH parts (FORM then has no effect, sphrun.model.controls)
    formulation: FormSpec | None = None
    #: *CONTROL_UNITS as written ({"LENGTH", "TIME", "MASS", "TEMP"}), None without the card (sphrun.units)
    units: dict | None = None

    def part(self, pid: int) -> Part:
        for p in self.parts:
            if p.pid == pid:
                return p
        raise KeyError(pid)

    @property
    def sph_parts(self) -> list[Part]:
        return [p for p in self.parts if p.kind == SPH]

    @property
    def solid_parts(self) -> list[Part]:
        return [p for p in self.parts if p.kind == SOLID]

    def state_bytes(self) -> int:
        arrays = [self.particles.ids, self.particles.x, self.particles.v, self.particles.mass,
                  self.particles.volume, self.particles.rho0, self.particles.h0, self.particles.part,
                  self.nodes.ids, self.nodes.x, self.nodes.v, self.hexes.ids, self.hexes.nodes,
                  self.hexes.part, self.hexes.volume]
        return int(sum(a.nbytes for a in arrays))
