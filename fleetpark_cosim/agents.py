"""A vehicle in the lot: its legs, its plan, its command, and how it goes from one leg to the next.

An agent's life is a sequence of legs: an arriving vehicle drives along its lane (`LaneLeg`), replays
its maneuver (`ManeuverLeg`) and stands in its spot (`StandLeg`); a leaving one replays its exit
(`ExitLeg`), drives along its lane (`LaneLeg`) and is handed over past the outlet (`OutletLeg`). The
agent knows how to take on each leg's state (`next_leg`, and backwards `back_to`); the controller
(controller.py) decides when, gives maneuvers and exits their plans, and notes the events.

Pure data and numpy, below the controller and the deadlock resolutions: both read agents, and only
the controller changes them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .commands import CommandKind, VehicleCommand
from .config import ScenarioConfig
from .frames import Mode
from .geometry import Pose2D
from .grid import ManeuverFootprints, PathFootprints
from .layout import LaneId, LanePath, ParkPose, Spot

# Plain values of the hot loop (an Enum's .value is a descriptor call).
_QUEUING, _MANEUVERING, _PARKED = Mode.QUEUING, Mode.MANEUVERING, Mode.PARKED
_ON_LANE, _AT_POSE, _PARKED_CMD = CommandKind.ON_LANE, CommandKind.AT_POSE, CommandKind.PARKED


@dataclass(slots=True)
class ManeuverPlan:
    poses: np.ndarray            # (M, 3) world rear-axle poses, one per step
    footprints: ManeuverFootprints
    k: int = 0                   # current sample
    # the rows as Python floats, made poses only when asked for (a run without a run folder
    # or recording reads few of them)
    _rows: list[list[float]] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self._rows = np.asarray(self.poses, dtype=float).tolist()

    def pose(self) -> Pose2D:
        """The rear-axle pose of the current sample."""
        x, y, h = self._rows[self.k]
        return Pose2D(x, y, h)

    @property
    def finished(self) -> bool:
        return self.k >= len(self.poses) - 1


@dataclass(frozen=True)
class Replanned:
    """The answer of an online re-plan: playback poses and footprints, or why not."""

    poses: np.ndarray | None
    footprints: ManeuverFootprints | None
    reason: str = ""
    free_k: int = -1             # an exit's: the first sample at which the body is out of its spot

    @property
    def ok(self) -> bool:
        return self.poses is not None


@dataclass(frozen=True, slots=True)
class LaneLeg:
    """Drive along a lane path from s_from to s_to (eq. 1; arc lengths of the reference point)."""

    path: LanePath
    footprints: PathFootprints
    s_from: float
    s_to: float


@dataclass(frozen=True, slots=True)
class ManeuverLeg:
    """Replay a library maneuver into `spot` from its lane (the agent's pose choice, which a
    deadlock resolution may change)."""

    spot: Spot


@dataclass(frozen=True, slots=True)
class StandLeg:
    """Stand in `spot`: parked."""

    spot: Spot


@dataclass(frozen=True, slots=True)
class ExitLeg:
    """Replay the exit maneuver out of `spot` onto the lane (departures.py); the spot is free for
    allocation from sample `free_k` on, the first at which the body is out of the spot."""

    spot: Spot
    poses: np.ndarray
    footprints: ManeuverFootprints
    free_k: int


@dataclass(frozen=True, slots=True)
class OutletLeg:
    """Past the outlet: the vehicle leaves the lot (the simulator drives it on)."""


Leg = LaneLeg | ManeuverLeg | StandLeg | ExitLeg | OutletLeg


def parking_legs(lane_path: LanePath, footprints: PathFootprints, s0: float, s_start: float,
                 spot: Spot) -> tuple[Leg, ...]:
    """An arriving vehicle's life in the lot: along its lane to the maneuver start, the maneuver, parked."""
    return (LaneLeg(lane_path, footprints, s0, s_start), ManeuverLeg(spot), StandLeg(spot))


@dataclass(slots=True)
class Agent:
    """A vehicle in the lot (the set A(k) of the paper).

    Its life is a sequence of legs (`legs`, the current one `leg_index`); the fields below them
    hold the current leg's state for the per-step rules: on a lane leg its path, footprints, arc
    length s and the leg's end s_start; on a maneuver leg its plan.
    """

    vehicle_id: str
    index: int                   # arrival order (the priority, see `priority`)
    lane: LaneId
    pose_choice: ParkPose
    spot: Spot
    lane_path: LanePath
    path: PathFootprints
    s: float                     # arc length of the queuing reference point along the lane path
    s_start: float               # where the maneuver starts
    ref_offset: float            # rear axle -> queuing reference point, along the heading (m)
    mode: Mode = Mode.QUEUING
    plan: ManeuverPlan | None = None
    yielding: bool = False
    yield_rule: str = ""
    wait_steps: int = 0
    alternative_used: bool = False
    replanned: bool = False
    maneuver_start_s: float | None = None
    priority: float = 0.0        # lower goes first: the arrival index, unless a deadlock resolution raised it
    moved_m: float = 0.0         # how far it moved along its lane in the last step (0 while yielding)
    legs: tuple[Leg, ...] = ()
    leg_index: int = 0
    cmd: VehicleCommand | None = None  # its command, set anew every step (commands.py)
    leaving: bool = False        # on its way out of the lot (departures.py)
    free_k: int = -1             # leaving: the exit sample from which its spot is free
    exit_start_s: float | None = None  # leaving: when its exit maneuver first moved
    _pose_cache: tuple[float, Pose2D] | None = None
    # (B, D) of the queuing body at s = _cells_s: a vehicle that yields keeps its cells for many steps
    _cells_s: float = math.nan
    _cells: tuple[int, int] = (0, 0)

    def body_bits(self) -> int:
        if self.mode is _MANEUVERING:
            assert self.plan is not None
            return self.plan.footprints.body[self.plan.k]
        return self.path.body(self.path.index(self.s))

    def queue_cells(self, preview_m: float) -> tuple[int, int]:
        """(B, D) of a queuing vehicle: its body, and its body swept over the next preview_m of its
        lane, capped at the maneuver start (eq. 5)."""
        s = self.s
        if s == self._cells_s:
            return self._cells
        end = s + preview_m
        cells = self.path.body_and_reach(s, end if end < self.s_start else self.s_start)
        self._cells_s, self._cells = s, cells
        return cells

    def pose(self) -> Pose2D:
        """The rear-axle pose (world frame)."""
        if self.mode is _MANEUVERING or self.mode is _PARKED:
            assert self.plan is not None
            return self.plan.pose()
        if self._pose_cache is not None and self._pose_cache[0] == self.s:
            return self._pose_cache[1]
        pose = Pose2D(*self.lane_path.pose_ahead_scalar(self.s, -self.ref_offset))
        self._pose_cache = (self.s, pose)
        return pose

    def __post_init__(self) -> None:
        self.cmd = VehicleCommand(self.vehicle_id, _ON_LANE, self.lane_path, self.s, -self.ref_offset)

    # ------------------------------------------------------------------ its legs
    def next_leg(self) -> Leg:
        """Begin the next leg with the state the agent knows of it: a lane leg from its start, an exit
        leg at its first sample, a stand leg parked. A maneuver leg's plan is the controller's to give
        (`start_maneuver`); past the outlet nothing changes."""
        self.leg_index += 1
        leg = self.legs[self.leg_index]
        if isinstance(leg, LaneLeg):
            self.mode = _QUEUING
            self.lane_path, self.path, self.s, self.s_start = leg.path, leg.footprints, leg.s_from, leg.s_to
            self.plan = None
        elif isinstance(leg, ExitLeg):
            self.plan = ManeuverPlan(leg.poses, leg.footprints)
            self.mode = _MANEUVERING
        elif isinstance(leg, StandLeg):
            self.mode = _PARKED
        return leg

    def start_maneuver(self, plan: ManeuverPlan, t_s: float) -> None:
        """Its maneuver leg begins at t_s with `plan`."""
        self.plan = plan
        self.mode = _MANEUVERING
        self.maneuver_start_s = round(t_s, 9)

    def take_exit(self, replanned: Replanned) -> None:
        """A deadlock resolution re-planned its exit from where it stands: the rest of its exit leg is the
        new one, and its spot, unless freed already, is free from the new exit's first sample out of it."""
        assert replanned.poses is not None and replanned.footprints is not None
        leg = self.legs[self.leg_index]
        assert isinstance(leg, ExitLeg), leg
        new = ExitLeg(leg.spot, replanned.poses, replanned.footprints, replanned.free_k)
        self.legs = self.legs[:self.leg_index] + (new,) + self.legs[self.leg_index + 1:]
        self.plan = ManeuverPlan(new.poses, new.footprints)
        if self.free_k >= 0:
            self.free_k = new.free_k
        self.replanned = True

    def back_to(self, k: int, s: float) -> None:
        """Put it in a state it has been in (a central order's back-out, deadlock/central.py): maneuver
        sample k >= 0 (back on its exit leg if it is on the lane after it), or with k = -1 arc length s
        on its lane (back on the lane leg before its maneuver if it is maneuvering; its library
        maneuver starts anew when it reaches the maneuver start)."""
        if k >= 0:
            if self.leaving and self.mode is _QUEUING:
                self.back_to_exit_leg()
            assert self.plan is not None
            self.plan.k = k
            return
        if self.mode is _MANEUVERING:
            self.back_to_lane_leg()
        self.s = s
        self.moved_m = 0.0

    def back_to_lane_leg(self) -> None:
        """Backed out of its maneuver onto its lane: on the lane leg before the maneuver again, at its end."""
        self.leg_index -= 1
        leg = self.legs[self.leg_index]
        assert isinstance(leg, LaneLeg), leg
        self.mode = _QUEUING
        self.lane_path, self.path, self.s, self.s_start = leg.path, leg.footprints, leg.s_to, leg.s_to
        self.plan = None

    def back_to_exit_leg(self) -> None:
        """Leaving, backed from its lane into its exit maneuver: on its exit leg again (at the sample
        `back_to` sets)."""
        self.leg_index -= 1
        leg = self.legs[self.leg_index]
        assert isinstance(leg, ExitLeg), leg
        self.mode = _MANEUVERING
        self.s = self.s_start = self.legs[self.leg_index + 1].s_from
        self.plan = ManeuverPlan(leg.poses, leg.footprints)


def leaving_agent(vehicle_id: str, order: int, lane: LaneId, pose: ParkPose, spot: Spot, legs: tuple[Leg, ...],
                  ref_offset: float, priority: float) -> Agent:
    """The active vehicle of a departure request: on the legs stand, exit, lane, outlet
    (departures.leaving_legs), standing at its exit's first sample."""
    exit_leg, lane_leg = legs[1], legs[2]
    assert isinstance(exit_leg, ExitLeg) and isinstance(lane_leg, LaneLeg), legs
    a = Agent(vehicle_id, order, lane, pose, spot, lane_leg.path, lane_leg.footprints, lane_leg.s_from,
              lane_leg.s_from, ref_offset, legs=legs, leaving=True, free_k=exit_leg.free_k)
    a.next_leg()
    a.priority = priority
    return a


def commands_of(agents: list[Agent]) -> list[VehicleCommand]:
    """Each vehicle's command for the step just done, set whole in its own command object (the
    steps that resolve a deadlock or run the central order, where any vehicle's plan may change)."""
    for a in agents:
        set_command(a)
    return [a.cmd for a in agents]


def set_command(a: Agent) -> None:
    """A vehicle's whole command from its state after the step."""
    c = a.cmd
    if a.mode is _QUEUING:
        c.kind, c.path, c.s, c.moved_m = _ON_LANE, a.lane_path, a.s, a.moved_m
    else:
        plan = a.plan
        c.kind = _AT_POSE if a.mode is _MANEUVERING else _PARKED_CMD
        c.poses, c.k = plan.poses, plan.k


def queue_reference_offset(cfg: ScenarioConfig) -> float:
    """Distance from the rear axle forward to the point that follows the lane centre line (rules.queue_reference)."""
    return cfg.vehicle.shape.center_offset_m if cfg.rules.queue_reference == "body_center" else 0.0
