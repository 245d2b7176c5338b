"""Parts and their bodies: SPH particles and FEM hexahedra from the deck, stored part by part.

* particles come from ``*ELEMENT_SPH`` (positions from ``*NODE``; MASS > 0 a mass, < 0 a volume,
  NEND generating NID..NEND), ``*DEFINE_SPH_MESH_BOX`` and ``*SPHRUN_SPH_CYLINDER``; generated ids
  start one past the largest id so far (1 for the first generator) unless NID1 is given;
* hexahedra from ``*ELEMENT_SOLID`` and ``*SPHRUN_SOLID_CYLINDER``;
* mass rule of the generators: m = ρ · (exact geometric volume) / N;
* h0 per SPH part: SPHINI, or CSLH × the part's largest nearest-neighbour distance
  (:mod:`sphrun.sph.smoothing`); bounds HMIN·h0, HMAX·h0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..deck import Deck, Entry
from ..errors import ModelError, Where
from . import generate, library
from .context import Builder
from .model import SOLID, SPH, Control, Hexes, Nodes, Part, Particles, SectionSPH

# Planned bytes of solver state per particle (positions, velocities, stresses, neighbour lists ...):
# used to refuse a generator whose particles would not fit in memory before allocating them.
BYTES_PER_PARTICLE = 1024
BYTES_PER_NODE = 256


class PartRefs:
    """The ``*PART`` cards by PID, their references (SECID, MID, EOSID, HGID) checked."""

    def __init__(self, deck: Deck, sections: dict, mats: dict, eoss: dict):
        self.sections = sections
        self.entries: dict[int, Entry] = {}
        for e in deck.find("PART"):
            if e["SECID"] not in sections:
                raise e.error(f"section {e['SECID']} is not defined", "SECID",
                              expected="the SECID of a *SECTION_SPH or *SECTION_SOLID", cls=ModelError)
            if e["MID"] not in mats:
                raise e.error(f"material {e['MID']} is not defined", "MID",
                              expected="the MID of a *MAT_ keyword", cls=ModelError)
            if e["EOSID"] and e["EOSID"] not in eoss:
                raise e.error(f"equation of state {e['EOSID']} is not defined", "EOSID",
                              expected="the EOSID of an *EOS_ keyword, or 0", cls=ModelError)
            if e["HGID"] and not any(h["HGID"] == e["HGID"] for h in deck.find("HOURGLASS")):
                raise e.error(f"hourglass control {e['HGID']} is not defined", "HGID",
                              expected="the HGID of an *HOURGLASS, or 0", cls=ModelError)
            self.entries[e["PID"]] = e
        if not self.entries:
            raise ModelError("the deck defines no *PART", Where(deck.source), "PART",
                             expected="at least one *PART with a section and a material")

    def part_of(self, pid: int, e: Entry, field: str, where: Where | None = None, kind: str = SPH) -> Entry:
        """The part ``pid`` that card ``e`` names in ``field``; it must exist and be of ``kind``."""
        pe = self.entries.get(pid)
        if pe is None:
            raise ModelError(f"part {pid} is not defined", where or e.where_of(field), e.full_name, field,
                             expected="the PID of a *PART")
        sec = self.sections[pe["SECID"]][0]
        is_sph = isinstance(sec, SectionSPH)
        if (kind == SPH) != is_sph:
            want = "*SECTION_SPH" if kind == SPH else "*SECTION_SOLID"
            raise ModelError(f"part {pid} has section {pe['SECID']}, which is not a {want}",
                             where or e.where_of(field), e.full_name, field,
                             expected=f"a part whose section is a {want}")
        return pe


@dataclass
class Geometry:
    """Particles and hexahedra as the deck gives them (lists of blocks, not yet sorted by part)."""

    node_rows: list
    node_index: dict
    node_x: np.ndarray
    max_id: int
    max_eid: int = 0
    p_ids: list = field(default_factory=list)
    p_x: list = field(default_factory=list)
    p_mass: list = field(default_factory=list)
    p_vol: list = field(default_factory=list)
    p_pid: list = field(default_factory=list)
    p_spacing: list = field(default_factory=list)
    geometry_volume: dict = field(default_factory=dict)
    used_as_particle: set = field(default_factory=set)
    h_ids: list = field(default_factory=list)
    h_nodes: list = field(default_factory=list)  # node *ids*
    h_pid: list = field(default_factory=list)
    fem_node_ids: list = field(default_factory=lambda: [np.zeros(0, dtype=np.int64)])
    fem_node_x: list = field(default_factory=lambda: [np.zeros((0, 3))])

    def next_id(self, start: int) -> int:
        return start if start > 0 else self.max_id + 1

    def add_generated(self, x, first, pid, vol_total, rho) -> None:
        n = len(x)
        self.p_ids.append(np.arange(first, first + n, dtype=np.int64))
        self.p_x.append(x)
        self.p_vol.append(np.full(n, vol_total / n))
        self.p_mass.append(np.full(n, rho * (vol_total / n)))
        self.p_pid.append(np.full(n, pid, dtype=np.int64))


def read_geometry(b: Builder, refs: PartRefs, mats: dict) -> Geometry:
    """Every particle and hexahedron of the deck (*NODE, *ELEMENT_SPH/SOLID and the generators)."""
    deck = b.deck
    node_rows = [(r, w, e) for e in deck.find("NODE") for r, w in zip(e.rows, e.row_where)]
    node_index = {r[0]: k for k, (r, w, e) in enumerate(node_rows)}
    node_x = np.array([r[1:4] for r, w, e in node_rows], dtype=float).reshape(-1, 3)
    g = Geometry(node_rows, node_index, node_x, max(node_index, default=0))
    _element_sph(deck, g, refs, mats)
    _sph_generators(b, g, refs, mats)
    _element_solid(deck, g, refs)
    _solid_cylinders(b, g, refs)
    return g


def _element_sph(deck: Deck, g: Geometry, refs: PartRefs, mats: dict) -> None:
    for e in deck.find("ELEMENT_SPH"):
        volume_option = "VOLUME" in e.options
        for r, w in zip(e.rows, e.row_where):
            nid, pid, mass, nend = r
            pe = refs.part_of(pid, e, "PID", w)
            if nend and nend < nid:
                raise ModelError(f"NEND {nend} is smaller than NID {nid}", w, e.full_name, "NEND",
                                 expected="NEND >= NID (or 0)")
            span = (nend or nid) - nid + 1
            if span > len(g.node_index):  # some id is missing: found without allocating the range (NEND 2e9)
                k = nid
                while k in g.node_index:
                    k += 1
                raise ModelError(f"node {k} of this SPH element is not defined in *NODE (NID {nid} .. NEND {nend} "
                                 f"spans {span:,} node ids, the deck defines only {len(g.node_index):,} nodes)", w,
                                 e.full_name, "NEND", expected="an NEND within the *NODE ids")
            ids = np.arange(nid, (nend or nid) + 1, dtype=np.int64)
            missing = [int(i) for i in ids if int(i) not in g.node_index]
            if missing:
                raise ModelError(f"node {missing[0]} of this SPH element is not defined in *NODE", w,
                                 e.full_name, "NID", expected="a *NODE with that id")
            if mass == 0.0:
                raise ModelError("MASS = 0 is not allowed", w, e.full_name, "MASS",
                                 expected="> 0 a mass, < 0 a volume")
            rho = mats[pe["MID"]][0]["RO"]
            if volume_option or mass < 0:
                vol, m = abs(mass), abs(mass) * rho
            else:
                vol, m = mass / rho, mass
            idx = np.array([g.node_index[int(i)] for i in ids])
            g.p_ids.append(ids)
            g.p_x.append(g.node_x[idx])
            g.p_mass.append(np.full(len(ids), m))
            g.p_vol.append(np.full(len(ids), vol))
            g.p_pid.append(np.full(len(ids), pid, dtype=np.int64))
            g.p_spacing.append(np.full(len(ids), np.cbrt(vol)))
            g.used_as_particle.update(int(i) for i in ids)


def _sph_generators(b: Builder, g: Geometry, refs: PartRefs, mats: dict) -> None:
    deck = b.deck
    for e in deck.find("DEFINE_SPH_MESH_BOX"):
        pe = refs.part_of(e["IPID"], e, "IPID")
        if e["IDSEG"]:
            b.unsupported(e, "IDSEG", "particle removal by a segment set (IDSEG)")
        n = generate.count_sph_mesh_box(e["NX"], e["NY"], e["NZ"])
        b.check_memory(e, n, BYTES_PER_PARTICLE, "particles")
        x = generate.sph_mesh_box(e["XMIN"], e["YMIN"], e["ZMIN"], e["XLEN"], e["YLEN"], e["ZLEN"],
                                  e["NX"], e["NY"], e["NZ"])
        vol_total = e["XLEN"] * e["YLEN"] * e["ZLEN"]
        first = g.next_id(0)
        g.add_generated(x, first, e["IPID"], vol_total, mats[pe["MID"]][0]["RO"])
        g.p_spacing.append(np.full(len(x), np.cbrt(vol_total / len(x))))
        g.geometry_volume[e["IPID"]] = g.geometry_volume.get(e["IPID"], 0.0) + vol_total
        g.max_id = max(g.max_id, first + len(x) - 1)
        b.note(f"DEFINE_SPH_MESH_BOX (line {e.where.line}): {len(x)} particles at cell centres, ids "
               f"{first}-{first + len(x) - 1}, mass = RO x box volume / N")

    for e in deck.find("SPHRUN_SPH_CYLINDER"):
        pe = refs.part_of(e["PID"], e, "PID")
        try:
            n = generate.count_sph_cylinder(e["R"], e["L"], e["PITCH"])
            b.check_memory(e, n, BYTES_PER_PARTICLE, "particles")
            x = generate.sph_cylinder((e["XO"], e["YO"], e["ZO"]), (e["AX"], e["AY"], e["AZ"]), e["R"], e["L"],
                                      e["PITCH"])
        except ValueError as exc:
            raise e.error(str(exc), "PITCH" if "pitch" in str(exc).lower() else "R", cls=ModelError) from None
        vol_total = math.pi * e["R"] ** 2 * e["L"]
        first = g.next_id(e["NID1"])
        g.add_generated(x, first, e["PID"], vol_total, mats[pe["MID"]][0]["RO"])
        g.p_spacing.append(np.full(len(x), float(e["PITCH"])))
        g.geometry_volume[e["PID"]] = g.geometry_volume.get(e["PID"], 0.0) + vol_total
        g.max_id = max(g.max_id, first + len(x) - 1)
        b.note(f"SPHRUN_SPH_CYLINDER (line {e.where.line}): {len(x)} particles, pitch {e['PITCH']:g}, ids "
               f"{first}-{first + len(x) - 1}, mass = RO pi R^2 L / N")


def _element_solid(deck: Deck, g: Geometry, refs: PartRefs) -> None:
    for e in deck.find("ELEMENT_SOLID"):
        for r, w in zip(e.rows, e.row_where):
            eid, pid, *ns = r
            refs.part_of(pid, e, "PID", w, kind=SOLID)
            bad = [n for n in ns if n not in g.node_index]
            if bad:
                raise ModelError(f"node {bad[0]} of element {eid} is not defined in *NODE", w, e.full_name,
                                 f"N{ns.index(bad[0]) + 1}", expected="a *NODE with that id")
            clash = [n for n in ns if n in g.used_as_particle]
            if clash:
                raise ModelError(f"node {clash[0]} is an SPH particle and a hexahedron node", w, e.full_name,
                                 f"N{ns.index(clash[0]) + 1}", expected="separate node ids")
            g.h_ids.append(np.array([eid], dtype=np.int64))
            g.h_nodes.append(np.array([ns], dtype=np.int64))
            g.h_pid.append(np.array([pid], dtype=np.int64))
            g.max_eid = max(g.max_eid, eid)
    if g.h_ids:
        used = sorted({int(n) for a in g.h_nodes for n in a.ravel()})
        g.fem_node_ids.append(np.array(used, dtype=np.int64))
        g.fem_node_x.append(g.node_x[[g.node_index[n] for n in used]])


def _solid_cylinders(b: Builder, g: Geometry, refs: PartRefs) -> None:
    for e in b.deck.find("SPHRUN_SOLID_CYLINDER"):
        refs.part_of(e["PID"], e, "PID", kind=SOLID)
        nn, ne = generate.count_solid_cylinder(e["NCORE"], e["MRING"], e["KLAYER"])
        b.check_memory(e, nn, BYTES_PER_NODE, "nodes")
        try:
            xn, hx = generate.solid_cylinder((e["XO"], e["YO"], e["ZO"]), (e["AX"], e["AY"], e["AZ"]), e["R"],
                                             e["L"], e["NCORE"], e["MRING"], e["KLAYER"], e["CORE"])
        except ValueError as exc:
            raise e.error(str(exc), "CORE" if "core" in str(exc).lower() else "R", cls=ModelError) from None
        n1 = g.next_id(e["NID1"])
        e1 = e["EID1"] if e["EID1"] > 0 else g.max_eid + 1
        nids = np.arange(n1, n1 + len(xn), dtype=np.int64)
        g.fem_node_ids.append(nids)
        g.fem_node_x.append(xn)
        g.h_ids.append(np.arange(e1, e1 + len(hx), dtype=np.int64))
        g.h_nodes.append(nids[hx])
        g.h_pid.append(np.full(len(hx), e["PID"], dtype=np.int64))
        g.geometry_volume[e["PID"]] = g.geometry_volume.get(e["PID"], 0.0) + math.pi * e["R"] ** 2 * e["L"]
        g.max_id = max(g.max_id, n1 + len(xn) - 1)
        g.max_eid = max(g.max_eid, e1 + len(hx) - 1)
        b.note(f"SPHRUN_SOLID_CYLINDER (line {e.where.line}): {len(xn)} nodes (ids {n1}-{n1 + len(xn) - 1}), "
               f"{len(hx)} hexahedra (ids {e1}-{e1 + len(hx) - 1}), outer nodes area-preserving")


@dataclass
class Sorted:
    """Particles and hexahedra sorted part by part (parts in PID order, ids ascending within a part)."""

    ids: np.ndarray
    x: np.ndarray
    mass: np.ndarray
    vol: np.ndarray
    ppid: np.ndarray
    spacing: np.ndarray
    nid_all: np.ndarray
    nx_all: np.ndarray
    hid: np.ndarray
    hn_idx: np.ndarray
    hpid: np.ndarray
    hvol: np.ndarray
    pids_sorted: list
    part_rank: dict


def assemble(deck: Deck, g: Geometry, refs: PartRefs) -> Sorted:
    """Concatenate the blocks, check id uniqueness and element volumes, sort by part."""
    ids = np.concatenate(g.p_ids) if g.p_ids else np.zeros(0, dtype=np.int64)
    _check_unique(ids, "particle", deck)
    x = np.concatenate(g.p_x) if g.p_x else np.zeros((0, 3))
    mass = np.concatenate(g.p_mass) if g.p_mass else np.zeros(0)
    vol = np.concatenate(g.p_vol) if g.p_vol else np.zeros(0)
    ppid = np.concatenate(g.p_pid) if g.p_pid else np.zeros(0, dtype=np.int64)
    spacing = np.concatenate(g.p_spacing) if g.p_spacing else np.zeros(0)

    nid_all = np.concatenate(g.fem_node_ids)
    nx_all = np.concatenate(g.fem_node_x)
    _check_unique(np.concatenate([ids, nid_all]), "node/particle", deck)
    n_order = np.argsort(nid_all, kind="stable")
    nid_all, nx_all = nid_all[n_order], nx_all[n_order]
    nid_pos = {int(i): k for k, i in enumerate(nid_all)}
    hid = np.concatenate(g.h_ids) if g.h_ids else np.zeros(0, dtype=np.int64)
    _check_unique(hid, "element", deck)
    hn = np.concatenate(g.h_nodes) if g.h_nodes else np.zeros((0, 8), dtype=np.int64)
    hpid = np.concatenate(g.h_pid) if g.h_pid else np.zeros(0, dtype=np.int64)
    hn_idx = np.vectorize(nid_pos.__getitem__, otypes=[np.int64])(hn) if len(hn) else hn
    hvol = generate.hex_volumes(nx_all, hn_idx) if len(hn) else np.zeros(0)
    if len(hvol) and np.any(hvol <= 0):
        k = int(np.argmin(hvol))
        raise ModelError(f"hexahedron {hid[k]} has a non-positive volume {hvol[k]:.3g} (inverted or "
                         "degenerate node order)", Where(deck.source), "ELEMENT_SOLID", "N1",
                         expected="LS-DYNA node order N1-N4 one face, N5-N8 opposite, right-handed")

    pids_sorted = sorted(refs.entries)
    part_rank = {pid: k for k, pid in enumerate(pids_sorted)}
    p_order = np.lexsort((ids, np.array([part_rank[int(p)] for p in ppid], dtype=np.int64))) if len(ids) else \
        np.zeros(0, dtype=np.int64)
    ids, x, mass, vol, ppid = ids[p_order], x[p_order], mass[p_order], vol[p_order], ppid[p_order]
    spacing = spacing[p_order]
    h_order = np.lexsort((hid, np.array([part_rank[int(p)] for p in hpid], dtype=np.int64))) if len(hid) else \
        np.zeros(0, dtype=np.int64)
    hid, hn_idx, hpid, hvol = hid[h_order], hn_idx[h_order], hpid[h_order], hvol[h_order]
    return Sorted(ids, x, mass, vol, ppid, spacing, nid_all, nx_all, hid, hn_idx, hpid, hvol, pids_sorted, part_rank)


def make_parts(b: Builder, s: Sorted, g: Geometry, refs: PartRefs, library_objects: tuple,
               control: Control) -> tuple[list[Part], Particles, Nodes, Hexes]:
    """The Parts (material resolved, h0, hourglass) and the particle, node and hexahedron arrays."""
    sections, mats, eoss, eos_entries = library_objects
    parts: list[Part] = []
    h0 = np.zeros(len(s.ids))
    part_index = np.zeros(len(s.ids), dtype=np.int32)
    hex_part_index = np.zeros(len(s.hid), dtype=np.int32)
    for k, pid in enumerate(s.pids_sorted):
        pe = refs.entries[pid]
        sec, sec_e = sections[pe["SECID"]]
        me, mkind = mats[pe["MID"]]
        eos = eoss.get(pe["EOSID"]) if pe["EOSID"] else None
        mat = library.material(b, me, mkind, eos, pe, eos_entries)
        if isinstance(sec, SectionSPH):
            sel = np.nonzero(s.ppid == pid)[0]
            start, stop = (int(sel[0]), int(sel[-1]) + 1) if len(sel) else (0, 0)
            part_index[start:stop] = k
            hpart = _part_h0(b, pid, sec, sec_e, s, start, stop, control)
            h0[start:stop] = hpart
            parts.append(Part(pid, pe["HEADING"] or "", SPH, mat, sec, eos, start, stop, hpart,
                              float(s.mass[start:stop].sum()), float(s.vol[start:stop].sum()),
                              g.geometry_volume.get(pid)))
        else:
            sel = np.nonzero(s.hpid == pid)[0]
            start, stop = (int(sel[0]), int(sel[-1]) + 1) if len(sel) else (0, 0)
            hex_part_index[start:stop] = k
            hg, bvq = _hourglass_and_viscosity(b, pe, control)
            v_part = float(s.hvol[start:stop].sum())
            parts.append(Part(pid, pe["HEADING"] or "", SOLID, mat, sec, eos, start, stop, 0.0,
                              v_part * mat.rho, v_part, g.geometry_volume.get(pid), hg, bvq))
            b.note(f"PART {pid}: hourglass IHQ {hg[0]}, QM {hg[1]:g}; bulk viscosity Q1 {bvq[0]:g}, Q2 {bvq[1]:g}")

    particles = Particles(s.ids, s.x, np.zeros_like(s.x), s.mass, s.vol, s.mass / np.where(s.vol > 0, s.vol, 1.0),
                          h0, part_index, s.spacing)
    nodes = Nodes(s.nid_all, s.nx_all, np.zeros_like(s.nx_all))
    hexes = Hexes(s.hid, s.hn_idx, hex_part_index, s.hvol)
    # The density of a particle is its material's RO (mass/volume equals it by construction).
    for p in parts:
        if p.kind == SPH:
            particles.rho0[p.start:p.stop] = p.material.rho
    return parts, particles, nodes, hexes


def _part_h0(b: Builder, pid: int, sec: SectionSPH, sec_e: Entry, s: Sorted, start: int, stop: int,
             control: Control) -> float:
    if stop == start:
        b.note(f"PART {pid} has an SPH section but no particles")
        return 0.0
    try:
        hpart = _h0(sec, s.x[start:stop], s.vol[start:stop], control.ini)
    except ValueError as exc:
        raise sec_e.error(str(exc), "SPHINI", cls=ModelError) from None
    how = f"SPHINI = {sec.sphini:g}" if sec.sphini > 0 else \
        f"CSLH {sec.cslh:g} x largest nearest-neighbour distance {hpart / sec.cslh:g}" \
        if control.ini != 2 else "CSLH x (m/rho)^(1/3) (INI = 2, sphrun's choice)"
    b.note(f"PART {pid}: h0 = {hpart:g} ({how}); h in [{sec.hmin * hpart:g}, {sec.hmax * hpart:g}]")
    return hpart


def _hourglass_and_viscosity(b: Builder, pe: Entry, control: Control) -> tuple[tuple, tuple]:
    deck = b.deck
    hg = _hourglass(deck, pe, control)
    if hg[0] > 5:  # the FEM engine has IHQ 1-5 (sphrun.fem.hex8); 6-10 are LS-DYNA forms it lacks
        src = (next(h for h in deck.find("HOURGLASS") if h["HGID"] == pe["HGID"]) if pe["HGID"]
               else deck.first("CONTROL_HOURGLASS"))
        b.unsupported(src, "IHQ", f"hourglass type IHQ {hg[0]} (sphrun has IHQ 1-5)")
        hg = (1, hg[1])  # --lenient: the standard viscous form
    bvq = (control.q1, control.q2)
    if pe["HGID"]:
        he = next(h for h in deck.find("HOURGLASS") if h["HGID"] == pe["HGID"])
        bvq = (he["Q1"], he["Q2"])
    return hg, bvq


def _check_unique(ids: np.ndarray, what: str, deck: Deck) -> None:
    if len(ids) == 0:
        return
    u, counts = np.unique(ids, return_counts=True)
    if np.any(counts > 1):
        dup = int(u[np.argmax(counts > 1)])
        raise ModelError(f"{what} id {dup} is used twice (a generator's ids overlap other ids?)",
                         Where(deck.source), None, "NID1", expected="set NID1 of the generators apart")


def _h0(sec: SectionSPH, x, vol, ini: int) -> float:
    from ..sph.smoothing import initial_h

    return initial_h(x, vol, sec.cslh, sec.sphini, ini)


def _hourglass(deck: Deck, pe: Entry, control: Control) -> tuple[int, float]:
    if pe["HGID"]:
        he = next(h for h in deck.find("HOURGLASS") if h["HGID"] == pe["HGID"])
        return (he["IHQ"] or 1, he["QM"])
    return (control.ihq, control.qh)
