"""Geometry generators of the model builder (sphrun.model.generate).

Expected numbers come from geometry (the paper's 4000 particles / 2993 nodes / 2560 elements, πR²L,
lattice enumeration by hand), not from the code under test.
"""

from __future__ import annotations

import math
from collections import Counter

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from sphrun.model.generate import (
    axis_frame,
    count_solid_cylinder,
    count_sph_cylinder,
    count_sph_mesh_box,
    hex_corner_jacobians,
    hex_volumes,
    solid_cylinder,
    sph_cylinder,
    sph_mesh_box,
)

R, L, PITCH = 5.0, 50.0, 1.0
CORE = 4 * 1.077
ORIGIN = (0.0, 0.0, 0.0)
X = (1.0, 0.0, 0.0)


def nearest_distances(p: np.ndarray) -> np.ndarray:
    """Brute-force nearest-neighbour distance of every point (chunked)."""
    out = np.empty(len(p))
    for i0 in range(0, len(p), 500):
        d2 = ((p[i0:i0 + 500, None, :] - p[None, :, :]) ** 2).sum(-1)
        idx = np.arange(i0, min(i0 + 500, len(p)))
        d2[idx - i0, idx] = np.inf
        out[idx] = np.sqrt(d2.min(axis=1))
    return out


def brute_section_count(radius: float, pitch: float) -> int:
    """Half-integer lattice points (i+½, j+½)·pitch with ρ² ≤ R², by plain enumeration."""
    n = int(radius / pitch) + 2
    c = (np.arange(-n, n) + 0.5) * pitch
    u1, u2 = np.meshgrid(c, c, indexing="ij")
    return int(np.count_nonzero(u1 ** 2 + u2 ** 2 <= radius ** 2))


def local_coords(p, origin, axis):
    """Axial coordinate and distance to the axis, computed without the code under test."""
    a = np.asarray(axis, float) / np.linalg.norm(axis)
    d = p - np.asarray(origin, float)
    s = d @ a
    r = np.linalg.norm(d - s[:, None] * a, axis=1)
    return s, r


# ---------------------------------------------------------------------------------------------------
# axis frame


@pytest.mark.parametrize("axis", [(1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, 0, 1), (0, 0, -3),
                                  (1, 1, 1), (1, -2, 0.5), (1e-3, 0, 1), (3, 3, 0)])
def test_axis_frame_is_right_handed_orthonormal(axis):
    F = axis_frame(axis)
    assert F.shape == (3, 3)
    np.testing.assert_allclose(F.T @ F, np.eye(3), atol=1e-14)
    assert np.linalg.det(F) == pytest.approx(1.0, abs=1e-14)
    np.testing.assert_allclose(F[:, 0], np.asarray(axis, float) / np.linalg.norm(axis), atol=1e-15)
    np.testing.assert_allclose(np.cross(F[:, 0], F[:, 1]), F[:, 2], atol=1e-14)


def test_axis_frame_plus_x_is_identity():
    assert np.array_equal(axis_frame((2.5, 0, 0)), np.eye(3))


@pytest.mark.parametrize("scale", [1e200, 1e-200])
def test_axis_frame_of_a_huge_or_tiny_axis_is_its_direction(scale):
    """|a|² would overflow (or underflow to 0, a spurious "zero vector"); the direction is what counts."""
    assert np.array_equal(axis_frame((scale, 0, 0)), np.eye(3))
    F = axis_frame((scale, -2 * scale, 0.5 * scale))
    np.testing.assert_allclose(F, axis_frame((1, -2, 0.5)), atol=1e-15)


@pytest.mark.parametrize("axis", [(0, 0, 0), (0.0, 0.0, 0.0), (np.nan, 1, 0), (1, 2)])
def test_axis_frame_rejects_bad_axis(axis):
    with pytest.raises(ValueError, match="axis"):
        axis_frame(axis)


# ---------------------------------------------------------------------------------------------------
# SPH cylinder


@pytest.fixture(scope="module")
def bar():
    return sph_cylinder(ORIGIN, X, R, L, PITCH)


def test_paper_bar_has_4000_particles_80_per_layer(bar):
    assert bar.shape == (4000, 3) and bar.dtype == np.float64
    assert count_sph_cylinder(R, L, PITCH) == 4000
    layers = Counter(bar[:, 0].tolist())
    assert sorted(layers) == [k + 0.5 for k in range(50)]
    assert set(layers.values()) == {80}
    # 80 by hand: per quadrant columns u1 = 0.5 … 4.5 hold 5, 5, 4, 4, 2 points with ρ² ≤ 25
    assert 4 * (5 + 5 + 4 + 4 + 2) == 80 == brute_section_count(R, PITCH)


def test_paper_bar_points_inside_cylinder(bar):
    rho = np.hypot(bar[:, 1], bar[:, 2])
    assert rho.max() <= R
    assert bar[:, 0].min() == 0.5 and bar[:, 0].max() == L - 0.5
    # cell-centred: all coordinates are half-integers
    assert np.all(np.abs(bar - np.floor(bar) - 0.5) < 1e-12)


def test_paper_bar_nearest_neighbour_is_pitch(bar):
    nn = nearest_distances(bar)
    np.testing.assert_allclose(nn, 1.0, rtol=0, atol=1e-12)


def test_paper_bar_ordering(bar):
    first = bar[:80]
    assert np.all(first[:, 0] == 0.5)
    order = np.lexsort((first[:, 2], first[:, 1]))
    assert np.array_equal(order, np.arange(80))
    # particle id 1: smallest y is −4.5 where z² ≤ 25 − 20.25 → z ≥ −1.5
    assert first[0].tolist() == [0.5, -4.5, -1.5]
    assert bar[-1].tolist() == [49.5, 4.5, 1.5]
    # whole array: layer (x) slowest, then y, then z
    assert np.array_equal(np.lexsort((bar[:, 2], bar[:, 1], bar[:, 0])), np.arange(4000))
    # every layer is the same section
    sec = bar[:80, 1:]
    for k in range(50):
        assert np.array_equal(bar[80 * k:80 * (k + 1), 1:], sec)


@pytest.mark.parametrize("radius,length,pitch", [
    (5.0, 50.0, 1.0), (5.0, 50.0, 0.5), (5.0, 50.0, 0.25), (1.0, 3.0, 1.0), (7.3, 2.2, 0.2),
    (10.0, 1.0, 0.1), (0.75, 1.0, 1.0), (3.0, 6.0, 2.0),
])
def test_cylinder_counts_match(radius, length, pitch):
    p = sph_cylinder((1.0, -2.0, 0.5), X, radius, length, pitch)
    n_layers = round(length / pitch)
    assert count_sph_cylinder(radius, length, pitch) == len(p) == n_layers * brute_section_count(radius, pitch)
    s, r = local_coords(p, (1.0, -2.0, 0.5), X)
    assert r.max() <= radius * (1 + 1e-12)
    assert s.min() == pytest.approx(pitch / 2) and s.max() == pytest.approx(length - pitch / 2)


def test_cylinder_boundary_is_inclusive():
    # R = pitch/√2: the four points (±½, ±½) lie exactly on the circle and are kept
    p = sph_cylinder(ORIGIN, X, math.sqrt(0.5), 1.0, 1.0)
    assert len(p) == 4
    # just inside that radius nothing is left → error (empty section)
    with pytest.raises(ValueError, match="too small"):
        sph_cylinder(ORIGIN, X, math.sqrt(0.5) * (1 - 1e-9), 1.0, 1.0)
    # R = √2.5: (±0.5, ±1.5) and (±1.5, ±0.5) on the circle → 4 + 8 = 12
    assert count_sph_cylinder(math.sqrt(2.5), 1.0, 1.0) == 12


@settings(deadline=None, max_examples=150)
@given(radius=st.floats(0.75, 25.0), pitch=st.floats(0.05, 3.0), n_layers=st.integers(1, 4))
def test_cylinder_count_property(radius, pitch, n_layers):
    assume(radius / pitch < 80 and radius >= pitch)
    # keep away from lattice points within 1e-9 of the circle (where ≤ and round-off interplay)
    n = int(radius / pitch) + 2
    c = (np.arange(-n, n) + 0.5) * pitch
    rho2 = c[:, None] ** 2 + c[None, :] ** 2
    assume(np.abs(rho2 - radius ** 2).min() > 1e-9 * radius ** 2)
    length = n_layers * pitch
    p = sph_cylinder(ORIGIN, X, radius, length, pitch)
    assert len(p) == count_sph_cylinder(radius, length, pitch) == n_layers * brute_section_count(radius, pitch)
    assert np.hypot(p[:, 1], p[:, 2]).max() <= radius


def test_cylinder_arbitrary_axis_is_the_same_set_rotated(bar):
    origin, axis = (1.0, 2.0, 3.0), (1.0, 1.0, 1.0)
    p = sph_cylinder(origin, axis, R, L, PITCH)
    assert p.shape == (4000, 3)
    s, r = local_coords(p, origin, axis)
    s0, r0 = local_coords(bar, ORIGIN, X)
    # same (axial, radial) multiset, and in id order the axial coordinates agree one by one
    np.testing.assert_allclose(s, s0, atol=1e-12)
    key = lambda s_, r_: np.lexsort((np.round(r_, 9), np.round(s_, 9)))
    np.testing.assert_allclose(r[key(s, r)], r0[key(s0, r0)], atol=1e-12)
    # rigid motion: pairwise distances preserved (nearest neighbour still the pitch)
    np.testing.assert_allclose(nearest_distances(p[:800]), 1.0, atol=1e-12)
    i, j = np.random.default_rng(0).integers(0, 4000, size=(2, 500))
    np.testing.assert_allclose(np.linalg.norm(p[i] - p[j], axis=1),
                               np.linalg.norm(bar[i] - bar[j], axis=1), atol=1e-11)


def test_cylinder_negative_axis_goes_the_other_way():
    p = sph_cylinder((0, 0, 0), (-1, 0, 0), R, 10.0, 1.0)
    assert p[:, 0].max() == -0.5 and p[:, 0].min() == -9.5
    assert np.all(p[:80, 0] == -0.5)


def test_cylinder_length_tolerance():
    assert count_sph_cylinder(5.0, 50.0 * (1 + 1e-11), 1.0) == 4000
    assert count_sph_cylinder(0.3 * 3, 0.1 * 3, 0.1) == 3 * brute_section_count(0.9, 0.1)
    with pytest.raises(ValueError, match="integer number of pitches"):
        count_sph_cylinder(5.0, 50.5, 1.0)
    with pytest.raises(ValueError, match="integer number of pitches"):
        sph_cylinder(ORIGIN, X, 5.0, 50.0 * (1 + 1e-7), 1.0)
    with pytest.raises(ValueError, match="integer number of pitches"):
        sph_cylinder(ORIGIN, X, 5.0, 0.4, 1.0)


@pytest.mark.parametrize("args,match", [
    ((ORIGIN, X, 0.0, 50.0, 1.0), "radius"),
    ((ORIGIN, X, -5.0, 50.0, 1.0), "radius"),
    ((ORIGIN, X, 5.0, 50.0, 0.0), "pitch"),
    ((ORIGIN, X, 5.0, 50.0, -1.0), "pitch"),
    ((ORIGIN, X, 5.0, 0.0, 1.0), "length"),
    ((ORIGIN, X, math.nan, 50.0, 1.0), "radius"),
    ((ORIGIN, X, 5.0, math.inf, 1.0), "length"),
    ((ORIGIN, (0, 0, 0), 5.0, 50.0, 1.0), "axis"),
    (((0, 0), X, 5.0, 50.0, 1.0), "origin"),
    ((ORIGIN, X, 0.5, 50.0, 1.0), "too small"),
])
def test_cylinder_bad_inputs(args, match):
    with pytest.raises(ValueError, match=match):
        sph_cylinder(*args)


def test_cylinder_count_rejects_like_generator():
    for args in [(0.0, 50.0, 1.0), (5.0, 50.0, 0.0), (5.0, 49.5, 1.0), (0.5, 1.0, 1.0)]:
        with pytest.raises(ValueError):
            count_sph_cylinder(*args)


def test_cylinder_count_is_cheap_for_huge_lattices():
    # 3.1e10 particles: counted without allocating them (π·1e5² per layer)
    n = count_sph_cylinder(1e5, 1.0, 1.0)
    assert n == pytest.approx(math.pi * 1e10, rel=1e-4)


# ---------------------------------------------------------------------------------------------------
# *DEFINE_SPH_MESH_BOX


def test_mesh_box_counts_spacing_order():
    p = sph_mesh_box(-1.0, 2.0, 0.0, 4.0, 3.0, 1.0, 8, 3, 2)
    assert p.shape == (48, 3) and count_sph_mesh_box(8, 3, 2) == 48
    xs, ys, zs = (np.unique(p[:, d]) for d in range(3))
    np.testing.assert_allclose(xs, -1.0 + 0.25 + 0.5 * np.arange(8))
    np.testing.assert_allclose(ys, 2.0 + 0.5 + np.arange(3))
    np.testing.assert_allclose(zs, 0.25 + 0.5 * np.arange(2))
    # cell centres: half a spacing from each face, mean at the box centre
    np.testing.assert_allclose(p.mean(axis=0), [1.0, 3.5, 0.5], atol=1e-14)
    # x slowest, then y, then z fastest
    assert np.array_equal(np.lexsort((p[:, 2], p[:, 1], p[:, 0])), np.arange(48))
    assert p[0].tolist() == [-0.75, 2.5, 0.25] and p[1].tolist() == [-0.75, 2.5, 0.75]
    assert p[2].tolist() == [-0.75, 3.5, 0.25]
    np.testing.assert_allclose(nearest_distances(p), 0.5, atol=1e-14)


def test_mesh_box_cubic_lattice():
    p = sph_mesh_box(0, 0, 0, 10, 10, 10, 10, 10, 10)
    assert len(p) == 1000
    np.testing.assert_allclose(nearest_distances(p), 1.0, atol=1e-13)
    assert p.min() == 0.5 and p.max() == 9.5


@pytest.mark.parametrize("args,match", [
    ((0, 0, 0, 0.0, 1, 1, 1, 1, 1), "xlen"),
    ((0, 0, 0, 1, -1, 1, 1, 1, 1), "ylen"),
    ((0, 0, 0, 1, 1, 1, 0, 1, 1), "nx"),
    ((0, 0, 0, 1, 1, 1, 1, -2, 1), "ny"),
    ((0, 0, 0, 1, 1, 1, 1, 1, 2.5), "nz"),
    ((math.nan, 0, 0, 1, 1, 1, 1, 1, 1), "corner"),
])
def test_mesh_box_bad_inputs(args, match):
    with pytest.raises(ValueError, match=match):
        sph_mesh_box(*args)


def test_mesh_box_count_is_exact_python_int():
    assert count_sph_mesh_box(100000, 100000, 100000) == 10 ** 15
    with pytest.raises(ValueError):
        count_sph_mesh_box(0, 1, 1)


# ---------------------------------------------------------------------------------------------------
# butterfly hexahedral mesh


@pytest.fixture(scope="module")
def fem():
    return solid_cylinder(ORIGIN, X, R, L, 4, 3, 40, CORE)


def test_paper_mesh_counts(fem):
    nodes, hexes = fem
    assert nodes.shape == (2993, 3) and nodes.dtype == np.float64
    assert hexes.shape == (2560, 8) and hexes.dtype == np.int64
    assert count_solid_cylinder(4, 3, 40) == (2993, 2560) == (41 * 73, 40 * 64)
    assert hexes.min() == 0 and hexes.max() == 2992
    assert len(np.unique(hexes)) == 2993  # every node used
    sections = Counter(np.round(nodes[:, 0], 12).tolist())
    np.testing.assert_allclose(sorted(sections), 1.25 * np.arange(41), atol=1e-12)
    assert set(sections.values()) == {73}


def test_paper_mesh_volume(fem):
    nodes, hexes = fem
    v = hex_volumes(nodes, hexes)
    assert np.all(v > 0)
    assert v.sum() == pytest.approx(math.pi * R ** 2 * L, rel=1e-9)
    # each layer holds π R² × 1.25
    np.testing.assert_allclose(v.reshape(40, 64).sum(axis=1), math.pi * R ** 2 * 1.25, rtol=1e-12)
    assert np.all(hex_corner_jacobians(nodes, hexes) > 0)


def test_paper_mesh_outer_polygon_area_is_pi_r2(fem):
    nodes, _ = fem
    sec = nodes[:73]
    rho = np.hypot(sec[:, 1], sec[:, 2])
    outer = sec[rho > rho.max() - 1e-9]
    assert len(outer) == 16
    ang = np.arctan2(outer[:, 2], outer[:, 1])
    y, z = outer[np.argsort(ang), 1], outer[np.argsort(ang), 2]
    area = 0.5 * abs(np.dot(y, np.roll(z, -1)) - np.dot(z, np.roll(y, -1)))
    assert area == pytest.approx(math.pi * R ** 2, rel=1e-12)
    # regular 16-gon: equal angles, and (16/2) ρ² sin(2π/16) = π R²
    np.testing.assert_allclose(np.diff(np.sort(ang)), 2 * math.pi / 16, atol=1e-12)
    assert 8 * rho.max() ** 2 * math.sin(2 * math.pi / 16) == pytest.approx(math.pi * 25, rel=1e-12)
    assert rho.max() > R  # a polygon inscribed in the circle would lose area


def test_paper_mesh_element_sizes(fem):
    nodes, hexes = fem
    x = nodes[hexes]  # (E, 8, 3)
    axial = x[:, 4:, :] - x[:, :4, :]  # N5−N1 … N8−N4
    np.testing.assert_allclose(axial, np.broadcast_to([1.25, 0, 0], axial.shape), atol=1e-12)
    half = CORE / 2 + 1e-9
    core = np.all((np.abs(x[:, :, 1]) <= half) & (np.abs(x[:, :, 2]) <= half), axis=1)
    assert core.sum() == 16 * 40
    xc = x[core]
    e12 = np.linalg.norm(xc[:, 1] - xc[:, 0], axis=1)
    e14 = np.linalg.norm(xc[:, 3] - xc[:, 0], axis=1)
    np.testing.assert_allclose(e12, 1.077, rtol=1e-12)
    np.testing.assert_allclose(e14, 1.077, rtol=1e-12)
    # every element edge between ~0.6 and 2.1 mm (well shaped section)
    edges = np.concatenate([np.linalg.norm(x[:, (q + 1) % 4] - x[:, q], axis=1) for q in range(4)])
    assert edges.min() > 0.6 and edges.max() < 2.1


def test_paper_mesh_core_lattice_and_centre_node(fem):
    nodes, _ = fem
    sec = nodes[:73, 1:]
    g = 1.077 * np.arange(-2, 3)
    for y in g:
        for z in g:
            assert np.min(np.hypot(sec[:, 0] - y, sec[:, 1] - z)) < 1e-12
    # a node on the axis at the impact face and at the rear face (head / tail history points)
    assert np.min(np.linalg.norm(nodes - [0, 0, 0], axis=1)) < 1e-12
    assert np.min(np.linalg.norm(nodes - [50, 0, 0], axis=1)) < 1e-12


def test_paper_mesh_no_duplicate_nodes(fem):
    nodes, _ = fem
    assert nearest_distances(nodes).min() > 1e-9


def test_paper_mesh_is_conforming(fem):
    nodes, hexes = fem
    faces_local = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]
    keys = Counter()
    for f in faces_local:
        for row in np.sort(hexes[:, f], axis=1):
            keys[tuple(row.tolist())] += 1
    assert max(keys.values()) == 2
    boundary = [k for k, c in keys.items() if c == 1]
    # 64 faces on each end cap + 16 outer faces per layer
    assert len(boundary) == 2 * 64 + 16 * 40
    assert sum(1 for c in keys.values() if c == 2) == (6 * 2560 - len(boundary)) // 2
    rho_out = np.hypot(nodes[:, 1], nodes[:, 2]).max()
    for k in boundary:
        p = nodes[list(k)]
        on_cap = np.all(np.abs(p[:, 0]) < 1e-12) or np.all(np.abs(p[:, 0] - L) < 1e-12)
        on_side = np.all(np.abs(np.hypot(p[:, 1], p[:, 2]) - rho_out) < 1e-12)
        assert on_cap or on_side


def test_paper_mesh_orders(fem):
    nodes, hexes = fem
    # nodes: section by section from the impact end, then by y, then z (y ties within 1e-9)
    assert np.all(np.diff(nodes[:, 0]) >= 0)
    assert np.all(nodes[:73, 0] == 0.0) and np.all(nodes[-73:, 0] == L)
    for l in (0, 17, 40):
        sec = nodes[73 * l:73 * (l + 1)]
        dy = np.diff(sec[:, 1])
        assert np.all(dy > -1e-12)
        tie = np.abs(dy) < 1e-9
        assert np.all(np.diff(sec[:, 2])[tie] > 0)
        np.testing.assert_array_equal(sec[:, 1:], nodes[:73, 1:])
    # elements: layer by layer, N1–N4 on section l, N5–N8 on section l+1
    x = nodes[hexes]
    layer = np.repeat(np.arange(40), 64)
    np.testing.assert_allclose(x[:, :4, 0], np.broadcast_to(1.25 * layer[:, None], (2560, 4)), atol=1e-12)
    np.testing.assert_allclose(x[:, 4:, 0], np.broadcast_to(1.25 * (layer[:, None] + 1), (2560, 4)), atol=1e-12)
    # LS-DYNA orientation: (N2−N1) × (N4−N1) · (N5−N1) > 0
    trip = np.einsum("ij,ij->i", np.cross(x[:, 1] - x[:, 0], x[:, 3] - x[:, 0]), x[:, 4] - x[:, 0])
    assert np.all(trip > 0)


def test_mesh_arbitrary_axis_is_rotated(fem):
    origin, axis = (10.0, -3.0, 2.0), (0.0, 1.0, 1.0)
    nodes, hexes = solid_cylinder(origin, axis, R, L, 4, 3, 40, CORE)
    assert np.array_equal(hexes, fem[1])
    s, r = local_coords(nodes, origin, axis)
    s0, r0 = local_coords(fem[0], ORIGIN, X)
    np.testing.assert_allclose(s, s0, atol=1e-12)
    key = lambda s_, r_: np.lexsort((np.round(r_, 9), np.round(s_, 9)))
    np.testing.assert_allclose(r[key(s, r)], r0[key(s0, r0)], atol=1e-12)
    np.testing.assert_allclose(hex_volumes(nodes, hexes), hex_volumes(*fem), rtol=1e-10)


@settings(deadline=None, max_examples=60)
@given(n=st.integers(1, 8), m=st.integers(1, 6), k=st.integers(1, 5),
       frac=st.floats(0.02, 0.98), radius=st.floats(0.1, 100.0), length=st.floats(0.1, 100.0))
def test_butterfly_property(n, m, k, frac, radius, length):
    core = frac * radius * math.sqrt(2)
    nodes, hexes = solid_cylinder((0, 0, 0), (0.3, -1, 2), radius, length, n, m, k, core)
    assert (len(nodes), len(hexes)) == count_solid_cylinder(n, m, k) \
        == ((k + 1) * ((n + 1) ** 2 + 4 * n * m), k * (n * n + 4 * n * m))
    v = hex_volumes(nodes, hexes)
    assert np.all(v > 0)
    assert v.sum() == pytest.approx(math.pi * radius ** 2 * length, rel=1e-9)
    assert np.all(hex_corner_jacobians(nodes, hexes) > 0)


@pytest.mark.parametrize("kw,match", [
    (dict(core_side=5 * math.sqrt(2)), "core_side"),
    (dict(core_side=7.5), "inside the circle"),
    (dict(core_side=0.0), "core_side"),
    (dict(radius=-5.0), "radius"),
    (dict(length=0.0), "length"),
    (dict(n_core=0), "n_core"),
    (dict(m_rings=0), "m_rings"),
    (dict(k_layers=-1), "k_layers"),
    (dict(n_core=2.5), "n_core"),
    (dict(axis=(0, 0, 0)), "axis"),
])
def test_butterfly_bad_inputs(kw, match):
    args = dict(origin=ORIGIN, axis=X, radius=R, length=L, n_core=4, m_rings=3, k_layers=40,
                core_side=CORE)
    args.update(kw)
    with pytest.raises(ValueError, match=match):
        solid_cylinder(**args)


def test_count_solid_cylinder_rejects_bad_counts():
    with pytest.raises(ValueError, match="m_rings"):
        count_solid_cylinder(4, 0, 40)


# ---------------------------------------------------------------------------------------------------
# hexahedron volume


BOX = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0],
                [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]], dtype=float)
ONE = np.arange(8)[None, :]


def test_hex_volume_box_and_parallelepiped():
    box = BOX * [2.0, 3.0, 5.0] + [1.0, -1.0, 4.0]
    assert hex_volumes(box, ONE)[0] == pytest.approx(30.0, rel=1e-14)
    np.testing.assert_allclose(hex_corner_jacobians(box, ONE), 30.0 / 8, rtol=1e-14)
    A = np.array([[1.0, 0.3, -0.2], [0.1, 2.0, 0.4], [0.0, -0.5, 1.5]])
    par = BOX @ A.T
    assert hex_volumes(par, ONE)[0] == pytest.approx(np.linalg.det(A), rel=1e-13)
    # mirrored node order (N1↔N2 …) is left-handed: negative volume
    assert hex_volumes(box, np.array([[1, 0, 3, 2, 5, 4, 7, 6]]))[0] == pytest.approx(-30.0)


def test_hex_volume_warped_face_exact():
    # unit cube with N7 (+,+,+) raised by d: top face z = 1 + d·u·v → V = 1 + d/4
    for d in (0.3, -0.6, 1.7):
        h = BOX.copy()
        h[6, 2] += d
        assert hex_volumes(h, ONE)[0] == pytest.approx(1 + d / 4, rel=1e-14)
    # frustum-like hex: bottom 2×2, top 1×1 centred, height 3 → (4 + 1 + 2)·3/3 = 7
    fr = np.array([[0, 0, 0], [2, 0, 0], [2, 2, 0], [0, 2, 0],
                   [0.5, 0.5, 3], [1.5, 0.5, 3], [1.5, 1.5, 3], [0.5, 1.5, 3]])
    assert hex_volumes(fr, ONE)[0] == pytest.approx(7.0, rel=1e-14)


def test_hex_volume_additive_under_subdivision():
    rng = np.random.default_rng(1)
    for _ in range(5):
        h = BOX + 0.2 * rng.standard_normal((8, 3))

        def tri(u, v, w):  # trilinear map of [0,1]³
            return ((1 - u) * (1 - v) * (1 - w) * h[0] + u * (1 - v) * (1 - w) * h[1]
                    + u * v * (1 - w) * h[2] + (1 - u) * v * (1 - w) * h[3]
                    + (1 - u) * (1 - v) * w * h[4] + u * (1 - v) * w * h[5]
                    + u * v * w * h[6] + (1 - u) * v * w * h[7])

        sub = []
        for i in range(2):
            for j in range(2):
                for k in range(2):
                    sub.append([tri((i + a) / 2, (j + b) / 2, (k + c) / 2) for a, b, c in BOX])
        sub = np.asarray(sub).reshape(-1, 3)
        vs = hex_volumes(sub, np.arange(64).reshape(8, 8))
        assert vs.sum() == pytest.approx(hex_volumes(h, ONE)[0], rel=1e-12)
        # renumbering the same element (rotate the base about ζ) keeps its volume
        assert hex_volumes(h, np.array([[1, 2, 3, 0, 5, 6, 7, 4]]))[0] == pytest.approx(hex_volumes(h, ONE)[0], rel=1e-12)


def test_hex_volume_detects_inverted_corner():
    h = BOX.copy()
    h[6] = [0.2, 0.2, 0.2]  # N7 pushed through the element towards N1
    assert np.min(hex_corner_jacobians(h, ONE)) < 0


def test_hex_volume_bad_shapes():
    with pytest.raises(ValueError, match="hexes"):
        hex_volumes(BOX, np.arange(6)[None, :])
    with pytest.raises(ValueError, match="nodes"):
        hex_volumes(BOX[:, :2], ONE)
