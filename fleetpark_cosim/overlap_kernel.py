"""The separating-axis test of `geometry.any_polygons_overlap`, compiled by numba.

The exact checks of a deadlock's resolutions (a queuing vehicle's swept body against its
neighbours, a central order's paths and back-outs) test some 60 polygons against a few at a time,
about 120 times a run with a deadlock. In numpy each test costs 120-170 us, most of it the
overhead of its few dozen array operations; compiled, a few microseconds.

`any_overlap` makes the decision of the numpy formulation it replaced with the same arithmetic in
the same order: the prefilter on circumscribed circles, then, for every pair of polygons in a row
and a column the prefilter kept, the edge-normal projections. Only additions, multiplications,
minima, maxima and sqrt enter, each rounded as IEEE 754 prescribes, and the C library's hypot,
which numpy's calls too (in the prefilter alone, whose slack keeps its last bits from mattering).
"""

from __future__ import annotations

import math

import numpy as np

from .jit import compiled

CIRCLE_SLACK_M = 1e-6   # polygons whose circumscribed circles are farther apart than this are separated


@compiled
def _separated(p: np.ndarray, q: np.ndarray, tol: float) -> bool:
    """Whether an edge normal of polygon p (n, 2) separates it from q (m, 2) by more than tol (the
    normals are unnormalised: edge k's (-edge y, edge x), as its length scales both projections)."""
    n, m = p.shape[0], q.shape[0]
    for e in range(n):
        f = e + 1 if e + 1 < n else 0
        nx = p[e, 1] - p[f, 1]
        ny = p[f, 0] - p[e, 0]
        own_min, own_max = math.inf, -math.inf
        for v in range(n):
            d = p[v, 0] * nx + p[v, 1] * ny
            own_min, own_max = min(own_min, d), max(own_max, d)
        other_min, other_max = math.inf, -math.inf
        for v in range(m):
            d = q[v, 0] * nx + q[v, 1] * ny
            other_min, other_max = min(other_min, d), max(other_max, d)
        if own_max <= other_min + tol or other_max <= own_min + tol:
            return True
    return False


@compiled
def _circles(a: np.ndarray) -> np.ndarray:
    """(A, 3): each polygon's vertex mean and the distance from it to its farthest vertex."""
    out = np.empty((a.shape[0], 3))
    n = a.shape[1]
    for i in range(a.shape[0]):
        sx, sy = a[i, 0, 0], a[i, 0, 1]
        for v in range(1, n):
            sx += a[i, v, 0]
            sy += a[i, v, 1]
        cx, cy = sx / n, sy / n
        r2 = -math.inf
        for v in range(n):
            dx, dy = a[i, v, 0] - cx, a[i, v, 1] - cy
            r2 = max(r2, dx * dx + dy * dy)
        out[i, 0], out[i, 1], out[i, 2] = cx, cy, math.sqrt(r2)
    return out


@compiled
def any_overlap(a: np.ndarray, b: np.ndarray, tol: float) -> bool:
    """Whether a polygon of a (A, n, 2) and one of b (B, m, 2), convex and counter-clockwise, overlap
    with positive area (neither separates the pair by more than tol along its edge normals)."""
    if a.shape[0] == 0 or b.shape[0] == 0:
        return False
    ca, cb = _circles(a), _circles(b)
    rows = np.zeros(a.shape[0], dtype=np.bool_)
    cols = np.zeros(b.shape[0], dtype=np.bool_)
    for i in range(a.shape[0]):
        for j in range(b.shape[0]):
            gap = math.hypot(ca[i, 0] - cb[j, 0], ca[i, 1] - cb[j, 1]) - ca[i, 2] - cb[j, 2]
            if gap <= CIRCLE_SLACK_M:
                rows[i] = cols[j] = True
    for i in range(a.shape[0]):
        if rows[i]:
            for j in range(b.shape[0]):
                if cols[j] and not _separated(a[i], b[j], tol) and not _separated(b[j], a[i], tol):
                    return True
    return False
