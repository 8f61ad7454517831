"""What the controller tells the simulator each step: one command per vehicle it drives.

The controller returns a `VehicleCommand` for every vehicle in the lot after each step (in
priority order); the co-simulation loop forwards them to SUMO, and a vehicle the controller
does not name is SUMO's. The values are read-only views of the step's outcome: a command holds
the plan a maneuvering vehicle replays (so that a simulator can convert a whole plan once) and
the lane position of a vehicle on its lane (its pose is computed only when asked for: SUMO
moves a vehicle that cruises along a straight lane by itself).
"""

from __future__ import annotations

from enum import Enum
from typing import NamedTuple

import numpy as np

from .geometry import Pose2D
from .layout import LanePath


class CommandKind(Enum):
    ON_LANE = "on_lane"      # follows its lane's centre line (moved_m along it in this step)
    AT_POSE = "at_pose"      # off the lane: at sample k of its plan (a maneuver)
    PARKED = "parked"        # in its spot at the plan's last pose: it leaves the simulator's road


class VehicleCommand(NamedTuple):
    """One vehicle's command of one step (rear-axle poses, world frame)."""

    vehicle_id: str
    kind: CommandKind
    path: LanePath | None = None       # ON_LANE: the lane path
    s: float = 0.0                     # ON_LANE: arc length of the reference point
    ahead_m: float = 0.0               # ON_LANE: rear axle relative to the reference point (m, < 0)
    moved_m: float = 0.0               # ON_LANE: how far it moved along the lane in this step
    poses: np.ndarray | None = None    # AT_POSE, PARKED: the plan's (M, 3) rear-axle poses
    k: int = 0                         # AT_POSE, PARKED: the plan's current sample

    def pose(self) -> Pose2D:
        """The rear-axle pose the vehicle has after the step."""
        if self.kind is CommandKind.ON_LANE:
            assert self.path is not None
            return Pose2D(*self.path.pose_ahead_scalar(self.s, self.ahead_m))
        assert self.poses is not None
        x, y, h = self.poses[self.k]
        return Pose2D(float(x), float(y), float(h))
