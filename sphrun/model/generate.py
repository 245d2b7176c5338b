"""Pure-geometry generators of the model builder: SPH lattices and a butterfly hexahedral mesh.

Plain NumPy, no deck or keyword knowledge: :mod:`sphrun.model.build` reads the numbers from the deck
(``*SPHRUN_SPH_CYLINDER``, ``*DEFINE_SPH_MESH_BOX``, ``*SPHRUN_SOLID_CYLINDER``), calls the ``count_*``
function first (so that a generator that would not fit in memory is refused before anything is
allocated), then the generator, and turns a :class:`ValueError` raised here into a ``DeckError`` at the
card's line. Every generator is vectorised and O(N) in time and memory.

Local frame of a cylinder
-------------------------
A cylinder is given by ``origin`` (centre of the *impact* face), ``axis`` (any non-zero vector, normalised
here), ``radius`` R and ``length`` L; it occupies ``origin + s·a + u1·e1 + u2·e2`` with 0 ≤ s ≤ L and
u1² + u2² ≤ R². :func:`axis_frame` builds the right-handed orthonormal frame (a, e1, e2), a × e1 = e2,
deterministically: let i be the index of the largest |a_i| (first one on a tie); e1 is the unit
projection of the global basis vector e_((i+1) mod 3) onto the plane normal to a, and e2 = a × e1.
For a = +x this gives e1 = +y, e2 = +z exactly (the frame is the identity); +y gives (z, x); +z gives
(x, y). The projected vector always makes an angle of at least 45° with a, so the frame is
well-conditioned. "By y, then by z" in the ordering rules below means by u1, then by u2.

1. SPH lattice of a cylinder (:func:`sph_cylinder`, ``*SPHRUN_SPH_CYLINDER``)
----------------------------------------------------------------------------------
Cell-centred cubic lattice of spacing p (the pitch):

* cross-section: u1 = (i + ½)p, u2 = (j + ½)p for all integers i, j (both signs) with
  u1² + u2² ≤ R² — the boundary is *included* (≤), with a relative tolerance of 10⁻¹² on ρ²
  (:data:`BOUNDARY_RTOL`), so that a point whose exact position lies on the circle is kept whatever the
  round-off. (With R and p given as decimal numbers the exact-tie case needs an irrational R/p — a sum of
  two odd squares is never a perfect square — so the tolerance only matters for radii such as
  R = p/√2 typed to full precision.) R = 5, p = 1 gives 80 points per section (no point lies on
  the circle, so ≤ and < agree there).
* along the axis: s = (k + ½)p for k = 0 … n_layers − 1, n_layers = round(L/p). L must be an integer
  number of pitches to within 10⁻⁹ relative (:data:`LENGTH_RTOL`), otherwise the lattice would not
  fill the bar and :class:`ValueError` is raised.
* ordering (fixes the particle ids, 1-based in this order): layer by layer along the axis from the
  origin end (the impact end, k = 0 first), within a layer by u1 ascending, then by u2 ascending.
* the paper's bar (R 5, L 50, p 1) gives 50 layers × 80 = 4000 particles (NG §6; sph-theory §16).
* mass rule (applied by the builder): particle mass m = ρ·πR²L / N, so the bar's mass is the exact
  geometric ρπR²L at any pitch (the lattice volume N·p³ is 4000 mm³ against πR²L = 3927 mm³ for the
  paper's bar, +1.86 %; conventions "Units and the paper's bar").

:func:`count_sph_cylinder` counts the same set in O(R/p) time and memory without building it: both use
one per-column count (:func:`_half_column_counts`), so they agree by construction.

2. ``*DEFINE_SPH_MESH_BOX`` (:func:`sph_mesh_box`)
---------------------------------------------------
NX × NY × NZ particles filling the box [XMIN, XMIN+XLEN] × [YMIN, YMIN+YLEN] × [ZMIN, ZMIN+ZLEN]: the
box is divided into NX × NY × NZ equal cells of size XLEN/NX × YLEN/NY × ZLEN/NZ and one particle
sits at each cell centre. LS-DYNA's manual does not publish the exact placement inside the box; sphrun
chooses cell centres (the same cell-centred rule as the cylinder, so the particles' volumes tile the
box and the particles on opposite faces of two touching boxes are one spacing apart). Mass rule
(builder): m = ρ·XLEN·YLEN·ZLEN / N. Ordering, consistent with the cylinder: x slowest (layer by layer
in x from XMIN), then y, then z fastest.

3. Butterfly (O-grid) hexahedral mesh of a cylinder (:func:`solid_cylinder`, ``*SPHRUN_SOLID_CYLINDER``)
---------------------------------------------------------------------------------------------------
Cross-section (in the (u1, u2) plane), N = 4n boundary nodes:

* core: the square |u1|, |u2| ≤ c/2 (c = ``core_side``) divided into n × n equal squares; (n+1)² nodes at
  u = c·(2i − n)/(2n), i = 0 … n. Its boundary has 4n nodes S_t, t = 0 … 4n−1, numbered
  counter-clockwise (seen from +a) starting at the corner (−c/2, −c/2): bottom side, right side, top
  side, left side — equally spaced along the sides.
* outer polygon: 4n nodes P_t = ρ_out (cos φ_t, sin φ_t), **equal angles** φ_t = −3π/4 + 2πt/N, so
  the square's corners (t = 0, n, 2n, 3n) and mid-sides map to the same angles, and in between the
  outer node is within a few degrees of the ray through S_t.
* area-preserving radius. The hexahedra cover the polygon P_0 … P_(N−1), not the circle (every face
  of a hexahedron is planar here, its outer faces are flat rectangles). A regular N-gon of circumradius
  ρ is N isosceles triangles of apex angle θ = 2π/N, so its area is (N/2)ρ² sin θ. Setting it to πR²:
        ρ_out² = 2πR² / (N sin(2π/N)) = R² θ / sin θ,   ρ_out = R·sqrt(θ / sin θ)   (> R).
  For n = 4 (N = 16): ρ_out = 1.01297·R. The mesh volume is then πR²L exactly (up to round-off), as
  is the mass ρV of the lumped masses.
* m rings: ring r = 1 … m has the 4n nodes X_(r,t) = S_t + (r/m)(P_t − S_t) (linear blend in the
  ring index between the square boundary, r = 0, and the outer polygon, r = m).
* requirement: the square's corners must lie inside the circle, c/√2 < R, else ValueError. As a
  guard, the generator also checks the Jacobian determinant at all 8 corners of every element and
  raises ValueError if one is not positive (it never triggers for c/√2 < R in the tested range).
* k layers along the axis: node sections at s = L·l/k, l = 0 … k.
* counts: (k+1)·((n+1)² + 4nm) nodes and k·(n² + 4nm) elements. n = 4, m = 3, k = 40, c = 4 × 1.077 on
  R 5 × L 50 gives 41 × 73 = 2993 nodes and 40 × 64 = 2560 elements, element size 1.25 (axial) ×
  1.077 × 1.077 (core), the paper's FEM model (NG §6; sph-theory §15.3).

Node order (fixes the node ids, 1-based in this order), as conventions.md's "mesh nodes likewise":
section by section along the axis from the origin (impact) end; within a section by u1 ascending, then
u2 ascending. Coordinates are compared after rounding to 10⁻⁹·R so that nominally equal u1 values
(e.g. mirror-image ring nodes) tie exactly and are then ordered by u2.

Element order: layer by layer from the impact end; within a layer the n² core elements (cell (i, j),
i along e1 slowest, j along e2), then ring 1 (innermost) … ring m, each ring's 4n elements in boundary
order t = 0 … 4n−1 (counter-clockwise from the (−,−) corner). Element node order is LS-DYNA's
hexahedron convention (sph-theory §15.1): N1–N4 the face on section l (nearer the impact end), N5–N8
the face on section l+1 with N(4+q) above Nq, and N1→N2→N3→N4 counter-clockwise seen from +a, so the
element is right-handed with positive volume: core cell [(i,j), (i+1,j), (i+1,j+1), (i,j+1)], ring cell
[X(r−1,t), X(r,t), X(r,t+1), X(r−1,t+1)] (ξ radially outward, η counter-clockwise, ζ along a).

4. Hexahedron volume (:func:`hex_volumes`) and corner Jacobians (:func:`hex_corner_jacobians`)
------------------------------------------------------------------------------------------------
The volume of a trilinear hexahedron is V = ∫ det J dξ dη dζ over [−1, 1]³. Each column of J is of
degree 0 in its own variable and 1 in the other two, so det J is a polynomial of degree ≤ 2 in each of
ξ, η, ζ and the 2 × 2 × 2 Gauss–Legendre rule (points ±1/√3, weights 1) integrates it *exactly*. This is
the exact trilinear volume for warped faces as well (the same number as the closed forms of Grandy 1997
or Long et al.). The corner Jacobians det J(±1, ±1, ±1) are all positive for a valid (non-inverted,
non-degenerate) element; the builder uses them to reject inverted elements.
"""

from __future__ import annotations

import math
import operator

import numpy as np

__all__ = [
    "BOUNDARY_RTOL",
    "LENGTH_RTOL",
    "axis_frame",
    "count_sph_cylinder",
    "count_sph_mesh_box",
    "count_solid_cylinder",
    "hex_corner_jacobians",
    "hex_volumes",
    "outer_polygon_radius",
    "solid_cylinder",
    "sph_cylinder",
    "sph_mesh_box",
]

#: Relative tolerance on ρ² ≤ R² for the cylinder lattice's boundary (points on the circle are kept).
BOUNDARY_RTOL = 1e-12
#: Relative tolerance of "L is an integer number of pitches".
LENGTH_RTOL = 1e-9

_CHUNK = 1 << 18  # elements per chunk in hex_volumes / columns per chunk in counting

# ---------------------------------------------------------------------------------------------------
# validation helpers


def _positive(name: str, value) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a positive number, got {value!r}") from None
    if not math.isfinite(v) or v <= 0.0:
        raise ValueError(f"{name} must be a positive finite number, got {value!r}")
    return v


def _count(name: str, value, minimum: int = 1) -> int:
    if isinstance(value, bool):
        raise ValueError(f"{name} must be an integer ≥ {minimum}, got {value!r}")
    try:
        v = operator.index(value)
    except TypeError:
        # accept floats that are exact integers (decks may write 4.0)
        if isinstance(value, float) and value.is_integer():
            v = int(value)
        else:
            raise ValueError(f"{name} must be an integer ≥ {minimum}, got {value!r}") from None
    if v < minimum:
        raise ValueError(f"{name} must be an integer ≥ {minimum}, got {v}")
    return int(v)


def _point(name: str, value) -> np.ndarray:
    try:
        p = np.asarray(value, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be three numbers, got {value!r}") from None
    if p.shape != (3,) or not np.all(np.isfinite(p)):
        raise ValueError(f"{name} must be three finite numbers, got {value!r}")
    return p


# ---------------------------------------------------------------------------------------------------
# frame


def axis_frame(axis) -> np.ndarray:
    """Right-handed orthonormal frame of a cylinder axis.

    Returns a 3 × 3 float64 rotation matrix ``F`` whose **columns** are (a, e1, e2): a = axis/|axis|,
    e1 ⊥ a, e2 = a × e1, det F = +1. A local point (s, u1, u2) maps to ``origin + F @ (s, u1, u2)``
    (for row arrays: ``origin + local @ F.T``). Rule: i = argmax |a_i| (first on a tie), e1 = unit
    projection of the global basis vector e_((i+1) mod 3) onto the plane ⊥ a. For axis +x, F is the
    identity (e1 = +y, e2 = +z). Raises ValueError for a zero or non-finite axis.
    """
    a = _point("axis", axis)
    big = float(np.max(np.abs(a)))
    if big == 0.0 or not math.isfinite(big):
        raise ValueError(f"axis must be a non-zero vector, got {tuple(a.tolist())}")
    a = a / big  # scaled first: |a|² of an axis of 1e200 (or 1e-200) would overflow (underflow)
    a = a / np.sqrt(a @ a)
    i = int(np.argmax(np.abs(a)))
    ref = np.zeros(3)
    ref[(i + 1) % 3] = 1.0
    e1 = ref - (ref @ a) * a
    e1 = e1 / np.sqrt(e1 @ e1)
    e2 = np.cross(a, e1)
    e2 = e2 / np.sqrt(e2 @ e2)
    return np.column_stack([a, e1, e2])


def _to_global(origin: np.ndarray, frame: np.ndarray, s, u1, u2) -> np.ndarray:
    """origin + s·a + u1·e1 + u2·e2 as an (N, 3) C-contiguous float64 array."""
    out = np.empty((np.size(s), 3), dtype=np.float64)
    for d in range(3):
        out[:, d] = origin[d] + s * frame[d, 0] + u1 * frame[d, 1] + u2 * frame[d, 2]
    return out


# ---------------------------------------------------------------------------------------------------
# 1. SPH lattice of a cylinder


def _cylinder_params(radius, length, pitch) -> tuple[float, float, int, float]:
    R = _positive("radius", radius)
    L = _positive("length", length)
    p = _positive("pitch", pitch)
    if not (R / p < 1.0e7 and L / p < 1.0e12):  # beyond any lattice a machine holds (and beyond float range)
        raise ValueError(f"radius/pitch = {R / p:.3g} and length/pitch = {L / p:.3g} would make far too many "
                         "particles for a lattice: choose a coarser pitch or a smaller body")
    ratio = L / p
    n_layers = int(round(ratio))
    if n_layers < 1 or abs(L - n_layers * p) > LENGTH_RTOL * L:
        raise ValueError(
            f"length {L!r} is not an integer number of pitches (length/pitch = {ratio:.12g}); "
            f"the cell-centred lattice puts one layer per pitch, so choose length or pitch so that "
            f"length/pitch is a whole number ≥ 1 (to within {LENGTH_RTOL:g} relative)"
        )
    # lattice boundary in units of (p/2)²: (2i+1)² + (2j+1)² ≤ s_tol
    s_tol = 4.0 * (R / p) ** 2 * (1.0 + BOUNDARY_RTOL)
    if s_tol < 2.0:
        raise ValueError(
            f"radius {R!r} is too small for pitch {p!r}: no lattice point (±pitch/2, ±pitch/2) lies "
            f"inside the circle (radius must be ≥ pitch/√2 = {p / math.sqrt(2.0):.6g})"
        )
    n_cols = int(math.floor((math.sqrt(s_tol - 1.0) + 1.0) / 2.0)) + 1  # generous, zeros drop out
    if n_cols > 1 << 31:
        raise ValueError(f"radius/pitch = {R / p:.6g} is far too large for a particle lattice")
    return R, p, n_layers, s_tol


def _half_column_counts(s_tol: float, m0: int, m1: int) -> np.ndarray:
    """For columns m = m0 … m1−1 (u1 = (m+½)p), the number of j ≥ 0 with (2m+1)² + (2j+1)² ≤ s_tol."""
    odd = 2.0 * np.arange(m0, m1, dtype=np.float64) + 1.0
    t = np.maximum(s_tol - odd * odd, 0.0)
    c = np.floor((np.sqrt(t) + 1.0) / 2.0)
    # correct a possible one-ulp error of sqrt: largest kept j is c−1, i.e. (2c−1)² ≤ t < (2c+1)²
    c = np.where((c >= 1.0) & ((2.0 * c - 1.0) ** 2 > t), c - 1.0, c)
    c = np.where((2.0 * c + 1.0) ** 2 <= t, c + 1.0, c)
    return c.astype(np.int64)


def count_sph_cylinder(radius, length, pitch) -> int:
    """Number of particles :func:`sph_cylinder` would generate, in O(radius/pitch) time and memory.

    Raises the same ValueError as :func:`sph_cylinder` for invalid input.
    """
    _, _, n_layers, s_tol = _cylinder_params(radius, length, pitch)
    n_cols = int(math.floor((math.sqrt(s_tol - 1.0) + 1.0) / 2.0)) + 1
    per_quadrant = 0
    for m0 in range(0, n_cols, _CHUNK):
        per_quadrant += int(_half_column_counts(s_tol, m0, min(n_cols, m0 + _CHUNK)).sum())
    return 4 * per_quadrant * n_layers


def sph_cylinder(origin, axis, radius, length, pitch) -> np.ndarray:
    """Cell-centred SPH lattice of a cylinder; returns (N, 3) float64 positions in id order.

    ``origin`` is the centre of the impact face, ``axis`` any non-zero vector pointing from the impact
    face into the bar, ``radius`` R, ``length`` L, ``pitch`` p (particle spacing). Points: cross-section
    u1 = (i+½)p, u2 = (j+½)p with u1² + u2² ≤ R² (boundary included, relative tolerance
    :data:`BOUNDARY_RTOL` on ρ²), axial s = (k+½)p, k = 0 … round(L/p) − 1. Order (ids start at 1 in it):
    layer by layer from the origin end, then by u1, then by u2 (u1, u2 along e1, e2 of
    :func:`axis_frame`; for axis +x these are y, z). Mass rule for the builder: m = ρ·πR²L / N (exact
    bar mass at any pitch). Raises ValueError for non-positive R, L or p, a zero axis, a length that is
    not an integer number of pitches (to 10⁻⁹ relative), or R < p/√2 (empty section).
    """
    o = _point("origin", origin)
    frame = axis_frame(axis)
    R, p, n_layers, s_tol = _cylinder_params(radius, length, pitch)
    n_cols = int(math.floor((math.sqrt(s_tol - 1.0) + 1.0) / 2.0)) + 1
    half = _half_column_counts(s_tol, 0, n_cols)
    half = half[half > 0]
    m = half.size
    # columns in ascending u1: i = −m … m−1, column i ↔ |2i+1| = 2·(m−1−…)+1 on the negative side
    cnt = np.concatenate([half[::-1], half])  # points with j ≥ 0 in each column; column has 2·cnt
    i_idx = np.arange(-m, m, dtype=np.int64)
    col_len = 2 * cnt
    n_sec = int(col_len.sum())
    starts = np.cumsum(col_len) - col_len
    col_of = np.repeat(np.arange(2 * m), col_len)
    j_idx = np.arange(n_sec, dtype=np.int64) - starts[col_of] - cnt[col_of]  # −cnt … cnt−1
    u1 = (i_idx[col_of] + 0.5) * p
    u2 = (j_idx + 0.5) * p
    s = (np.arange(n_layers, dtype=np.float64) + 0.5) * p
    return _to_global(o, frame, np.repeat(s, n_sec), np.tile(u1, n_layers), np.tile(u2, n_layers))


# ---------------------------------------------------------------------------------------------------
# 2. *DEFINE_SPH_MESH_BOX


def _box_params(xlen, ylen, zlen, nx, ny, nz):
    lens = (_positive("xlen", xlen), _positive("ylen", ylen), _positive("zlen", zlen))
    ns = (_count("nx", nx), _count("ny", ny), _count("nz", nz))
    return lens, ns


def count_sph_mesh_box(nx, ny, nz) -> int:
    """Number of particles of :func:`sph_mesh_box`: NX·NY·NZ (a Python int, no overflow)."""
    return _count("nx", nx) * _count("ny", ny) * _count("nz", nz)


def sph_mesh_box(xmin, ymin, zmin, xlen, ylen, zlen, nx, ny, nz) -> np.ndarray:
    """LS-DYNA ``*DEFINE_SPH_MESH_BOX``: (NX·NY·NZ, 3) float64 particle positions at cell centres.

    Cell size XLEN/NX × YLEN/NY × ZLEN/NZ; particle (i, j, k) at (XMIN + (i+½)·XLEN/NX, …). LS-DYNA's
    manual does not publish the exact placement; sphrun uses cell centres. Order (ids): x slowest, then
    y, then z fastest, i.e. index = (i·NY + j)·NZ + k. Mass rule for the builder: m = ρ·XLEN·YLEN·ZLEN/N.
    Raises ValueError for a non-positive length or count or a non-finite corner.
    """
    lo = _point("box corner (xmin, ymin, zmin)", (xmin, ymin, zmin))
    lens, ns = _box_params(xlen, ylen, zlen, nx, ny, nz)
    axes = [lo[d] + (np.arange(ns[d], dtype=np.float64) + 0.5) * (lens[d] / ns[d]) for d in range(3)]
    n = ns[0] * ns[1] * ns[2]
    out = np.empty((n, 3), dtype=np.float64)
    out[:, 0] = np.repeat(axes[0], ns[1] * ns[2])
    out[:, 1] = np.tile(np.repeat(axes[1], ns[2]), ns[0])
    out[:, 2] = np.tile(axes[2], ns[0] * ns[1])
    return out


# ---------------------------------------------------------------------------------------------------
# 3. butterfly hexahedral mesh of a cylinder


def outer_polygon_radius(radius, n_sides) -> float:
    """Circumradius of the regular ``n_sides``-gon whose area is πR²: R·sqrt(θ / sin θ), θ = 2π/n_sides."""
    R = _positive("radius", radius)
    n = _count("n_sides", n_sides, minimum=3)
    theta = 2.0 * math.pi / n
    return R * math.sqrt(theta / math.sin(theta))


def count_solid_cylinder(n_core, m_rings, k_layers) -> tuple[int, int]:
    """(n_nodes, n_elements) of :func:`solid_cylinder`: ((k+1)·((n+1)² + 4nm), k·(n² + 4nm))."""
    n = _count("n_core", n_core)
    m = _count("m_rings", m_rings)
    k = _count("k_layers", k_layers)
    return (k + 1) * ((n + 1) ** 2 + 4 * n * m), k * (n * n + 4 * n * m)


def _butterfly_section(R: float, c: float, n: int, m: int):
    """Structural cross-section: (u1, u2) of the (n+1)² + 4nm nodes and the (n² + 4nm, 4) CCW quads."""
    N = 4 * n
    n_core = (n + 1) ** 2
    g = c * (2.0 * np.arange(n + 1) - n) / (2.0 * n)  # exactly symmetric about 0
    core_u1 = np.repeat(g, n + 1)  # core node (i, j) at index i·(n+1) + j
    core_u2 = np.tile(g, n + 1)

    def cidx(i, j):
        return i * (n + 1) + j

    t = np.arange(n)
    boundary = np.concatenate([
        cidx(t, 0),            # bottom side, (−,−) → (+,−)
        cidx(n, t),            # right side, (+,−) → (+,+)
        cidx(n - t, n),        # top side, (+,+) → (−,+)
        cidx(0, n - t),        # left side, (−,+) → (−,−)
    ]).astype(np.int64)
    rho = outer_polygon_radius(R, N)
    phi = -0.75 * math.pi + 2.0 * math.pi * np.arange(N) / N
    pu1, pu2 = rho * np.cos(phi), rho * np.sin(phi)
    su1, su2 = core_u1[boundary], core_u2[boundary]
    frac = (np.arange(1, m + 1, dtype=np.float64) / m)[:, None]  # ring r = 1 … m
    ring_u1 = su1 + frac * (pu1 - su1)
    ring_u2 = su2 + frac * (pu2 - su2)
    u1 = np.concatenate([core_u1, ring_u1.reshape(-1)])
    u2 = np.concatenate([core_u2, ring_u2.reshape(-1)])

    ii, jj = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    ii, jj = ii.reshape(-1), jj.reshape(-1)
    core_q = np.stack([cidx(ii, jj), cidx(ii + 1, jj), cidx(ii + 1, jj + 1), cidx(ii, jj + 1)], axis=1)
    # ring node ids: ring 0 = the square boundary, ring r ≥ 1 at n_core + (r−1)·N + t
    ring_ids = np.concatenate([boundary[None, :],
                               n_core + np.arange(m * N, dtype=np.int64).reshape(m, N)])
    tt = np.arange(N)
    tn = (tt + 1) % N
    ring_q = np.concatenate([
        np.stack([ring_ids[r - 1, tt], ring_ids[r, tt], ring_ids[r, tn], ring_ids[r - 1, tn]], axis=1)
        for r in range(1, m + 1)
    ])
    quads = np.concatenate([core_q, ring_q]).astype(np.int64)
    return u1, u2, quads


def solid_cylinder(origin, axis, radius, length, n_core, m_rings, k_layers, core_side):
    """Butterfly (O-grid) hexahedral mesh of a cylinder.

    Returns ``(nodes, hexes)``: ``nodes`` (M, 3) float64 in node-id order (ids start at 1), ``hexes``
    (E, 8) int64 **zero-based** indices into ``nodes``, LS-DYNA node order N1…N8 (N1–N4 on the section
    nearer the impact end, counter-clockwise seen from +axis; N5–N8 above them), positive volume.
    M = (k+1)·((n+1)² + 4nm), E = k·(n² + 4nm). Core square of side ``core_side`` divided n × n;
    ``m_rings`` rings linearly blended from the square boundary to the outer regular 4n-gon of
    circumradius R·sqrt(θ/sin θ), θ = 2π/(4n), whose area is exactly πR²; ``k_layers`` equal layers
    along the axis. Node order: section by section from the origin (impact) end, within a section by
    u1 then u2 (y then z for axis +x). Element order: layer by layer from the impact end; within a
    layer the core cells then rings 1 … m. See the module docstring for the full rules.

    Raises ValueError for non-positive radius, length or core_side, counts < 1, a zero axis, a core
    square whose corners are not inside the circle (core_side ≥ R·√2), or (guard) an element with a
    non-positive corner Jacobian.
    """
    o = _point("origin", origin)
    frame = axis_frame(axis)
    R = _positive("radius", radius)
    L = _positive("length", length)
    c = _positive("core_side", core_side)
    n = _count("n_core", n_core)
    m = _count("m_rings", m_rings)
    k = _count("k_layers", k_layers)
    if c / math.sqrt(2.0) >= R:
        raise ValueError(
            f"core_side {c!r} is too large for radius {R!r}: the core square's corners (at distance "
            f"core_side/√2 = {c / math.sqrt(2.0):.6g} from the axis) must lie inside the circle, "
            f"i.e. core_side < radius·√2 = {R * math.sqrt(2.0):.6g}"
        )
    u1, u2, quads = _butterfly_section(R, c, n, m)
    n_sec = u1.size

    # node order within a section: by u1, then u2 (compared on a 1e-9·R grid so mirror images tie)
    q = 1e-9 * R
    order = np.lexsort((np.round(u2 / q), np.round(u1 / q)))
    inv = np.empty_like(order)
    inv[order] = np.arange(n_sec)
    u1, u2 = u1[order], u2[order]
    quads = inv[quads]

    s = L * np.arange(k + 1, dtype=np.float64) / k
    nodes = _to_global(o, frame, np.repeat(s, n_sec), np.tile(u1, k + 1), np.tile(u2, k + 1))

    n_q = quads.shape[0]
    offs = (np.arange(k, dtype=np.int64) * n_sec)[:, None, None]
    bottom = quads[None, :, :] + offs
    hexes = np.concatenate([bottom, bottom + n_sec], axis=2).reshape(k * n_q, 8)

    # guard: every element is a prism of its section quad, so the first layer tells all
    jac = hex_corner_jacobians(nodes, hexes[:n_q])
    if not np.all(jac > 0.0):
        bad = int(np.argmin(jac.min(axis=1)))
        raise ValueError(
            f"the butterfly mesh (n_core={n}, m_rings={m}, core_side={c!r}, radius={R!r}) has an "
            f"inverted or degenerate element (section element {bad + 1}); use a smaller core_side "
            f"or more rings"
        )
    return nodes, hexes


# ---------------------------------------------------------------------------------------------------
# 4. hexahedron volume and corner Jacobians

# natural coordinates of the LS-DYNA node order N1..N8 (sph-theory §15.1)
_XI = np.array([[-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1],
                [-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]], dtype=np.float64)


def _dN(points: np.ndarray) -> np.ndarray:
    """Derivatives of the 8 trilinear shape functions at natural points: (P, 8, 3)."""
    xi = points[:, None, :] * _XI[None, :, :]  # ξ_I ξ etc.
    f = 1.0 + xi  # (P, 8, 3)
    d = np.empty((points.shape[0], 8, 3))
    d[..., 0] = 0.125 * _XI[None, :, 0] * f[..., 1] * f[..., 2]
    d[..., 1] = 0.125 * _XI[None, :, 1] * f[..., 0] * f[..., 2]
    d[..., 2] = 0.125 * _XI[None, :, 2] * f[..., 0] * f[..., 1]
    return d


_G = 1.0 / math.sqrt(3.0)
_DN_GAUSS = _dN(_XI * _G)  # 2×2×2 Gauss points (weights 1)
_DN_CORNER = _dN(_XI)


def _jacobians(nodes: np.ndarray, hexes: np.ndarray, dn: np.ndarray, reduce_sum: bool) -> np.ndarray:
    nodes = np.asarray(nodes, dtype=np.float64)
    hexes = np.asarray(hexes)
    if nodes.ndim != 2 or nodes.shape[1] != 3:
        raise ValueError(f"nodes must be an (M, 3) array, got shape {nodes.shape}")
    if hexes.ndim != 2 or hexes.shape[1] != 8:
        raise ValueError(f"hexes must be an (E, 8) array, got shape {hexes.shape}")
    n_e = hexes.shape[0]
    out = np.empty(n_e if reduce_sum else (n_e, dn.shape[0]), dtype=np.float64)
    for e0 in range(0, n_e, _CHUNK):
        blk = hexes[e0:e0 + _CHUNK]
        ne = blk.shape[0]
        x = nodes[blk.T].reshape(8, ne * 3)  # x[I, (e, k)] = coordinate k of node I of element e
        # columns of J at each natural point p: g_d[p, e, :] = ∂x/∂ξ_d = Σ_I ∂N_I/∂ξ_d(p) x_I
        a, b, c = ((dn[:, :, d] @ x).reshape(-1, ne, 3) for d in range(3))
        det = (a[..., 0] * (b[..., 1] * c[..., 2] - b[..., 2] * c[..., 1])
               + a[..., 1] * (b[..., 2] * c[..., 0] - b[..., 0] * c[..., 2])
               + a[..., 2] * (b[..., 0] * c[..., 1] - b[..., 1] * c[..., 0]))  # (P, e)
        out[e0:e0 + ne] = det.sum(axis=0) if reduce_sum else det.T
    return out


def hex_volumes(nodes, hexes) -> np.ndarray:
    """Exact volume of each trilinear hexahedron: (E,) float64.

    ``nodes`` (M, 3), ``hexes`` (E, 8) zero-based, LS-DYNA node order. V = ∫ det J over [−1, 1]³,
    computed exactly by 2 × 2 × 2 Gauss–Legendre quadrature (det J has degree ≤ 2 in each natural
    coordinate). Negative for an inverted (left-handed) element.
    """
    return _jacobians(nodes, hexes, _DN_GAUSS, reduce_sum=True)


def hex_corner_jacobians(nodes, hexes) -> np.ndarray:
    """Jacobian determinant det(∂x/∂ξ) at the 8 corners of each hexahedron: (E, 8) float64.

    Column q is node N(q+1)'s corner. All positive for a valid element; a value ≤ 0 marks an inverted
    or degenerate corner. (For a right-angled box of sides a × b × c each entry is abc/8.)
    """
    return _jacobians(nodes, hexes, _DN_CORNER, reduce_sum=False)
