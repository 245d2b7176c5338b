"""Time histories: glstat, nodout, rwforc, matsum, sphout as LS-DYNA ASCII files, and the same data as CSV.

Layouts are those of the keyword reference, §12 (``/work/shared/reference/lsdyna-keywords.md``,
after LSTC's ``l2a`` binout-to-ASCII translator), **newer revision** wherever the two revisions
differ. Every record is produced by C-compatible ``%`` formatting, so fixed columns hold exactly
as the reference lists them (parsers must slice by column: a three-digit exponent fills a ``%12.4E``
field with no separating blank).

Files (all under the output directory, no extension for the LS-DYNA ones)::

    glstat   glstat.csv    global energies, time step and its controlling element      (§12.3)
    nodout   nodout.csv    history points: displacement, velocity, acceleration, position (§12.2)
    rwforc   rwforc.csv    rigid-wall forces                                            (§12.5)
    matsum   matsum.csv    per-part energies, momentum, rigid-body velocity, mass       (§12.4)
    sphout   sphout.csv    SPH particles of *DATABASE_HISTORY_SPH: stress, strain, ...  (§12.6)

Every file starts with the common header (§12.1): ``" %s"`` with the deck title cut to 72
characters, then ``"                         ls-dyna %-22s date %s"`` with the version string
``sphrun <version>`` and the date ``mm/dd/yyyy``; then the legend block (entity id, title padded
to 70 characters) where the entities have titles, else ``"\\n\\n"``. glstat has no entities, hence
no legend.

Choices (the reference leaves them open, §13):

* glstat's time-step banner uses the type names ``sph   `` (particles) and ``solid `` (hexahedra),
  6 characters, so element id and part id fall at columns 45-54 and 63-72 as third-party parsers
  slice them. ``State.dt_controlled_by`` is a :class:`sphrun.solver.state.StepLimit` (data, never
  parsed text); "none" is written as ``unknown``.
* glstat writes the mandatory lines and, of the optional ones, the per-wall stonewall energy
  (``wall#`` = wall id; energy from ``State.walls``, or the global stonewall energy when the model
  has one wall and the state lists none), the hourglass energy, the eroded kinetic/internal
  energies, the node and element counts (SPH particles count as nodes *and* elements, as in
  LS-DYNA) and "time per zone cycle" (wall-clock nanoseconds per element and cycle since the
  previous sample). Rigid-body stopper, spring/damper, joint, eroded hourglass and the ratio
  without eroded energy are not written (sphrun has none of them). System damping and sliding
  interface energies are written as 0.
* glstat's kinetic energy includes the kinetic energy ½ M u² of moving rigid walls
  (``*RIGIDWALL_PLANAR_MOVING``), so the total energy and the ratio balance the energy a free wall
  takes up; their stonewall energy is the energy the contact dissipated (:mod:`sphrun.contact.rigidwall`).
  The global velocities are those of the parts (a wall is not a part).
* rwforc of a model with a moving rigid wall: two more columns after z-force (``%15.6E`` each,
  columns 81-95 and 96-110; CSV ``n-displacement``, ``n-velocity``): the wall's displacement d along
  its normal n at the sample time (the plane passes through T0 + d n) and its velocity along n
  during the step that ends there (u^(n−½); positive along n, towards the body). A fixed wall of such
  a model writes 0 in both. The reference's rwforc layout has no such columns (sphrun's choice);
  models without a moving wall keep the reference layout exactly.
* matsum: one entry per part (``mat.#`` = part id, as LS-DYNA's matsum is per part); the eroded
  energies are always written (sphrun always tracks them, and a file keeps one layout); solid
  parts get the ``hgeng``/``+mass`` line (followed by the newer revision's blank lines), SPH parts
  the ``+mass``-only line.
* sphout: ``mat`` = part id; ``sig-*`` = s − p I (Cauchy, tension positive); ``eps-*`` = the
  integrated total strain tensor (tensor shear components, not engineering); ``act`` = 1 active,
  0 deactivated; the newer density line with ``temperature`` written as 0; ``effsg`` = von Mises
  stress of s; ``state`` = ``elastic`` / ``plastic`` (yield > 0 and effsg ≥ 0.999·yield) /
  ``deleted`` (inactive).
* nodout: one row per history point in the Model's order; a point of kind ``"sph"`` reads
  ``State.x/x0/v/a`` at its particle index, a ``"node"`` point ``State.nx/nx0/nv/na``. A missing
  array (None) is written as NaN, never as a made-up 0.

CSV files: a header row of the LS-DYNA labels, one row per entity and sample, floats written with
``repr`` (shortest text that reads back to the same double, ``nan``/``inf`` for non-finite).
``nodout.csv``: ``time,id,name,x-disp,...,z-coor`` exactly as the conventions page says;
``glstat.csv``: ``time,time step,kinetic energy,internal energy,hourglass energy,stonewall energy,
total energy,total energy / initial energy`` then ``external work,eroded kinetic energy,eroded
internal energy,global x velocity,global y velocity,global z velocity,number of nodes,number of
elements,cycle``; ``rwforc.csv``: ``time,wall#,normal-force,x-force,y-force,z-force`` (a model with a
``RIGIDWALL_PLANAR_MOVING`` adds ``n-displacement,n-velocity``, see rwforc below);
``matsum.csv``: ``time,mat.#,inten,kinen,eroded_ie,eroded_ke,x-mom,y-mom,z-mom,x-rbv,y-rbv,z-rbv,
hgeng,mass``; ``sphout.csv``: ``time,particle,mat,sig-xx..sig-zx,eps-xx..eps-zx,density,smooth,
neigh,act,yield,effsg,state,epsp``.

Buffering: a sample is formatted when it is taken (the solver reuses its arrays) and kept in
memory; complete records are appended to the files in chunks (every ``chunk`` samples, at least
every ``flush_s`` seconds of wall time, and at close). The files are created (truncated) with their
headers when the writers start, then only ever appended to, whole records at a time, so a run that
stops early leaves every flushed sample and no partial line. Nothing here is called from jitted code.
"""

from __future__ import annotations

import math
import os
import time as _time
from pathlib import Path

import numpy as np

from .. import __version__

CHUNK = 200  # samples buffered before a flush
FLUSH_S = 10.0  # ... or this many wall-clock seconds since the last flush

_SPH_TYPE, _SOLID_TYPE = "sph   ", "solid "


# --------------------------------------------------------------------------------------------------
# small formatting helpers
# --------------------------------------------------------------------------------------------------
def header_text(title: str, date: str | None = None) -> str:
    """The common header of §12.1 (newer revision)."""
    date = date or _time.strftime("%m/%d/%Y")
    version = f"sphrun {__version__}"
    return " %s\n" % (title or "")[:72] + "                         ls-dyna %-22s date %s\n" % (version, date[:10])


def legend_text(entities: list[tuple[int, str]]) -> str:
    """The legend block of §12.1; ``"\\n\\n"`` when no entity has a title."""
    if not entities or not any(t for _, t in entities):
        return "\n\n"
    out = ["\n{BEGIN LEGEND}\n", " Entity #        Title\n"]
    out += ["%9d     %-70.70s\n" % (i, t) for i, t in entities]
    out.append("\n{END LEGEND}\n")
    return "".join(out)


def csv_float(v) -> str:
    return repr(float(v))


def csv_text(s: str) -> str:
    s = str(s)
    if any(c in s for c in ',"\n\r'):
        return '"' + s.replace('"', '""') + '"'
    return s


def dt_banner(cycle: int, controlled_by) -> str:
    """glstat's time-step banner (§12.3, newer revision) from the solver's
    :class:`sphrun.solver.state.StepLimit` (kind "sph" / "solid" with element and part id, or "none")."""
    kind = {"sph": _SPH_TYPE, "solid": _SOLID_TYPE}.get(getattr(controlled_by, "kind", None))
    if kind is None:
        return "\n\n dt of cycle%8d is controlled by %s\n" % (cycle, "unknown")
    return "\n\n dt of cycle%8d is controlled by %s%10d of part%10d\n" % (cycle, kind, controlled_by.id,
                                                                              controlled_by.part)


def von_mises(s: np.ndarray) -> np.ndarray:
    """Von Mises stress sqrt(3/2 s':s') of (..., 3, 3) tensors (s' = deviator of s)."""
    s = np.asarray(s, dtype=float)
    tr = np.trace(s, axis1=-2, axis2=-1)
    d = s - tr[..., None, None] / 3.0 * np.eye(3)
    return np.sqrt(1.5 * np.sum(d * d, axis=(-2, -1)))


def _row3(arr, i) -> tuple[float, float, float]:
    if arr is None:
        return (math.nan, math.nan, math.nan)
    r = arr[i]
    return (float(r[0]), float(r[1]), float(r[2]))


def _at(arr, i, default=math.nan):
    return default if arr is None else arr[i]


def append_records(path: Path, text: str) -> None:
    """Append whole records: when the write fails (a full disk), the file is cut back to its size before,
    so it never ends in a partial line; the error is re-raised."""
    size = path.stat().st_size if path.exists() else 0
    try:
        with open(path, "a", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
    except OSError:
        try:
            os.truncate(path, size)
        except OSError:
            pass
        raise


# --------------------------------------------------------------------------------------------------
# cadence
# --------------------------------------------------------------------------------------------------
class Cadence:
    """Output times k·DT, k = 0, 1, 2 ...: a sample is due at the first step with t ≥ k·DT.

    After a sample at t the next k is the first with k·DT > t, so a step longer than DT writes one
    sample, not several. A relative tolerance of 1e-9·DT absorbs round-off of accumulated times
    (t = 10 × 3e-7 counts as reaching 3e-6). DT ≤ 0: never due.
    """

    TOL = 1e-9

    def __init__(self, dt: float):
        self.dt = float(dt or 0.0)
        self.k = 0

    @property
    def active(self) -> bool:
        return self.dt > 0.0

    @property
    def next_time(self) -> float:
        return self.k * self.dt - self.TOL * self.dt if self.active else math.inf

    def due(self, t: float) -> bool:
        return self.active and t >= self.next_time

    def advance(self, t: float) -> None:
        if not self.active:
            return
        self.k = max(self.k + 1, int(math.floor(t / self.dt)))
        while self.k * self.dt - self.TOL * self.dt <= t:
            self.k += 1


# --------------------------------------------------------------------------------------------------
# one history file (ASCII + CSV)
# --------------------------------------------------------------------------------------------------
class HistoryFile:
    """Base: an ASCII file and its CSV twin, a cadence, a buffer of formatted records."""

    name = ""
    csv_columns: tuple[str, ...] = ()

    def __init__(self, model, outdir: Path, dt: float, chunk: int = CHUNK, flush_s: float = FLUSH_S):
        self.model = model
        self.outdir = Path(outdir)
        self.path = self.outdir / self.name
        self.csv_path = self.outdir / (self.name + ".csv")
        self.cadence = Cadence(dt)
        self.chunk, self.flush_s = int(chunk), float(flush_s)
        self._text: list[str] = []
        self._csv: list[str] = []
        self._pending = 0
        self._last_flush = _time.monotonic()
        self.samples = 0
        self.last_cycle: int | None = None
        self.last_time: float | None = None
        self.opened = False

    # -- to override ------------------------------------------------------------------------------
    def legend(self) -> str:
        return "\n\n"

    def preamble(self) -> str:
        """Text after the legend, before the first state (e.g. rwforc's column header)."""
        return ""

    def format(self, state) -> tuple[str, list[str]]:
        """(ASCII record, CSV lines) of one sample."""
        raise NotImplementedError

    # -- machinery --------------------------------------------------------------------------------
    def open(self) -> None:
        """Create both files with their headers (truncating what was there)."""
        self.outdir.mkdir(parents=True, exist_ok=True)
        with open(self.path, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(header_text(self.model.title) + self.legend() + self.preamble())
        with open(self.csv_path, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(",".join(csv_text(c) for c in self.csv_columns) + "\n")
        self.opened = True
        self._last_flush = _time.monotonic()

    def sample(self, state) -> None:
        text, rows = self.format(state)
        self._text.append(text)
        self._csv.extend(rows)
        self._pending += 1
        self.samples += 1
        self.last_cycle, self.last_time = int(state.cycle), float(state.t)
        if self._pending >= self.chunk or _time.monotonic() - self._last_flush >= self.flush_s:
            self.flush()

    def maybe_sample(self, state) -> bool:
        if self.cadence.due(state.t):
            self.sample(state)
            self.cadence.advance(state.t)
            return True
        return False

    def flush(self) -> None:
        if not self.opened:
            self.open()
        if self._text:
            append_records(self.path, "".join(self._text))
            self._text.clear()
        if self._csv:
            append_records(self.csv_path, "".join(self._csv))
            self._csv.clear()
        self._pending = 0
        self._last_flush = _time.monotonic()

    def files(self) -> list[Path]:
        return [self.path, self.csv_path] if self.opened else []


# --------------------------------------------------------------------------------------------------
# glstat (§12.3)
# --------------------------------------------------------------------------------------------------
class Glstat(HistoryFile):
    name = "glstat"
    csv_columns = ("time", "time step", "kinetic energy", "internal energy", "hourglass energy",
                   "stonewall energy", "total energy", "total energy / initial energy", "external work",
                   "eroded kinetic energy", "eroded internal energy", "global x velocity",
                   "global y velocity", "global z velocity", "number of nodes", "number of elements",
                   "cycle")

    def __init__(self, *a, **kw):
        super().__init__(*a, **kw)
        m = self.model
        self.n_nodes = len(m.particles) + len(m.nodes)
        self.n_elements = len(m.particles) + len(m.hexes)
        self._clock = (_time.perf_counter(), 0)

    def legend(self) -> str:
        return ""

    def wall_energies(self, state) -> list[tuple[int, float]]:
        by_id = {w.wid: float(w.energy) for w in (state.walls or [])}
        walls = self.model.walls
        if not by_id and len(walls) == 1:
            return [(walls[0].wid, float(state.stonewall_energy))]
        return [(w.wid, by_id.get(w.wid, 0.0)) for w in walls]

    def zone_ns(self, cycle: int) -> int:
        now = _time.perf_counter()
        t0, c0 = self._clock
        self._clock = (now, cycle)
        n = (cycle - c0) * max(self.n_elements, 1)
        return int(round((now - t0) * 1e9 / n)) if n > 0 else 0

    def format(self, state):
        gv = state.global_velocity if state.global_velocity is not None else np.full(3, math.nan)
        te, ratio = state.total_energy, state.energy_ratio
        L = [dt_banner(int(state.cycle), state.dt_controlled_by)]
        L.append(" time...........................%14.5E\n" % state.t)
        L.append(" time step......................%14.5E\n" % state.dt)
        L.append(" kinetic energy.................%14.5E\n" % state.kinetic_energy)
        L.append(" internal energy................%14.5E\n" % state.internal_energy)
        for wid, e in self.wall_energies(state):
            L.append(" stonewall energy...............%14.5E wall#%2d\n" % (e, wid))
        L.append(" hourglass energy ..............%14.5E\n" % state.hourglass_energy)
        L.append(" system damping energy..........%14.5E\n" % 0.0)
        L.append(" sliding interface energy.......%14.5E\n" % 0.0)
        L.append(" external work..................%14.5E\n" % state.external_work)
        L.append(" eroded kinetic energy..........%14.5E\n" % state.eroded_kinetic_energy)
        L.append(" eroded internal energy.........%14.5E\n" % state.eroded_internal_energy)
        L.append(" total energy...................%14.5E\n" % te)
        L.append(" total energy / initial energy..%14.5E\n" % ratio)
        L.append(" global x velocity..............%14.5E\n" % gv[0])
        L.append(" global y velocity..............%14.5E\n" % gv[1])
        L.append(" global z velocity..............%14.5E\n" % gv[2])
        L.append(" number of nodes................%14d\n" % self.n_nodes)
        L.append(" number of elements.............%14d\n" % self.n_elements)
        L.append(" time per zone cycle.(nanosec)..%14d\n" % self.zone_ns(int(state.cycle)))
        f = csv_float
        row = ",".join([f(state.t), f(state.dt), f(state.kinetic_energy), f(state.internal_energy),
                        f(state.hourglass_energy), f(state.stonewall_energy), f(te), f(ratio),
                        f(state.external_work), f(state.eroded_kinetic_energy),
                        f(state.eroded_internal_energy), f(gv[0]), f(gv[1]), f(gv[2]),
                        str(self.n_nodes), str(self.n_elements), str(int(state.cycle))]) + "\n"
        return "".join(L), [row]


# --------------------------------------------------------------------------------------------------
# nodout (§12.2)
# --------------------------------------------------------------------------------------------------
NODOUT_COLUMNS = ("time", "id", "name", "x-disp", "y-disp", "z-disp", "x-vel", "y-vel", "z-vel",
                  "x-accl", "y-accl", "z-accl", "x-coor", "y-coor", "z-coor")


class Nodout(HistoryFile):
    name = "nodout"
    csv_columns = NODOUT_COLUMNS

    def legend(self) -> str:
        return legend_text([(h.id, h.name) for h in self.model.outputs.history])

    def point(self, state, h) -> tuple[float, ...]:
        if h.kind == "sph":
            x, x0, v, a = state.x, state.x0, state.v, state.a
        else:
            x, x0, v, a = state.nx, state.nx0, state.nv, state.na
        xi, x0i = _row3(x, h.index), _row3(x0, h.index)
        d = tuple(p - q for p, q in zip(xi, x0i))
        return d + _row3(v, h.index) + _row3(a, h.index) + xi

    def format(self, state):
        L = ["\n\n\n n o d a l   p r i n t   o u t   f o r   t i m e  s t e p%8d"
             "                              ( at time%14.7E )\n" % (int(state.cycle), state.t),
             "\n nodal point  x-disp     y-disp      z-disp      x-vel       y-vel       z-vel      "
             "x-accl      y-accl      z-accl      x-coor      y-coor      z-coor\n"]
        rows = []
        tt = csv_float(state.t)
        for h in self.model.outputs.history:
            q = self.point(state, h)
            L.append("%9d%13.4E%12.4E%12.4E" % ((h.id,) + q[0:3])
                     + "%12.4E%12.4E%12.4E" % q[3:6] + "%12.4E%12.4E%12.4E" % q[6:9]
                     + "%12.4E%12.4E%12.4E\n" % q[9:12])
            rows.append(",".join([tt, str(h.id), csv_text(h.name)] + [csv_float(v) for v in q]) + "\n")
        return "".join(L), rows


# --------------------------------------------------------------------------------------------------
# rwforc (§12.5)
# --------------------------------------------------------------------------------------------------
class Rwforc(HistoryFile):
    name = "rwforc"
    csv_columns = ("time", "wall#", "normal-force", "x-force", "y-force", "z-force")
    MOVING_COLUMNS = ("n-displacement", "n-velocity")  # models with a RIGIDWALL_PLANAR_MOVING

    def __init__(self, *a, **kw):
        super().__init__(*a, **kw)
        self.moving = any(w.moving is not None for w in self.model.walls)
        if self.moving:
            self.csv_columns = Rwforc.csv_columns + Rwforc.MOVING_COLUMNS

    def legend(self) -> str:
        return legend_text([(w.wid, w.title) for w in self.model.walls])

    def preamble(self) -> str:
        head = "\n\n    time       wall#   normal-force    x-force        y-force        z-force"
        return head + ("    n-displacement     n-velocity\n" if self.moving else "\n")

    def format(self, state):
        by_id = {w.wid: w for w in (state.walls or [])}
        L, rows = [], []
        for w in self.model.walls:
            ws = by_id.get(w.wid)
            if ws is None:
                fn, f = 0.0, (0.0, 0.0, 0.0)
            else:
                fn, f = float(ws.normal_force), tuple(float(c) for c in ws.force)
            line = "%12.5E%8d%15.6E%15.6E%15.6E%15.6E" % ((state.t, w.wid, fn) + f)
            row = [csv_float(state.t), str(w.wid), csv_float(fn)] + [csv_float(c) for c in f]
            if self.moving:  # a fixed wall of such a model: 0, 0 (it does not move)
                dv = (float(ws.position), float(ws.velocity)) if ws is not None and w.moving is not None else (0.0, 0.0)
                line += "%15.6E%15.6E" % dv
                row += [csv_float(c) for c in dv]
            L.append(line + "\n")
            rows.append(",".join(row) + "\n")
        return "".join(L), rows


# --------------------------------------------------------------------------------------------------
# matsum (§12.4)
# --------------------------------------------------------------------------------------------------
class Matsum(HistoryFile):
    name = "matsum"
    csv_columns = ("time", "mat.#", "inten", "kinen", "eroded_ie", "eroded_ke", "x-mom", "y-mom", "z-mom",
                   "x-rbv", "y-rbv", "z-rbv", "hgeng", "mass")

    def legend(self) -> str:
        return legend_text([(p.pid, p.name) for p in self.model.parts])

    def format(self, state):
        from ..solver.state import PartSums

        by_id = {ps.pid: ps for ps in (state.parts or [])}
        L = ["\n\n time =%13.4E\n" % state.t]
        rows = []
        for part in self.model.parts:
            ps = by_id.get(part.pid) or PartSums(part.pid, mass=part.mass)
            mom = tuple(float(c) for c in ps.momentum)
            rbv = tuple(float(c) for c in ps.rigid_body_velocity)
            L.append((" mat.#=%5d   " if part.pid < 100000 else " mat.#=%8d") % part.pid)
            L.append("          inten=%13.4E     kinen=%13.4E" % (ps.internal_energy, ps.kinetic_energy))
            L.append("     eroded_ie=%13.4E     eroded_ke=%13.4E" % (ps.eroded_internal_energy,
                                                                      ps.eroded_kinetic_energy))
            L.append("\n")
            L.append(" x-mom=%13.4E     y-mom=%13.4E     z-mom=%13.4E\n" % mom)
            L.append(" x-rbv=%13.4E     y-rbv=%13.4E     z-rbv=%13.4E\n" % rbv)
            if part.kind == "solid":
                L.append("                         hgeng=%13.4E     " % ps.hourglass_energy
                         + "+mass=%13.4E\n" % ps.mass + "\n\n")
            else:
                L.append(" " * 49 + "+mass=%13.4E\n" % ps.mass)
            f = csv_float
            rows.append(",".join([f(state.t), str(part.pid), f(ps.internal_energy), f(ps.kinetic_energy),
                                  f(ps.eroded_internal_energy), f(ps.eroded_kinetic_energy)]
                                 + [f(c) for c in mom] + [f(c) for c in rbv]
                                 + [f(ps.hourglass_energy), f(ps.mass)]) + "\n")
        return "".join(L), rows


# --------------------------------------------------------------------------------------------------
# sphout (§12.6)
# --------------------------------------------------------------------------------------------------
_COMP = ((0, 0), (1, 1), (2, 2), (0, 1), (1, 2), (2, 0))


class Sphout(HistoryFile):
    name = "sphout"
    csv_columns = (("time", "particle", "mat") + tuple("sig-" + c for c in ("xx", "yy", "zz", "xy", "yz", "zx"))
                   + tuple("eps-" + c for c in ("xx", "yy", "zz", "xy", "yz", "zx"))
                   + ("density", "smooth", "neigh", "act", "yield", "effsg", "state", "epsp"))

    def __init__(self, *a, **kw):
        super().__init__(*a, **kw)
        m = self.model
        self.index = np.asarray(m.outputs.history_sph, dtype=np.int64)
        pids = np.array([p.pid for p in m.parts], dtype=np.int64)
        self.ids = m.particles.ids[self.index] if len(self.index) else np.zeros(0, np.int64)
        self.pid = pids[m.particles.part[self.index]] if len(self.index) else np.zeros(0, np.int64)

    def legend(self) -> str:
        used = set(int(p) for p in self.pid)
        return legend_text([(p.pid, p.name) for p in self.model.parts if p.pid in used])

    def format(self, state):
        idx = self.index
        n = len(idx)
        nan6 = np.full((n, 3, 3), math.nan)
        s = np.asarray(state.s[idx], float) if state.s is not None else nan6
        p = np.asarray(state.p[idx], float) if state.p is not None else np.full(n, math.nan)
        sig = s - p[:, None, None] * np.eye(3)
        eps = np.asarray(state.eps[idx], float) if state.eps is not None else nan6
        vm = von_mises(s)
        L = ["\n\n\n S P H   o u t p u t       at time%11.4E     for  time  step%10d\n" % (state.t, int(state.cycle))]
        rows = [[csv_float(state.t), str(int(self.ids[k])), str(int(self.pid[k]))] for k in range(n)]
        for label, ten in (("sig", sig), ("eps", eps)):
            L.append("\n particle  mat    %s-xx      %s-yy      %s-zz      %s-xy      %s-yz      %s-zx %s\n"
                     % ((label,) * 6 + (" " if label == "sig" else "",)))
            for k in range(n):
                c = tuple(float(ten[k][i, j]) for i, j in _COMP)
                L.append("%8d%6d%12.4E%12.4E%12.4E%12.4E%12.4E%12.4E\n" % ((int(self.ids[k]), int(self.pid[k])) + c))
                rows[k] += [csv_float(v) for v in c]
        L.append("\n particle  mat    density     smooth     neigh   act  temperature\n")
        states = []
        for k in range(n):
            i = int(idx[k])
            rho, h = float(_at(state.rho, i)), float(_at(state.h, i))
            nn = int(_at(state.nneigh, i, 0))
            act = int(bool(_at(state.active, i, True)))
            L.append("%8d%6d%12.4E%12.4E%7d%6d  %12.4E\n" % (int(self.ids[k]), int(self.pid[k]), rho, h, nn, act, 0.0))
            rows[k] += [csv_float(rho), csv_float(h), str(nn), str(act)]
            states.append(act)
        L.append("\n particle  mat    yield       effsg       state \n")
        for k in range(n):
            i = int(idx[k])
            y = float(_at(state.yield_stress, i, 0.0))
            st = "deleted" if not states[k] else ("plastic" if y > 0.0 and vm[k] >= 0.999 * y else "elastic")
            L.append("%8d%6d%12.4E%12.4E   %7s\n" % (int(self.ids[k]), int(self.pid[k]), y, vm[k], st))
            rows[k] += [csv_float(y), csv_float(vm[k]), st, csv_float(_at(state.epsp, i))]
        return "".join(L), [",".join(r) + "\n" for r in rows]


def make_histories(model, outdir: Path, chunk: int = CHUNK, flush_s: float = FLUSH_S) -> tuple[list[HistoryFile], list[str]]:
    """The history files the DATABASE cards request (DT > 0), and notes on requests that write nothing."""
    o = model.outputs
    out, notes = [], []
    if o.glstat > 0:
        out.append(Glstat(model, outdir, o.glstat, chunk, flush_s))
    if o.matsum > 0:
        out.append(Matsum(model, outdir, o.matsum, chunk, flush_s))
    if o.rwforc > 0:
        if model.walls:
            out.append(Rwforc(model, outdir, o.rwforc, chunk, flush_s))
        else:
            notes.append("DATABASE_RWFORC requested but the model has no rigid wall: no rwforc written")
    if o.nodout > 0:
        if o.history:
            out.append(Nodout(model, outdir, o.nodout, chunk, flush_s))
        else:
            notes.append("DATABASE_NODOUT requested but no history points (DATABASE_HISTORY_NODE / "
                         "SPHRUN_HISTORY_POINT): no nodout written")
    if o.sphout > 0:
        if o.history_sph:
            out.append(Sphout(model, outdir, o.sphout, chunk, flush_s))
        else:
            notes.append("DATABASE_SPHOUT requested but no DATABASE_HISTORY_SPH particles: no sphout written")
    return out, notes
