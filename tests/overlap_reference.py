"""The numpy formulation of `geometry.any_polygons_overlap`, which the compiled kernel
(fleetpark_cosim/overlap_kernel.py) must decide exactly as: tests/test_overlap_kernel.py compares them."""

from __future__ import annotations

import numpy as np


def any_polygons_overlap(a: np.ndarray, b: np.ndarray, tol: float = 1e-9) -> bool:
    """Whether any polygon of a (A, n, 2) overlaps any of b (B, m, 2): `polygons_overlap` on every pair.

    The same separating-axis test in one set of array operations, for the many-against-many checks
    of a swept body (a Python loop over pairs costs about 90 us per pair).
    """
    if len(a) == 0 or len(b) == 0:
        return False
    # Only polygons whose circumscribed circles (about their vertex means) meet can overlap: the
    # others are apart by more than tol, so the test below would find them separated. Testing
    # only the rows and columns with such a pair gives the same answer with fewer pairs (a swept
    # body of some 60 poses against the few vehicles next to it).
    ca, cb = np.add.reduce(a, axis=1) / a.shape[1], np.add.reduce(b, axis=1) / b.shape[1]
    ra = np.sqrt(np.maximum.reduce(((a - ca[:, None]) ** 2).sum(axis=2), axis=1))
    rb = np.sqrt(np.maximum.reduce(((b - cb[:, None]) ** 2).sum(axis=2), axis=1))
    gap = np.hypot(ca[:, None, 0] - cb[None, :, 0], ca[:, None, 1] - cb[None, :, 1]) - ra[:, None] - rb[None, :]
    may = gap <= 1e-6
    rows = may.any(axis=1)
    if not rows.any():
        return False
    a, b = a[rows], b[may.any(axis=0)]
    # A pair overlaps unless an edge normal of one of the two separates them: the normals of a
    # first, and those of b only if a's leave a pair.
    separated = _separated_on_normals_of(a, b, tol)
    if separated.all():
        return False
    return not bool((separated | _separated_on_normals_of(b, a, tol).T).all())


def _separated_on_normals_of(a: np.ndarray, b: np.ndarray, tol: float) -> np.ndarray:
    """(A, B) bool: some edge normal of polygon a[i] separates it from b[j].

    The arrays are laid out vertex (or edge) first, C-contiguous, with the longer of the polygon
    axes innermost: the minima and maxima over a polygon's few vertices and the any over its
    edges reduce over the leading axis, and every operation runs along a long inner axis (numpy's
    fast cases; a short or strided inner axis costs several times more)."""
    ax, ay = np.ascontiguousarray(a[..., 0].T), np.ascontiguousarray(a[..., 1].T)   # (n vertices, A)
    nx = ay - np.concatenate([ay[1:], ay[:1]])       # edge k's normal (-edge y, edge x): (n edges, A)
    ny = np.concatenate([ax[1:], ax[:1]]) - ax
    own = ax[:, None] * nx[None] + ay[:, None] * ny[None]                # (n vertices, n edges, A)
    own_min, own_max = np.minimum.reduce(own), np.maximum.reduce(own)    # (n, A)
    bx, by = np.ascontiguousarray(b[..., 0].T), np.ascontiguousarray(b[..., 1].T)   # (m vertices, B)
    b_inner = len(b) > len(a)
    if b_inner:          # (m, n, A, B)
        other = bx[:, None, None, :] * nx[None, :, :, None] + by[:, None, None, :] * ny[None, :, :, None]
        own_min, own_max = own_min[..., None], own_max[..., None]
    else:                # (m, n, B, A)
        other = bx[:, None, :, None] * nx[None, :, None, :] + by[:, None, :, None] * ny[None, :, None, :]
        own_min, own_max = own_min[:, None], own_max[:, None]
    other_min, other_max = np.minimum.reduce(other), np.maximum.reduce(other)
    separated = np.logical_or.reduce((own_max <= other_min + tol) | (other_max <= own_min + tol))
    return separated if b_inner else separated.T
