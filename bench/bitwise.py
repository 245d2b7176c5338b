"""Bitwise comparison of two sphrun checkouts: run the same cases, dump every State array, compare.

    # in each checkout (PYTHONPATH pointing at it), then compare the two dumps:
    PYTHONPATH=/path/to/old python bench/bitwise.py run /path/to/old old.npz [--cycles 150]
    PYTHONPATH=/path/to/new python bench/bitwise.py run /path/to/new new.npz [--cycles 150]
    python bench/bitwise.py compare old.npz new.npz

Used for the physics-core refactor (issue 13): 12 cases, 330 arrays, bit-identical to c052dbd.
Works with the old single-class loop (sphrun.solver.loop) and the integrator (sphrun.solver.integrator).
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import numpy as np

CASES = {
    "taylor": ("decks/taylor_bar.yaml", []),
    **{f"form{f}": ("decks/taylor_bar.yaml", [f"CONTROL_SPH.FORM={f}"]) for f in (1, 2, 3, 5, 6)},
    "fem": ("decks/taylor_bar_fem.yaml", []),
    "elastic_sym": ("decks/elastic_bar.yaml", []),
    "copper": ("decks/taylor_bar_copper_jc.yaml", []),
    "wilkins": ("decks/taylor_bar_al_wilkins.yaml", []),
    "maxv": ("decks/taylor_bar.yaml", ["CONTROL_SPH.MAXV=-1.5e5"]),
    "aseps_f1": ("decks/taylor_bar.yaml", ["SPHRUN_CONTROL_SPH.ASEPS=0.3", "CONTROL_SPH.FORM=1"]),
    "quintic_f3": ("decks/taylor_bar.yaml", ["SECTION_SPH.SPHKERN=1", "CONTROL_SPH.FORM=3"]),
}
MOVING = """TITLE: moving wall
CONTROL_TERMINATION: {ENDTIM: 2.0e-5}
SECTION_SPH: {SECID: 1, CSLH: 1.2}
MAT_ELASTIC: {MID: 1, RO: 7.85e-9, E: 2.0e5, PR: 0.3}
PART: {HEADING: bar, PID: 1, SECID: 1, MID: 1}
SPHRUN_SPH_CYLINDER: {PID: 1, R: 2.0, L: 10.0, PITCH: 1.0}
INITIAL_VELOCITY_GENERATION: {ID: 1, STYP: 2, VX: -1.0e5}
RIGIDWALL_PLANAR_MOVING: {XH: 1.0, MASS: 1.0e-6}
"""


def _run_model():
    try:
        from sphrun.solver.integrator import run_model
    except ImportError:  # the single-class loop before issue 13
        from sphrun.solver.loop import run_model
    return run_model


def _dump(name, st, out: dict) -> None:
    for k, v in vars(st).items():
        if isinstance(v, np.ndarray):
            out[f"{name}.{k}"] = v
        elif isinstance(v, (int, float)):
            out[f"{name}.{k}"] = np.array(v)
    out[f"{name}.walls"] = np.array([[w.energy, w.normal_force, w.position, w.velocity] for w in st.walls] or [[0.0]])


def run(root: Path, dest: str, cycles: int) -> None:
    from sphrun import api

    run_model = _run_model()
    res = {}
    decks = dict(CASES)
    tmp = Path(tempfile.mkdtemp()) / "moving.yaml"
    tmp.write_text(MOVING)
    for name, (deck, sets) in list(decks.items()) + [("moving", (str(tmp), []))]:
        model = api.build(root / deck, sets + [f"CONTROL_TERMINATION.ENDCYC={cycles}"])[1]
        st = run_model(model, threads=2).state
        _dump(name, st, res)
        print(name, st.cycle, st.energy_ratio, flush=True)
    np.savez(dest, **res)


def compare(a_path: str, b_path: str) -> int:
    a, b = np.load(a_path), np.load(b_path)
    common = sorted(set(a.files) & set(b.files))
    bad = 0
    for k in common:
        x, y = a[k], b[k]
        if x.shape != y.shape or not np.array_equal(x, y, equal_nan=True):
            bad += 1
            scale = float(np.abs(x).max()) if x.size and x.shape == y.shape else 0.0
            rel = float(np.abs(x - y).max()) / scale if scale else float("nan")
            print(f"differs: {k}  max |diff| / max |value| = {rel:.3g}")
    print(f"{len(common)} arrays compared, {bad} differ")
    return 1 if bad else 0


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("root", type=Path)
    r.add_argument("dest")
    r.add_argument("--cycles", type=int, default=150)
    c = sub.add_parser("compare")
    c.add_argument("a")
    c.add_argument("b")
    args = ap.parse_args()
    raise SystemExit(run(args.root, args.dest, args.cycles) if args.cmd == "run" else compare(args.a, args.b))
