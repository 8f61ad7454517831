"""SUMO's conventions (front bumper, compass degrees, lane indices) against ours, both ways."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fleetpark_cosim.geometry import Pose2D, VehicleShape, rear_axle_to_center
from fleetpark_cosim.layout import LaneId
from fleetpark_cosim.sumo.convert import (front_to_rear_axle, heading_to_sumo_angle, pose_to_sumo,
                                          rear_axle_to_front, sumo_angle_to_heading, sumo_to_center, sumo_to_pose)
from fleetpark_cosim.sumo.network import lane_from_sumo_index, sumo_lane_index

SHAPE = VehicleShape(front_m=3.7, rear_m=1.0, half_width_m=1.0)


@pytest.mark.parametrize("heading, angle", [(0.0, 90.0), (math.pi / 2, 0.0), (math.pi, 270.0),
                                            (-math.pi / 2, 180.0), (math.pi / 4, 45.0), (-3 * math.pi / 4, 225.0)])
def test_compass_angles_of_known_headings(heading: float, angle: float) -> None:
    # east = 90, north = 0, west = 270, south = 180 in SUMO's compass degrees
    assert float(heading_to_sumo_angle(heading)) == pytest.approx(angle, abs=1e-12)
    back = float(sumo_angle_to_heading(angle))
    assert math.isclose(math.cos(back), math.cos(heading), abs_tol=1e-12)
    assert math.isclose(math.sin(back), math.sin(heading), abs_tol=1e-12)


def test_pose_round_trip_many_random_poses() -> None:
    rng = np.random.default_rng(7)
    for x, y, h in rng.uniform([-50, -20, -math.pi], [50, 30, math.pi], size=(200, 3)):
        sx, sy, angle = pose_to_sumo(Pose2D(x, y, h), SHAPE)
        assert 0.0 <= angle < 360.0
        # the front bumper is front_m ahead of the rear axle along the heading
        assert math.hypot(sx - x, sy - y) == pytest.approx(3.7, abs=1e-12)
        p = sumo_to_pose(sx, sy, angle, SHAPE)
        assert (p.x, p.y) == pytest.approx((x, y), abs=1e-9)
        assert math.remainder(p.heading - h, 2 * math.pi) == pytest.approx(0.0, abs=1e-12)
        assert -math.pi <= p.heading < math.pi


def test_sumo_position_of_an_east_facing_car_is_its_front_bumper() -> None:
    sx, sy, angle = pose_to_sumo(Pose2D(-10.0, 1.5, 0.0), SHAPE)
    assert (sx, sy, angle) == pytest.approx((-6.3, 1.5, 90.0))
    cx, cy, h = sumo_to_center(sx, sy, angle, SHAPE)
    # body centre: (front - rear) / 2 = 1.35 m ahead of the rear axle
    assert (cx, cy, h) == pytest.approx((-8.65, 1.5, 0.0))
    ex, ey = rear_axle_to_center(-10.0, 1.5, 0.0, SHAPE)
    assert (cx, cy) == pytest.approx((float(ex), float(ey)))


def test_vectorised_front_and_rear_axle_are_inverse() -> None:
    x = np.array([0.0, 1.0, -3.0])
    y = np.array([2.0, -1.0, 5.0])
    h = np.array([0.3, -2.0, 3.0])
    fx, fy = rear_axle_to_front(x, y, h, SHAPE)
    bx, by = front_to_rear_axle(fx, fy, h, SHAPE)
    np.testing.assert_allclose(bx, x, atol=1e-12)
    np.testing.assert_allclose(by, y, atol=1e-12)


def test_lane_indices_count_from_the_right() -> None:
    assert sumo_lane_index(LaneId.RIGHT) == 0
    assert sumo_lane_index(LaneId.LEFT) == 1
    for lane in LaneId:
        assert lane_from_sumo_index(sumo_lane_index(lane)) is lane
    with pytest.raises(ValueError, match="2"):
        lane_from_sumo_index(2)
