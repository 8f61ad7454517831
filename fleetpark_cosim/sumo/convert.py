"""The one place where SUMO's conventions meet the project's.

SUMO: a vehicle's position is the centre of its front bumper; its angle is a compass heading in
degrees (0 = north, clockwise).
Project: a pose is the rear axle (x, y in metres) with the heading in radians counter-clockwise
from +x (SPEC "World frame"); outputs use the body centre. Which SUMO lane is which of the lot's
lanes is the lot's business (network.py, lot_mapping.py).

All functions are pure and vectorise over numpy arrays.
"""

from __future__ import annotations

import math

import numpy as np

from ..geometry import Pose2D, VehicleShape, rear_axle_to_center, wrap_angle


def heading_to_sumo_angle(heading_rad: np.ndarray | float) -> np.ndarray | float:
    """Compass angle in degrees, [0, 360), of a heading in radians CCW from +x."""
    return np.mod(90.0 - np.degrees(heading_rad), 360.0)


def sumo_angle_to_heading(angle_deg: np.ndarray | float) -> np.ndarray | float:
    """Heading in radians CCW from +x, [-pi, pi), of a compass angle in degrees."""
    return wrap_angle(np.radians(90.0 - np.asarray(angle_deg, dtype=float)))


def rear_axle_to_front(x: np.ndarray | float, y: np.ndarray | float, heading: np.ndarray | float,
                       shape: VehicleShape) -> tuple[np.ndarray, np.ndarray]:
    """Front-bumper centre of rear-axle positions (metres)."""
    return np.asarray(x) + shape.front_m * np.cos(heading), np.asarray(y) + shape.front_m * np.sin(heading)


def front_to_rear_axle(x: np.ndarray | float, y: np.ndarray | float, heading: np.ndarray | float,
                       shape: VehicleShape) -> tuple[np.ndarray, np.ndarray]:
    """Rear-axle position of front-bumper centres (metres)."""
    return np.asarray(x) - shape.front_m * np.cos(heading), np.asarray(y) - shape.front_m * np.sin(heading)


def pose_to_sumo(pose: Pose2D, shape: VehicleShape) -> tuple[float, float, float]:
    """SUMO's (x, y, angle) -- front bumper, compass degrees -- of a rear-axle pose."""
    c, s = math.cos(pose.heading), math.sin(pose.heading)
    angle = (90.0 - math.degrees(pose.heading)) % 360.0
    return pose.x + shape.front_m * c, pose.y + shape.front_m * s, angle


def poses_to_sumo(poses: np.ndarray, shape: VehicleShape) -> list[tuple[float, float, float]]:
    """`pose_to_sumo` of every row of rear-axle poses (M, 3), as plain floats."""
    p = np.asarray(poses, dtype=float).reshape(-1, 3)
    x, y = rear_axle_to_front(p[:, 0], p[:, 1], p[:, 2], shape)
    return list(zip(x.tolist(), y.tolist(), heading_to_sumo_angle(p[:, 2]).tolist()))


def sumo_to_pose(x: float, y: float, angle_deg: float, shape: VehicleShape) -> Pose2D:
    """Rear-axle pose of SUMO's front-bumper position and compass angle."""
    # math, not numpy: this runs for every SUMO-driven vehicle every step
    heading = (math.radians(90.0 - angle_deg) + math.pi) % (2.0 * math.pi) - math.pi
    return Pose2D(x - shape.front_m * math.cos(heading), y - shape.front_m * math.sin(heading), heading)


def sumo_to_center(x: float, y: float, angle_deg: float, shape: VehicleShape) -> tuple[float, float, float]:
    """Body centre (x, y) and heading (radians) of SUMO's front-bumper position and compass angle."""
    p = sumo_to_pose(x, y, angle_deg, shape)
    cx, cy = rear_axle_to_center(p.x, p.y, p.heading, shape)
    return float(cx), float(cy), p.heading
