"""What the controller tells the simulator each step: one command per vehicle it drives.

The controller returns a `VehicleCommand` for every vehicle in the lot after each step (in
priority order); the co-simulation loop forwards them to SUMO, and a vehicle the controller
does not name is SUMO's. A command holds the plan a maneuvering vehicle replays (so that a
simulator can convert a whole plan once) and the lane position of a vehicle on its lane (its
pose is computed only when asked for, once per position: SUMO moves a vehicle that cruises along
a straight lane by itself, and one that waits in the U-turn is placed at the same pose for many
steps).

The controller keeps one command per vehicle and sets it anew in every step (a vehicle that
waits or drives on along its lane gets only its move written), so that the per-step loop
allocates nothing per vehicle (a new object per vehicle and step would cost the paper run about
5% of its time): a command describes the step it was returned in; `copy()` keeps it.
"""

from __future__ import annotations

import math
from enum import Enum

import numpy as np

from .geometry import Pose2D
from .layout import LanePath


class CommandKind(Enum):
    ON_LANE = "on_lane"      # follows its lane's centre line (moved_m along it in this step)
    AT_POSE = "at_pose"      # off the lane: at sample k of its plan (a maneuver)
    PARKED = "parked"        # in its spot at the plan's last pose: it leaves the simulator's road


_ON_LANE = CommandKind.ON_LANE


class VehicleCommand:
    """One vehicle's command of one step (rear-axle poses, world frame)."""

    __slots__ = ("vehicle_id", "kind", "path", "s", "ahead_m", "moved_m", "poses", "k", "_pose_path", "_pose_s",
                 "_pose")

    def __init__(self, vehicle_id: str, kind: CommandKind, path: LanePath | None = None, s: float = 0.0,
                 ahead_m: float = 0.0, moved_m: float = 0.0, poses: np.ndarray | None = None, k: int = 0) -> None:
        self.vehicle_id = vehicle_id
        self.kind = kind
        self.path = path          # ON_LANE: the lane path
        self.s = s                # ON_LANE: arc length of the reference point
        self.ahead_m = ahead_m    # ON_LANE: rear axle relative to the reference point (m, < 0)
        self.moved_m = moved_m    # ON_LANE: how far it moved along the lane in this step
        self.poses = poses        # AT_POSE, PARKED: the plan's (M, 3) rear-axle poses
        self.k = k                # AT_POSE, PARKED: the plan's current sample
        # ON_LANE: the pose last asked for, at (_pose_path, _pose_s)
        self._pose_path: LanePath | None = None
        self._pose_s = math.nan
        self._pose: Pose2D | None = None

    def copy(self) -> "VehicleCommand":
        return VehicleCommand(self.vehicle_id, self.kind, self.path, self.s, self.ahead_m, self.moved_m,
                              self.poses, self.k)

    def __repr__(self) -> str:
        where = f"s={self.s:.3f}" if self.kind is CommandKind.ON_LANE else f"k={self.k}"
        return f"VehicleCommand({self.vehicle_id!r}, {self.kind.name}, {where})"

    def pose(self) -> Pose2D:
        """The rear-axle pose the vehicle has after the step."""
        if self.kind is _ON_LANE:
            path, s = self.path, self.s
            if s != self._pose_s or path is not self._pose_path:
                assert path is not None
                self._pose = Pose2D(*path.pose_ahead_scalar(s, self.ahead_m))
                self._pose_path, self._pose_s = path, s
            return self._pose
        assert self.poses is not None
        x, y, h = self.poses[self.k]
        return Pose2D(float(x), float(y), float(h))
