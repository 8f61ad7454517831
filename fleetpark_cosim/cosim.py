"""The co-simulation loop: SUMO drives arrivals and the outside queue, the controller drives the lot.

One `step()` per 0.1 s, always in this order:
1. SUMO advances (inserting arrivals, moving the outside queue, applying last step's poses);
2. where vehicles leave, parked vehicles whose time has come ask to leave, and vehicles waiting at
   the takeover line for a free spot are allocated one if there is one;
   vehicles whose front bumper reached the takeover line are taken over and allocated (or wait
   there while the lot is full);
3. the controller applies the yield rules and deadlock handling and moves its vehicles;
4. the new poses go back to SUMO; parked vehicles leave SUMO's road; vehicles past the outlet enter
   SUMO's exit road;
5. the step's state goes to the run log (and the recording, if any).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from enum import Enum

import numpy as np

from .allocation import LotState, initial_occupancy, make_policy
from .arrivals import Arrival, run_streams
from .agents import Agent
from .capture import EXPLICIT, StepCapture
from .config import ScenarioConfig, to_dict
from .context import LotContext
from .day import DayLog
from .fleet import ASKED_TO_LEAVE, FleetVehicle, Phase
from .demand import arrival_stays, demand_streams, make_demand_arrivals, parked_at_start
from .departures import DepartureSchedule, exit_lane
from .commands import CommandKind, VehicleCommand
from .controller import Controller, StepOutcome
from .frames import Event, EventKind, Mode
from .geometry import Pose2D, rear_axle_to_center
from .layout import LaneId
from .outputs import OccupancyBuffer, TrajectoryBuffer, VehicleRecord, spots_frame
from .sumo.adapter import SumoAdapter
from .sumo.bridge import open_lot_sumo
from .sumo.network import EXIT_EDGE, sumo_lane_index, unreachable_past_gate_m


_OUTSIDE, _QUEUING, _MANEUVERING = Mode.OUTSIDE, Mode.QUEUING, Mode.MANEUVERING  # plain values for the loops
_EXITING, _LEAVING = Mode.EXITING, Mode.LEAVING
_ON_LANE, _PARKED = CommandKind.ON_LANE, CommandKind.PARKED
_HELD, _IN_LOT, _PARKED_PHASE = Phase.HELD, Phase.IN_LOT, Phase.PARKED
CAPTURE_BATCH_STEPS = 1000  # steps captured before they go to the run folder's buffers and the recorder
EXIT_ROUTE_ID = "fleet_exit"  # SUMO route of a vehicle that left the lot: the exit road alone


class RunStatus(str, Enum):
    """How a run ended (summary.json results.status)."""

    COMPLETED = "completed"      # every vehicle parked
    STALLED = "stalled"          # an unresolved deadlock
    TIMEOUT = "timeout"          # timing.max_sim_time_s reached


@dataclass
class RunLog:
    """What a run collects besides the vehicles' rows (FleetVehicle.row); the trajectory, event and grid
    buffers only when a run folder is written."""

    detailed: bool
    events: list[Event] = field(default_factory=list)
    trajectories: TrajectoryBuffer = field(default_factory=TrajectoryBuffer)
    occupancy: OccupancyBuffer | None = None
    max_queue: int = 0


def run_end_s(begin_s: float, end_s: float | None, max_sim_time_s: float) -> float:
    """Where a run ends on SUMO's clock: timing.max_sim_time_s after its begin, or at the scenario's
    end if that comes first."""
    limit = begin_s + max_sim_time_s
    return limit if end_s is None else min(limit, end_s)


class CoSimulation:
    """One run: SUMO, the controller, and the log, stepped together."""

    def __init__(self, cfg: ScenarioConfig, ctx: LotContext, detailed: bool, recorder=None,
                 begin_s: float = 0.0, end_s: float | None = None, vehicle_prefix: str = "") -> None:
        self.cfg = cfg
        self.ctx = ctx
        # SUMO's clock where the run begins (arrivals and departures are drawn from there) and, in a
        # wider scenario, where it ends (None: at timing.max_sim_time_s after its begin)
        self.begin_s, self.end_s = begin_s, end_s
        # before every vehicle id of this lot (several lots share one SUMO: scenario/cosim.py)
        self.vehicle_prefix = vehicle_prefix
        self.until_s = run_end_s(begin_s, end_s, cfg.timing.max_sim_time_s)
        streams = run_streams(cfg.run.seed)
        self.occupied = initial_occupancy(ctx.lot, cfg.lot.initially_free, streams["occupancy"])
        dstreams = demand_streams(cfg.run.seed)
        self.arrivals: list[Arrival] = make_demand_arrivals(cfg, streams, dstreams)
        if begin_s:
            self.arrivals = [replace(a, t_s=round(a.t_s + begin_s, 9)) for a in self.arrivals]
        if vehicle_prefix:
            self.arrivals = [replace(a, vehicle_id=vehicle_prefix + a.vehicle_id) for a in self.arrivals]
        # every fleet vehicle of this lot, by its SUMO id: arrivals, then those parked at the start
        self.vehicles: dict[str, FleetVehicle] = {
            a.vehicle_id: FleetVehicle(a.vehicle_id, VehicleRecord(a.vehicle_id, a.t_s, ctx.lot.lane_name(a.lane),
                                                                   a.pose.value), vehicle_prefix, arrival=a)
            for a in self.arrivals}
        self.lot_state = LotState(ctx.lot, self.occupied)
        policy = make_policy(cfg.policy, ctx.lot, streams["policy"])
        self.controller = Controller(cfg, ctx.lot, ctx.grid, ctx.paths, ctx.maneuvers, policy, self.lot_state,
                                     ctx.exits)
        self.log = RunLog(detailed)
        # Vehicles that leave (docs/model.md, "A day in the lot"); None in the paper's scenarios.
        self.day: DayLog | None = None
        self.schedule: DepartureSchedule | None = None
        self._held: list[FleetVehicle] = []  # HELD, in arrival order (admitted as spots become free)
        self._first_capture = True
        # more arrivals than free spots are possible: an arrival then waits at the takeover line
        self._may_fill = cfg.has_departures or cfg.demand.profile != "constant"
        if cfg.has_departures:
            self._setup_departures(dstreams)
        if detailed:
            g = ctx.grid
            self.log.occupancy = OccupancyBuffer(g.origin_x, g.origin_y, g.cell_m, g.nx, g.ny)
        self.recorder = recorder
        # Every vehicle's pose and the grid layers of each step are kept only for a run folder or a recording.
        self.capture = (StepCapture(ctx.grid, cfg.vehicle.shape, {lane: ctx.lot.lane(lane) for lane in LaneId},
                                    self.controller.ref_offset)
                        if detailed or recorder is not None else None)
        if self.capture is not None:
            index = self.capture.lane_index
            for a in self.arrivals:
                self.vehicles[a.vehicle_id].capture_lane = index[a.lane]
        self.shape = cfg.vehicle.shape
        self.takeover_m = cfg.lot.takeover_before_gate_m
        self.entrance_aisle = ctx.lot.aisles[0]  # vehicles are taken over on its lanes' approach
        self.n_arrived = 0
        self.n_entered = 0  # admitted to the lot
        self.n_parked = 0
        self.status = RunStatus.COMPLETED
        self.bridge: SumoAdapter | None = None
        # this lot's road on the run's SUMO adapter, and whether its loop steps SUMO (several lots in
        # one SUMO: the first one's does, scenario/cosim.run_together)
        self.road = 0
        self.steps_sumo = True
        self._maneuver_centres: dict[tuple, np.ndarray] = {}  # the recorder's plan points per maneuver
        # sumo.mirror_lot = false: controlled vehicles out of SUMO's reach leave it (docs/sumo.md)
        self._mirror_lot = cfg.sumo.mirror_lot
        # a queuing vehicle's reference point beyond this arc length has its rear out of reach
        self._release_s = unreachable_past_gate_m(cfg) + self.controller.ref_offset + cfg.vehicle.shape.rear_m
        self.sim_time_s = 0.0
        self.sumo_counters = None

    # ------------------------------------------------------------------ the loop
    def run(self, net) -> None:
        self.bridge = open_lot_sumo(self.cfg, self.ctx.lot, net, self.arrivals, self.cfg.run.seed)
        if self.recorder is not None:
            self._log_static_spots()
        try:
            self._step_until_done()
        finally:
            self.sim_time_s = self.bridge.time_s - self.begin_s
            self.sumo_counters = self.bridge.counters()
            self.bridge.close()
            if self.capture is not None:
                self.capture.drop_unfinished_step()
                self._hand_over_capture()
        for vid, wait_s in self.controller.active_waits_s().items():  # vehicles still in the lot when the run ended
            self.vehicles[vid].row.wait_s = wait_s

    def _log_static_spots(self) -> None:
        # vehicles parked at the start that may leave are drawn as vehicles (their rows), not as static cars
        drawn = {p.spot_id for p in self.day.parked_at_start} if self.day is not None else set()
        self.recorder.log_static(spots_frame(self.ctx.lot, self.occupied - drawn, {}))

    def _busy(self) -> bool:
        """Whether the run has more to do: vehicles still to park, or departures still to come."""
        return self.n_parked < len(self.arrivals) or (self.schedule is not None and self.schedule.open)

    def _step_until_done(self) -> None:
        """Steps while the run is busy, until it times out or stalls (its status says which)."""
        while self._busy():
            if self.bridge.time_s >= self.until_s - 1e-9:
                # out of time with the lot's own work left (a wider scenario's traffic may go on past its end)
                if CoSimulation._busy(self):
                    self.status = RunStatus.TIMEOUT
                break
            if self.step():
                self.status = RunStatus.STALLED
                break

    def step(self) -> bool:
        """One 0.1 s step in the fixed order of the module docstring; True if the run is stalled."""
        bridge = self.bridge
        assert bridge is not None
        if self.steps_sumo:
            bridge.step()
        t = bridge.time_s
        events: list[Event] = []
        self._note_arrivals(t, events)
        if self.schedule is not None:
            self._request_departures(t, events)
        if self._may_fill:
            self._admit_held(t, events)
        self._take_over(t, events)
        in_lot = None
        if self.capture is not None:
            in_lot = list(self.controller.agents)  # before the step: parked vehicles leave the list
            self._capture_poses(t)
        outcome = self.controller.step(t)
        events.extend(outcome.events)
        if self.recorder is not None:
            for vid, poses in outcome.resolved_plans:  # a deadlock resolution's new or resumed maneuver
                self.recorder.log_plan(t, vid, _centres(poses, self.shape))
        self._forward_to_sumo(outcome.commands)
        for agent in outcome.parked:
            self._record_parked(agent)
        if self.schedule is not None:
            self._departure_step(t, outcome, events)
        if self.capture is not None:
            self._log_step(t, in_lot, outcome, events)
        return outcome.stalled

    def _forward_to_sumo(self, commands: list[VehicleCommand]) -> None:
        """The controller's commands of the step to SUMO: a vehicle on its lane is placed there
        (nothing is sent while SUMO's own step takes it where it must be), a maneuvering one at
        its plan's sample (the plan converted to SUMO's placements once), a parked one removed."""
        bridge = self.bridge
        keeps_cruising = bridge.keeps_cruising
        vehicles = self.vehicles
        mirror = self._mirror_lot
        for cmd in commands:
            vid, kind = cmd.vehicle_id, cmd.kind
            fv = vehicles[vid]
            if fv.phase in ASKED_TO_LEAVE:
                continue  # in the lot SUMO does not see it; it enters SUMO at the outlet (_departure_step)
            if kind is _PARKED:
                fv.placements = None
                if fv.released:
                    fv.released = False
                else:
                    bridge.remove(vid)
                continue
            if not mirror and (fv.released or self._release(cmd, fv)):
                continue
            if kind is _ON_LANE:
                if not keeps_cruising(vid, cmd.moved_m):
                    bridge.place(vid, cmd.pose(), on_lane=True)
                continue
            poses = cmd.poses
            cached = fv.placements
            if cached is None or cached[0] is not poses:  # a new maneuver: its SUMO placements at once
                cached = fv.placements = (poses, bridge.exact_placements(poses))
            bridge.place_exact(vid, cached[1][cmd.k])

    def _release(self, cmd: VehicleCommand, fv: FleetVehicle) -> bool:
        """sumo.mirror_lot = false: take a vehicle out of SUMO if no vehicle SUMO drives can meet it
        any more, and say so. A maneuvering vehicle goes once SUMO has it off the road (from the
        step after its first placement: until then it may still be a leader on its lane); a
        queuing one once its rear is out of reach past the gate (`unreachable_past_gate_m`).
        Either way the vehicles SUMO drives see exactly what they would have seen."""
        vid = cmd.vehicle_id
        if cmd.kind is _ON_LANE:
            if cmd.s <= self._release_s:
                return False
        elif fv.placements is None or not self.bridge.is_off_road(vid):
            return False
        fv.released = True
        fv.placements = None
        self.bridge.remove(vid)
        return True

    def _take_over(self, t: float, events: list[Event]) -> None:
        """Allocation mode for vehicles at the takeover line."""
        line_m = self.takeover_m + 1e-9
        for av in self.bridge.due_for_takeover(line_m, self.road):
            vid = av.vehicle_id
            self._before_takeover(vid)
            self.bridge.take_over(vid)
            if self._may_fill and (self._held or not self.lot_state.has_free_spot()):
                fv = self.vehicles[vid]  # the lot is full: it waits at the line
                fv.phase, fv.standing = _HELD, av.pose
                self._held.append(fv)
                self.bridge.place(vid, av.pose, on_lane=True)
                continue
            self._admit(vid, av.pose, t, events)
        self.log.max_queue = max(self.log.max_queue, self.n_arrived - self.n_entered)

    def _before_takeover(self, vehicle_id: str) -> None:
        """What a vehicle's arrival learns just before it is taken over (a lot alone: nothing)."""

    def _admit(self, vehicle_id: str, pose: Pose2D, t: float, events: list[Event]) -> None:
        """Allocation mode for one vehicle at the takeover line, rear axle at `pose`."""
        fv = self.vehicles[vehicle_id]
        arrival = fv.arrival
        lane_path = self.ctx.lot.lane(arrival.lane)
        s0 = lane_path.s_of_x_in_aisle(self.entrance_aisle, pose.x + self.controller.ref_offset)
        agent, event = self.controller.admit(arrival.vehicle_id, arrival.index, arrival.lane, arrival.pose,
                                             s0, t)
        fv.phase, fv.spot, fv.standing = _IN_LOT, agent.spot, None
        self.n_entered += 1
        rec = fv.row
        rec.enter_lot_s = t
        rec.section, rec.X, rec.Y, rec.spot_id = (agent.spot.section, agent.spot.X, agent.spot.Y,
                                                  agent.spot.spot_id)
        events.append(event)
        if self.recorder is not None:
            self.recorder.log_plan(t, agent.vehicle_id, self._plan_xy(agent))

    def _note_arrivals(self, t: float, events: list[Event]) -> None:
        """Arrival at the system (t0): joining the outside queue, or the gate if there is none."""
        while self.n_arrived < len(self.arrivals) and self.arrivals[self.n_arrived].t_s <= t + 1e-9:
            a = self.arrivals[self.n_arrived]
            events.append(Event(a.t_s, a.vehicle_id, EventKind.ARRIVED, f"lane={self.ctx.lot.lane_name(a.lane)}"))
            self.vehicles[a.vehicle_id].phase = Phase.OUTSIDE
            self.n_arrived += 1

    # ------------------------------------------------------------------ departures (docs/model.md)
    def _setup_departures(self, dstreams: dict) -> None:
        """Stays, the vehicles parked at the start, the schedule of requests, the day's log."""
        cfg = self.cfg
        until = cfg.departures.requests_until_s or cfg.timing.max_sim_time_s
        self.schedule = DepartureSchedule(self.begin_s + until)
        stays = arrival_stays(cfg, self.arrivals, dstreams)
        initial = [replace(p, vehicle_id=self.vehicle_prefix + p.vehicle_id)
                   for p in parked_at_start(cfg, self.ctx.lot, self.occupied, dstreams)]
        self.day = DayLog(initial, cfg.timing.dt_s, self.begin_s)
        lot = self.ctx.lot
        for p in initial:
            spot = lot.spots[p.spot_id]
            rec = VehicleRecord(p.vehicle_id, None, "", p.pose.value, section=spot.section, X=spot.X, Y=spot.Y,
                                spot_id=spot.spot_id, parked_at_start=True, stay_s=p.departure_s)
            self.vehicles[p.vehicle_id] = FleetVehicle(p.vehicle_id, rec, self.vehicle_prefix, _PARKED_PHASE,
                                                       spot=spot, parked_pose=p.pose)
            self.schedule.schedule(p.vehicle_id, self.begin_s + p.departure_s)
        for vid, stay in stays.items():
            fv = self.vehicles[vid]
            fv.stay_s = stay
            fv.row.stay_s = round(stay, 6)
        self._request_order = 0

    def _start_pose(self, p) -> Pose2D:
        """Where a vehicle parked at the start stands: its exit's first pose."""
        spot = self.ctx.lot.spots[p.spot_id]
        poses = self.ctx.exits.placed(spot, exit_lane(self.cfg, spot, None), p.pose)[0]
        return Pose2D(*(float(v) for v in poses[0]))

    def _request_departures(self, t: float, events: list[Event]) -> None:
        """Parked vehicles whose time has come ask to leave."""
        for vid in self.schedule.due(t):
            fv = self.vehicles[vid]
            agent, event = self.controller.request_departure(vid, fv.spot, fv.parked_pose, fv.lane,
                                                             self._request_order, t)
            self._request_order += 1
            fv.phase = Phase.LEAVING
            events.append(event)
            rec = fv.row
            rec.request_s = t
            rec.exit_lane = self.ctx.lot.lane_name(agent.lane)
            if self.recorder is not None:
                self.recorder.log_plan(t, vid, _centres(agent.plan.poses, self.shape))

    def _admit_held(self, t: float, events: list[Event]) -> None:
        """Vehicles waiting at the takeover line enter, in arrival order, as spots become free."""
        while self._held and self.lot_state.has_free_spot():
            fv = self._held.pop(0)
            self._admit(fv.id, fv.standing, t, events)
        for fv in self._held:
            self.bridge.place(fv.id, fv.standing, on_lane=True)

    def _departure_step(self, t: float, outcome: StepOutcome, events: list[Event]) -> None:
        """After the controller's step: vehicles that parked get their departure time, those past the
        outlet enter SUMO on the exit road, and the day's counts are sampled."""
        dt = self.cfg.timing.dt_s
        vehicles = self.vehicles
        for agent in outcome.parked:
            fv = vehicles[agent.vehicle_id]
            if fv.stay_s is not None:
                step = math.ceil((fv.row.parked_s + fv.stay_s) / dt - 1e-9)
                self.schedule.schedule(fv.id, round(step * dt, 9))
        for e in outcome.events:
            if e.kind is EventKind.SPOT_FREED:
                vehicles[e.vehicle_id].row.spot_freed_s = e.t_s
        for agent in outcome.left:
            fv = vehicles[agent.vehicle_id]
            fv.phase = Phase.HANDED_BACK
            rec = fv.row
            rec.outlet_s = round(t + dt, 9)
            rec.exit_start_s = agent.exit_start_s
            rec.time_to_leave_s = round(rec.outlet_s - rec.request_s, 9)
            rec.wait_s = round(rec.wait_s + agent.wait_steps * dt, 9)
            self.schedule.left += 1
            lane_length = agent.lane_path.length
            front_m = agent.s - agent.ref_offset + self.shape.front_m - lane_length
            self._hand_to_sumo(agent, front_m, agent.moved_m / dt, rec.outlet_s)
        self.day.sample(t, self.lot_state, len(self.ctx.lot.always_occupied))

    def _hand_to_sumo(self, agent: Agent, front_m: float, speed_mps: float, t_s: float) -> None:
        """A vehicle past the outlet enters SUMO's exit road (front bumper at front_m), and SUMO drives
        it to the road's end."""
        self.bridge.reenter(agent.vehicle_id, EXIT_ROUTE_ID, [EXIT_EDGE], sumo_lane_index(agent.lane),
                            front_m, speed_mps)

    def _plan_xy(self, agent: Agent) -> np.ndarray:
        """Body-centre points of a vehicle's remaining plan: its lane up to the maneuver start, then the maneuver."""
        if agent.plan is not None:
            return _centres(agent.plan.poses[agent.plan.k:], self.shape)
        s = np.append(np.arange(agent.s, agent.s_start, 0.5), agent.s_start)
        x, y, _ = agent.lane_path.pose_ahead(s, self.shape.center_offset_m - agent.ref_offset)
        key = (agent.spot.spot_id, agent.lane, agent.pose_choice)
        maneuver = self._maneuver_centres.get(key)
        if maneuver is None:  # a library maneuver's centres, once per run and case
            poses, _ = self.ctx.maneuvers.placed(agent.spot, agent.lane, agent.pose_choice)
            maneuver = self._maneuver_centres[key] = _centres(poses, self.shape)
        return np.concatenate([np.column_stack([x, y]), maneuver])

    def _capture_poses(self, t: float) -> None:
        """Every vehicle's pose before this step's move, as SUMO shows it: those SUMO drives, then the lot's."""
        self._capture_outside(t)
        self._capture_lot(t)

    def _capture_outside(self, t: float) -> None:
        """The vehicles SUMO drives (by their distance to the gate on the straight approach)."""
        cap = self.capture
        rows = cap.rows
        vehicles = self.vehicles
        # the approach lane's arc length of the reference point: the gate is at s = 0
        back_m = self.shape.front_m - self.controller.ref_offset
        outside = self.bridge.outside_distances(self.road)
        for vid, to_gate in outside:
            if to_gate >= 0.0:
                rows.append((t, vid, _OUTSIDE, None, vehicles[vid].capture_lane, -to_gate - back_m))
            else:  # past the gate and still driven by SUMO
                rows.append((t, vid, _OUTSIDE, self.bridge.pose_of(vid), EXPLICIT, 0.0))
        cap.yielding.extend([False] * len(outside))

    def _capture_lot(self, t: float) -> None:
        """The vehicles parked at the start (once), those waiting at the takeover line, then the lot's
        in priority order."""
        cap = self.capture
        rows = cap.rows
        vehicles = self.vehicles
        if self._first_capture and self.day is not None:  # the vehicles parked at the start, once
            self._first_capture = False
            for p in self.day.parked_at_start:
                rows.append((t, p.vehicle_id, Mode.PARKED, self._start_pose(p), EXPLICIT, 0.0))
                cap.yielding.append(False)
        for fv in self._held:  # standing at the takeover line
            rows.append((t, fv.id, _OUTSIDE, fv.standing, EXPLICIT, 0.0))
            cap.yielding.append(False)
        for a in self.controller.agents:
            if a.leaving:
                rows.append((t, a.vehicle_id, _EXITING if a.mode is _MANEUVERING else _LEAVING, a.pose(),
                             EXPLICIT, 0.0))
            elif a.mode is _QUEUING:
                rows.append((t, a.vehicle_id, _QUEUING, None, vehicles[a.vehicle_id].capture_lane, a.s))
            else:
                rows.append((t, a.vehicle_id, a.mode, a.pose(), EXPLICIT, 0.0))

    def _record_parked(self, agent: Agent) -> None:
        fv = self.vehicles[agent.vehicle_id]
        fv.phase, fv.parked_pose = _PARKED_PHASE, agent.pose_choice
        rec = fv.row
        rec.parked_s = round(self.bridge.time_s + self.cfg.timing.dt_s, 9)
        rec.maneuver_start_s = agent.maneuver_start_s
        rec.pose = agent.pose_choice.value
        rec.wait_s = round(agent.wait_steps * self.cfg.timing.dt_s, 9)
        self.n_parked += 1

    def _log_step(self, t: float, in_lot: list[Agent], outcome: StepOutcome, events: list[Event]) -> None:
        """Whether each vehicle of the step yielded, the grid layers and the counts into the capture
        (the poses are in already); a vehicle that parked shows its last pose at t + dt."""
        cap = self.capture
        assert cap is not None
        self.log.events.extend(events)
        if self.day is not None:
            self.day.event_leaving.extend(self._asked_to_leave(e.vehicle_id) for e in events)
        rows = cap.rows
        cap.yielding.extend([a.yielding for a in in_lot])
        bits = (outcome.body_bits, outcome.reach_bits, outcome.reserved_bits)
        queue, n_in_lot = self.n_arrived - self.n_entered, len(self.controller.agents)
        cap.step(t, bits, queue, n_in_lot, self.n_parked, events)
        if outcome.parked:
            t_next = round(t + self.cfg.timing.dt_s, 9)
            for agent in outcome.parked:
                rows.append((t_next, agent.vehicle_id, Mode.PARKED, agent.pose(), EXPLICIT, 0.0))
                cap.yielding.append(False)
            cap.step(t_next, bits, queue, n_in_lot, self.n_parked, loop_step=False)
        if len(cap) >= CAPTURE_BATCH_STEPS:
            self._hand_over_capture()

    def _asked_to_leave(self, vehicle_id: str) -> bool:
        """Whether an event's vehicle asked to leave (a run-wide event has no vehicle: "")."""
        fv = self.vehicles.get(vehicle_id)
        return fv is not None and fv.phase in ASKED_TO_LEAVE

    def _hand_over_capture(self) -> None:
        """The captured steps as one batch to the run folder's buffers and the recorder."""
        assert self.capture is not None
        batch = self.capture.take()
        if self.log.detailed:
            self.log.trajectories.add(batch.vehicles)
            assert self.log.occupancy is not None
            self.log.occupancy.add(batch)
        if self.recorder is not None:
            self.recorder.log_batch(batch)

    # ------------------------------------------------------------------ results
    def summary(self, wall_time_s: float) -> dict:
        cfg = self.cfg
        rows = [fv.row for fv in self.vehicles.values()]
        parked = [r for r in rows if r.parked_s is not None]
        mtt = float(np.mean([r.parked_s - r.arrival_s for r in parked])) if parked else math.nan
        settings = {
            "policy": cfg.policy.name, "dp": cfg.policy.dp, "lanes": cfg.policy.lanes,
            "mean_headway_s": cfg.arrivals.mean_headway_s, "seed": cfg.run.seed,
            "n_vehicles": cfg.arrivals.vehicles, "playback": cfg.timing.playback,
            "layout_id": self.ctx.lot.geometry_id(), "maneuver_library_id": self.ctx.library_id,
            "config": to_dict(cfg),
        }
        results = {
            "mtt_s": round(mtt, 6) if parked else None, "mql": self.log.max_queue,
            "n_vehicles": len(self.arrivals), "n_parked": len(parked),
            "deadlocks": self.controller.deadlocks, "deadlocks_unresolved": self.controller.deadlocks_unresolved,
            **{f"deadlocks_{how}": n for how, n in self.controller.deadlocks_resolved_by.items()},
            "sim_time_s": round(self.sim_time_s, 9),
            "wall_time_s": round(wall_time_s, 4), "status": self.status.value,
            "stuck_vehicles": self.controller.stuck_vehicles() if self.status != RunStatus.COMPLETED else [],
            "sumo_collisions": self.sumo_counters.collisions if self.sumo_counters else None,
            "sumo_teleports": self.sumo_counters.teleports if self.sumo_counters else None,
            "sumo_emergency_braking": self.sumo_counters.emergency_braking if self.sumo_counters else None,
        }
        if self.day is not None:
            settings["demand"] = to_dict(cfg.demand)
            results.update(self.day.results(rows, self.sim_time_s, self.schedule))
        return {"settings": settings, "results": results}


def _centres(poses: np.ndarray, shape) -> np.ndarray:
    """Body-centre points (M, 2) of rear-axle poses (M, 3)."""
    cx, cy = rear_axle_to_center(poses[:, 0], poses[:, 1], poses[:, 2], shape)
    return np.column_stack([cx, cy])
