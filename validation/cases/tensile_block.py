#!/usr/bin/env python
"""Deck generator of the SPH tensile-instability case (Swegle, Hicks & Attaway 1995).

An elastic steel block as an explicit ``*NODE`` / ``*ELEMENT_SPH`` lattice (pitch DP, cubic kernel,
h = 1.2 DP, FORM 0), given the homogeneous stretching velocity of ``*INITIAL_VELOCITY_NODE``

    v = RATE * (x - x_c)    (hydrostatic: all three components; uniaxial: x only)

with x_c the corner on the symmetry planes, so the interior starts stress free and goes into
tension (RATE > 0) or compression (RATE < 0) at once. Symmetry planes (BOUNDARY_SPH_SYMMETRY_PLANE):
hydrostatic, the three faces through x_c (an octant of a block twice the size); uniaxial, x = 0 and
the four side faces (uniaxial strain, a bar along x whose only free face is x = L). Lattice
positions get an optional uniform random perturbation of +-PERTURB*DP per component (fixed seed)
to seed the instability. ``*SPHRUN_CONTROL_SPH`` is always written, with ASEPS / ASN as given
(ASEPS 0: no artificial stress), so the same deck runs with artificial stress by
``--set SPHRUN_CONTROL_SPH.ASEPS=0.3``.

Why the instability must show: for the cubic spline at h = 1.2 DP the nearest neighbours sit at
q = r/h = 0.83 > 2/3, where W'' > 0, so a tensile stress satisfies Swegle's condition sigma W'' > 0
(sph-theory.md section 9); a compressive one does not.

Units: mm, s, tonne, N, MPa (steel: RO 7.87e-9, E 2.05e5, PR 0.29, as decks/elastic_bar.yaml).

    python validation/cases/tensile_block.py OUT.k [--mode uniaxial|hydrostatic] [--rate=-1e3] [--aseps 0.3] ...

The deck is written with sphrun's own writer (lossless: a value that does not fit its fixed field
makes that card free format), so it reads back exactly as generated.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

RHO, E, PR = 7.87e-9, 2.05e5, 0.29

# Defaults of the two modes. uniaxial: a 100 mm bar (1600 particles); the release wave from the free
# end reaches the symmetry plane at L/c = 17 us and the stress there changes sign at 2L/c = 34 us, so
# over the 30 us the part near the plane stays in tension (compression for RATE < 0); before release
# the axial stress is M RATE t (M = K + 4G/3 = 2.8e5 MPa), 2.8 GPa at 10 us (elastic by construction:
# the case tests the numerics, not steel).
# hydrostatic: a 16 mm octant (4096 particles); release reaches the centre at 2.7 us, after which the
# block breathes (tension and compression alternate with a period of about 9 us).
MODES = {
    "uniaxial": {"n": (100, 4, 4), "rate": 1.0e3, "endtim": 3.0e-5},
    "hydrostatic": {"n": (16, 16, 16), "rate": 2.0e4, "endtim": 1.6e-5},
}


def lattice(n, dp: float, perturb: float, seed: int) -> np.ndarray:
    """Cell-centred lattice of n = (nx, ny, nz) points in [0, n dp]; ids layer by layer along x, then by y, then z."""
    nx, ny, nz = n
    i, j, k = np.meshgrid(np.arange(nx), np.arange(ny), np.arange(nz), indexing="ij")
    x = (np.stack([i.ravel(), j.ravel(), k.ravel()], axis=1) + 0.5) * dp
    if perturb:
        x = x + np.random.default_rng(seed).uniform(-perturb * dp, perturb * dp, x.shape)
    return x


def deck_yaml(mode: str = "uniaxial", n=None, dp: float = 1.0, rate: float | None = None,
              endtim: float | None = None, perturb: float = 1.0e-3, seed: int = 1995,
              aseps: float = 0.0, asn: float = 4.0, states: int = 15, form: int = 0) -> str:
    """The deck as YAML text (sphrun's YAML deck shape); :func:`write_deck` converts it to ``.k``."""
    if mode not in MODES:
        raise ValueError(f"mode {mode!r}: expected one of {', '.join(MODES)}")
    d = MODES[mode]
    n = tuple(n or d["n"])
    rate = d["rate"] if rate is None else rate
    endtim = d["endtim"] if endtim is None else endtim
    x = lattice(n, dp, perturb, seed)
    v = rate * x if mode == "hydrostatic" else np.column_stack([rate * x[:, 0], np.zeros((len(x), 2))])
    L = [float(c) * dp for c in n]
    planes = [[0.0, 0.0, 0.0, 1.0, 0.0, 0.0]]
    if mode == "hydrostatic":
        planes += [[0.0, 0.0, 0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 0.0, 0.0, 1.0]]
    else:
        planes += [[0.0, 0.0, 0.0, 0.0, 1.0, 0.0], [0.0, L[1], 0.0, 0.0, L[1] - 1.0, 0.0],
                   [0.0, 0.0, 0.0, 0.0, 0.0, 1.0], [0.0, 0.0, L[2], 0.0, 0.0, L[2] - 1.0]]
    kind = "tension" if rate > 0 else "compression" if rate < 0 else "at rest"
    lines = [
        f"TITLE: tensile instability, {mode} {kind}, rate {rate:g}/s, {len(x)} particles, ASEPS {aseps:g}"
        + (f", FORM {form}" if form else ""),
        f"CONTROL_TERMINATION: {{ENDTIM: {endtim!r}}}",
        "CONTROL_TIMESTEP: {TSSFAC: 0.9}",
        f"CONTROL_SPH: {{NCBS: 1, FORM: {form}}}",
        f"SPHRUN_CONTROL_SPH: {{ASEPS: {aseps!r}, ASN: {asn!r}}}",
        "SECTION_SPH: {SECID: 1, CSLH: 1.2, SPHKERN: 0}",
        f"MAT_ELASTIC_TITLE: {{TITLE: steel (elastic), MID: 1, RO: {RHO!r}, E: {E!r}, PR: {PR!r}}}",
        "PART: {HEADING: block, PID: 1, SECID: 1, MID: 1}",
        "NODE:",
        *(f"  - [{k + 1}, {p[0]!r}, {p[1]!r}, {p[2]!r}]" for k, p in enumerate(x.tolist())),
        f"ELEMENT_SPH: [[1, 1, {-dp ** 3!r}, {len(x)}]]",
        "INITIAL_VELOCITY_NODE:",
        *(f"  - [{k + 1}, {w[0]!r}, {w[1]!r}, {w[2]!r}]" for k, w in enumerate(v.tolist())),
        "BOUNDARY_SPH_SYMMETRY_PLANE:",
        *(f"  - [{', '.join(repr(float(c)) for c in p)}]" for p in planes),
        f"DATABASE_GLSTAT: {{DT: {endtim / 100!r}}}",
        f"DATABASE_BINARY_D3PLOT: {{DT: {endtim / states!r}}}",
    ]
    return "\n".join(lines) + "\n"


def write_deck(path: str | Path, **kw) -> Path:
    """Write the deck (``.k`` or ``.yaml`` by suffix) through sphrun's reader and writer."""
    from sphrun.deck import save_deck
    from sphrun.deck.yamlfile import read_yaml_string

    path = Path(path)
    deck = read_yaml_string(deck_yaml(**kw), name=str(path.with_suffix(".yaml")))
    path.parent.mkdir(parents=True, exist_ok=True)
    save_deck(deck, path)
    return path


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out", help="deck to write (.k or .yaml)")
    ap.add_argument("--mode", choices=sorted(MODES), default="uniaxial")
    ap.add_argument("--n", type=int, nargs=3, metavar=("NX", "NY", "NZ"), help="particles per direction")
    ap.add_argument("--dp", type=float, default=1.0, help="lattice pitch [mm]")
    ap.add_argument("--rate", type=float, help="strain rate [1/s]; < 0 compression")
    ap.add_argument("--endtim", type=float, help="termination time [s]")
    ap.add_argument("--perturb", type=float, default=1.0e-3, help="position perturbation, fraction of DP")
    ap.add_argument("--seed", type=int, default=1995)
    ap.add_argument("--aseps", type=float, default=0.0, help="artificial-stress epsilon (0 = off)")
    ap.add_argument("--asn", type=float, default=4.0, help="artificial-stress exponent n")
    ap.add_argument("--states", type=int, default=15, help="field states (d3plot) over the run")
    ap.add_argument("--form", type=int, default=0, help="CONTROL_SPH FORM (0: the Swegle case; 7, 8 total Lagrangian)")
    a = ap.parse_args(argv)
    p = write_deck(a.out, mode=a.mode, n=a.n, dp=a.dp, rate=a.rate, endtim=a.endtim, perturb=a.perturb,
                   seed=a.seed, aseps=a.aseps, asn=a.asn, states=a.states, form=a.form)
    print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
