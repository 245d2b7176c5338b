"""LS-DYNA binary d3plot family: ``d3plot`` (control words and geometry), ``d3plot01``, ``d3plot02`` ... (states).

Written at the times of the VTU field states (:mod:`.fields`) when the deck has
*DATABASE_BINARY_D3PLOT, so LS-PrePost and lasso-python open a sphrun run. Layout from the LS-DYNA
Database Manual (d3plot: control data, geometry, user ids, SPH node and material list, part titles,
state data; "Database binary output", LSTC), cross-checked against lasso-python's reader
(``lasso.dyna.D3plot``, which the tests read it back with). Single precision, 4-byte words,
little endian, ``FILETYPE`` 1 (d3plot).

Files: ``d3plot`` holds the 64 control words, the SPH flags, the geometry, the id section, the SPH
node list, an end mark (−999999.0), the part titles (ntype 90001), the run title (90000) and a second
end mark. States go into ``d3plot01``, ``d3plot02`` ... — a member takes states until the next one
would take it past :data:`FAMILY_BYTES`. Every member ends with the end mark after its last state;
the next state overwrites that mark and writes a new one, so a run stopped at any moment leaves a
family whose complete states read back. The files hold no date or host (the RUNTIME word is 0):
two identical runs write identical bytes.

What is written (the variables LS-PrePost shows):

* control words: TITLE (40 characters), FILETYPE 1, VERSION 971.0, NDIM 4, NUMNP (particles +
  FEM nodes), ICODE 6, NGLBV, IU = IV = 1 (coordinates and velocities; no accelerations), NEL8
  (hexahedra), NUMMAT8 (solid parts), NV3D 7, MAXINT 3, or −10003 with hexahedra (element deletion
  flags), NMSPH (particles), NGPSPH (SPH parts), NARBS (the id section), IOSHL1 = IOSHL2 = 1000
  (stress and plastic strain), NMMAT (parts). Every other word is 0.
* SPH flags (ISPHFG1 = 11 words): radius = the smoothing length h, pressure, stress (6),
  effective plastic strain, density, number of neighbours, mass; no internal energy, strain or
  history variables.
* geometry: nodes = the SPH particles in Model order, then the FEM nodes; hexahedra N1..N8 and
  their part index; user ids (NSORT < 0: part ids too): node ids (particle ids, then FEM node ids,
  as the deck has them), element ids, part ids; SPH node list (node index, part index).
* state: time; globals KE, IE, total energy (KE + IE + hourglass + stonewall, as glstat), global
  velocity (3); per part IE, KE, rigid-body velocity (3), mass, hourglass energy; per rigid wall the
  normal force and the position of its plane's point (4 words, VERSION ≥ 971); node coordinates
  (LS-DYNA's "displacement" words hold the current coordinates) and velocities; per hexahedron the
  Cauchy stress σ = s − p I (xx, yy, zz, xy, yz, zx) and the effective plastic strain; with
  hexahedra, one alive flag per element (1 alive, 0 eroded); per particle its part index (negative
  when deactivated), h, p, σ, εp, ρ, neighbour count, mass.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

FAMILY_BYTES = 256 * 1024 * 1024  # largest member of the family (a single larger state gets a file of its own)
END_MARK = np.float32(-999999.0)
BASE_NAME = "d3plot"
SPH_FLAGS = (11, 1, 1, 6, 1, 1, 0, 1, 0, 1, 0)  # ISPHFG1..11: length, h, p, stress, epsp, rho, ie, neigh, strain, mass, hist
NV3D = 7  # solid variables: stress (6) + effective plastic strain
_F32 = "<f4"
_I32 = "<i4"


def member_name(k: int) -> str:
    """``d3plot`` (k = 0), ``d3plot01`` ... ``d3plot99``, ``d3plot100`` ... as LS-DYNA names its family."""
    return BASE_NAME if k == 0 else f"{BASE_NAME}{k:02d}"


def _text(s: str, nbytes: int) -> bytes:
    return s.encode("ascii", "replace")[:nbytes].ljust(nbytes, b" ")


def _i(a) -> bytes:
    return np.ascontiguousarray(a, dtype=_I32).tobytes()


def _counts(model) -> dict:
    n, m, e = len(model.particles), len(model.nodes), len(model.hexes)
    nparts, nwalls = len(model.parts), len(model.walls)
    return {"n": n, "m": m, "e": e, "nparts": nparts, "nwalls": nwalls,
            "nglbv": 6 + 7 * nparts + 4 * nwalls, "nsph_vars": 1 + sum(SPH_FLAGS[1:])}


def control_words(model, title: str) -> bytes:
    """The 64 control words."""
    c = _counts(model)
    w = np.zeros(64, dtype=_I32)
    w[11] = 1  # FILETYPE d3plot
    w[15] = 4  # NDIM: 3-D, element connectivities unpacked, no material type section
    w[16] = c["n"] + c["m"]  # NUMNP
    w[17] = 6  # ICODE: LS-DYNA 3-D
    w[18] = c["nglbv"]
    w[20] = w[21] = 1  # IU, IV
    w[23] = c["e"]  # NEL8
    w[24] = sum(1 for p in model.parts if p.kind == "solid") if c["e"] else 0  # NUMMAT8
    w[27] = NV3D if c["e"] else 0
    w[36] = -10003 if c["e"] else 3  # MAXINT (3 layers, no shells); -10000-: element deletion flags
    w[37] = c["n"]  # NMSPH
    w[38] = sum(1 for p in model.parts if p.kind == "sph") if c["n"] else 0  # NGPSPH
    w[39] = 16 + c["n"] + c["m"] + c["e"] + 3 * c["nparts"]  # NARBS
    w[43] = w[44] = 1000  # IOSHL1, IOSHL2: stresses and plastic strains written
    w[51] = c["nparts"]  # NMMAT
    b = bytearray(w.tobytes())
    b[0:40] = _text(title, 40)
    b[13 * 4:14 * 4] = _text("SPHR", 4)  # RELEASE_VERSION (four characters)
    b[14 * 4:15 * 4] = np.float32(971.0).tobytes()  # VERSION
    return bytes(b)


def geometry(model, title: str) -> bytes:
    """Control words through the second end mark: the whole of the ``d3plot`` member."""
    c = _counts(model)
    n, m, e, nparts = c["n"], c["m"], c["e"], c["nparts"]
    out = [control_words(model, title)]
    if n:
        out.append(_i(SPH_FLAGS))
    xyz = np.concatenate([np.asarray(model.particles.x, float).reshape(n, 3),
                          np.asarray(model.nodes.x, float).reshape(m, 3)])
    out.append(np.ascontiguousarray(xyz, dtype=_F32).tobytes())
    if e:
        conn = np.empty((e, 9), dtype=np.int64)
        conn[:, :8] = np.asarray(model.hexes.nodes) + n + 1
        conn[:, 8] = np.asarray(model.hexes.part) + 1
        out.append(_i(conn))
    # user ids (NSORT < 0: part ids follow); pointers are 1-based word positions in this section
    nsort = 17
    nsrh = nsort + n + m
    nsrb = nsrh + e
    nsrs = nsrt = nsrb
    nsrmu = nsrt
    nsrma = nsrmu + nparts
    nsrmp = nsrma + nparts
    out.append(_i([-nsort, nsrh, nsrb, nsrs, nsrt, n + m, e, 0, 0, 0, nsrma, nsrmu, nsrmp, nparts, 0, nparts]))
    out.append(_i(np.concatenate([model.particles.ids, model.nodes.ids]).astype(np.int64)))
    out.append(_i(model.hexes.ids))
    pids = [p.pid for p in model.parts]
    out.append(_i(pids) + _i(pids) + _i(np.arange(1, nparts + 1)))
    if n:
        sph = np.empty((n, 2), dtype=np.int64)
        sph[:, 0] = np.arange(1, n + 1)
        sph[:, 1] = np.asarray(model.particles.part) + 1
        out.append(_i(sph))
    out.append(END_MARK.tobytes())
    out.append(_i([90001, nparts]))
    for p in model.parts:
        out.append(_i([p.pid]) + _text(p.name or f"part {p.pid}", 72))
    out.append(_i([90000]) + _text(title, 72))
    out.append(END_MARK.tobytes())
    return b"".join(out)


def _cauchy(s, p, count: int) -> np.ndarray:
    """(count, 6) Cauchy stress σ = s − p I in LS-DYNA's order xx, yy, zz, xy, yz, zx (NaN when absent)."""
    if s is None or p is None:
        return np.full((count, 6), np.nan)
    s = np.asarray(s, float).reshape(count, 3, 3)
    p = np.asarray(p, float).reshape(count)
    return np.stack([s[:, 0, 0] - p, s[:, 1, 1] - p, s[:, 2, 2] - p, s[:, 0, 1], s[:, 1, 2], s[:, 2, 0]], axis=1)


def _col(a, count: int, fill=np.nan) -> np.ndarray:
    return np.full(count, fill) if a is None else np.asarray(a, float).reshape(count)


def _globals(model, state) -> list:
    parts = {ps.pid: ps for ps in (state.parts or [])}
    rows = [parts.get(p.pid) for p in model.parts]

    def per_part(get):
        return [get(r) if r is not None else 0.0 for r in rows]

    out = [[state.t, state.kinetic_energy, state.internal_energy, state.total_energy],
           np.asarray(state.global_velocity, float).reshape(3),
           per_part(lambda r: r.internal_energy), per_part(lambda r: r.kinetic_energy),
           np.concatenate([np.asarray(r.rigid_body_velocity, float).reshape(3) if r is not None else np.zeros(3)
                           for r in rows]) if rows else [],
           per_part(lambda r: r.mass), per_part(lambda r: r.hourglass_energy)]
    walls = {ws.wid: ws for ws in (state.walls or [])}
    forces, points = [], []
    for w in model.walls:
        ws = walls.get(w.wid)
        forces.append(ws.normal_force if ws is not None else 0.0)
        d = ws.position if ws is not None else 0.0
        points.append(np.asarray(w.point, float) + d * np.asarray(w.normal, float))
    out += [forces, np.concatenate(points) if points else []]
    return out


def state_words(model, state) -> np.ndarray:
    """One state's words (float32), in the order of the module docstring."""
    c = _counts(model)
    n, m, e = c["n"], c["m"], c["e"]
    parts = _globals(model, state)
    xs, vs = [], []
    if n:
        xs.append(np.asarray(state.x if state.x is not None else model.particles.x, float).reshape(n, 3))
        vs.append(np.full((n, 3), np.nan) if state.v is None else np.asarray(state.v, float).reshape(n, 3))
    if m:
        xs.append(np.asarray(state.nx if state.nx is not None else model.nodes.x, float).reshape(m, 3))
        vs.append(np.full((m, 3), np.nan) if state.nv is None else np.asarray(state.nv, float).reshape(m, 3))
    parts += [np.concatenate(xs).ravel() if xs else [], np.concatenate(vs).ravel() if vs else []]
    if e:
        solid = np.empty((e, NV3D))
        solid[:, :6] = _cauchy(state.hs, state.hp, e)
        solid[:, 6] = _col(state.hepsp, e)
        parts += [solid.ravel(), _col(state.hactive, e, 1.0)]
    if n:
        active = np.ones(n, bool) if state.active is None else np.asarray(state.active, bool).reshape(n)
        mat = (np.asarray(model.particles.part) + 1).astype(float)
        sph = np.empty((n, c["nsph_vars"]))
        sph[:, 0] = np.where(active, mat, -mat)
        sph[:, 1] = _col(state.h, n)
        sph[:, 2] = _col(state.p, n)
        sph[:, 3:9] = _cauchy(state.s, state.p, n)
        sph[:, 9] = _col(state.epsp, n)
        sph[:, 10] = _col(state.rho, n)
        sph[:, 11] = _col(state.nneigh, n, 0.0)
        sph[:, 12] = np.asarray(model.particles.mass, float)
        parts.append(sph.ravel())
    return np.concatenate([np.asarray(p, dtype=float).ravel() for p in parts]).astype(_F32)


class D3plotWriter:
    """The d3plot family of one run; :meth:`write` appends one state (the first call writes ``d3plot``)."""

    def __init__(self, model, outdir: Path, title: str | None = None, family_bytes: int | None = None):
        self.model = model
        self.outdir = Path(outdir)
        self.title = model.title if title is None else title
        self.family_bytes = int(FAMILY_BYTES if family_bytes is None else family_bytes)
        self.state_bytes = (1 + _counts(model)["nglbv"] + self._field_words()) * 4
        self.members: list[Path] = []  # d3plot, d3plot01, ... written so far
        self._member_bytes = 0  # bytes in the current state member, end mark included
        self.nstates = 0

    def _field_words(self) -> int:
        c = _counts(self.model)
        return 6 * (c["n"] + c["m"]) + (NV3D + 1) * c["e"] + c["nsph_vars"] * c["n"]

    def _needs_new_member(self) -> bool:
        return len(self.members) < 2 or (self._member_bytes + self.state_bytes > self.family_bytes)

    def next_files(self) -> list[str]:
        """The files the next :meth:`write` creates or appends to (relative to the output directory)."""
        k = len(self.members) if self._needs_new_member() else len(self.members) - 1
        return ([BASE_NAME] if not self.members else []) + [member_name(max(k, 1))]

    def write(self, state) -> Path:
        if not self.members:
            path = self.outdir / BASE_NAME
            path.write_bytes(geometry(self.model, self.title))
            self.members.append(path)
        words = state_words(self.model, state).tobytes() + END_MARK.tobytes()
        if self._needs_new_member():
            path = self.outdir / member_name(len(self.members))
            path.write_bytes(words)
            self.members.append(path)
            self._member_bytes = len(words)
        else:
            path = self.members[-1]
            with open(path, "r+b") as fh:
                fh.seek(self._member_bytes - 4)  # over the previous end mark
                fh.write(words)
            self._member_bytes += len(words) - 4
        self.nstates += 1
        return path

    def files(self) -> list[Path]:
        return list(self.members)
