"""Initial conditions and constraints: node sets, initial velocities, rigid walls, SPH symmetry planes, SPC.

Each keyword acts on particles and on FEM nodes alike (a node set may hold both); ids become zero-based
indices into ``Particles`` and ``Nodes`` here.
"""

from __future__ import annotations

import numpy as np

from ..deck import Entry
from ..errors import ModelError
from .context import unit
from .model import SPH, Spc, SymmetryPlane, Wall


class NodeSets:
    """``*SET_NODE_LIST`` lookups, called as ``node_set(sid, entry, field)``; SID 0 is everything."""

    def __init__(self, deck, particle_ids: np.ndarray, node_ids: np.ndarray):
        self.n_particles, self.n_nodes = len(particle_ids), len(node_ids)
        self.pidx = {int(i): k for k, i in enumerate(particle_ids)}
        self.nidx = {int(i): k for k, i in enumerate(node_ids)}
        self.sets = {e["SID"]: (e, e.ids()) for e in deck.find("SET_NODE_LIST")}
        self.psets = {e["SID"]: (e, e.ids()) for e in deck.find("SET_PART_LIST")}

    def __call__(self, sid: int, e: Entry, field: str) -> tuple[np.ndarray, np.ndarray]:
        """(particle indices, node indices) of a node set; sid 0 = everything."""
        if sid == 0:
            return np.arange(self.n_particles), np.arange(self.n_nodes)
        if sid not in self.sets:
            raise e.error(f"node set {sid} is not defined", field, expected="the SID of a *SET_NODE_LIST",
                          cls=ModelError)
        se, lst = self.sets[sid]
        pi, ni = [], []
        for i in lst:
            if i in self.pidx:
                pi.append(self.pidx[i])
            elif i in self.nidx:
                ni.append(self.nidx[i])
            else:
                raise se.error(f"node {i} of set {sid} is neither a particle nor an element node", "SID",
                               cls=ModelError)
        return np.array(pi, dtype=np.int64), np.array(ni, dtype=np.int64)


def symmetry_planes(deck) -> list[SymmetryPlane]:
    symmetry = []
    for e in deck.find("BOUNDARY_SPH_SYMMETRY_PLANE"):
        for r, w in zip(e.rows, e.row_where):
            nvec = np.array(r[3:6]) - np.array(r[0:3])
            if not np.linalg.norm(nvec) > 0:
                raise ModelError("symmetry-plane vector has zero length", w, e.full_name, "VHX",
                                 expected="VH different from VT (pointing into the body)")
            symmetry.append(SymmetryPlane(tuple(r[0:3]), tuple(nvec / np.linalg.norm(nvec))))
    return symmetry


def initial_velocities(b, particles, nodes, node_set, part_entries, part_rank, parts, hexes) -> None:
    """*INITIAL_VELOCITY, *INITIAL_VELOCITY_GENERATION, then *INITIAL_VELOCITY_NODE (the most specific wins)."""
    deck = b.deck
    _initial_velocity(deck, b, particles, nodes, node_set)
    _initial_velocity_generation(deck, b, particles, nodes, node_set, part_entries, part_rank, parts, hexes)
    _initial_velocity_node(deck, b, particles, nodes)


def _initial_velocity(deck, b, particles, nodes, node_set) -> None:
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


def _initial_velocity_generation(deck, b, particles, nodes, node_set, part_entries, part_rank, parts,
                                 hexes) -> None:
    psets = node_set.psets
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
            axis = unit((e["NX"], e["NY"], e["NZ"]), e, "NX")
            c = np.array([e["XC"], e["YC"], e["ZC"]])
            particles.v[pi] = v + e["OMEGA"] * np.cross(axis, particles.x[pi] - c)
            nodes.v[ni] = v + e["OMEGA"] * np.cross(axis, nodes.x[ni] - c)
        else:
            particles.v[pi] = v
            nodes.v[ni] = v
        b.note(f"INITIAL_VELOCITY_GENERATION (line {e.where.line}): v = ({v[0]:g}, {v[1]:g}, {v[2]:g})"
               + (f" + {e['OMEGA']:g} n x (x - xc)" if e["OMEGA"] else "")
               + f" on {len(pi)} particles and {len(ni)} nodes")


def _initial_velocity_node(deck, b, particles, nodes) -> None:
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


def rigid_walls(deck, b, node_set, particles, nodes, formulation=None) -> list[Wall]:
    walls = []
    ghost_walls = _ghost_walls(deck, b, formulation)
    for k, e in enumerate(deck.find("RIGIDWALL_PLANAR"), 1):
        tail = np.array([e["XT"], e["YT"], e["ZT"]])
        n = unit(np.array([e["XH"], e["YH"], e["ZH"]]) - tail, e, "XH")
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
            lu = unit(lvec, e, "XHEV")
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
                          "FORCES" in e.options, e.get("TITLE", ""), ghost_walls.get(wid) is not None))
        b.note(f"RIGIDWALL_PLANAR {wid}: normal ({n[0]:g}, {n[1]:g}, {n[2]:g}) through ({tail[0]:g}, {tail[1]:g}, "
               f"{tail[2]:g}), FRIC {e['FRIC']:g}, tracks {len(pi)} particles and {len(ni)} nodes; kinematic "
               "constraint (a particle touches it when its centre is within half its spacing of the plane)")
    _check_ghost_walls(b, ghost_walls, walls)
    return walls


def _ghost_walls(deck, b, formulation) -> dict:
    """{RWID: (entry, row Where)} of *SPHRUN_RIGIDWALL_GHOST; FORM 7/8 refused (their ghosts are reference ones)."""
    out = {}
    for e in deck.find("SPHRUN_RIGIDWALL_GHOST"):
        wid, w = int(e["RWID"]), e.where_of("RWID")
        if wid in out:
            raise ModelError(f"wall {wid} is named twice", w, e.full_name, "RWID", expected="each wall once")
        if formulation is not None and formulation.total_lagrangian:
            b.unsupported(e, None, f"ghost walls with the total-Lagrangian FORM {formulation.form} (its "
                          "neighbours are fixed in the reference configuration)", ignorable=False)
        out[wid] = (e, w)
    return out


def _check_ghost_walls(b, ghost_walls: dict, walls: list) -> None:
    """Every RWID names a wall; moving walls refused; the interpretation (and friction's) recorded."""
    by_id = {w.wid: w for w in walls}
    for wid, (e, where) in ghost_walls.items():
        w = by_id.get(wid)
        if w is None:
            have = ", ".join(str(k) for k in by_id) or "none"
            raise ModelError(f"no *RIGIDWALL_PLANAR has ID {wid} (walls in this deck: {have})", where, e.full_name,
                             "RWID", expected="the ID of a *RIGIDWALL_PLANAR of the deck")
        if w.moving is not None:
            raise ModelError(f"ghost particles at the moving wall {wid} are not implemented in sphrun", where,
                             e.full_name, "RWID", expected="a fixed *RIGIDWALL_PLANAR")
        if w.fric > 0.0:
            b.note(f"SPHRUN_RIGIDWALL_GHOST: wall {wid} FRIC {w.fric:g}: the mirror gives no shear traction, so the "
                   "ghosts' normal force is shared among the particles pressing on the wall (by normal traction times "
                   "area) and each one's tangential velocity is reduced by at most FRIC times its share's impulse "
                   "(Coulomb; docs/contact.md); the kinematic impulses keep their own friction")
        b.note(f"SPHRUN_RIGIDWALL_GHOST: wall {wid} mirrors the particles it tracks within the search reach of its "
               "plane while they are in contact (compressive normal stress, or touching and not moving away): "
               "complete kernel support at the wall, beside its kinematic constraint (docs/contact.md)")


_TC = {0: (0, 0, 0), 1: (1, 0, 0), 2: (0, 1, 0), 3: (0, 0, 1), 4: (1, 1, 0), 5: (0, 1, 1), 6: (1, 0, 1), 7: (1, 1, 1)}


def spc(deck, b, pidx, nidx, node_set, node_rows, used_as_particle) -> Spc:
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
