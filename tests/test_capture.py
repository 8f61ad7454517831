"""The step capture: lane rows (arc length only) give the poses the controller and SUMO use."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fleetpark_cosim.capture import EXPLICIT, StepCapture
from fleetpark_cosim.config import load_config
from fleetpark_cosim.frames import Mode
from fleetpark_cosim.geometry import Pose2D
from fleetpark_cosim.grid import Grid
from fleetpark_cosim.layout import LaneId, build_lot
from fleetpark_cosim.paths import DEFAULT_CONFIG


@pytest.mark.parametrize("reference", ["body_center", "rear_axle"])
def test_lane_rows_give_the_pose_of_the_scalar_path_on_every_piece(reference):
    cfg = load_config(DEFAULT_CONFIG).with_overrides(rules={"queue_reference": reference})
    lot = build_lot(cfg.lot)
    shape = cfg.vehicle.shape
    ref = shape.center_offset_m if reference == "body_center" else 0.0
    cap = StepCapture(Grid.for_lot(lot, cfg.grid.cell_m), shape, {lane: lot.lane(lane) for lane in LaneId}, ref)
    expected = []
    for lane in LaneId:
        path = lot.lane(lane)
        # the approach (s < 0), the near aisle, the U-turn, the far aisle and the exit
        for s in np.linspace(-30.0, path.length + 10.0, 97):
            x, y, h = path.pose_at_scalar(float(s))
            rear = Pose2D(x - ref * math.cos(h), y - ref * math.sin(h), h)  # as Agent.pose() computes it
            cap.rows.append((0.0, "v", Mode.QUEUING, None, cap.lane_index[lane], float(s)))
            cap.rows.append((0.0, "v", Mode.QUEUING, rear, EXPLICIT, 0.0))
            d = shape.center_offset_m
            expected.append((rear.x + d * math.cos(h), rear.y + d * math.sin(h)))
    cap.yielding.extend([False] * len(cap.rows))
    cap.step(0.0, (0, 0, 0), 0, 0, 0)
    rows = cap.take().vehicles
    np.testing.assert_allclose(rows.x[0::2], rows.x[1::2], atol=1e-9)
    np.testing.assert_allclose(rows.y[0::2], rows.y[1::2], atol=1e-9)
    np.testing.assert_allclose(np.column_stack([rows.x[1::2], rows.y[1::2]]), expected, atol=1e-9)
    assert np.allclose(np.cos(rows.heading[0::2] - rows.heading[1::2]), 1.0)


def test_rows_without_their_yielding_flags_are_refused():
    cfg = load_config(DEFAULT_CONFIG)
    lot = build_lot(cfg.lot)
    cap = StepCapture(Grid.for_lot(lot, cfg.grid.cell_m), cfg.vehicle.shape,
                      {lane: lot.lane(lane) for lane in LaneId}, 0.0)
    cap.rows.append((0.0, "v", Mode.OUTSIDE, None, 0, -10.0))
    cap.step(0.0, (0, 0, 0), 1, 0, 0)
    with pytest.raises(ValueError, match="1 vehicle rows but 0 yielding flags"):
        cap.take()
