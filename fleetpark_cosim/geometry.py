"""Planar geometry shared by every module: poses, vehicle bodies, rectangles.

World frame: metres, x to the right, y up, heading in radians counter-clockwise from +x.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Pose2D:
    """A planar pose: position in metres, heading in radians (CCW from +x)."""

    x: float
    y: float
    heading: float


@dataclass(frozen=True)
class VehicleShape:
    """The rectangle of a car relative to its rear-axle reference point.

    front_m: body length ahead of the rear axle; rear_m: behind it; half_width_m: to each side.
    """

    front_m: float
    rear_m: float
    half_width_m: float

    @property
    def length_m(self) -> float:
        return self.front_m + self.rear_m

    @property
    def center_offset_m(self) -> float:
        """Distance from the rear axle forward to the body centre."""
        return (self.front_m - self.rear_m) / 2.0


def wrap_angle(angle: np.ndarray | float) -> np.ndarray | float:
    """Wrap an angle (radians) to [-pi, pi)."""
    return (np.asarray(angle) + np.pi) % (2.0 * np.pi) - np.pi


def body_corners(x: np.ndarray | float, y: np.ndarray | float, heading: np.ndarray | float,
                 shape: VehicleShape) -> np.ndarray:
    """Corners of the body for rear-axle poses, shape (..., 4, 2), counter-clockwise.

    Order: rear-right, front-right, front-left, rear-left.
    """
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    heading = np.asarray(heading, dtype=float)
    c, s = np.cos(heading)[..., None], np.sin(heading)[..., None]
    lx, ly = _corner_offsets(shape)
    px = x[..., None] + c * lx - s * ly
    py = y[..., None] + s * lx + c * ly
    return np.stack([px, py], axis=-1)


@functools.lru_cache(maxsize=16)
def _corner_offsets(shape: VehicleShape) -> tuple[np.ndarray, np.ndarray]:
    """The body's corners in its own frame (rear axle at the origin), x and y, in body_corners' order."""
    lx = np.array([-shape.rear_m, shape.front_m, shape.front_m, -shape.rear_m])
    ly = np.array([-shape.half_width_m, -shape.half_width_m, shape.half_width_m, shape.half_width_m])
    lx.flags.writeable = ly.flags.writeable = False
    return lx, ly


def rear_axle_to_center(x: np.ndarray | float, y: np.ndarray | float, heading: np.ndarray | float,
                        shape: VehicleShape) -> tuple[np.ndarray, np.ndarray]:
    """Body-centre position of rear-axle poses."""
    d = shape.center_offset_m
    return np.asarray(x) + d * np.cos(heading), np.asarray(y) + d * np.sin(heading)


def center_to_rear_axle(x: np.ndarray | float, y: np.ndarray | float, heading: np.ndarray | float,
                        shape: VehicleShape) -> tuple[np.ndarray, np.ndarray]:
    """Rear-axle position of body-centre poses."""
    d = shape.center_offset_m
    return np.asarray(x) - d * np.cos(heading), np.asarray(y) - d * np.sin(heading)


@dataclass(frozen=True)
class Rect:
    """An axis-aligned rectangle [x_min, x_max] x [y_min, y_max] in metres."""

    x_min: float
    x_max: float
    y_min: float
    y_max: float

    @property
    def center(self) -> tuple[float, float]:
        return (self.x_min + self.x_max) / 2.0, (self.y_min + self.y_max) / 2.0

    def corners(self) -> np.ndarray:
        """Corners, shape (4, 2), counter-clockwise from the lower left."""
        return np.array([[self.x_min, self.y_min], [self.x_max, self.y_min],
                         [self.x_max, self.y_max], [self.x_min, self.y_max]])


def polygons_overlap(a: np.ndarray, b: np.ndarray, tol: float = 1e-9) -> bool:
    """True if two convex polygons (n, 2) overlap with positive area (separating-axis test)."""
    for poly in (a, b):
        edges = np.roll(poly, -1, axis=0) - poly
        normals = np.stack([-edges[:, 1], edges[:, 0]], axis=1)
        for n in normals:
            pa, pb = a @ n, b @ n
            if pa.max() <= pb.min() + tol or pb.max() <= pa.min() + tol:
                return False
    return True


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
