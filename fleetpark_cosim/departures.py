"""Leaving the lot: exit maneuvers placed at spots (and re-planned), the leaving vehicle's legs, and when it asks.

A parked vehicle asks to leave at its departure time (its arrival's parked time plus its stay, or a
vehicle parked at the start at its drawn time). It becomes an active vehicle again with the legs

    exit maneuver (ExitLeg)  ->  its lane to past the outlet (LaneLeg)  ->  handed over (OutletLeg)

and follows the same grid rules as every other vehicle: standing in its spot at the exit's first
sample, it is a maneuvering vehicle whose remaining maneuver B_M must be clear of every body (6a)
and of earlier reservations (6b) before it moves; on its lane it queues (5a, 5b). Its spot is free
for allocation from the first exit sample at which its exact body is out of the spot's rectangle.
It is handed to SUMO on the exit road once its rear is past the outlet. The controller builds the
leaving vehicle from these legs (`Controller.request_departure`).
"""

from __future__ import annotations

import heapq
from dataclasses import dataclass, field

import numpy as np

from .agents import ExitLeg, LaneLeg, Leg, OutletLeg, Replanned, StandLeg, queue_reference_offset
from .config import ConfigError, ScenarioConfig
from .geometry import Pose2D, any_polygons_overlap, body_corners
from .grid import Grid, ManeuverFootprints, PathFootprints
from .layout import LaneId, Lot, ParkPose, Spot
from .maneuvers import ManeuverCase, ManeuverLibrary, place_maneuver
from .playback import playback_poses

# Priorities of leaving vehicles: below (leaving first) or above (arriving first) every arrival index.
PRIORITY_OFFSET = 1e9
HANDOVER_MARGIN_M = 0.5  # the rear this far past the outlet before the vehicle is handed over


def handover_s(cfg: ScenarioConfig, lot: Lot, lane: LaneId) -> float:
    """Arc length of the queuing reference point at which a leaving vehicle's rear is past the outlet."""
    return lot.lane(lane).length + queue_reference_offset(cfg) + cfg.vehicle.shape.rear_m + HANDOVER_MARGIN_M


def leaving_tail_m(cfg: ScenarioConfig) -> float:
    """How far past the outlet the lane footprint tables must reach for leaving vehicles."""
    return queue_reference_offset(cfg) + cfg.vehicle.shape.rear_m + HANDOVER_MARGIN_M + 1.0


def exit_lane(cfg: ScenarioConfig, spot: Spot, arrived_on: LaneId | None) -> LaneId:
    """The lane a vehicle leaves on (departures.exit_lane): the one next to its row, or its arrival lane."""
    if cfg.departures.exit_lane == "arrival" and arrived_on is not None:
        return arrived_on
    return LaneId.LEFT if spot.Y == 0 else LaneId.RIGHT


def exit_end_s(cfg: ScenarioConfig, lot: Lot, spot: Spot, lane: LaneId) -> float:
    """Arc length of the queuing reference point where the exit maneuver ends on the lane."""
    aisle = lot.aisle(spot.section)
    rear_x = spot.x_center + aisle.direction * cfg.departures.exit_offset_m
    return lot.lane(lane).s_of_x_in_aisle(aisle, rear_x) + queue_reference_offset(cfg)


def check_exitable_spots(cfg: ScenarioConfig, lot: Lot) -> None:
    """Every spot a vehicle may leave must have its exit end on the straight part of its aisle (or past
    the outlet, where the exit road runs straight on): an exit that would end in a U-turn is not on
    the lane there. Such spots must be listed in lot.always_occupied (as the paper does with the spots
    whose parking maneuver would start in the turn)."""
    last = lot.aisles[-1].section
    ref = queue_reference_offset(cfg)
    bad = []
    for spot in lot.spots:
        if spot.spot_id in lot.always_occupied or spot.section == last:
            continue
        for lane in LaneId:
            _, s1 = lot.lane(lane).aisle_span(spot.section)
            if exit_end_s(cfg, lot, spot, lane) - ref > s1 + 1e-9:
                bad.append(f"{{ section = \"{spot.section}\", X = {spot.X}, Y = {spot.Y} }}")
                break
    if bad:
        raise ConfigError(f"lot.always_occupied: {len(bad)} spots cannot be left (their exit maneuvers would end "
                          f"in a U-turn, departures.exit_offset_m = {cfg.departures.exit_offset_m:g} m); list them "
                          f"there: {', '.join(bad)}")


@dataclass
class ExitManeuvers:
    """Exit maneuvers of the library placed at spots, with their footprints and the sample that frees the
    spot; and online re-plans of an exit for deadlock resolution."""

    cfg: ScenarioConfig
    lot: Lot
    grid: Grid
    library: ManeuverLibrary
    _cache: dict[tuple[int, LaneId, ParkPose], tuple[np.ndarray, ManeuverFootprints, int]] = \
        field(default_factory=dict)

    def placed(self, spot: Spot, lane: LaneId, pose: ParkPose) -> tuple[np.ndarray, ManeuverFootprints, int]:
        key = (spot.spot_id, lane, pose)
        hit = self._cache.get(key)
        if hit is None:
            m = self.library.get(ManeuverCase(lane=lane, row=spot.row_side(lane), pose=pose))
            world = place_maneuver(m, self.lot, spot)
            poses = playback_poses(world, np.asarray(m.t_s), self.cfg.timing.playback, self.cfg.timing.dt_s)
            hit = self._cache[key] = (poses, ManeuverFootprints(self.grid, poses, self.cfg.vehicle.shape),
                                      first_sample_out_of(poses, spot, self.cfg))
        return hit


    def replan(self, start: Pose2D, spot: Spot, lane: LaneId, obstacles: list[np.ndarray]) -> Replanned:
        """A new exit out of `spot` from `start` to the exit's end on `lane` (the library exits'), avoiding
        `obstacles` (world polygons); its spot is free from the sample on which its body stays out of it."""
        from .maneuvers.replanning import replan_exit  # CasADi: only when a re-plan runs

        result = replan_exit(self.cfg, self.lot, start, spot, lane, obstacles, self.cfg.maneuvers.replan_max_iter)
        if not result.ok or result.poses is None or result.t_s is None:
            return Replanned(None, None, result.reason)
        poses = playback_poses(result.poses, result.t_s, self.cfg.timing.playback, self.cfg.timing.dt_s)
        return Replanned(poses, ManeuverFootprints(self.grid, poses, self.cfg.vehicle.shape),
                         free_k=first_sample_out_for_good(poses, spot, self.cfg))


def first_sample_out_of(poses: np.ndarray, spot: Spot, cfg: ScenarioConfig) -> int:
    """The first sample at which the exact body no longer overlaps the spot's rectangle."""
    rect = spot.rect.corners()[None]
    bodies = body_corners(poses[:, 0], poses[:, 1], poses[:, 2], cfg.vehicle.shape)
    for k in range(len(poses)):
        if not any_polygons_overlap(bodies[k:k + 1], rect):
            return k
    return len(poses) - 1


def first_sample_out_for_good(poses: np.ndarray, spot: Spot, cfg: ScenarioConfig) -> int:
    """The first sample from which the exact body no longer overlaps the spot's rectangle (a re-planned exit
    may turn back towards its spot after leaving it)."""
    rect = spot.rect.corners()[None]
    bodies = body_corners(poses[:, 0], poses[:, 1], poses[:, 2], cfg.vehicle.shape)
    for k in range(len(poses) - 1, -1, -1):
        if any_polygons_overlap(bodies[k:k + 1], rect):
            return min(k + 1, len(poses) - 1)
    return 0


def leaving_legs(cfg: ScenarioConfig, lot: Lot, exits: ExitManeuvers, paths: dict[LaneId, PathFootprints],
                 spot: Spot, pose: ParkPose, arrived_on: LaneId | None) -> tuple[LaneId, tuple[Leg, ...]]:
    """The lane a vehicle parked in `spot` in `pose` leaves on, and its legs: standing in its spot, its
    exit, its lane from the exit's end to past the outlet, handed over. `arrived_on`: the lane it came in
    on (None: parked at the start)."""
    lane = exit_lane(cfg, spot, arrived_on)
    poses, fps, free_k = exits.placed(spot, lane, pose)
    s_exit = exit_end_s(cfg, lot, spot, lane)
    s_out = max(handover_s(cfg, lot, lane), s_exit)
    legs = (StandLeg(spot), ExitLeg(spot, poses, fps, free_k), LaneLeg(lot.lane(lane), paths[lane], s_exit, s_out),
            OutletLeg())
    return lane, legs


def leaving_priority(cfg: ScenarioConfig, order: int) -> float:
    """The priority of the `order`-th departure request: before every arrival, or after (departures.priority)."""
    return order + (-PRIORITY_OFFSET if cfg.departures.priority == "leaving" else PRIORITY_OFFSET)


@dataclass(order=True)
class Request:
    t_s: float
    order: int
    vehicle_id: str = field(compare=False)


class DepartureSchedule:
    """Departure requests by time: each parked vehicle with a stay is scheduled when it parks (or at the
    start), and asked to leave at its time. Requests at or after `until_s` are never made."""

    def __init__(self, until_s: float) -> None:
        self.until_s = until_s
        self._heap: list[Request] = []
        self._n = 0
        self.requested = 0
        self.left = 0

    def schedule(self, vehicle_id: str, t_s: float) -> None:
        if t_s < self.until_s - 1e-9:
            heapq.heappush(self._heap, Request(t_s, self._n, vehicle_id))
            self._n += 1

    def due(self, t_s: float) -> list[str]:
        out = []
        while self._heap and self._heap[0].t_s <= t_s + 1e-9:
            out.append(heapq.heappop(self._heap).vehicle_id)
        self.requested += len(out)
        return out

    @property
    def open(self) -> bool:
        """Requests still to come, or vehicles that asked and have not left."""
        return bool(self._heap) or self.requested > self.left
