"""Maneuver cases and the maneuver frame: where a maneuver starts, where it ends, which side its row is.

Maneuver frame (docs/maneuvers.md): origin at the target spot's centre projected onto the aisle
centre line, x along the aisle's driving direction, y to its left; metres and radians. The inner
lane is at y = +lane_width/2, the outer lane at -lane_width/2; the row next to the inner lane
(Y = 0) spans y in [lane_width, lane_width + depth], the other row the mirror image.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..config import ScenarioConfig
from ..geometry import Pose2D, VehicleShape
from ..layout import LaneId, ParkPose, RowSide


class ManeuverError(ValueError):
    """A maneuver geometry or setting that cannot work; the message names the bad value."""


@dataclass(frozen=True, order=True)
class ManeuverCase:
    """One of the 8 final-leg maneuvers: start lane, target row seen from it, final pose."""

    lane: LaneId
    row: RowSide
    pose: ParkPose

    @property
    def name(self) -> str:
        """A file-name-safe id, e.g. "inner_own_forward"."""
        return f"{self.lane.value}_{self.row.value}_{self.pose.value}"

    @classmethod
    def from_name(cls, name: str) -> "ManeuverCase":
        try:
            lane, row, pose = name.split("_")
            return cls(LaneId(lane), RowSide(row), ParkPose(pose))
        except ValueError:
            raise ManeuverError(f"not a maneuver case name: {name!r}") from None

    @property
    def row_sign(self) -> int:
        """+1 if the target row is left of the driving direction (y > 0), -1 if right."""
        lane_sign = 1 if self.lane is LaneId.LEFT else -1
        return lane_sign if self.row is RowSide.OWN else -lane_sign


ALL_CASES: tuple[ManeuverCase, ...] = tuple(
    ManeuverCase(lane, row, pose) for lane in LaneId for row in RowSide for pose in ParkPose)


def row_sign_of_spot_y(Y: int) -> int:
    """Side of a spot row in its aisle's frame: Y = 0 (next to the inner lane) is on the left."""
    return 1 if Y == 0 else -1


@dataclass(frozen=True)
class FrameGeometry:
    """The lot and vehicle dimensions a maneuver depends on, in the maneuver frame (metres)."""

    lane_width: float
    spot_width: float
    spot_depth: float
    shape: VehicleShape
    wheelbase: float
    start_offset: float
    forward_inset: float
    corridor_half_length: float
    safety_distance: float

    @classmethod
    def from_config(cls, cfg: ScenarioConfig) -> "FrameGeometry":
        lot, veh, man = cfg.lot, cfg.vehicle, cfg.maneuvers
        geo = cls(lot.lane_width_m, lot.spot_width_m, lot.spot_depth_m, veh.shape, veh.wheelbase_m,
                  man.start_offset_m, man.forward_inset_m, man.corridor_half_length_m,
                  man.safety_distance_m)
        geo.validate()
        return geo

    def validate(self) -> None:
        """Reject geometries in which no maneuver can exist, naming the value."""
        s = self.shape
        if 2 * s.half_width_m >= self.spot_width:
            raise ManeuverError(f"lot.spot_width_m: {self.spot_width} m spot is not wider than the "
                                f"{2 * s.half_width_m} m vehicle; no parking maneuver exists")
        if 2 * (s.half_width_m + self.safety_distance) > self.spot_width:
            raise ManeuverError(f"lot.spot_width_m: {self.spot_width} m spot leaves less than the safety "
                                f"distance {self.safety_distance} m beside the {2 * s.half_width_m} m vehicle")
        if self.safety_distance < 0:
            raise ManeuverError(f"maneuvers.safety_distance_m: must be >= 0, got {self.safety_distance}")
        if s.length_m > self.spot_depth:
            raise ManeuverError(f"lot.spot_depth_m: {self.spot_depth} m spot is shorter than the "
                                f"{s.length_m} m vehicle; no parking maneuver exists")
        if not s.rear_m - 1e-9 <= self.forward_inset <= self.spot_depth - s.front_m + 1e-9:
            raise ManeuverError(f"maneuvers.forward_inset_m: {self.forward_inset} m puts the parked "
                                f"body beyond the {self.spot_depth} m spot")
        if 2 * s.half_width_m >= self.lane_width:
            raise ManeuverError(f"lot.lane_width_m: {self.lane_width} m lane is not wider than the vehicle")
        if self.corridor_half_length < self.start_offset + s.rear_m:
            raise ManeuverError(f"maneuvers.corridor_half_length_m: {self.corridor_half_length} m does not "
                                f"contain the start pose ({self.start_offset + s.rear_m} m behind the spot)")

    def lane_y(self, lane: LaneId) -> float:
        return self.lane_width / 2.0 if lane is LaneId.LEFT else -self.lane_width / 2.0

    def start_pose(self, case: ManeuverCase) -> Pose2D:
        """On the lane centre line, start_offset before the spot centre, heading along the lane."""
        return Pose2D(-self.start_offset, self.lane_y(case.lane), 0.0)

    def end_pose(self, row_sign: int, pose: ParkPose) -> Pose2D:
        """Parked pose in a row on side row_sign (+1 left, -1 right), laterally centred."""
        opening = self.lane_width
        back = self.lane_width + self.spot_depth
        if pose is ParkPose.FORWARD:
            # rear axle forward_inset inside the opening, nose towards the back line
            return Pose2D(0.0, row_sign * (opening + self.forward_inset), row_sign * math.pi / 2)
        # reverse: rear of the body on the back line, nose towards the aisle
        return Pose2D(0.0, row_sign * (back - self.shape.rear_m), -row_sign * math.pi / 2)

    def end_pose_of_case(self, case: ManeuverCase) -> Pose2D:
        return self.end_pose(case.row_sign, case.pose)
