"""A run folder as Python objects, for notebooks: :func:`open_run` (``sphrun.open_run``).

``Result`` reads files only, and only when asked (every attribute is read on first use):

* ``histories`` — pandas DataFrames, one per history file (``glstat``, ``nodout``, ``rwforc``,
  ``matsum``, ``sphout``: the ``.csv`` twin of each LS-DYNA ASCII file, columns exactly the CSV
  header), and per history point: ``histories.point("head")`` (the nodout rows of that point);
* ``fields`` — the field states of ``fields.pvd`` in time order: ``fields.times``, ``fields[k]``
  (a meshio Mesh, read when indexed), ``fields.at(t)`` (the state nearest to t),
  ``fields.pyvista(k)`` (when pyvista is installed);
* ``metrics`` — :func:`sphrun.post.metrics.run_metrics` (maxima of the history points, contact,
  energy ratio, shape of the final state ...);
* ``run_info`` — run.json as a dict; ``units`` — its units record.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from functools import cached_property
from pathlib import Path

from ..errors import DeckError, Where

HISTORY_FILES = ("glstat", "nodout", "rwforc", "matsum", "sphout")


def read_frame(path: Path):
    """A sphrun CSV as a DataFrame (floats parsed exactly as Python's float() does)."""
    import pandas as pd

    return pd.read_csv(path, float_precision="round_trip")


class Histories(Mapping):
    """name -> DataFrame for every history CSV of the run (read on first access)."""

    def __init__(self, folder: Path):
        self.folder = folder
        self._frames: dict = {}

    def _names(self) -> list[str]:
        return [n for n in HISTORY_FILES if (self.folder / f"{n}.csv").exists()]

    def __getitem__(self, name: str):
        if name not in self._names():
            raise KeyError(f"{name!r}: this run has no {name}.csv (it has {', '.join(self._names()) or 'none'})")
        if name not in self._frames:
            self._frames[name] = read_frame(self.folder / f"{name}.csv")
        return self._frames[name]

    def __iter__(self):
        return iter(self._names())

    def __len__(self) -> int:
        return len(self._names())

    @property
    def points(self) -> list[str]:
        """The history point names of nodout, in the file's order."""
        return list(dict.fromkeys(self["nodout"]["name"].astype(str))) if "nodout" in self else []

    def point(self, name):
        """The nodout rows of one history point, by name or by id, indexed 0.. in time order."""
        nd = self["nodout"]
        sel = (nd["name"].astype(str) == str(name)) | (nd["id"].astype(str) == str(name))
        if not sel.any():
            raise KeyError(f"history point {name!r}: nodout has {', '.join(self.points)}")
        return nd[sel].reset_index(drop=True)


class Fields(Sequence):
    """The field states of the run, in time order; each VTU is read when indexed."""

    def __init__(self, folder: Path):
        from .metrics import field_states

        self.states = field_states(folder)

    @property
    def times(self) -> list[float]:
        return [t for t, _ in self.states]

    @property
    def files(self) -> list[Path]:
        return [f for _, f in self.states]

    def __len__(self) -> int:
        return len(self.states)

    def __getitem__(self, k):
        import meshio

        if isinstance(k, slice):
            return [self[i] for i in range(*k.indices(len(self)))]
        return meshio.read(self.states[k][1])

    def index_at(self, t: float) -> int:
        """Index of the state nearest to time t."""
        if not self.states:
            raise IndexError("this run has no field states")
        return min(range(len(self.states)), key=lambda k: abs(self.states[k][0] - t))

    def at(self, t: float):
        return self[self.index_at(t)]

    def pyvista(self, k: int):
        import pyvista  # optional: not a dependency of sphrun

        return pyvista.read(self.states[k][1])


class Result:
    """One run folder (see the module docstring)."""

    def __init__(self, folder: str | Path, solver=None):
        self.folder = Path(folder).resolve()  # lazy reads must not depend on a later chdir
        self.solver = solver  # the RunResult when this process ran it (sphrun.run), else None

    def __repr__(self) -> str:
        info = self.run_info
        return (f"Result({str(self.folder)!r}: {info.get('stop_reason', '?')} at t = {info.get('time')}, "
                f"{info.get('cycles')} cycles)")

    @cached_property
    def run_info(self) -> dict:
        p = self.folder / "run.json"
        return json.loads(p.read_text()) if p.exists() else {}

    @property
    def units(self) -> dict:
        return dict(self.run_info.get("units") or {})

    @cached_property
    def histories(self) -> Histories:
        return Histories(self.folder)

    @cached_property
    def fields(self) -> Fields:
        return Fields(self.folder)

    @cached_property
    def metrics(self) -> dict:
        from .metrics import run_metrics

        return run_metrics(self.folder)

    def point(self, name):
        """Shortcut for ``histories.point(name)``."""
        return self.histories.point(name)


def open_run(folder: str | Path) -> Result:
    """The run that ``sphrun run`` wrote into ``folder``."""
    folder = Path(folder)
    if not folder.is_dir() or not any((folder / f).exists() for f in ("run.json", "glstat.csv", "fields.pvd")):
        raise DeckError(f"{folder} is not a sphrun output directory", Where(str(folder)),
                        expected="a folder that sphrun run wrote (run.json, histories, fields.pvd)")
    return Result(folder)
