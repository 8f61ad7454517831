"""Vectorised distances between vehicle bodies and convex polygons / half-planes (numpy)."""

from __future__ import annotations

import numpy as np

from .scene import HalfPlane


def _edge_normals(poly: np.ndarray) -> np.ndarray:
    """Unit outward normals of a counter-clockwise convex polygon (k, 2) -> (k, 2)."""
    e = np.roll(poly, -1, axis=-2) - poly
    n = np.stack([e[..., 1], -e[..., 0]], axis=-1)
    return n / np.linalg.norm(n, axis=-1, keepdims=True)


def axis_separation(bodies: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Largest gap (m) over the separating axes of bodies (P, 4, 2) and one polygon (k, 2).

    Negative: the shapes overlap, and its magnitude is the penetration depth. Positive: a lower
    bound of the true distance (exact when the closest features are parallel edges).
    """
    body_axes = _edge_normals(bodies)[:, :2, :]                      # (P, 2, 2): a rectangle has 2 axes
    poly_axes = np.broadcast_to(_edge_normals(poly), (bodies.shape[0],) + poly.shape)
    axes = np.concatenate([body_axes, poly_axes], axis=1)            # (P, A, 2)
    pb = np.einsum("pcd,pad->pac", bodies, axes)                      # (P, A, 4)
    pp = np.einsum("kd,pad->pak", poly, axes)                         # (P, A, k)
    gap = np.maximum(pb.min(-1) - pp.max(-1), pp.min(-1) - pb.max(-1))
    return gap.max(axis=1)


def _point_segment_distance(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance of points (..., 2) to segments a-b (..., 2), broadcast."""
    ab = b - a
    t = np.clip(np.sum((points - a) * ab, -1) / np.maximum(np.sum(ab * ab, -1), 1e-300), 0.0, 1.0)
    closest = a + t[..., None] * ab
    return np.linalg.norm(points - closest, axis=-1)


def signed_distance(bodies: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Exact signed distance (m) between bodies (P, 4, 2) and a convex polygon (k, 2).

    Positive: Euclidean distance; negative: minus the penetration depth.
    """
    sep = axis_separation(bodies, poly)
    # vertex-to-edge distances both ways; for disjoint convex polygons the minimum is the distance
    pa, pb = poly, np.roll(poly, -1, axis=0)
    d1 = _point_segment_distance(bodies[:, :, None, :], pa[None, None], pb[None, None]).min(axis=(1, 2))
    ba, bb = bodies, np.roll(bodies, -1, axis=1)
    d2 = _point_segment_distance(poly[None, :, None, :], ba[:, None], bb[:, None]).min(axis=(1, 2))
    return np.where(sep < 0, sep, np.minimum(d1, d2))


def half_plane_margin(bodies: np.ndarray, hp: HalfPlane) -> np.ndarray:
    """b - max over the body of a . p (m): how far the body stays inside a keep-in half-plane."""
    a = np.asarray(hp.a)
    return hp.b - (bodies @ a).max(axis=-1)
