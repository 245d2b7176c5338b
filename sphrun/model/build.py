"""Deck -> Model: the only place that turns LS-DYNA names into physics.

Every default applied and every interpretation sphrun makes is recorded in
``Model.interpretations`` (echoed by ``sphrun check`` and the run log). Errors point at the card
and field that caused them (:class:`~sphrun.errors.ModelError`, exit code 2).

Resolution rules (sources: LS-DYNA keyword reference, conventions page):

* particles come from ``*ELEMENT_SPH`` (positions from ``*NODE``; MASS > 0 a mass, < 0 a volume,
  NEND generating NID..NEND), ``*DEFINE_SPH_MESH_BOX`` and ``*SPHRUN_SPH_CYLINDER``; generated ids
  start one past the largest id so far (1 for the first generator) unless NID1 is given;
* mass rule of the generators: m = ρ · (exact geometric volume) / N;
* h0 per SPH part: SPHINI, or CSLH × the part's largest nearest-neighbour distance
  (:mod:`sphrun.sph.smoothing`); bounds HMIN·h0, HMAX·h0;
* materials (:mod:`.library`, by their model in :mod:`sphrun.materials.registry`): G = E/(2(1+ν)),
  K = E/(3(1−2ν)); with an EOS (MAT_NULL, MAT_JOHNSON_COOK) K is the EOS's ambient isentropic bulk
  modulus ρ0 c0² (C1 + C5 E0 + C4 (C0 + C4 E0) of the linear polynomial, ρ0 C² + (A + γ0²) E0 of
  Gruneisen; C1 and ρ0 C² when E0 = 0); the card and its EOS are validated once there and packed into
  ``Material.props`` (RATEOP ≠ 0, DMODEL ≠ 0, EOS V0 ≠ 1, Gruneisen LCID … are refused, naming the card
  and field);
* the stable-time-step estimate uses the plane-wave speed c = sqrt((K + 4G/3)/ρ):
  SPH Δt = TSSFAC · min h0/(c + |v|); hexahedra Δt = TSSFAC · min L_e/(c + |v|) with
  L_e = V_e / (largest face area), as LS-DYNA's solid element;
* Monaghan viscosity: β = Q1, α = Q2 of ``*CONTROL_BULK_VISCOSITY`` unless ``*SPHRUN_CONTROL_SPH``
  overrides them (sph-theory §8.2: the mapping is sphrun's documented choice);
* physics sphrun does not implement is an error naming it; ``lenient=True`` turns the ones that
  can be ignored into warnings (recorded as interpretations).
"""

from __future__ import annotations

import math
import os

import numpy as np

from ..deck import Deck, Entry
from ..errors import ModelError, Where
from ..sph import forms as _forms
from . import generate, library
from .model import (SOLID, SPH, Control, Curve, Eos, Hexes, HistoryPoint, Material, Model, Nodes, Outputs, Part,
                    Particles, SectionSolid, SectionSPH, Spc, SymmetryPlane, Wall)

# Planned bytes of solver state per particle (positions, velocities, stresses, neighbour lists ...):
# used to refuse a generator whose particles would not fit in memory before allocating them.
BYTES_PER_PARTICLE = 1024
BYTES_PER_NODE = 256

# Words of ``sphrun check`` for each FORM, with the reference (definitions: sphrun.sph.forms).
FORM_NAMES = _forms.FORM_NAMES
FORMS_REFUSED = {9: "adaptive SPH (ASPH)", 10: "renormalised ASPH", 12: "moving-least-squares (MPP only)",
                 13: "implicit incompressible (MPP only)", 15: "enhanced fluid", 16: "enhanced fluid renormalised"}


class _Builder:
    def __init__(self, deck: Deck, lenient: bool):
        self.deck, self.lenient = deck, lenient
        self.notes: list[str] = []

    # -- helpers ---------------------------------------------------------------------------------
    def note(self, text: str) -> None:
        self.notes.append(text)

    def note_once(self, text: str) -> None:
        if text not in self.notes:
            self.notes.append(text)

    def ignored(self, where, text: str) -> None:
        """Warn and record that ``--lenient`` ignores a setting (``text`` says which)."""
        from ..log import warn

        msg = f"{where}: {text}; ignored (--lenient)"
        warn(msg)
        self.note(msg)

    def unsupported(self, e: Entry, field: str | None, what: str, ignorable: bool = True) -> None:
        if self.lenient and ignorable:
            from ..log import warn

            msg = f"{e.where_of(field) if field else e.where}: {what} is not implemented; ignored (--lenient)"
            warn(msg)
            self.note(msg)
            return
        raise e.error(f"{what} is not implemented in sphrun", field,
                      expected="a supported setting" + (" (or --lenient to ignore it)" if ignorable else ""),
                      cls=ModelError)

    # -- controls --------------------------------------------------------------------------------
    def control(self, has_sph: bool) -> Control:
        d = self.deck
        term = d.first("CONTROL_TERMINATION")
        if term is None or not term["ENDTIM"] > 0.0:
            where = term.where_of("ENDTIM") if term else Where(d.source)
            raise ModelError("a termination time ENDTIM > 0 is required", where, "CONTROL_TERMINATION",
                             "ENDTIM", expected="*CONTROL_TERMINATION with ENDTIM > 0 (or --endtim T)")
        kw = {"endtim": term["ENDTIM"], "endcyc": term["ENDCYC"], "dtmin": term["DTMIN"],
              "endeng": term["ENDENG"]}
        ts = d.first("CONTROL_TIMESTEP")
        tssfac = 0.9
        if ts is not None:
            tssfac = ts["TSSFAC"]
            if tssfac == 0.0:
                tssfac = 0.9
                self.note("CONTROL_TIMESTEP TSSFAC = 0 -> 0.90 (LS-DYNA's default)")
            if tssfac < 0.0:
                self.unsupported(ts, "TSSFAC", "TSSFAC < 0 (scale-factor curve)", ignorable=False)
            if ts["DT2MS"] != 0.0:
                self.unsupported(ts, "DT2MS", "mass scaling (DT2MS)")
            if ts["LCTM"]:
                self.unsupported(ts, "LCTM", "a maximum-time-step curve (LCTM)")
            kw.update(dtinit=ts["DTINIT"], erode=ts["ERODE"])
        else:
            self.note("no *CONTROL_TIMESTEP: TSSFAC = 0.90")
        kw["tssfac"] = tssfac
        sph = d.first("CONTROL_SPH")
        if sph is None and has_sph:
            self.note("no *CONTROL_SPH: its defaults apply (FORM 0, NCBS 1, IDIM 3)")
        elif sph is not None:
            if sph["IDIM"] in (2, -2):
                raise sph.error("2D plane-strain and axisymmetric SPH (IDIM 2, -2) are not implemented yet",
                                "IDIM", expected="IDIM 3", cls=ModelError)
            if sph["FORM"] in FORMS_REFUSED:
                raise sph.error(f"FORM {sph['FORM']} ({FORMS_REFUSED[sph['FORM']]}) is out of sphrun's scope",
                                "FORM", expected="FORM 0, 1, 2, 3, 5 or 6", cls=ModelError)
            if sph["FORM"] in _forms.REFUSED:
                raise sph.error(_forms.REFUSED[sph["FORM"]], "FORM", expected="FORM 0, 1, 2, 3, 5 or 6",
                                cls=ModelError)
            if sph["FORM"] in _forms.SPECS:
                self.note(f"CONTROL_SPH FORM {sph['FORM']}: {FORM_NAMES[sph['FORM']]}")
            for sec in d.find("SECTION_SPH"):  # SECTION_SPH SPHKERN remarks: warn and run
                why = _forms.kernel_conflict(sph["FORM"], sec["SPHKERN"])
                if why:
                    from ..log import warn

                    warn(f"{sec.where_of('SPHKERN')}: {why}")
                    self.note(f"section {sec['SECID']}: {why}")
            if sph["BOXID"]:
                self.unsupported(sph, "BOXID", "SPH activation box (BOXID)")
            if sph["ISHIFT"]:
                self.unsupported(sph, "ISHIFT", "particle shifting (ISHIFT)")
            if sph["IAVIS"] == 1:
                self.unsupported(sph, "IAVIS", "the solid-element bulk viscosity for SPH (IAVIS = 1); sphrun uses "
                                 "the Monaghan viscosity (IAVIS = 0)")
            kw.update(ncbs=sph["NCBS"], sph_death=sph["DT"], idim=sph["IDIM"], nmneigh=sph["NMNEIGH"],
                      form=sph["FORM"], sph_start=sph["START"], maxv=sph["MAXV"], cont=sph["CONT"],
                      deriv=sph["DERIV"], ini=sph["INI"], ierod=sph["IEROD"], icont=sph["ICONT"],
                      iavis=sph["IAVIS"], isymp=sph["ISYMP"], ithk=sph["ITHK"])
            if sph["DERIV"] == 1:
                self.note("CONTROL_SPH DERIV = 1: the printed law is dimensionally inconsistent; sphrun "
                          "implements the form documented in docs (sph-theory §6)")
        bv = d.first("CONTROL_BULK_VISCOSITY")
        q1, q2 = (bv["Q1"], bv["Q2"]) if bv is not None else (1.5, 0.06)
        kw.update(q1=q1, q2=q2)
        ext = d.first("SPHRUN_CONTROL_SPH")
        alpha = ext["ALPHA"] if ext is not None and ext["ALPHA"] is not None else q2
        beta = ext["BETA"] if ext is not None and ext["BETA"] is not None else q1
        src = "SPHRUN_CONTROL_SPH" if ext is not None and (ext["ALPHA"] is not None or ext["BETA"] is not None) \
            else "CONTROL_BULK_VISCOSITY Q2/Q1" + ("" if bv is not None else " defaults")
        if has_sph:
            self.note(f"SPH artificial viscosity (Monaghan): alpha = {alpha:g}, beta = {beta:g} (from {src})")
        kw.update(av_alpha=alpha, av_beta=beta)
        if ext is not None:
            if ext["ASEPS"] > 0.0 and has_sph:
                self.note(f"SPH artificial stress (Monaghan 2000; Gray, Monaghan & Swift 2001): epsilon = "
                          f"{ext['ASEPS']:g}, n = {ext['ASN']:g}, W(r)/W(particle spacing) with the pair's mean h; "
                          "acts on tensile principal stresses only"
                          + ("; WARNING: epsilon above 0.5 made the tensile test case unstable (ASEPS = 1: the "
                             "energy ratio explodes); Gray et al. use 0.3" if ext["ASEPS"] > 0.5 else ""))
            if ext["XSPH"] > 0.0 and has_sph:
                self.note(f"XSPH (Monaghan 1989): particles move with v + {ext['XSPH']:g} sum_j m_j/rho_ij (v_j - v_i) "
                          "W_ij; momentum and energies use v")
            kw.update(as_eps=ext["ASEPS"], as_n=ext["ASN"], xsph=ext["XSPH"])
        hg = d.first("CONTROL_HOURGLASS")
        if hg is not None:
            kw.update(ihq=hg["IHQ"] or 1, qh=hg["QH"])
        en = d.first("CONTROL_ENERGY")
        if en is not None:
            kw.update(hgen=en["HGEN"], rwen=en["RWEN"])
        return Control(**kw)

    # -- library objects ---------------------------------------------------------------------------
    def curves(self) -> dict[int, Curve]:
        out = {}
        for e in self.deck.find("DEFINE_CURVE"):
            sfa = e["SFA"] or 1.0
            sfo = e["SFO"] or 1.0
            if not e.rows:
                raise e.error("curve without points", "LCID", expected="at least one (A1, O1) row", cls=ModelError)
            a = np.array([r[0] for r in e.rows]) * sfa + e["OFFA"]
            o = np.array([r[1] for r in e.rows]) * sfo + e["OFFO"]
            if e["DATTYP"] == 0 and np.any(np.diff(a) <= 0):
                k = int(np.argmax(np.diff(a) <= 0)) + 1
                raise ModelError("curve abscissae must increase", e.row_where[k], e.full_name, "A1",
                                 expected="increasing A1 values")
            out[e["LCID"]] = Curve(e["LCID"], a, o)
        return out

    def sections(self) -> dict[int, tuple[SectionSPH | SectionSolid, Entry]]:
        out = {}
        for e in self.deck.find("SECTION_SPH"):
            if e["HMIN"] > 1.0 or e["HMAX"] < 1.0:
                raise e.error("HMIN <= 1 <= HMAX is required (h is clamped to [HMIN h0, HMAX h0])",
                              "HMIN" if e["HMIN"] > 1.0 else "HMAX", cls=ModelError)
            if e["CSLH"] < 1.0:
                from ..log import warn

                warn(f"{e.where_of('CSLH')}: CSLH {e['CSLH']:g} < 1 is inadmissible per the LS-DYNA manual")
            out[e["SECID"]] = (SectionSPH(e["SECID"], e["CSLH"], e["HMIN"], e["HMAX"], e["SPHINI"], e["DEATH"],
                                          e["START"], e["SPHKERN"]), e)
        for e in self.deck.find("SECTION_SOLID"):
            if e["ELFORM"] != 1:
                raise e.error(f"ELFORM {e['ELFORM']} is not implemented", "ELFORM",
                              expected="ELFORM 1 (constant-stress one-point hexahedron)", cls=ModelError)
            out[e["SECID"]] = (SectionSolid(e["SECID"], e["ELFORM"]), e)
        return out

    def eos(self) -> dict[int, Eos]:
        out, self.eos_entries = library.equations_of_state(self)
        return out

    def materials(self) -> dict[int, tuple[Entry, int]]:
        return library.material_entries(self)

    def material(self, e: Entry, kind: int, eos: Eos | None, part: Entry) -> Material:
        """The Material of card ``e`` on ``part``, resolved by its model (sphrun.materials.registry)."""
        return library.material(self, e, kind, eos, part, self.eos_entries)

    # -- geometry ----------------------------------------------------------------------------------
    def check_memory(self, e: Entry, count: int, per: int, what: str) -> None:
        try:
            total = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
        except (ValueError, OSError, AttributeError):  # pragma: no cover - non-POSIX
            total = 0
        need = count * per
        if total and need > 0.8 * total:
            raise e.error(f"this generator would create {count:,} {what}, needing about "
                          f"{need / 2**30:,.1f} GiB; this machine has {total / 2**30:,.1f} GiB", None,
                          expected="a coarser pitch or a smaller body", cls=ModelError)


def _unit(v, e: Entry, field: str) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    n = float(np.linalg.norm(v))
    if n == 0.0:
        raise e.error("zero-length direction vector", field, expected="a non-zero vector", cls=ModelError)
    return v / n


def build_model(deck: Deck, lenient: bool = False) -> Model:
    """Turn a Deck into a Model (see the module docstring); raises ModelError for inconsistent input."""
    b = _Builder(deck, lenient)
    sph_secs = {e["SECID"] for e in deck.find("SECTION_SPH")}
    control = b.control(has_sph=any(p["SECID"] in sph_secs for p in deck.find("PART")))
    curves = b.curves()
    sections = b.sections()
    eoss = b.eos()
    mats = b.materials()

    # -- parts ---------------------------------------------------------------------------------------
    part_entries: dict[int, Entry] = {}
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
        part_entries[e["PID"]] = e
    if not part_entries:
        raise ModelError("the deck defines no *PART", Where(deck.source), "PART",
                         expected="at least one *PART with a section and a material")

    def part_of(pid: int, e: Entry, field: str, where: Where | None = None, kind: str = SPH) -> Entry:
        pe = part_entries.get(pid)
        if pe is None:
            raise ModelError(f"part {pid} is not defined", where or e.where_of(field), e.full_name, field,
                             expected="the PID of a *PART")
        sec = sections[pe["SECID"]][0]
        is_sph = isinstance(sec, SectionSPH)
        if (kind == SPH) != is_sph:
            want = "*SECTION_SPH" if kind == SPH else "*SECTION_SOLID"
            raise ModelError(f"part {pid} has section {pe['SECID']}, which is not a {want}",
                             where or e.where_of(field), e.full_name, field,
                             expected=f"a part whose section is a {want}")
        return pe

    # -- nodes (*NODE) -------------------------------------------------------------------------------
    node_rows = [(r, w, e) for e in deck.find("NODE") for r, w in zip(e.rows, e.row_where)]
    node_index = {r[0]: k for k, (r, w, e) in enumerate(node_rows)}
    node_x = np.array([r[1:4] for r, w, e in node_rows], dtype=float).reshape(-1, 3)
    max_id = max(node_index, default=0)

    # -- SPH particles -------------------------------------------------------------------------------
    p_ids: list[np.ndarray] = []
    p_x: list[np.ndarray] = []
    p_mass: list[np.ndarray] = []
    p_vol: list[np.ndarray] = []
    p_pid: list[np.ndarray] = []
    p_spacing: list[np.ndarray] = []
    geometry_volume: dict[int, float] = {}
    used_as_particle: set[int] = set()

    for e in deck.find("ELEMENT_SPH"):
        volume_option = "VOLUME" in e.options
        for r, w in zip(e.rows, e.row_where):
            nid, pid, mass, nend = r
            pe = part_of(pid, e, "PID", w)
            if nend and nend < nid:
                raise ModelError(f"NEND {nend} is smaller than NID {nid}", w, e.full_name, "NEND",
                                 expected="NEND >= NID (or 0)")
            ids = np.arange(nid, (nend or nid) + 1, dtype=np.int64)
            missing = [int(i) for i in ids if int(i) not in node_index]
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
            idx = np.array([node_index[int(i)] for i in ids])
            p_ids.append(ids)
            p_x.append(node_x[idx])
            p_mass.append(np.full(len(ids), m))
            p_vol.append(np.full(len(ids), vol))
            p_pid.append(np.full(len(ids), pid, dtype=np.int64))
            p_spacing.append(np.full(len(ids), np.cbrt(vol)))
            used_as_particle.update(int(i) for i in ids)

    def next_id(start: int) -> int:
        return start if start > 0 else max_id + 1

    for e in deck.find("DEFINE_SPH_MESH_BOX"):
        pe = part_of(e["IPID"], e, "IPID")
        if e["IDSEG"]:
            b.unsupported(e, "IDSEG", "particle removal by a segment set (IDSEG)")
        n = generate.count_sph_mesh_box(e["NX"], e["NY"], e["NZ"])
        b.check_memory(e, n, BYTES_PER_PARTICLE, "particles")
        x = generate.sph_mesh_box(e["XMIN"], e["YMIN"], e["ZMIN"], e["XLEN"], e["YLEN"], e["ZLEN"],
                                  e["NX"], e["NY"], e["NZ"])
        vol_total = e["XLEN"] * e["YLEN"] * e["ZLEN"]
        first = next_id(0)
        _add_generated(p_ids, p_x, p_mass, p_vol, p_pid, x, first, e["IPID"], vol_total,
                       mats[pe["MID"]][0]["RO"])
        p_spacing.append(np.full(len(x), np.cbrt(vol_total / len(x))))
        geometry_volume[e["IPID"]] = geometry_volume.get(e["IPID"], 0.0) + vol_total
        max_id = max(max_id, first + len(x) - 1)
        b.note(f"DEFINE_SPH_MESH_BOX (line {e.where.line}): {len(x)} particles at cell centres, ids "
               f"{first}-{first + len(x) - 1}, mass = RO x box volume / N")

    for e in deck.find("SPHRUN_SPH_CYLINDER"):
        pe = part_of(e["PID"], e, "PID")
        try:
            n = generate.count_sph_cylinder(e["R"], e["L"], e["PITCH"])
            b.check_memory(e, n, BYTES_PER_PARTICLE, "particles")
            x = generate.sph_cylinder((e["XO"], e["YO"], e["ZO"]), (e["AX"], e["AY"], e["AZ"]), e["R"], e["L"],
                                      e["PITCH"])
        except ValueError as exc:
            raise e.error(str(exc), "PITCH" if "pitch" in str(exc).lower() else "R", cls=ModelError) from None
        vol_total = math.pi * e["R"] ** 2 * e["L"]
        first = next_id(e["NID1"])
        _add_generated(p_ids, p_x, p_mass, p_vol, p_pid, x, first, e["PID"], vol_total, mats[pe["MID"]][0]["RO"])
        p_spacing.append(np.full(len(x), float(e["PITCH"])))
        geometry_volume[e["PID"]] = geometry_volume.get(e["PID"], 0.0) + vol_total
        max_id = max(max_id, first + len(x) - 1)
        b.note(f"SPHRUN_SPH_CYLINDER (line {e.where.line}): {len(x)} particles, pitch {e['PITCH']:g}, ids "
               f"{first}-{first + len(x) - 1}, mass = RO pi R^2 L / N")

    # -- FEM nodes and hexahedra ----------------------------------------------------------------------
    h_ids: list[np.ndarray] = []
    h_nodes: list[np.ndarray] = []  # node *ids*
    h_pid: list[np.ndarray] = []
    fem_node_ids: list[np.ndarray] = [np.zeros(0, dtype=np.int64)]
    fem_node_x: list[np.ndarray] = [np.zeros((0, 3))]
    max_eid = 0
    for e in deck.find("ELEMENT_SOLID"):
        for r, w in zip(e.rows, e.row_where):
            eid, pid, *ns = r
            part_of(pid, e, "PID", w, kind=SOLID)
            bad = [n for n in ns if n not in node_index]
            if bad:
                raise ModelError(f"node {bad[0]} of element {eid} is not defined in *NODE", w, e.full_name,
                                 f"N{ns.index(bad[0]) + 1}", expected="a *NODE with that id")
            clash = [n for n in ns if n in used_as_particle]
            if clash:
                raise ModelError(f"node {clash[0]} is an SPH particle and a hexahedron node", w, e.full_name,
                                 f"N{ns.index(clash[0]) + 1}", expected="separate node ids")
            h_ids.append(np.array([eid], dtype=np.int64))
            h_nodes.append(np.array([ns], dtype=np.int64))
            h_pid.append(np.array([pid], dtype=np.int64))
            max_eid = max(max_eid, eid)
    if h_ids:
        used = sorted({int(n) for a in h_nodes for n in a.ravel()})
        fem_node_ids.append(np.array(used, dtype=np.int64))
        fem_node_x.append(node_x[[node_index[n] for n in used]])

    for e in deck.find("SPHRUN_SOLID_CYLINDER"):
        part_of(e["PID"], e, "PID", kind=SOLID)
        nn, ne = generate.count_solid_cylinder(e["NCORE"], e["MRING"], e["KLAYER"])
        b.check_memory(e, nn, BYTES_PER_NODE, "nodes")
        try:
            xn, hx = generate.solid_cylinder((e["XO"], e["YO"], e["ZO"]), (e["AX"], e["AY"], e["AZ"]), e["R"],
                                             e["L"], e["NCORE"], e["MRING"], e["KLAYER"], e["CORE"])
        except ValueError as exc:
            raise e.error(str(exc), "CORE" if "core" in str(exc).lower() else "R", cls=ModelError) from None
        n1 = next_id(e["NID1"])
        e1 = e["EID1"] if e["EID1"] > 0 else max_eid + 1
        nids = np.arange(n1, n1 + len(xn), dtype=np.int64)
        fem_node_ids.append(nids)
        fem_node_x.append(xn)
        h_ids.append(np.arange(e1, e1 + len(hx), dtype=np.int64))
        h_nodes.append(nids[hx])
        h_pid.append(np.full(len(hx), e["PID"], dtype=np.int64))
        geometry_volume[e["PID"]] = geometry_volume.get(e["PID"], 0.0) + math.pi * e["R"] ** 2 * e["L"]
        max_id = max(max_id, n1 + len(xn) - 1)
        max_eid = max(max_eid, e1 + len(hx) - 1)
        b.note(f"SPHRUN_SOLID_CYLINDER (line {e.where.line}): {len(xn)} nodes (ids {n1}-{n1 + len(xn) - 1}), "
               f"{len(hx)} hexahedra (ids {e1}-{e1 + len(hx) - 1}), outer nodes area-preserving")

    # -- assemble particles, part by part ---------------------------------------------------------------
    ids = np.concatenate(p_ids) if p_ids else np.zeros(0, dtype=np.int64)
    _check_unique(ids, "particle", deck)
    x = np.concatenate(p_x) if p_x else np.zeros((0, 3))
    mass = np.concatenate(p_mass) if p_mass else np.zeros(0)
    vol = np.concatenate(p_vol) if p_vol else np.zeros(0)
    ppid = np.concatenate(p_pid) if p_pid else np.zeros(0, dtype=np.int64)
    spacing = np.concatenate(p_spacing) if p_spacing else np.zeros(0)

    nid_all = np.concatenate(fem_node_ids)
    nx_all = np.concatenate(fem_node_x)
    _check_unique(np.concatenate([ids, nid_all]), "node/particle", deck)
    n_order = np.argsort(nid_all, kind="stable")
    nid_all, nx_all = nid_all[n_order], nx_all[n_order]
    nid_pos = {int(i): k for k, i in enumerate(nid_all)}
    hid = np.concatenate(h_ids) if h_ids else np.zeros(0, dtype=np.int64)
    _check_unique(hid, "element", deck)
    hn = np.concatenate(h_nodes) if h_nodes else np.zeros((0, 8), dtype=np.int64)
    hpid = np.concatenate(h_pid) if h_pid else np.zeros(0, dtype=np.int64)
    hn_idx = np.vectorize(nid_pos.__getitem__, otypes=[np.int64])(hn) if len(hn) else hn
    hvol = generate.hex_volumes(nx_all, hn_idx) if len(hn) else np.zeros(0)
    if len(hvol) and np.any(hvol <= 0):
        k = int(np.argmin(hvol))
        raise ModelError(f"hexahedron {hid[k]} has a non-positive volume {hvol[k]:.3g} (inverted or "
                         "degenerate node order)", Where(deck.source), "ELEMENT_SOLID", "N1",
                         expected="LS-DYNA node order N1-N4 one face, N5-N8 opposite, right-handed")

    pids_sorted = sorted(part_entries)
    part_rank = {pid: k for k, pid in enumerate(pids_sorted)}
    p_order = np.lexsort((ids, np.array([part_rank[int(p)] for p in ppid], dtype=np.int64))) if len(ids) else \
        np.zeros(0, dtype=np.int64)
    ids, x, mass, vol, ppid = ids[p_order], x[p_order], mass[p_order], vol[p_order], ppid[p_order]
    spacing = spacing[p_order]
    h_order = np.lexsort((hid, np.array([part_rank[int(p)] for p in hpid], dtype=np.int64))) if len(hid) else \
        np.zeros(0, dtype=np.int64)
    hid, hn_idx, hpid, hvol = hid[h_order], hn_idx[h_order], hpid[h_order], hvol[h_order]

    parts: list[Part] = []
    h0 = np.zeros(len(ids))
    part_index = np.zeros(len(ids), dtype=np.int32)
    hex_part_index = np.zeros(len(hid), dtype=np.int32)
    for k, pid in enumerate(pids_sorted):
        pe = part_entries[pid]
        sec, sec_e = sections[pe["SECID"]]
        me, mkind = mats[pe["MID"]]
        eos = eoss.get(pe["EOSID"]) if pe["EOSID"] else None
        mat = b.material(me, mkind, eos, pe)
        if isinstance(sec, SectionSPH):
            sel = np.nonzero(ppid == pid)[0]
            start, stop = (int(sel[0]), int(sel[-1]) + 1) if len(sel) else (0, 0)
            part_index[start:stop] = k
            if stop == start:
                b.note(f"PART {pid} has an SPH section but no particles")
                hpart = 0.0
            else:
                try:
                    hpart = _h0(sec, x[start:stop], vol[start:stop], control.ini)
                except ValueError as exc:
                    raise sec_e.error(str(exc), "SPHINI", cls=ModelError) from None
                how = f"SPHINI = {sec.sphini:g}" if sec.sphini > 0 else \
                    f"CSLH {sec.cslh:g} x largest nearest-neighbour distance {hpart / sec.cslh:g}" \
                    if control.ini != 2 else "CSLH x (m/rho)^(1/3) (INI = 2, sphrun's choice)"
                b.note(f"PART {pid}: h0 = {hpart:g} ({how}); h in [{sec.hmin * hpart:g}, {sec.hmax * hpart:g}]")
            h0[start:stop] = hpart
            parts.append(Part(pid, pe["HEADING"] or "", SPH, mat, sec, eos, start, stop, hpart,
                              float(mass[start:stop].sum()), float(vol[start:stop].sum()),
                              geometry_volume.get(pid)))
        else:
            sel = np.nonzero(hpid == pid)[0]
            start, stop = (int(sel[0]), int(sel[-1]) + 1) if len(sel) else (0, 0)
            hex_part_index[start:stop] = k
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
            v_part = float(hvol[start:stop].sum())
            parts.append(Part(pid, pe["HEADING"] or "", SOLID, mat, sec, eos, start, stop, 0.0,
                              v_part * mat.rho, v_part, geometry_volume.get(pid), hg, bvq))
            b.note(f"PART {pid}: hourglass IHQ {hg[0]}, QM {hg[1]:g}; bulk viscosity Q1 {bvq[0]:g}, Q2 {bvq[1]:g}")

    particles = Particles(ids, x, np.zeros_like(x), mass, vol, mass / np.where(vol > 0, vol, 1.0), h0, part_index,
                          spacing)
    nodes = Nodes(nid_all, nx_all, np.zeros_like(nx_all))
    hexes = Hexes(hid, hn_idx, hex_part_index, hvol)
    # The density of a particle is its material's RO (mass/volume equals it by construction).
    for p in parts:
        if p.kind == SPH:
            particles.rho0[p.start:p.stop] = p.material.rho

    # -- sets, initial velocities, boundaries, outputs -----------------------------------------------------
    pidx = {int(i): k for k, i in enumerate(ids)}
    nidx = {int(i): k for k, i in enumerate(nid_all)}
    sets = {e["SID"]: (e, e.ids()) for e in deck.find("SET_NODE_LIST")}
    psets = {e["SID"]: (e, e.ids()) for e in deck.find("SET_PART_LIST")}

    def node_set(sid: int, e: Entry, field: str) -> tuple[np.ndarray, np.ndarray]:
        """(particle indices, node indices) of a node set; sid 0 = everything."""
        if sid == 0:
            return np.arange(len(ids)), np.arange(len(nid_all))
        if sid not in sets:
            raise e.error(f"node set {sid} is not defined", field, expected="the SID of a *SET_NODE_LIST",
                          cls=ModelError)
        se, lst = sets[sid]
        pi, ni = [], []
        for i in lst:
            if i in pidx:
                pi.append(pidx[i])
            elif i in nidx:
                ni.append(nidx[i])
            else:
                raise se.error(f"node {i} of set {sid} is neither a particle nor an element node", "SID",
                               cls=ModelError)
        return np.array(pi, dtype=np.int64), np.array(ni, dtype=np.int64)

    _initial_velocities(deck, b, particles, nodes, node_set, part_entries, part_rank, parts, hexes, psets)
    walls = _walls(deck, b, node_set, particles, nodes)
    symmetry = []
    for e in deck.find("BOUNDARY_SPH_SYMMETRY_PLANE"):
        for r, w in zip(e.rows, e.row_where):
            nvec = np.array(r[3:6]) - np.array(r[0:3])
            if not np.linalg.norm(nvec) > 0:
                raise ModelError("symmetry-plane vector has zero length", w, e.full_name, "VHX",
                                 expected="VH different from VT (pointing into the body)")
            symmetry.append(SymmetryPlane(tuple(r[0:3]), tuple(nvec / np.linalg.norm(nvec))))
    spc = _spc(deck, b, pidx, nidx, node_set, node_rows, used_as_particle)
    outputs = _outputs(deck, b, particles, nodes, pidx, nidx)

    for e in deck.entries:
        if e.schema.effect == "noeffect":
            b.note(f"*{e.full_name} (line {e.where.line}): accepted, no effect in sphrun")
    return Model(deck.title, control, parts, particles, nodes, hexes, walls, symmetry, spc, curves, outputs,
                 b.notes, deck.source)


def _add_generated(p_ids, p_x, p_mass, p_vol, p_pid, x, first, pid, vol_total, rho):
    n = len(x)
    p_ids.append(np.arange(first, first + n, dtype=np.int64))
    p_x.append(x)
    p_vol.append(np.full(n, vol_total / n))
    p_mass.append(np.full(n, rho * (vol_total / n)))
    p_pid.append(np.full(n, pid, dtype=np.int64))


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


def _initial_velocities(deck, b, particles, nodes, node_set, part_entries, part_rank, parts, hexes, psets):
    for e in deck.find("INITIAL_VELOCITY"):
        if e["ICID"]:
            b.unsupported(e, "ICID", "a local coordinate system (ICID)")
        if e["BOXID"]:
            b.unsupported(e, "BOXID", "a box restriction (BOXID)")
        if any(e[f] for f in ("VXR", "VYR", "VZR")):
            b.unsupported(e, "VXR", "angular initial velocity of INITIAL_VELOCITY (no rotational dofs)")
        pi, ni = node_set(e["NSID"], e, "NSID")
        ex_p, ex_n = (node_set(e["NSIDEX"], e, "NSIDEX") if e["NSIDEX"] else (np.zeros(0, int), np.zeros(0, int)))
        v = np.array([e["VX"], e["VY"], e["VZ"]])
        particles.v[pi] = v
        nodes.v[ni] = v
        if e["NSIDEX"]:
            ve = np.array([e["VXE"], e["VYE"], e["VZE"]])
            particles.v[ex_p] = ve
            nodes.v[ex_n] = ve
        b.note(f"INITIAL_VELOCITY (line {e.where.line}): v = ({v[0]:g}, {v[1]:g}, {v[2]:g}) on "
               f"{len(pi)} particles and {len(ni)} nodes")
    for e in deck.find("INITIAL_VELOCITY_GENERATION"):
        if e["ICID"]:
            b.unsupported(e, "ICID", "a local coordinate system (ICID)")
        styp, sid = e["STYP"], e["ID"]
        if sid == 0:
            pi, ni = np.arange(len(particles)), np.arange(len(nodes))
        elif styp == 3:
            pi, ni = node_set(sid, e, "ID")
        else:
            pids = [sid] if styp == 2 else None
            if styp == 1:
                if sid not in psets:
                    raise e.error(f"part set {sid} is not defined", "ID", expected="the SID of a *SET_PART_LIST",
                                  cls=ModelError)
                pids = psets[sid][1]
            for pid in pids:
                if pid not in part_entries:
                    raise e.error(f"part {pid} is not defined", "ID", expected="the PID of a *PART", cls=ModelError)
            pi_l, ni_l = [], []
            for pid in pids:
                p = parts[part_rank[pid]]
                if p.kind == SPH:
                    pi_l.append(np.arange(p.start, p.stop))
                else:
                    ni_l.append(np.unique(hexes.nodes[p.start:p.stop].ravel()))
            pi = np.concatenate(pi_l) if pi_l else np.zeros(0, dtype=np.int64)
            ni = np.concatenate(ni_l) if ni_l else np.zeros(0, dtype=np.int64)
        v = np.array([e["VX"], e["VY"], e["VZ"]])
        if e["OMEGA"]:
            if e["NX"] == -999:
                b.unsupported(e, "NX", "an axis given by two nodes (NX = -999)", ignorable=False)
            axis = _unit((e["NX"], e["NY"], e["NZ"]), e, "NX")
            c = np.array([e["XC"], e["YC"], e["ZC"]])
            particles.v[pi] = v + e["OMEGA"] * np.cross(axis, particles.x[pi] - c)
            nodes.v[ni] = v + e["OMEGA"] * np.cross(axis, nodes.x[ni] - c)
        else:
            particles.v[pi] = v
            nodes.v[ni] = v
        b.note(f"INITIAL_VELOCITY_GENERATION (line {e.where.line}): v = ({v[0]:g}, {v[1]:g}, {v[2]:g})"
               + (f" + {e['OMEGA']:g} n x (x - xc)" if e["OMEGA"] else "")
               + f" on {len(pi)} particles and {len(ni)} nodes")
    # *INITIAL_VELOCITY_NODE last: a listed node keeps its own velocity over the set- and part-wide
    # keywords above (LS-DYNA: the node-wise card wins over *INITIAL_VELOCITY for the listed nodes;
    # over *INITIAL_VELOCITY_GENERATION it is sphrun's choice, the most specific definition wins).
    p_of = {int(i): k for k, i in enumerate(particles.ids)}
    n_of = {int(i): k for k, i in enumerate(nodes.ids)}
    for e in deck.find("INITIAL_VELOCITY_NODE"):
        n_p = n_n = n_rot = 0
        for r, w in zip(e.rows, e.row_where):
            nid, vx, vy, vz, vxr, vyr, vzr, icid = r
            if icid:
                what = f"a local coordinate system (ICID {icid}) for node {nid}"
                if not b.lenient:
                    raise ModelError(f"{what} is not implemented in sphrun", w, e.full_name, "ICID",
                                     expected="ICID 0 (global axes) (or --lenient to ignore it)")
                from ..log import warn

                msg = f"{w}: {what} is not implemented; ignored, velocity taken in global axes (--lenient)"
                warn(msg)
                b.note(msg)
            if nid in p_of:
                particles.v[p_of[nid]] = (vx, vy, vz)
                n_p += 1
            elif nid in n_of:
                nodes.v[n_of[nid]] = (vx, vy, vz)
                n_n += 1
            else:
                raise ModelError(f"node {nid} is neither a particle nor an element node", w, e.full_name, "NID",
                                 expected="the NID of an SPH particle or of a node of a hexahedron")
            n_rot += bool(vxr or vyr or vzr)
        b.note(f"INITIAL_VELOCITY_NODE (line {e.where.line}): own velocities of {n_p} particles and {n_n} nodes "
               "(applied after INITIAL_VELOCITY and INITIAL_VELOCITY_GENERATION, so they take precedence)")
        if n_rot:
            b.note(f"INITIAL_VELOCITY_NODE (line {e.where.line}): VXR, VYR, VZR given for {n_rot} node(s): "
                   "accepted, no effect (SPH particles and solid-element nodes have translational dofs only)")


def _walls(deck, b, node_set, particles, nodes) -> list[Wall]:
    walls = []
    for k, e in enumerate(deck.find("RIGIDWALL_PLANAR"), 1):
        tail = np.array([e["XT"], e["YT"], e["ZT"]])
        n = _unit(np.array([e["XH"], e["YH"], e["ZH"]]) - tail, e, "XH")
        if e["FRIC"] >= 1.0:
            b.unsupported(e, "FRIC", f"FRIC = {e['FRIC']:g} (no sliding / welded walls)")
        pi, ni = node_set(e["NSID"], e, "NSID")
        if e["NSIDEX"]:
            xp, xn = node_set(e["NSIDEX"], e, "NSIDEX")
            pi, ni = np.setdiff1d(pi, xp), np.setdiff1d(ni, xn)
        if e["BOXID"]:
            box = next((bx for bx in deck.find("DEFINE_BOX") if bx["BOXID"] == e["BOXID"]), None)
            if box is None:
                raise e.error(f"box {e['BOXID']} is not defined", "BOXID", cls=ModelError)
            lo = np.array([box["XMN"], box["YMN"], box["ZMN"]])
            hi = np.array([box["XMX"], box["YMX"], box["ZMX"]])
            pi = pi[np.all((particles.x[pi] >= lo) & (particles.x[pi] <= hi), axis=1)]
            ni = ni[np.all((nodes.x[ni] >= lo) & (nodes.x[ni] <= hi), axis=1)]
        if e["OFFSET"] > 0:
            pi = pi[np.abs((particles.x[pi] - tail) @ n) <= e["OFFSET"]]
            ni = ni[np.abs((nodes.x[ni] - tail) @ n) <= e["OFFSET"]]
        finite = None
        if "FINITE" in e.options:
            lvec = np.array([e["XHEV"], e["YHEV"], e["ZHEV"]]) - tail
            lvec = lvec - (lvec @ n) * n
            lu = _unit(lvec, e, "XHEV")
            finite = (tuple(lu), tuple(np.cross(n, lu)), e["LENL"], e["LENM"])
        moving = (e["MASS"], e["V0"]) if "MOVING" in e.options else None
        if moving is not None and not (moving[0] and moving[0] > 0):
            raise e.error("a moving wall needs MASS > 0", "MASS", cls=ModelError)
        if moving is not None:  # a free rigid body moving along n (sphrun.contact.rigidwall)
            moving = (float(moving[0]), float(moving[1]))
            b.note(f"RIGIDWALL_PLANAR_MOVING: the wall is a rigid body of MASS {moving[0]:g} moving along its "
                   f"normal, initial velocity V0 {moving[1]:g} (positive towards the tracked body); its kinetic "
                   "energy is part of the glstat kinetic energy, rwforc reports its displacement and velocity")
        wid = e["ID"] if "ID" in e.options else k
        if e["RWKSF"] != 1.0:
            b.note(f"RIGIDWALL_PLANAR {wid}: RWKSF {e['RWKSF']:g} has no effect (a penalty stiffness scale; sphrun's "
                   "wall is a kinematic constraint)")
        if "FORCES" in e.options:
            if e["SOFT"] > 0:  # LS-DYNA spreads the velocity change over SOFT cycles: other physics
                b.unsupported(e, "SOFT", f"SOFT = {e['SOFT']} (zeroing the relative velocity over several cycles)")
            shown = [f for f in ("SSID", "N1", "N2", "N3", "N4") if e[f]]
            if shown:
                b.note(f"RIGIDWALL_PLANAR_FORCES {wid}: {', '.join(shown)} (segment set / display nodes for "
                       "LS-DYNA's force output) have no effect; rwforc reports the wall's total force")
        walls.append(Wall(wid, tuple(tail), tuple(n), e["FRIC"], e["BIRTH"], e["DEATH"], pi, ni, finite, moving,
                          "FORCES" in e.options, e.get("TITLE", "")))
        b.note(f"RIGIDWALL_PLANAR {wid}: normal ({n[0]:g}, {n[1]:g}, {n[2]:g}) through ({tail[0]:g}, {tail[1]:g}, "
               f"{tail[2]:g}), FRIC {e['FRIC']:g}, tracks {len(pi)} particles and {len(ni)} nodes; kinematic "
               "constraint (a particle touches it when its centre is within half its spacing of the plane)")
    return walls


_TC = {0: (0, 0, 0), 1: (1, 0, 0), 2: (0, 1, 0), 3: (0, 0, 1), 4: (1, 1, 0), 5: (0, 1, 1), 6: (1, 0, 1), 7: (1, 1, 1)}


def _spc(deck, b, pidx, nidx, node_set, node_rows, used_as_particle) -> Spc:
    pdofs: dict[int, np.ndarray] = {}
    ndofs: dict[int, np.ndarray] = {}

    def add(i_p, i_n, mask):
        for i in i_p:
            pdofs[int(i)] = pdofs.get(int(i), np.zeros(3, bool)) | mask
        for i in i_n:
            ndofs[int(i)] = ndofs.get(int(i), np.zeros(3, bool)) | mask

    for r, w, e in node_rows:
        if r[4]:
            nid = r[0]
            add([pidx[nid]] if nid in pidx else [], [nidx[nid]] if nid in nidx else [], np.array(_TC[r[4]], bool))
    for e in deck.find("BOUNDARY_SPC_NODE"):
        for r, w in zip(e.rows, e.row_where):
            nid, cid, dx, dy, dz = r[:5]
            if cid:
                b.unsupported(e, "CID", "SPC in a local coordinate system (CID)")
            if nid not in pidx and nid not in nidx:
                raise ModelError(f"node {nid} is neither a particle nor an element node", w, e.full_name, "NID",
                                 expected="the id of an SPH particle or a hexahedron node")
            add([pidx[nid]] if nid in pidx else [], [nidx[nid]] if nid in nidx else [], np.array([dx, dy, dz], bool))
    for e in deck.find("BOUNDARY_SPC_SET"):
        for r, w in zip(e.rows, e.row_where):
            sid, cid, dx, dy, dz = r[:5]
            if cid:
                b.unsupported(e, "CID", "SPC in a local coordinate system (CID)")
            pi, ni = node_set(sid, e, "NSID")
            add(pi, ni, np.array([dx, dy, dz], bool))
    pk = np.array(sorted(pdofs), dtype=np.int64)
    nk = np.array(sorted(ndofs), dtype=np.int64)
    return Spc(pk, np.array([pdofs[i] for i in pk], dtype=bool).reshape(-1, 3), nk,
               np.array([ndofs[i] for i in nk], dtype=bool).reshape(-1, 3))


def _outputs(deck, b, particles, nodes, pidx, nidx) -> Outputs:
    dts = {}
    for name in ("GLSTAT", "MATSUM", "RWFORC", "NODOUT", "SPHOUT"):
        e = deck.first("DATABASE_" + name)
        dts[name.lower()] = e["DT"] if e is not None else 0.0
        if e is not None and e["BINARY"] == 2:
            from ..log import warn

            warn(f"{e.where_of('BINARY')}: BINARY = 2 (binout only): sphrun writes the ASCII {name.lower()} instead")
        if e is not None and e["LCUR"]:
            b.unsupported(e, "LCUR", "an output-interval curve (LCUR)")
    d3 = deck.first("DATABASE_BINARY_D3PLOT")
    d3dt = 0.0
    if d3 is not None:
        endtim = deck.first("CONTROL_TERMINATION")["ENDTIM"]
        d3dt = endtim / d3["NPLTC"] if d3["NPLTC"] else (d3["DT"] or 0.0)
        if d3["LCDT"]:
            b.unsupported(d3, "LCDT", "a d3plot interval curve (LCDT)")
    dump = deck.first("DATABASE_BINARY_D3DUMP")
    history: list[HistoryPoint] = []
    seen = set()
    for e in deck.find("DATABASE_HISTORY_NODE"):
        for r, w in zip(e.rows, e.row_where):
            for k, i in enumerate(r):
                if not i or i in seen:
                    continue
                if i in pidx:
                    history.append(HistoryPoint(str(i), i, "sph", pidx[i]))
                elif i in nidx:
                    history.append(HistoryPoint(str(i), i, "node", nidx[i]))
                else:
                    raise ModelError(f"history id {i} is neither a particle nor an element node", w, e.full_name,
                                     f"ID{k + 1}", expected="the id of an SPH particle or a hexahedron node")
                seen.add(i)
    for e in deck.find("SPHRUN_HISTORY_POINT"):
        for r, w in zip(e.rows, e.row_where):
            name, px = r[0], np.array(r[1:4])
            cands = []
            if len(particles):
                dp = np.linalg.norm(particles.x - px, axis=1)
                cands += [(float(d), int(particles.ids[k]), "sph", int(k)) for k in np.nonzero(dp <= dp.min() * (1 + 1e-9) + 1e-300)[0] for d in [dp[k]]]
            if len(nodes):
                dn = np.linalg.norm(nodes.x - px, axis=1)
                cands += [(float(d), int(nodes.ids[k]), "node", int(k)) for k in np.nonzero(dn <= dn.min() * (1 + 1e-9) + 1e-300)[0] for d in [dn[k]]]
            if not cands:
                raise ModelError("a history point in a deck without particles or nodes", w, e.full_name, "NAME")
            dmin = min(c[0] for c in cands)
            tied = [c for c in cands if c[0] <= dmin * (1 + 1e-9) + 1e-300]
            d, i, kind, k = min(tied, key=lambda c: c[1])
            history.append(HistoryPoint(name, i, kind, k, d))
            b.note(f"history point {name} at ({px[0]:g}, {px[1]:g}, {px[2]:g}) -> {kind} id {i} "
                   f"(distance {d:.4g}{', lowest id among ' + str(len(tied)) + ' at equal distance' if len(tied) > 1 else ''})")
    hsph = []
    for e in deck.find("DATABASE_HISTORY_SPH"):
        for r, w in zip(e.rows, e.row_where):
            for k, i in enumerate(r):
                if i:
                    if i not in pidx:
                        raise ModelError(f"SPH history id {i} is not a particle", w, e.full_name, f"ID{k + 1}",
                                         expected="the id of an SPH particle")
                    hsph.append(pidx[i])
    return Outputs(dts["glstat"], dts["matsum"], dts["rwforc"], dts["nodout"], dts["sphout"], d3dt,
                   (dump["DT"] or 0.0) if dump is not None else 0.0, tuple(history), tuple(hsph))


def stable_dt(model: Model) -> tuple[float, str]:
    """Estimated stable time step TSSFAC * min(h/(c+|v|), L_e/(c+|v|)) and what controls it."""
    best, what = math.inf, "none"
    ts = model.control.tssfac
    for p in model.parts:
        if p.count == 0:
            continue
        c = p.material.sound_speed
        if p.kind == SPH:
            sl = slice(p.start, p.stop)
            speed = c + np.linalg.norm(model.particles.v[sl], axis=1)
            dt = ts * model.particles.h0[sl] / speed
            k = int(np.argmin(dt))
            if dt[k] < best:
                best, what = float(dt[k]), f"sph particle {model.particles.ids[p.start + k]} of part {p.pid}"
        else:
            sl = slice(p.start, p.stop)
            le = _char_length(model.nodes.x, model.hexes.nodes[sl], model.hexes.volume[sl])
            vmax = np.linalg.norm(model.nodes.v[model.hexes.nodes[sl]], axis=2).max(axis=1)
            dt = ts * le / (c + vmax)
            k = int(np.argmin(dt))
            if dt[k] < best:
                best, what = float(dt[k]), f"solid element {model.hexes.ids[p.start + k]} of part {p.pid}"
    return best, what


_FACES = np.array([[0, 1, 2, 3], [4, 5, 6, 7], [0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7]])


def _char_length(x, hexn, vol) -> np.ndarray:
    """LS-DYNA's solid characteristic length: element volume / largest face area."""
    amax = np.zeros(len(hexn))
    for f in _FACES:
        p = x[hexn[:, f]]
        area = 0.5 * np.linalg.norm(np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 1]), axis=1)
        amax = np.maximum(amax, area)
    return vol / amax
