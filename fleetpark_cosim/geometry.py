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


@functools.lru_cache(maxsize=4096)
def body_at(x: float, y: float, heading: float, shape: VehicleShape) -> np.ndarray:
    """`body_corners` of one pose (4, 2), read-only and memoised: while a deadlock is resolved, the
    vehicles that do not move are asked for their bodies every step."""
    corners = body_corners(x, y, heading, shape)
    corners.flags.writeable = False
    return corners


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


_KERNEL_LAYOUT = ("C", "W")   # float arrays C-ordered and writeable: the one signature the kernel is compiled for


def any_polygons_overlap(a: np.ndarray, b: np.ndarray, tol: float = 1e-9) -> bool:
    """Whether any polygon of a (A, n, 2) overlaps any of b (B, m, 2): `polygons_overlap` on every pair.

    The many-against-many checks of a swept body, compiled (overlap_kernel.py: numba is imported
    with the first check, so a run that makes none never loads it).
    """
    from .overlap_kernel import any_overlap

    return bool(any_overlap(np.require(a, np.float64, _KERNEL_LAYOUT), np.require(b, np.float64, _KERNEL_LAYOUT),
                            float(tol)))
