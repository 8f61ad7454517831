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
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from .agents import (Agent, ManeuverLeg, ManeuverPlan, OutletLeg, Replanned, StandLeg, commands_of, leaving_agent,
                     parking_legs, queue_reference_offset, set_command)
from .allocation import AssignmentRequest, LotState, SpotPolicy
from .commands import VehicleCommand
from .config import ScenarioConfig
from .deadlock import CentralOrder, next_move_clear, plan_order
from .departures import ExitManeuvers, leaving_legs, leaving_priority
from .frames import Event, EventKind, Mode, Rule
from .geometry import Pose2D, VehicleShape, any_polygons_overlap, body_at, body_corners
from .grid import Grid, ManeuverFootprints, PathFootprints, union_except
from .layout import LaneId, Lot, ParkPose, Spot, point_ahead

OTHER_POSE = {ParkPose.FORWARD: ParkPose.REVERSE, ParkPose.REVERSE: ParkPose.FORWARD}
# Plain values of the hot loop (an Enum's .value is a descriptor call).
_QUEUING, _MANEUVERING, _PARKED = Mode.QUEUING, Mode.MANEUVERING, Mode.PARKED
_QUEUE_BODY, _QUEUE_MANEUVER = Rule.QUEUE_BODY.value, Rule.QUEUE_MANEUVER.value
_MANEUVER_BODY, _MANEUVER_MANEUVER = Rule.MANEUVER_BODY.value, Rule.MANEUVER_MANEUVER.value
RESOLUTIONS = ("proceed", "alternative", "replan", "central")  # the values deadlock.resolve may list
PROCEED_CHECK_DS_M = 0.1   # sampling of the exact swept-body check of the "proceed" resolution


class ManeuverSource(Protocol):
    """Where the controller gets maneuvers: placed library maneuvers and online re-plans."""

    def placed(self, spot: Spot, lane: LaneId, pose: ParkPose) -> tuple[np.ndarray, ManeuverFootprints]:
        """Playback poses (M, 3), world rear axle, and their footprints for a library maneuver."""

    def replan(self, start: Pose2D, spot: Spot, pose: ParkPose, obstacles: list[np.ndarray]) -> Replanned:
        """A new maneuver from `start` avoiding `obstacles` (world polygons), or the reason there is none."""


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
    # (vehicle, remaining poses) of each vehicle a deadlock resolution set on a maneuver this step: a new
    # maneuver or exit, a central order's driver, a vehicle that proceeded into its maneuver (the recorder)
    resolved_plans: tuple[tuple[str, np.ndarray], ...] = ()


class Controller:
    """Owns A(k) and applies allocation, the yield rules and deadlock resolution.

    Its vehicles change only here: the loop admits arrivals (`admit`) and asks departures
    (`request_departure`), and reads the rest from each step's outcome; the central order
    (deadlock/central.py) reads the vehicles and says whether a move is clear, and the controller moves them.
    """

    def __init__(self, cfg: ScenarioConfig, lot: Lot, grid: Grid, paths: dict[LaneId, PathFootprints],
                 maneuvers: ManeuverSource, policy: SpotPolicy, lot_state: LotState,
                 exits: ExitManeuvers | None = None) -> None:
        self.cfg = cfg
        self.lot = lot
        self.grid = grid
        self.paths = paths
        self.maneuvers = maneuvers
        self.exits = exits                      # only where vehicles leave (departures.py)
        self.policy = policy
        self.lot_state = lot_state
        self._agents: list[Agent] = []          # active vehicles, in priority order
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
        # "proceed": the exact body swept over a D, and where it starts, by its lane and place on it
        self._swept_queue_bodies: dict[tuple, tuple[np.ndarray, float, float]] = {}
        self._resolutions: list[tuple[str, Agent]] = []  # of the current deadlock, in the order tried
        self._tried = 0
        self._stalled_steps = 0
        self._order: CentralOrder | None = None  # a running "central" resolution (deadlock/central.py)
        # cells of bodies the controller does not move but its vehicles must keep clear of: vehicles
        # SUMO drives on the exit road past the outlet, inside a wider network (scenario/cosim.py); 0 alone
        self._outside_bits = 0

    @property
    def agents(self) -> Sequence[Agent]:
        """The active vehicles in priority order (a copy: they change only through the controller)."""
        return tuple(self._agents)

    def set_outside_bits(self, bits: int) -> None:
        """The grid cells of bodies the controller does not move, for the steps to come (0: none)."""
        self._outside_bits = bits

    def active_waits_s(self) -> dict[str, float]:
        """How long each vehicle still active has yielded so far (s), by vehicle id."""
        dt = self.cfg.timing.dt_s
        return {a.vehicle_id: round(a.wait_steps * dt, 9) for a in self._agents}

    def maneuver_poses(self, agent: Agent) -> np.ndarray:
        """The playback poses of the library maneuver the vehicle drives into its spot (from its lane, in
        its pose choice)."""
        return self.maneuvers.placed(agent.spot, agent.lane, agent.pose_choice)[0]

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
        self._agents.append(agent)
        self._agents.sort(key=_by_priority)
        event = Event(t_s, vehicle_id, EventKind.ASSIGNED,
                      f"spot={spot.spot_id} section={spot.section} X={spot.X} Y={spot.Y} "
                      f"lane={self.lot.lane_name(lane)} pose={pose.value}")
        return agent, event

    # ------------------------------------------------------------------ one step
    def step(self, t_s: float) -> StepOutcome:
        out = StepOutcome()
        agents = self._agents
        n = len(agents)
        if n == 0:
            return out
        if self._order is not None:  # the last-resort resolution moves one vehicle, the others frozen
            if not self._step_order(self._order, t_s, out):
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
        outside = self._outside_bits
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
            for a in out.left:  # a leaving vehicle that proceeded past the outlet
                agents.remove(a)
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
                set_command(a)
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

    def request_departure(self, vehicle_id: str, spot: Spot, pose: ParkPose, arrived_on: LaneId | None,
                          order: int, t_s: float) -> tuple[Agent, Event]:
        """A parked vehicle asks to leave (the `order`-th request): it enters the active set on its exit leg
        (departures.leaving_legs), which starts (by the rules of eqs. 6a, 6b) once its remaining exit
        maneuver is clear. `arrived_on`: the lane it came in on (None: parked at the start)."""
        assert self.exits is not None, "a controller whose vehicles leave needs the exit maneuvers"
        lane, legs = leaving_legs(self.cfg, self.lot, self.exits, self.paths, spot, pose, arrived_on)
        agent = leaving_agent(vehicle_id, order, lane, pose, spot, legs, self.ref_offset,
                              leaving_priority(self.cfg, order))
        set_command(agent)  # active again: its command from its exit leg
        self._agents.append(agent)
        self._agents.sort(key=_by_priority)
        return agent, Event(t_s, vehicle_id, EventKind.DEPARTURE_REQUESTED,
                            f"spot={spot.spot_id} lane={self.lot.lane_name(lane)} pose={pose.value}")

    def _next_leg(self, a: Agent, t_s: float, out: StepOutcome) -> None:
        """The current leg is done at t_s: begin the next one."""
        leg = a.next_leg()
        if isinstance(leg, ManeuverLeg):
            poses, fps = self.maneuvers.placed(a.spot, a.lane, a.pose_choice)
            a.start_maneuver(ManeuverPlan(poses, fps), t_s)
            out.events.append(Event(round(t_s, 9), a.vehicle_id, EventKind.MANEUVER_START,
                                    f"pose={a.pose_choice.value} samples={len(poses)}"))
        elif isinstance(leg, OutletLeg):
            out.left.append(a)
            out.events.append(Event(round(t_s, 9), a.vehicle_id, EventKind.LEFT, ""))
        elif isinstance(leg, StandLeg):
            out.parked.append(a)
            out.events.append(Event(round(t_s, 9), a.vehicle_id, EventKind.PARKED, f"spot={leg.spot.spot_id}"))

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
        for j, b in enumerate(self._agents):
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
                self._resolutions = [(how, a) for how in self.cfg.deadlock.resolve for a in self._agents
                                     if (how == "proceed") == (a.mode is Mode.QUEUING) and how != "central"
                                     or how == "central" and a is self._agents[0]]  # once, for the whole lot
                self._tried = 0
        self._stalled_steps += 1
        for a in self._agents:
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
                _note_resolved_plan(self._order.driver, out)
                return
            if how == "proceed":
                done, why = self._proceed(target, rules.get(target.vehicle_id, ""), t_s, out)
                if done:
                    self._tried -= 1  # may be needed again next step, while the vehicles pass each other
                    self._stalled_steps = 0
                    self._last_resolution = how
                    out.events.append(Event(t_s, target.vehicle_id, EventKind.RESOLVED, why))
                    _note_resolved_plan(target, out)
                    return
                continue
            done, why = self._apply_resolution(how, target)
            if done:
                self._stalled_steps = 0
                self._last_resolution = how
                if self.cfg.deadlock.priority_to_resolved:
                    # Its new maneuver is deadlock-free only if the others now yield to it (eqs. 5b, 6b).
                    target.priority = min(a.priority for a in self._agents) - 1.0
                    self._agents.sort(key=_by_priority)
                    why += ", now first in priority"
                out.events.append(Event(t_s, target.vehicle_id, EventKind.RESOLVED, why))
                _note_resolved_plan(target, out)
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
        if how == "alternative":
            # The library's alternative starts where this one did: only possible before the vehicle moved.
            # An exit has none: a parked car's exit leads from its one parked pose.
            if a.leaving or a.alternative_used or a.plan.k != 0:
                return False, ""
            a.alternative_used = True
            a.pose_choice = OTHER_POSE[a.pose_choice]
            poses, fps = self.maneuvers.placed(a.spot, a.lane, a.pose_choice)
            a.plan = ManeuverPlan(poses, fps)
            return True, f"alternative maneuver ({a.pose_choice.value})"
        if a.leaving and self.exits is None:
            return False, ""
        # In a canonical order (the priority order changes during a deadlock), so that a re-plan is a
        # function of the scene alone: the same deadlock tried again, nobody having moved, gets the
        # same answer without solving again.
        obstacles = sorted((self._cell_box(b) for b in self._agents if b is not a), key=lambda o: o.tobytes())
        start = a.pose()
        # a leaving vehicle's exit is re-planned to its end on its lane, a parking one's maneuver into its spot
        goal = a.lane if a.leaving else a.pose_choice
        key = (start.x, start.y, start.heading, a.spot.spot_id, goal, tuple(o.tobytes() for o in obstacles))
        result = self._replans.get(key)
        if result is None:
            if a.leaving:
                assert self.exits is not None
                result = self.exits.replan(start, a.spot, a.lane, obstacles)
            else:
                result = self.maneuvers.replan(start, a.spot, a.pose_choice, obstacles)
            self._replans[key] = result
        if not result.ok:
            return False, f"re-plan failed: {result.reason}"
        assert result.poses is not None and result.footprints is not None
        if a.leaving:
            a.take_exit(result)
            return True, f"re-planned exit ({len(result.poses)} samples)"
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
        key = (a.lane_path.lane, a.ref_offset, a.s, end)  # what the swept body depends on, the shape aside
        swept = self._swept_queue_bodies.get(key)
        if swept is None:  # a vehicle that stays put through several deadlocks is checked again
            samples = np.append(np.arange(a.s, end, PROCEED_CHECK_DS_M), end)
            x, y, h = a.lane_path.pose_at(samples)
            swept = self._swept_queue_bodies[key] = (
                body_corners(*point_ahead(x, y, h, -a.ref_offset), self.cfg.vehicle.shape), float(x[0]), float(y[0]))
        bodies, x0, y0 = swept
        reach_m = self.preview_m + 2.0 * self.cfg.vehicle.length_m
        near = [pb for pb in (b.pose() for b in self._agents if b is not a)
                if math.hypot(pb.x - x0, pb.y - y0) <= reach_m]
        if near:
            shape = self.cfg.vehicle.shape
            others = np.stack([body_at(p.x, p.y, p.heading, shape) for p in near])
            if any_polygons_overlap(bodies, others):
                return False, ""
        self._advance(a, t_s, out)
        a.yielding, a.yield_rule = False, ""
        return True, "proceeds: its exact path is clear, the bodies only share grid cells"

    def _step_order(self, order: CentralOrder, t_s: float, out: StepOutcome) -> bool:
        """One step of a running central order: its mover backs out one state or drives one step, every
        other vehicle frozen; False when the order ends (the driver parked, or the order was given up as
        someone entered the mover's way)."""
        mover = order.mover
        for a in self._agents:
            if a is not mover:
                a.wait_steps += 1
                a.moved_m = 0.0
        if not next_move_clear(self, order):
            return False  # someone entered the path (a vehicle taken over meanwhile): start over
        mover.yielding, mover.yield_rule = False, ""
        state = order.pop_back_state()
        if state is not None:
            mover.back_to(*state)
        else:
            self._advance(mover, t_s, out)
        for a in self._agents:  # the grid's bodies, for the run folder's occupancy layers
            out.body_bits |= a.body_bits()
        if mover in out.parked or mover in out.left:
            self._agents.remove(mover)
            return False
        return True

    def _cell_box(self, b: Agent) -> np.ndarray:
        """The bounding box of a vehicle's grid cells: what a re-plan must avoid to clear the grid rules."""
        mask = self.grid.to_mask(b.body_bits())
        iy, ix = np.nonzero(mask)
        g = self.grid
        x0, x1 = g.origin_x + ix.min() * g.cell_m, g.origin_x + (ix.max() + 1) * g.cell_m
        y0, y1 = g.origin_y + iy.min() * g.cell_m, g.origin_y + (iy.max() + 1) * g.cell_m
        return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]])

    def _stuck_ids(self) -> str:
        return ";".join(a.vehicle_id for a in self._agents)

    def stuck_vehicles(self) -> list[str]:
        return [a.vehicle_id for a in self._agents]


def maneuver_start_s(lot: Lot, lane: LaneId, spot: Spot, start_offset_m: float, ref_offset: float = 0.0) -> float:
    """Arc length of the maneuver start: rear axle start_offset_m before the spot centre along the lane
    (the queuing reference point ref_offset ahead of it)."""
    aisle = lot.aisle(spot.section)
    start_x = spot.x_center - aisle.direction * (start_offset_m - ref_offset)
    return lot.lane(lane).s_of_x_in_aisle(aisle, start_x)


def queue_shape(cfg: ScenarioConfig) -> VehicleShape:
    """The body relative to the queuing reference point: what the lane footprint tables rasterise."""
    shape = cfg.vehicle.shape
    d = queue_reference_offset(cfg)
    return VehicleShape(shape.front_m - d, shape.rear_m + d, shape.half_width_m)


def _by_priority(a: Agent) -> float:
    return a.priority


def _note_resolved_plan(a: Agent, out: StepOutcome) -> None:
    """A resolution set `a` on a maneuver or exit, or let it go on along one: its remaining poses to the outcome."""
    if a.mode is _MANEUVERING:
        assert a.plan is not None
        out.resolved_plans += ((a.vehicle_id, a.plan.poses[a.plan.k:]),)
