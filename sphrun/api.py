"""The programmatic API: the command line is a thin layer over these functions.

They return objects and raise :class:`sphrun.errors.SphrunError` for user mistakes; they never
print to stdout or exit.
"""

from __future__ import annotations

import os

from . import signals
from .deck import Deck, load_deck, save_deck
from .errors import SphrunError


def convert(src: str | os.PathLike, dst: str | os.PathLike, lsdyna: bool = False,
            params: dict | None = None) -> Deck:
    """Read ``src`` and write it to ``dst`` in the syntax its suffix names."""
    deck = load_deck(src, params)
    if lsdyna:
        from .model.lsdyna import expand_for_lsdyna

        deck = expand_for_lsdyna(deck)
    save_deck(deck, dst, lsdyna=lsdyna)
    return deck


def build(path: str | os.PathLike, sets: list[str] | None = None, params: dict | None = None,
          lenient: bool = False):
    """Read a deck, apply ``--set`` overrides, build the Model. Returns (deck, model, override records)."""
    from .deck.overrides import apply_sets
    from .model.build import build_model

    deck = load_deck(path, params)
    records = apply_sets(deck, list(sets or []))
    return deck, build_model(deck, lenient=lenient), records


def check(path: str | os.PathLike, sets: list[str] | None = None, params: dict | None = None,
          lenient: bool = False) -> dict:
    """What ``sphrun check`` reports, as the JSON document of the conventions page (plus details)."""
    import math

    from .kernels import kernel_name
    from .model.build import FORM_NAMES, stable_dt
    from .model.model import EOS_NAMES, SPH

    deck, model, records = build(path, sets, params, lenient)
    dt, controlled_by = stable_dt(model)
    endtim = model.control.endtim
    sph_parts = model.sph_parts
    kernels = sorted({p.section.kernel for p in sph_parts})
    parts = []
    for p in model.parts:
        d = {"pid": p.pid, "kind": p.kind, "count": p.count, "h0": p.h0 if p.kind == SPH else None,
             "mass": p.mass, "volume": p.volume, "name": p.name,
             "geometry_volume": p.geometry_volume,
             "geometry_mass": p.geometry_volume * p.material.rho if p.geometry_volume else None,
             "material": {"mid": p.material.mid, "type": p.material.name, "rho": p.material.rho,
                          "sound_speed": p.material.sound_speed, "params": p.material.named_props()},
             "eos": None if p.eos is None else {"eosid": p.eos.eosid, "type": EOS_NAMES[p.eos.kind]}}
        if p.kind == SPH:
            d["kernel"] = kernel_name(p.section.kernel)
            d["h_bounds"] = [p.section.hmin * p.h0, p.section.hmax * p.h0]
        parts.append(d)
    return {
        "deck": str(path),
        "title": model.title,
        "particles": len(model.particles),
        "nodes": len(model.nodes),
        "elements": len(model.hexes),
        "parts": parts,
        "form": model.control.form,
        "form_name": FORM_NAMES.get(model.control.form, ""),
        "reference_neighbours": _reference_neighbours(model),
        "kernel": kernel_name(kernels[0]) if len(kernels) == 1 else [kernel_name(k) for k in kernels] or None,
        "dt_estimate": dt if math.isfinite(dt) else None,
        "dt_controlled_by": controlled_by,
        "steps_estimate": int(math.ceil(endtim / dt)) if math.isfinite(dt) and dt > 0 else None,
        "endtim": endtim,
        "history_points": [{"name": h.name, "id": h.id, "kind": h.kind, "distance": h.distance}
                           for h in model.outputs.history],
        "walls": [{"id": w.wid, "normal": list(w.normal), "point": list(w.point), "fric": w.fric}
                  for w in model.walls],
        "overrides": records,
        "interpretations": model.interpretations,
        "files": deck.files,
    }


def _reference_neighbours(model) -> dict | None:
    """{min, mean, max} of the reference neighbours per particle of a FORM 7/8 model (``sphrun check``),
    symmetry ghosts included; None for the other forms."""
    if model.formulation is None or not model.formulation.total_lagrangian:
        return None
    from .solver.integrator import Integrator

    body = Integrator(model).sph
    inter = body.interacting(0.0)
    body.passes.build(inter)
    body.passes.neighbour_counts(inter, body.state.nneigh)
    nn = body.state.nneigh[inter]
    return {"min": int(nn.min()), "mean": float(nn.mean()), "max": int(nn.max())} if len(nn) else None


def deck_digest(files: list[str]) -> str:
    """sha256 over the bytes of the deck and every file it includes, in reading order."""
    import hashlib

    h = hashlib.sha256()
    for f in files:
        with open(f, "rb") as fh:
            h.update(fh.read())
    return h.hexdigest()


def prepare_outdir(outdir: str | os.PathLike, overwrite: bool):
    """Create OUTDIR; an existing non-empty one needs ``overwrite``, which removes only the files the
    previous run's run.json lists (:func:`sphrun.output.outdir.prepare`; call it holding the lock)."""
    from .output.outdir import prepare

    return prepare(outdir, overwrite)


def run(path: str | os.PathLike, outdir: str | os.PathLike | None = None, sets: list[str] | None = None,
        params: dict | None = None, endtim: float | None = None, threads: int | None = None,
        fields: bool = True, overwrite: bool = False, observer=None, lenient: bool = False,
        command: str = ""):
    """Run a deck: build the model, run the solver with the writers; returns the RunResult.

    The output directory is locked while the run writes there and ``overwrite`` removes only what a
    previous run wrote (:mod:`sphrun.output.outdir`); SIGTERM and SIGHUP end the run as Ctrl-C does,
    with its outputs flushed and stop reason ``interrupted`` (:mod:`sphrun.signals`, main thread only).
    """
    from pathlib import Path

    restore = signals.install()  # the command line has installed it already: then a no-op
    try:
        import numba

        from .deck.kfile import dumps_k
        from .output import Writers
        from .output.outdir import OutdirLock
        from .solver.integrator import run_model

        nthreads = int(threads) if threads is not None else numba.get_num_threads()
        if not 1 <= nthreads <= numba.config.NUMBA_NUM_THREADS:
            from .errors import DeckError, Where

            raise DeckError(f"--threads {nthreads}: this machine runs 1 to {numba.config.NUMBA_NUM_THREADS} "
                            "threads", Where("--threads"),
                            expected=f"--threads N with 1 <= N <= {numba.config.NUMBA_NUM_THREADS}")
        sets = list(sets or [])
        if endtim is not None:
            sets.append(f"CONTROL_TERMINATION.ENDTIM={endtim!r}")
        deck, model, records = build(path, sets, params, lenient)
        out = Path(outdir) if outdir is not None else Path.cwd() / (Path(path).stem + ".out")
        with OutdirLock.acquire(out, command):
            prepare_outdir(out, overwrite)
            info = {"deck": str(path), "deck_digest": deck_digest(deck.files), "overrides": records,
                    "threads": nthreads, "command": command, "files": deck.files,
                    "echo": dumps_k(deck, headers=True).splitlines(),
                    "form": model.control.form, "sph_particles": len(model.particles),
                    "solid_elements": len(model.hexes)}
            writers = Writers(model, out, info, fields=fields)
            try:
                result = run_model(model, writers, observer, threads=nthreads)
            except BaseException as exc:  # before or after the time loop: still close the outputs
                reason = "interrupted" if isinstance(exc, KeyboardInterrupt) else "error"
                writers.close(writers.state, reason, _escaped(exc, writers.state))
                raise
    finally:
        restore()
    result.outdir = out
    return result


def _escaped(exc: BaseException, state) -> str:
    """run.json's message for an exception that escaped the solver (set-up, or between loop and close)."""
    if isinstance(exc, KeyboardInterrupt):
        where = f"t = {state.t:.6e}, cycle {state.cycle}" if state is not None else "before the first cycle"
        return f"interrupted at {where}"
    return str(exc) if isinstance(exc, SphrunError) else f"{type(exc).__name__}: {exc}"
