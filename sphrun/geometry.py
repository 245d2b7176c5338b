"""Geometry of point sets that several layers need (model building, post-processing): the distance
from each point to its nearest other point.

The nearest-neighbour distance uses a cell (bucket) search, O(N): points are binned into cubic
cells of side c; every point closer than c to x_i lies in the 27 cells around x_i's cell, so a
nearest distance found ≤ c is exact. Points whose nearest distance is > c (isolated ones) are
searched again with a doubled cell size until exact. :func:`nearest_distance_brute` is the O(N²)
twin used by the tests.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def _cell_pass(x, c, todo, best):
    """Nearest distances for points ``todo`` with cell size ``c``; returns a mask of exact results."""
    n = x.shape[0]
    lo = np.empty(3)
    for d in range(3):
        lo[d] = x[:, d].min()
    nc = np.empty(3, dtype=np.int64)
    for d in range(3):
        nc[d] = int((x[:, d].max() - lo[d]) / c) + 1
    keys = np.empty(n, dtype=np.int64)
    for i in range(n):
        ix = int((x[i, 0] - lo[0]) / c)
        iy = int((x[i, 1] - lo[1]) / c)
        iz = int((x[i, 2] - lo[2]) / c)
        keys[i] = (ix * nc[1] + iy) * nc[2] + iz
    order = np.argsort(keys)
    skeys = keys[order]
    exact = np.zeros(todo.shape[0], dtype=np.bool_)
    for t in range(todo.shape[0]):
        i = todo[t]
        ix = int((x[i, 0] - lo[0]) / c)
        iy = int((x[i, 1] - lo[1]) / c)
        iz = int((x[i, 2] - lo[2]) / c)
        b2 = np.inf
        for jx in range(max(ix - 1, 0), min(ix + 2, nc[0])):
            for jy in range(max(iy - 1, 0), min(iy + 2, nc[1])):
                for jz in range(max(iz - 1, 0), min(iz + 2, nc[2])):
                    key = (jx * nc[1] + jy) * nc[2] + jz
                    a = np.searchsorted(skeys, key)
                    while a < n and skeys[a] == key:
                        j = order[a]
                        if j != i:
                            d2 = 0.0
                            for d in range(3):
                                dd = x[i, d] - x[j, d]
                                d2 += dd * dd
                            if d2 < b2:
                                b2 = d2
                        a += 1
        best[i] = np.sqrt(b2)
        exact[t] = best[i] <= c
    return exact


def nearest_distance(x: np.ndarray) -> np.ndarray:
    """Distance from each point to its nearest other point (inf for a single point)."""
    x = np.ascontiguousarray(x, dtype=np.float64)
    n = len(x)
    best = np.full(n, np.inf)
    if n < 2:
        return best
    span = float(np.max(x.max(axis=0) - x.min(axis=0)))
    if span == 0.0:
        return np.zeros(n)
    ext = x.max(axis=0) - x.min(axis=0)
    dims = max(1, int(np.count_nonzero(ext > 1e-12 * span)))
    vol = float(np.prod(np.where(ext > 1e-12 * span, ext, 1.0)))
    c = max(1.5 * (vol / n) ** (1.0 / dims), 1e-12 * span)
    todo = np.arange(n, dtype=np.int64)
    while len(todo):
        exact = _cell_pass(x, c, todo, best)
        todo = todo[~exact]
        c *= 2.0
        if c > 4.0 * span:  # every pair is now in neighbouring cells
            _cell_pass(x, c, todo, best)
            break
    return best


def nearest_distance_brute(x: np.ndarray) -> np.ndarray:
    """O(N²) twin of :func:`nearest_distance` (tests only)."""
    d = np.sqrt(((x[:, None, :] - x[None, :, :]) ** 2).sum(-1))
    np.fill_diagonal(d, np.inf)
    return d.min(axis=1)
