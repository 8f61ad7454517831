"""The fleet controller: modes, the grid yield rules in Algorithm 2's order, deadlock handling.

Pure Python and numpy: vehicles' states and the lot in, poses out. Nothing here knows SUMO,
files or Rerun, so the controller can be stepped alone with eq. (1) (see tests) or coupled
to another simulator.

One step (paper Algorithm 2, per 0.1 s):
1. every active vehicle occupies its body B on the grid;
2. in priority order (arrival order), each maneuvering vehicle checks eqs. (6a, 6b); if clear
   it reserves its remaining maneuver B_M;
3. each queuing vehicle checks eqs. (5a, 5b); a clear vehicle proceeds (v = v_ref or the
   next maneuver sample), the others yield (v = 0);
4. if every active vehicle yields, the deadlock is resolved (docs/model.md, "Deadlocks": a
   queuing vehicle held only by the grid's rounding proceeds; else the earliest maneuvering
   vehicle's alternative maneuver, then an online re-plan, then the central order of
   deadlock/central.py) or the run ends stalled;
5. vehicles at the end of their maneuver are parked and leave the active set.

Footprints are Python ints used as bitsets over the grid's cells, so every rule is a few
AND/OR operations per vehicle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from .allocation import AssignmentRequest, LotState, SpotPolicy
from .commands import CommandKind, VehicleCommand
from .config import ScenarioConfig
from .deadlock import CentralOrder, plan_order, step_order
from .frames import Event, EventKind, Mode, Rule
from .geometry import Pose2D, VehicleShape, any_polygons_overlap, body_corners
from .grid import Grid, ManeuverFootprints, PathFootprints, union_except
from .layout import LaneId, LanePath, Lot, ParkPose, Spot, point_ahead

OTHER_POSE = {ParkPose.FORWARD: ParkPose.REVERSE, ParkPose.REVERSE: ParkPose.FORWARD}
# Plain values of the hot loop (an Enum's .value is a descriptor call).
_QUEUING, _MANEUVERING, _PARKED = Mode.QUEUING, Mode.MANEUVERING, Mode.PARKED
_ON_LANE, _AT_POSE, _PARKED_CMD = CommandKind.ON_LANE, CommandKind.AT_POSE, CommandKind.PARKED
_QUEUE_BODY, _QUEUE_MANEUVER = Rule.QUEUE_BODY.value, Rule.QUEUE_MANEUVER.value
_MANEUVER_BODY, _MANEUVER_MANEUVER = Rule.MANEUVER_BODY.value, Rule.MANEUVER_MANEUVER.value
RESOLUTIONS = ("proceed", "alternative", "replan", "central")  # the values deadlock.resolve may list
PROCEED_CHECK_DS_M = 0.1   # sampling of the exact swept-body check of the "proceed" resolution


class ManeuverSource(Protocol):
    """Where the controller gets maneuvers: placed library maneuvers and online re-plans."""

    def placed(self, spot: Spot, lane: LaneId, pose: ParkPose) -> tuple[np.ndarray, ManeuverFootprints]:
        """Playback poses (M, 3), world rear axle, and their footprints for a library maneuver."""

    def replan(self, start: Pose2D, spot: Spot, pose: ParkPose, obstacles: list[np.ndarray]) -> "Replanned":
        """A new maneuver from `start` avoiding `obstacles` (world polygons), or the reason there is none."""


@dataclass(frozen=True)
class Replanned:
    """The answer of an online re-plan: playback poses and footprints, or why not."""

    poses: np.ndarray | None
    footprints: ManeuverFootprints | None
    reason: str = ""

    @property
    def ok(self) -> bool:
        return self.poses is not None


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


@dataclass(slots=True)
class StepOutcome:
    """What one controller step did."""

    events: list[Event] = field(default_factory=list)
    parked: list[Agent] = field(default_factory=list)
    left: list[Agent] = field(default_factory=list)   # vehicles that passed the outlet in this step
    # one per vehicle in the lot: those still active in priority order, then those that parked
    commands: list[VehicleCommand] = field(default_factory=list)
    deadlock: bool = False
    stalled: bool = False        # an unresolved deadlock: the run cannot progress
    reach_bits: int = 0          # union of D / D_M of the vehicles checked this step (for the recorder)
    reserved_bits: int = 0       # union of reserved B_M
    body_bits: int = 0


class Controller:
    """Owns A(k) and applies allocation, the yield rules and deadlock resolution."""

    def __init__(self, cfg: ScenarioConfig, lot: Lot, grid: Grid, paths: dict[LaneId, PathFootprints],
                 maneuvers: ManeuverSource, policy: SpotPolicy, lot_state: LotState) -> None:
        self.cfg = cfg
        self.lot = lot
        self.grid = grid
        self.paths = paths
        self.maneuvers = maneuvers
        self.policy = policy
        self.lot_state = lot_state
        self.agents: list[Agent] = []          # active vehicles, in priority order
        self.ref_offset = queue_reference_offset(cfg)
        self.step_m = cfg.timing.v_ref_mps * cfg.timing.dt_s
        self.preview_m = cfg.grid.preview_steps * self.step_m
        self._reserve_all = cfg.rules.reserve_maneuvers == "all"
        self.deadlocks = 0
        self.deadlocks_unresolved = 0
        # Deadlocks by the resolution that got them moving: the last one applied before a step
        # in which some vehicle could go (deadlock.resolve names).
        self.deadlocks_resolved_by = {how: 0 for how in RESOLUTIONS}
        self._last_resolution = ""
        self._replans: dict[tuple, Replanned] = {}    # re-plans of this run by their inputs
        self._resolutions: list[tuple[str, Agent]] = []  # of the current deadlock, in the order tried
        self._tried = 0
        self._stalled_steps = 0
        self._order: CentralOrder | None = None  # a running "central" resolution (deadlock/central.py)
        # cells of bodies the controller does not move but its vehicles must keep clear of: vehicles
        # SUMO drives on the exit road past the outlet, inside a wider network (scenario/cosim.py); 0 alone
        self.outside_bits = 0

    # ------------------------------------------------------------------ admission
    def admit(self, vehicle_id: str, index: int, lane: LaneId, pose: ParkPose, s0: float,
              t_s: float) -> tuple[Agent, Event]:
        """Allocation mode: a vehicle at the takeover line gets its spot and path (paper Sec. IV-A, IV-B)."""
        spot = self.policy.assign(AssignmentRequest(vehicle_id, index, lane), self.lot_state)
        self.lot_state.assign(vehicle_id, spot)
        path = self.paths[lane]
        s_start = maneuver_start_s(self.lot, lane, spot, self.cfg.maneuvers.start_offset_m, self.ref_offset)
        if s0 > s_start + 1e-6:
            raise ValueError(f"vehicle {vehicle_id} taken over at s={s0:.2f} m, past its maneuver start "
                             f"s={s_start:.2f} m (spot {spot.spot_id}); raise lot.takeover_before_gate_m")
        lane_path = self.lot.lane(lane)
        agent = Agent(vehicle_id, index, lane, pose, spot, lane_path, path, s0, s_start, self.ref_offset,
                      legs=parking_legs(lane_path, path, s0, s_start, spot))
        agent.priority = float(index)
        self.agents.append(agent)
        self.agents.sort(key=_by_priority)
        event = Event(t_s, vehicle_id, EventKind.ASSIGNED,
                      f"spot={spot.spot_id} section={spot.section} X={spot.X} Y={spot.Y} "
                      f"lane={self.lot.lane_name(lane)} pose={pose.value}")
        return agent, event

    # ------------------------------------------------------------------ one step
    def step(self, t_s: float) -> StepOutcome:
        out = StepOutcome()
        agents = self.agents
        n = len(agents)
        if n == 0:
            return out
        if self._order is not None:  # the last-resort resolution moves one vehicle, the others frozen
            if not step_order(self, self._order, t_s, out):
                self._order = None
                self._end_deadlock()
            out.commands = commands_of(agents) + commands_of(out.parked)
            return out
        preview_m = self.preview_m
        bodies = [0] * n
        queue_reach = [0] * n
        for i, a in enumerate(agents):
            if a.mode is _QUEUING:
                bodies[i], queue_reach[i] = a.queue_cells(preview_m)
            else:
                plan = a.plan
                bodies[i] = plan.footprints.body[plan.k]
        others = union_except(bodies)
        outside = self.outside_bits
        if outside:
            others = [o | outside for o in others]
        out.body_bits = others[0] | bodies[0]

        # Algorithm 2's second and third loops in one pass over the priority order: a maneuvering
        # vehicle that is clear of every other body (6a) and of earlier reservations (6b) reserves its
        # B_M; a queuing vehicle checks its D against the bodies (5a) and against what the earlier
        # vehicles reserved (5b), which at its index is exactly `reserved` (later ones never count).
        # Yield events are noted as each vehicle's answer is known.
        go = [False] * n
        rule: list[str] = [""] * n
        reserved = 0
        reach = 0
        reserve_all = self._reserve_all
        for i, a in enumerate(agents):
            mode = a.mode
            if mode is _QUEUING:
                d = queue_reach[i]
                reach |= d
                if d & others[i]:
                    why = _QUEUE_BODY
                elif d & reserved:
                    why = _QUEUE_MANEUVER
                else:
                    why = ""
            elif mode is _MANEUVERING:
                plan = a.plan
                assert plan is not None
                dm = plan.footprints.remaining[plan.k]
                reach |= dm
                if dm & others[i]:
                    why = _MANEUVER_BODY
                elif dm & reserved:
                    why = _MANEUVER_MANEUVER
                else:
                    why = ""
                if not why or reserve_all:
                    reserved |= dm
            else:
                continue
            if not why:
                go[i] = True
                if a.yielding:  # goes again
                    self._note_yield(a, True, "", bodies, i, t_s, out)
            else:
                rule[i] = why
                if not a.yielding or a.yield_rule != why:  # starts yielding, or for another reason
                    self._note_yield(a, False, why, bodies, i, t_s, out)
        out.reach_bits = reach
        out.reserved_bits = reserved

        if not any(go) and outside:  # every vehicle waits for SUMO's past the outlet: not a deadlock
            for a in agents:
                a.wait_steps += 1
                a.moved_m = a.cmd.moved_m = 0.0
            out.commands = [a.cmd for a in agents]
            return out
        if not any(go):
            out.deadlock = True
            self._resolve_deadlock(t_s, out, dict(zip((a.vehicle_id for a in agents), rule)))
            out.commands = commands_of(agents)
            return out
        if self._resolutions or self._last_resolution or self._tried or self._stalled_steps:
            self._end_deadlock()

        # Each vehicle waits or moves, and its command is set in the same pass: its kind and lane or
        # plan change only with its leg or plan, so one that waits, or drives on along its lane leg,
        # gets only its move; one that went through `_advance` gets its whole command.
        step_m = self.step_m
        commands = []
        for i, a in enumerate(agents):
            c = a.cmd
            if not go[i]:
                a.wait_steps += 1
                a.moved_m = c.moved_m = 0.0
            elif a.mode is _QUEUING and a.s + step_m < a.s_start - 1e-9:
                before = a.s  # eq. (1), short of the maneuver start: _advance without its checks
                a.s = c.s = before + step_m
                a.moved_m = c.moved_m = a.s - before
            else:
                self._advance(a, t_s, out)
                _set_command(a)
                if a.mode is _PARKED or (out.left and out.left[-1] is a):
                    continue  # parked: its command goes after those still active; left: SUMO's again
            commands.append(c)
        for a in out.left:
            agents.remove(a)
        if out.parked:
            for a in out.parked:
                agents.remove(a)
            commands += [a.cmd for a in out.parked]
        out.commands = commands
        return out

    def _reach(self, a: Agent) -> int:
        """D(s): the body swept over the next dK steps of the queuing path, capped at the maneuver start."""
        return a.queue_cells(self.preview_m)[1]

    def _advance(self, a: Agent, t_s: float, out: StepOutcome) -> None:
        """Proceed one step: eq. (1) along the lane, or the next maneuver sample."""
        t_next = t_s + self.cfg.timing.dt_s
        if a.mode is _QUEUING:
            before = a.s
            a.s = min(a.s + self.step_m, a.s_start)
            a.moved_m = a.s - before
            if a.s >= a.s_start - 1e-9:
                self._next_leg(a, t_next, out)
            return
        assert a.plan is not None
        a.plan.k += 1
        if a.leaving:
            self._exit_progress(a, t_s, out)
        if a.plan.finished:
            self._next_leg(a, t_next, out)

    def _exit_progress(self, a: Agent, t_s: float, out: StepOutcome) -> None:
        """A leaving vehicle's exit moved: note its start, and free its spot once its body is out."""
        assert a.plan is not None
        if a.exit_start_s is None:
            a.exit_start_s = round(t_s, 9)
            out.events.append(Event(a.exit_start_s, a.vehicle_id, EventKind.EXIT_START,
                                    f"pose={a.pose_choice.value} samples={len(a.plan.poses)}"))
        if a.free_k >= 0 and a.plan.k >= a.free_k:
            a.free_k = -1
            self.lot_state.release(a.spot)
            out.events.append(Event(round(t_s + self.cfg.timing.dt_s, 9), a.vehicle_id, EventKind.SPOT_FREED,
                                    f"spot={a.spot.spot_id}"))

    def request_departure(self, agent: Agent, t_s: float) -> Event:
        """A parked vehicle asks to leave: it enters the active set on its exit leg, which starts (by the
        rules of eqs. 6a, 6b) once its remaining exit maneuver is clear (departures.leaving_agent)."""
        _set_command(agent)  # active again: its command from its exit leg
        self.agents.append(agent)
        self.agents.sort(key=_by_priority)
        return Event(t_s, agent.vehicle_id, EventKind.DEPARTURE_REQUESTED,
                     f"spot={agent.spot.spot_id} lane={self.lot.lane_name(agent.lane)} pose={agent.pose_choice.value}")

    def back_to_lane_leg(self, a: Agent) -> None:
        """A maneuvering vehicle that backed out of its maneuver onto its lane (deadlock/central.py)
        is on the lane leg before the maneuver again, at its end."""
        a.leg_index -= 1
        leg = a.legs[a.leg_index]
        assert isinstance(leg, LaneLeg), leg
        a.mode = Mode.QUEUING
        a.lane_path, a.path, a.s, a.s_start = leg.path, leg.footprints, leg.s_to, leg.s_to
        a.plan = None

    def back_to_exit_leg(self, a: Agent) -> None:
        """A leaving vehicle that backed from its lane into its exit maneuver (deadlock/central.py) is on
        its exit leg again (at the sample the caller sets)."""
        a.leg_index -= 1
        leg = a.legs[a.leg_index]
        assert isinstance(leg, ExitLeg), leg
        a.mode = Mode.MANEUVERING
        a.s = a.s_start = a.legs[a.leg_index + 1].s_from
        a.plan = ManeuverPlan(leg.poses, leg.footprints)

    def _next_leg(self, a: Agent, t_s: float, out: StepOutcome) -> None:
        """The current leg is done at t_s: begin the next one."""
        a.leg_index += 1
        leg = a.legs[a.leg_index]
        if isinstance(leg, LaneLeg):
            a.mode = Mode.QUEUING
            a.lane_path, a.path, a.s, a.s_start = leg.path, leg.footprints, leg.s_from, leg.s_to
            a.plan = None
        elif isinstance(leg, ManeuverLeg):
            self._start_maneuver(a, t_s, out)
        elif isinstance(leg, ExitLeg):
            a.plan = ManeuverPlan(leg.poses, leg.footprints)
            a.mode = Mode.MANEUVERING
        elif isinstance(leg, OutletLeg):
            out.left.append(a)
            out.events.append(Event(round(t_s, 9), a.vehicle_id, EventKind.LEFT, ""))
        else:
            a.mode = Mode.PARKED
            out.parked.append(a)
            out.events.append(Event(round(t_s, 9), a.vehicle_id, EventKind.PARKED, f"spot={leg.spot.spot_id}"))

    def _start_maneuver(self, a: Agent, t_s: float, out: StepOutcome) -> None:
        poses, fps = self.maneuvers.placed(a.spot, a.lane, a.pose_choice)
        a.plan = ManeuverPlan(poses, fps)
        a.mode = Mode.MANEUVERING
        a.maneuver_start_s = round(t_s, 9)
        out.events.append(Event(round(t_s, 9), a.vehicle_id, EventKind.MANEUVER_START,
                                f"pose={a.pose_choice.value} samples={len(poses)}"))

    def _note_yield(self, a: Agent, go: bool, rule: str, bodies: list[int], i: int, t_s: float,
                    out: StepOutcome) -> None:
        """Events only when a vehicle starts yielding, changes its reason, or goes again."""
        if go:
            if a.yielding:
                out.events.append(Event(t_s, a.vehicle_id, EventKind.GO))
            a.yielding, a.yield_rule = False, ""
            return
        if a.yielding and a.yield_rule == rule:
            return
        a.yielding, a.yield_rule = True, rule
        other = self._blocker(a, rule, bodies, i)
        out.events.append(Event(t_s, a.vehicle_id, EventKind.YIELD, "", other, rule))

    def _blocker(self, a: Agent, rule: str, bodies: list[int], i: int) -> str:
        """The vehicle a yield is owed to (first in priority order), for the event log."""
        mine = a.plan.footprints.remaining[a.plan.k] if a.mode is _MANEUVERING and a.plan else self._reach(a)
        against_bodies = rule == _QUEUE_BODY or rule == _MANEUVER_BODY
        for j, b in enumerate(self.agents):
            if j == i:
                continue
            if against_bodies:
                if mine & bodies[j]:
                    return b.vehicle_id
            elif j < i and b.mode is _MANEUVERING and b.plan is not None:
                if mine & b.plan.footprints.remaining[b.plan.k]:
                    return b.vehicle_id
        return ""

    # ------------------------------------------------------------------ deadlocks
    def _resolve_deadlock(self, t_s: float, out: StepOutcome, rules: dict[str, str]) -> None:
        """Every active vehicle yields: apply the next resolution of this deadlock, one per step.

        The configured resolutions (deadlock.resolve) are tried in their order, each over the vehicles
        it applies to in priority order (earliest arrival first).
        """
        if not self._resolutions:
            if self._stalled_steps == 0:
                self.deadlocks += 1
                out.events.append(Event(t_s, "", EventKind.DEADLOCK, f"stuck={self._stuck_ids()}"))
                # In the configured order of resolutions, each over the vehicles in priority order.
                self._resolutions = [(how, a) for how in self.cfg.deadlock.resolve for a in self.agents
                                     if (how == "proceed") == (a.mode is Mode.QUEUING) and how != "central"
                                     or how == "central" and a is self.agents[0]]  # once, for the whole lot
                self._tried = 0
        self._stalled_steps += 1
        for a in self.agents:
            a.wait_steps += 1
            a.moved_m = 0.0
        while self._tried < len(self._resolutions):
            how, target = self._resolutions[self._tried]
            self._tried += 1
            if how == "central":
                self._order = plan_order(self)
                if self._order is None:
                    out.events.append(Event(t_s, "", EventKind.RESOLUTION_FAILED,
                                            "central order: every vehicle's path is blocked by two or more "
                                            "bodies, or by one that cannot back out"))
                    continue
                self._stalled_steps = 0
                self._last_resolution = how
                out.events.append(Event(t_s, self._order.driver.vehicle_id, EventKind.RESOLVED,
                                        self._order.describe()))
                return
            if how == "proceed":
                done, why = self._proceed(target, rules.get(target.vehicle_id, ""), t_s, out)
                if done:
                    self._tried -= 1  # may be needed again next step, while the vehicles pass each other
                    self._stalled_steps = 0
                    self._last_resolution = how
                    out.events.append(Event(t_s, target.vehicle_id, EventKind.RESOLVED, why))
                    return
                continue
            done, why = self._apply_resolution(how, target)
            if done:
                self._stalled_steps = 0
                self._last_resolution = how
                if self.cfg.deadlock.priority_to_resolved:
                    # Its new maneuver is deadlock-free only if the others now yield to it (eqs. 5b, 6b).
                    target.priority = min(a.priority for a in self.agents) - 1.0
                    self.agents.sort(key=_by_priority)
                    why += ", now first in priority"
                out.events.append(Event(t_s, target.vehicle_id, EventKind.RESOLVED, why))
                return
            if why:
                out.events.append(Event(t_s, target.vehicle_id, EventKind.RESOLUTION_FAILED, why))
        if self._stalled_steps >= self.cfg.deadlock.stall_steps or not self._resolutions:
            self.deadlocks_unresolved += 1
            out.stalled = True
            out.events.append(Event(t_s, "", EventKind.UNRESOLVED, f"stuck={self._stuck_ids()}"))

    def _end_deadlock(self) -> None:
        if self._last_resolution:
            self.deadlocks_resolved_by[self._last_resolution] += 1
            self._last_resolution = ""
        self._resolutions = []
        self._tried = 0
        self._stalled_steps = 0

    def _apply_resolution(self, how: str, a: Agent) -> tuple[bool, str]:
        """Try one resolution on one vehicle: (applied, what happened)."""
        assert a.plan is not None
        if a.leaving:
            return False, ""  # an exit has no alternative and is not re-planned: "central" moves it
        if how == "alternative":
            # The library's alternative starts where this one did: only possible before the vehicle moved.
            if a.alternative_used or a.plan.k != 0:
                return False, ""
            a.alternative_used = True
            a.pose_choice = OTHER_POSE[a.pose_choice]
            poses, fps = self.maneuvers.placed(a.spot, a.lane, a.pose_choice)
            a.plan = ManeuverPlan(poses, fps)
            return True, f"alternative maneuver ({a.pose_choice.value})"
        # In a canonical order (the priority order changes during a deadlock), so that a re-plan is a
        # function of the scene alone: the same deadlock tried again, nobody having moved, gets the
        # same answer without solving again.
        obstacles = sorted((self._cell_box(b) for b in self.agents if b is not a), key=lambda o: o.tobytes())
        start = a.pose()
        key = (start.x, start.y, start.heading, a.spot.spot_id, a.pose_choice,
               tuple(o.tobytes() for o in obstacles))
        result = self._replans.get(key)
        if result is None:
            result = self._replans[key] = self.maneuvers.replan(start, a.spot, a.pose_choice, obstacles)
        if not result.ok:
            return False, f"re-plan failed: {result.reason}"
        assert result.poses is not None and result.footprints is not None
        a.plan = ManeuverPlan(result.poses, result.footprints)
        a.replanned = True
        return True, f"re-planned maneuver ({len(result.poses)} samples)"

    def _proceed(self, a: Agent, rule: str, t_s: float, out: StepOutcome) -> tuple[bool, str]:
        """A queuing vehicle held only by the grid's rounding moves one step (deadlock.resolve "proceed").

        It must yield by eq. (5a) alone (bodies, not a reserved maneuver), and its exact body swept
        over its whole reachable set D must overlap no other vehicle's exact body: then the bodies
        only share grid cells, as two vehicles side by side in the U-turn do on the 1 m grid.
        """
        if rule != Rule.QUEUE_BODY.value:
            return False, ""
        end = min(a.s + self.preview_m, a.s_start)
        samples = np.append(np.arange(a.s, end, PROCEED_CHECK_DS_M), end)
        x, y, h = a.lane_path.pose_at(samples)
        swept = body_corners(*point_ahead(x, y, h, -a.ref_offset), self.cfg.vehicle.shape)
        reach_m = self.preview_m + 2.0 * self.cfg.vehicle.length_m
        near = [pb for pb in (b.pose() for b in self.agents if b is not a)
                if math.hypot(pb.x - x[0], pb.y - y[0]) <= reach_m]
        if near:
            others = body_corners(np.array([p.x for p in near]), np.array([p.y for p in near]),
                                  np.array([p.heading for p in near]), self.cfg.vehicle.shape)
            if any_polygons_overlap(swept, others):
                return False, ""
        self._advance(a, t_s, out)
        a.yielding, a.yield_rule = False, ""
        return True, "proceeds: its exact path is clear, the bodies only share grid cells"

    def _cell_box(self, b: Agent) -> np.ndarray:
        """The bounding box of a vehicle's grid cells: what a re-plan must avoid to clear the grid rules."""
        mask = self.grid.to_mask(b.body_bits())
        iy, ix = np.nonzero(mask)
        g = self.grid
        x0, x1 = g.origin_x + ix.min() * g.cell_m, g.origin_x + (ix.max() + 1) * g.cell_m
        y0, y1 = g.origin_y + iy.min() * g.cell_m, g.origin_y + (iy.max() + 1) * g.cell_m
        return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])

    def _stuck_ids(self) -> str:
        return ";".join(a.vehicle_id for a in self.agents)

    def stuck_vehicles(self) -> list[str]:
        return [a.vehicle_id for a in self.agents]


def commands_of(agents: list[Agent]) -> list[VehicleCommand]:
    """Each vehicle's command for the step just done, set whole in its own command object (the
    steps that resolve a deadlock or run the central order, where any vehicle's plan may change)."""
    for a in agents:
        _set_command(a)
    return [a.cmd for a in agents]


def _set_command(a: Agent) -> None:
    """A vehicle's whole command from its state after the step."""
    c = a.cmd
    if a.mode is _QUEUING:
        c.kind, c.path, c.s, c.moved_m = _ON_LANE, a.lane_path, a.s, a.moved_m
    else:
        plan = a.plan
        c.kind = _AT_POSE if a.mode is _MANEUVERING else _PARKED_CMD
        c.poses, c.k = plan.poses, plan.k


def maneuver_start_s(lot: Lot, lane: LaneId, spot: Spot, start_offset_m: float, ref_offset: float = 0.0) -> float:
    """Arc length of the maneuver start: rear axle start_offset_m before the spot centre along the lane
    (the queuing reference point ref_offset ahead of it)."""
    aisle = lot.aisle(spot.section)
    start_x = spot.x_center - aisle.direction * (start_offset_m - ref_offset)
    return lot.lane(lane).s_of_x_in_aisle(aisle, start_x)


def queue_reference_offset(cfg: ScenarioConfig) -> float:
    """Distance from the rear axle forward to the point that follows the lane centre line (rules.queue_reference)."""
    return cfg.vehicle.shape.center_offset_m if cfg.rules.queue_reference == "body_center" else 0.0


def queue_shape(cfg: ScenarioConfig) -> VehicleShape:
    """The body relative to the queuing reference point: what the lane footprint tables rasterise."""
    shape = cfg.vehicle.shape
    d = queue_reference_offset(cfg)
    return VehicleShape(shape.front_m - d, shape.rear_m + d, shape.half_width_m)


def _by_priority(a: Agent) -> float:
    return a.priority
