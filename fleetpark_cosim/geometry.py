"""Planar geometry shared by every module: poses, vehicle bodies, rectangles.

World frame: metres, x to the right, y up, heading in radians counter-clockwise from +x.
"""

from __future__ import annotations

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
    c, s = np.cos(heading), np.sin(heading)
    local = np.array([
        [-shape.rear_m, -shape.half_width_m],
        [shape.front_m, -shape.half_width_m],
        [shape.front_m, shape.half_width_m],
        [-shape.rear_m, shape.half_width_m],
    ])
    px = x[..., None] + c[..., None] * local[:, 0] - s[..., None] * local[:, 1]
    py = y[..., None] + s[..., None] * local[:, 0] + c[..., None] * local[:, 1]
    return np.stack([px, py], axis=-1)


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
    ca, cb = a.mean(axis=1), b.mean(axis=1)
    ra = np.sqrt(((a - ca[:, None]) ** 2).sum(axis=2)).max(axis=1)
    rb = np.sqrt(((b - cb[:, None]) ** 2).sum(axis=2)).max(axis=1)
    gap = np.hypot(ca[:, None, 0] - cb[None, :, 0], ca[:, None, 1] - cb[None, :, 1]) - ra[:, None] - rb[None, :]
    may = gap <= 1e-6
    if not may.any():
        return False
    a, b = a[may.any(axis=1)], b[may.any(axis=0)]
    separated = _separated_on_normals_of(a, b, tol) | _separated_on_normals_of(b, a, tol).T
    return not bool(separated.all())


def _separated_on_normals_of(a: np.ndarray, b: np.ndarray, tol: float) -> np.ndarray:
    """(A, B) bool: some edge normal of polygon a[i] separates it from b[j]."""
    edges = np.roll(a, -1, axis=1) - a                                   # (A, n, 2)
    nx, ny = -edges[..., 1], edges[..., 0]                               # (A, n) normals
    own = a[:, None, :, 0] * nx[..., None] + a[:, None, :, 1] * ny[..., None]            # (A, n, n)
    other = (b[None, None, :, :, 0] * nx[:, :, None, None]
             + b[None, None, :, :, 1] * ny[:, :, None, None])                            # (A, n, B, m)
    own_min, own_max = own.min(axis=2)[..., None], own.max(axis=2)[..., None]           # (A, n, 1)
    other_min, other_max = other.min(axis=3), other.max(axis=3)                         # (A, n, B)
    return ((own_max <= other_min + tol) | (other_max <= own_min + tol)).any(axis=1)
