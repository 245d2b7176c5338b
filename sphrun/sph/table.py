"""Named columns of the packed particle table P of the pair passes (:func:`sphrun.sph.pairs.pack`).

One row per particle (real rows, then ghost rows), so a neighbour costs two cache lines instead of a
dozen scattered loads and no kernel constant or power is recomputed per pair:

=========  =====  ===========================================================================
name       width  content
=========  =====  ===========================================================================
``x``      3      position
``v``      3      velocity
``s``      6      σ/ρ² (σ/ρ for the fluid forms), σ = s − p I, components 00 11 22 01 02 12
``m``      1      mass, 0 for a particle that does not interact
``rinv``   1      1/ρ
``h``      1      smoothing length
``hinv``   1      1/h
``gf``     1      α_d/h⁴ (the kernel-gradient factor of the split form)
``ak``     1      α_d (the kernel's 3D normalisation)
``c``      1      sound speed
``dp``     1      particle spacing (artificial stress)
``kid``    1      kernel id (a float holding the integer)
``rho``    1      density
``kap``    1      support radius in units of h
``R``      6      artificial stress R (00 11 22 01 02 12), only in tables of :data:`NCOL_AS` columns
=========  =====  ===========================================================================

The pair terms (:mod:`sphrun.sph.terms`) name these values ``<name>_i`` / ``<name>_j`` (``h_j``,
``s_i3``); the composer (:mod:`sphrun.sph.compose`) turns every such name into its load from P.
"""

from __future__ import annotations

COLUMNS: dict[str, tuple[int, int]] = {
    "x": (0, 3), "v": (3, 3), "s": (6, 6), "m": (12, 1), "rinv": (13, 1), "h": (14, 1), "hinv": (15, 1),
    "gf": (16, 1), "ak": (17, 1), "c": (18, 1), "dp": (19, 1), "kid": (20, 1), "rho": (21, 1), "kap": (22, 1),
    "R": (23, 6),
}

CX, CV, CS = COLUMNS["x"][0], COLUMNS["v"][0], COLUMNS["s"][0]
CM, CRI, CH, CHI = COLUMNS["m"][0], COLUMNS["rinv"][0], COLUMNS["h"][0], COLUMNS["hinv"][0]
CGF, CAK, CC, CDP = COLUMNS["gf"][0], COLUMNS["ak"][0], COLUMNS["c"][0], COLUMNS["dp"][0]
CK, CRHO, CKAP, CR = COLUMNS["kid"][0], COLUMNS["rho"][0], COLUMNS["kap"][0], COLUMNS["R"][0]
NCOL = CR  # columns of a table without artificial stress
NCOL_AS = CR + COLUMNS["R"][1]
