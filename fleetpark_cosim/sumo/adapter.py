"""The SUMO adapter: every libsumo call and every SUMO convention, for any network; it knows no lot.

The adapter inserts vehicles, lets SUMO drive them, takes them over, places them at poses, hands
them back to SUMO and removes them. It keeps one `VehicleRecord` per vehicle it was asked to insert
or take over, with an explicit `VehicleState`; a verb called in a state that does not allow it
raises `VehicleStateError`. Vehicles it was not asked about (background traffic SUMO drives) are
never touched and never looked up.

What the adapter needs to know about the road comes as plain data (built for the lot by
lot_mapping.py): the `Entrance` lanes where vehicles are inserted, the `Gate` that takeover
distances are measured to along each vehicle's route, and the `StraightPiece`s of lane along which
a placed vehicle can be moved cheaply (moveTo + setSpeed instead of moveToXY).
Inside a wider network (docs/scenarios.md) vehicles may also start on a route SUMO knows
(`insert_on_route`) or be adopted from SUMO's own traffic (`adopt`); `RoadSettings.frame` then maps
every pose between the lot's frame and the network's, and a second lot's adapter can share the
first one's SUMO (`shares`).

How placed vehicles stay clear of SUMO's collision check (docs/sumo.md has the details):
- a taken-over vehicle gets speed mode 0 and the placed vehicle type, whose collisionMinGapFactor
  is 0 and whose speed and deceleration limits are far above anything moveToXY does;
- on a straight piece it is moved along the lane (moveTo + setSpeed, or nothing while it cruises),
  after two placements with moveToXY keepRoute=3 that put it onto the lane;
- elsewhere it is placed with keepRoute=2 and matchThreshold 0: SUMO keeps the exact position and
  takes the vehicle off the road unless it lies exactly on a lane centre line.
"""

from __future__ import annotations

import heapq
import math
from bisect import insort
from dataclasses import dataclass, field
from enum import Enum
from types import ModuleType
from typing import Iterable, Sequence

import numpy as np

from ..geometry import Pose2D, VehicleShape
from .frame import LotFrame
from .convert import pose_to_sumo, poses_to_sumo, sumo_to_pose
from .messages import SumoWarnings

# moveToXY keepRoute bits: 1 = stay on the route's edges, 2 = exact position, off-road allowed.
KEEP_ROUTE_ON_LANE = 3   # on the route's lanes, at the exact position
KEEP_ROUTE_FREE = 2
OFF_ROAD_MATCH_M = 0.0
SPEED_MODE_PLACED = 0      # no safe-speed, acceleration, deceleration or right-of-way checks
LANE_CHANGE_MODE_KEEP = 0  # never change lanes on SUMO's own initiative
LANE_CHANGE_MODE_SUMO = 1621  # SUMO's default: a vehicle changes lanes as any of SUMO's own
REMOVE_PARKING = 1         # libsumo's REMOVE_PARKING reason code
FAST_AFTER_PLACEMENTS = 2  # moveToXY placements on a straight piece before moveTo takes over
INVALID_DISTANCE = -1073741824.0  # libsumo's INVALID_DOUBLE_VALUE: the gate is not ahead on the route


class VehicleState(Enum):
    """Where a vehicle of ours is in its life with SUMO."""

    SCHEDULED = "scheduled"      # insert() called; given to SUMO during the step before its depart time
    INSERTING = "inserting"      # added to SUMO, waiting in SUMO's insertion backlog
    DRIVEN = "driven"            # SUMO drives it (car following); a takeover candidate
    TAKEN_OVER = "taken_over"    # ours, not placed yet
    PLACED = "placed"            # placed exactly (moveToXY, off the road unless on a centre line)
    ON_LANE = "on_lane"          # placed onto a straight piece by moveToXY (its first placements there)
    CRUISING = "cruising"        # on a straight piece, SUMO moves it at the speed we set
    HANDED_BACK = "handed_back"  # SUMO drives it again (no longer a takeover candidate)
    REMOVING = "removing"        # removed right after the next step (a moveToXY is pending)
    REMOVED = "removed"          # off SUMO's road (removed, or SUMO ended its route)

    # Members are singletons: hashing by identity spares Enum's Python-level __hash__ in the state
    # checks that placing runs for every vehicle in every step.
    __hash__ = object.__hash__


class Verb(Enum):
    INSERT = "insert"
    DRIVE = "drive"          # how SUMO drives one of ours (its lane-change mode, its type)
    TAKE_OVER = "take_over"
    PLACE = "place"
    HAND_BACK = "hand_back"
    REMOVE = "remove"


_S = VehicleState
_OURS_ON_ROAD = frozenset({_S.TAKEN_OVER, _S.PLACED, _S.ON_LANE, _S.CRUISING})
_ON_ROAD = _OURS_ON_ROAD | {_S.DRIVEN, _S.HANDED_BACK, _S.REMOVING}
# The states each verb may be called in (insert creates the record, so none).
LEGAL_FROM: dict[Verb, frozenset[VehicleState]] = {
    Verb.INSERT: frozenset(),
    Verb.DRIVE: frozenset({_S.DRIVEN}),
    Verb.TAKE_OVER: frozenset({_S.DRIVEN, _S.HANDED_BACK}),
    Verb.PLACE: _OURS_ON_ROAD,
    Verb.HAND_BACK: _OURS_ON_ROAD,
    Verb.REMOVE: frozenset({_S.SCHEDULED, _S.INSERTING, _S.DRIVEN, _S.HANDED_BACK}) | _OURS_ON_ROAD,
}


class VehicleStateError(RuntimeError):
    """A verb called for a vehicle in a state that does not allow it (or for a vehicle not ours)."""


def check_transition(vehicle_id: str, state: VehicleState | None, verb: Verb) -> None:
    """Raise VehicleStateError unless `verb` may be called in `state` (None: not one of ours)."""
    allowed = LEGAL_FROM[verb]
    if state is None:
        raise VehicleStateError(f"{verb.value}({vehicle_id!r}): not a vehicle of ours (never inserted or "
                                f"taken over)")
    if state not in allowed:
        names = ", ".join(sorted(s.name for s in allowed)) or "none (the vehicle already exists)"
        raise VehicleStateError(f"{verb.value}({vehicle_id!r}): the vehicle is {state.name}; allowed from {names}")


@dataclass(frozen=True, slots=True)
class Entrance:
    """A SUMO lane where vehicles are inserted; it runs straight for `straight_m` up to the gate.

    While a vehicle SUMO drives is on that straight stretch, its pose follows from its driving
    distance to the gate (one getter instead of position and angle)."""

    lane_id: str          # SUMO lane id, e.g. "approach_1"
    lane_index: int       # its index on its edge (departLane)
    entry_pos_m: float    # front-bumper lane position of an arrival on an empty lane
    gate_x_m: float       # the lane's centre line at the gate (our frame) ...
    gate_y_m: float
    gate_heading_rad: float  # ... and its heading there (radians CCW from +x)
    straight_m: float     # straight length of the lane before the gate


@dataclass(frozen=True, slots=True)
class Gate:
    """The point on the route that takeover distances are measured to (SUMO edge and lane position)."""

    edge_id: str
    pos_m: float


def _exact_unit(v: float) -> float:
    """cos/sin of an axis-aligned heading, snapped to exactly -1, 0 or 1 (keeps their arithmetic exact)."""
    for e in (-1.0, 0.0, 1.0):
        if abs(v - e) < 1e-12:
            return e
    return v


@dataclass(frozen=True, slots=True)
class StraightPiece:
    """A straight piece of a SUMO lane: a front bumper on it at lane position `pos` lies at
    (x_m, y_m) + (pos - ref_pos_m) * (cos, sin)(heading_rad). Front positions in [start_m, end_m]
    count as on the piece (end_m may be inf: the lane's end is never reached there).

    A piece starting at its reference point has ref_pos_m = 0; `start_m` above 0 leaves out
    positions where part of the body is still on a curve before the piece (SUMO turns an on-lane
    body by the lanes under its front and its back)."""

    lane_id: str
    x_m: float
    y_m: float
    heading_rad: float
    ref_pos_m: float
    start_m: float
    end_m: float


class StraightPieces:
    """Which straight lane piece a front-bumper pose lies on, and at which SUMO lane position.

    Pieces are grouped by direction, then by centre line (consecutive edges' lanes on one line);
    along a line the first piece, in the order given, whose range holds the position wins."""

    def __init__(self, pieces: Sequence[StraightPiece]) -> None:
        groups: list[tuple[float, float, list[tuple[float, list[StraightPiece]]]]] = []
        for p in pieces:
            ux, uy = _exact_unit(math.cos(p.heading_rad)), _exact_unit(math.sin(p.heading_rad))
            group = next((g for g in groups if abs(g[0] - ux) < 1e-12 and abs(g[1] - uy) < 1e-12), None)
            if group is None:
                group = (ux, uy, [])
                groups.append(group)
            lateral = p.y_m * ux - p.x_m * uy
            line = next((ln for ln in group[2] if abs(ln[0] - lateral) < 1e-9), None)
            if line is None:
                line = (lateral, [])
                group[2].append(line)
            line[1].append(p)
        self._groups = [(ux, uy, [(lat, tuple(ps)) for lat, ps in lines]) for ux, uy, lines in groups]
        self.pieces = tuple(pieces)

    def locate(self, x_front: float, y_front: float, heading: float) -> tuple[StraightPiece, float] | None:
        """(piece, SUMO lane position of the front) if a body heading `heading` with its front
        bumper at (x_front, y_front) lies on a straight piece, else None."""
        c, s = math.cos(heading), math.sin(heading)
        for ux, uy, lines in self._groups:
            if abs(s * ux - c * uy) > 1e-9 or c * ux + s * uy <= 0.0:
                continue
            lateral = y_front * ux - x_front * uy
            for lat, pieces in lines:
                if abs(lateral - lat) > 1e-6:
                    continue
                for p in pieces:
                    pos = p.ref_pos_m + ((x_front - p.x_m) * ux + (y_front - p.y_m) * uy)
                    if p.start_m <= pos <= p.end_m:
                        return p, pos
                return None
            return None
        return None


@dataclass(frozen=True, slots=True)
class RoadSettings:
    """What the adapter needs besides the SUMO command: the vehicles' body and types, and the road."""

    shape: VehicleShape      # body relative to the rear axle (SUMO's position is the front bumper)
    dt_s: float              # SUMO's step length
    route_id: str            # route of inserted vehicles
    driven_type: str         # vehicle type while SUMO drives
    placed_type: str         # vehicle type once taken over
    depart_speed_mps: float
    spacing_m: float         # front to front of an arrival behind the last vehicle on its lane
    gate: Gate
    pieces: tuple[StraightPiece, ...]
    frame: LotFrame | None = None  # where the lot lies in a wider network (poses stay in the lot's frame)


@dataclass(frozen=True)
class ApproachVehicle:
    """A vehicle SUMO drives (not yet taken over)."""

    vehicle_id: str
    pose: Pose2D            # rear-axle pose, our frame
    front_to_gate_m: float  # driving distance of the front bumper to the gate (negative once past)


@dataclass(frozen=True)
class SumoCounters:
    """SUMO's own safety statistics of the current run so far."""

    collisions: int
    teleports: int
    emergency_stops: int     # vehicles that could not stop where a stop required it
    emergency_braking: int   # decelerations beyond a vehicle type's decel


@dataclass(slots=True)
class VehicleRecord:
    """One vehicle of ours: its state and what that state needs."""

    vehicle_id: str
    state: VehicleState
    rank: int                          # insertion order: breaks ties in distance to the gate
    road: "_Road"                      # the lot (its gate, pieces, frame and types) it drives to
    entrance: Entrance | None = None   # SCHEDULED .. DRIVEN: where it was inserted (None: on a route's start)
    route_id: str = ""                 # SCHEDULED: the route it is inserted on (entrance None)
    depart_s: float = 0.0              # SCHEDULED: SUMO's depart time
    planned_pos_m: float = 0.0         # INSERTING: the lane position it waits to be inserted at
    gate_odometer_m: float = -math.inf  # DRIVEN: odometer reading at which its front reaches the gate
    max_step_m: float = 0.0            # DRIVEN: the farthest it can drive in one step
    seen: ApproachVehicle | None = None  # DRIVEN: last answer, reused while it stands
    piece: StraightPiece | None = None  # ON_LANE, CRUISING: its straight piece ...
    piece_pos_m: float = 0.0           # ... and its front's lane position there after the last placement
    placements: int = 0                # placements on that piece in a row (cruising steps without one not counted)
    speed_mps: float = 0.0             # CRUISING: the speed SUMO moves it at
    moved_step: int = -1               # the step whose moveToXY is pending (applied by the next step)
    own_type: str = ""                 # taken over: what hand_back restores
    own_speed_mode: int = 31
    own_lane_change_mode: int = LANE_CHANGE_MODE_KEEP


def open_sumo(cmd: list[str], gui: bool) -> ModuleType:
    """Start SUMO, or load the new run into the SUMO this process already runs; the API module.

    libsumo has no GUI, so sumo-gui runs through the traci package (the same API).
    """
    if gui:
        import traci

        traci.start(cmd)
        return traci
    import libsumo

    if libsumo.simulation.isLoaded():
        libsumo.load(cmd[1:])
    else:
        libsumo.start(cmd)
    return libsumo


def _moved_into(frame: LotFrame, move_to_xy):
    """moveToXY taking the lot's coordinates (front bumper, compass angle) into the network's."""
    def move(vehicle_id: str, edge: str, lane: int, x: float, y: float, angle: float, *rest) -> None:
        nx, ny, na = frame.sumo_to_net(x, y, angle)
        move_to_xy(vehicle_id, edge, lane, nx, ny, na, *rest)
    return move


_DRIVEN, _CRUISING, _INSERTING = _S.DRIVEN, _S.CRUISING, _S.INSERTING  # plain values for the hot paths


@dataclass(slots=True)
class _Road:
    """One lot's part of the adapter: its settings and what the hot paths read of them."""

    index: int
    settings: RoadSettings
    pieces: StraightPieces
    move_to_xy: object                 # moveToXY taking the lot's coordinates (its frame applied)
    frame: LotFrame | None             # None: the lot is the network (no transform)
    scheduled: list[VehicleRecord] = field(default_factory=list)  # SCHEDULED, by depart time ...
    next: int = 0                      # ... the first not given to SUMO yet
    driven: dict[str, VehicleRecord] = field(default_factory=dict)  # DRIVEN, in the order SUMO inserted them
    # Takeover checks: (step, rank, record), one per DRIVEN vehicle. It is read again only at the
    # first step it could reach the line driving at its top speed (docs/sumo.md, "Takeover from the route").
    checks: list[tuple[int, int, VehicleRecord]] = field(default_factory=list)
    line_m: float = math.nan


class SumoAdapter:
    """One run's SUMO, for every lot in it. `cmd` is SUMO's command line (binary first); the adapter
    adds its warning log. `roads`: each lot's RoadSettings (one for a lot alone); a vehicle belongs
    to the lot (road) it was inserted or adopted for, and the queries about the gate take the road's
    index."""

    def __init__(self, cmd: Sequence[str], roads: RoadSettings | Sequence[RoadSettings], gui: bool = False) -> None:
        roads = (roads,) if isinstance(roads, RoadSettings) else tuple(roads)
        self._shape = roads[0].shape
        self._dt = roads[0].dt_s
        self._warnings = SumoWarnings(roads[0].placed_type)
        try:
            self._api = api = open_sumo([*cmd, *self._warnings.options()], gui)
        except Exception:
            self._warnings.collect()  # what SUMO wrote before it gave up
            raise
        self._closed = False
        self._time_s = api.simulation.getTime()
        self._steps = 0
        veh = api.vehicle
        # Bound methods: a step calls these many times. libsumo's Python wrappers only forward to its
        # extension module; the hottest calls go there directly.
        ext = getattr(api, "_libsumo", None)
        move_to_xy = getattr(ext, "vehicle_moveToXY", veh.moveToXY)
        self._roads = []
        for k, road in enumerate(roads):
            # A lot inside a wider network: the one transform of poses to and from its coordinates.
            frame = road.frame if road.frame is not None and not road.frame.is_identity else None
            self._roads.append(_Road(k, road, StraightPieces(road.pieces),
                                     _moved_into(frame, move_to_xy) if frame is not None else move_to_xy, frame))
        self._driving_distance = getattr(ext, "vehicle_getDrivingDistance", veh.getDrivingDistance)
        self._get_position = veh.getPosition
        self._get_angle = veh.getAngle
        self._get_distance = veh.getDistance
        self._move_to = veh.moveTo
        self._set_speed = veh.setSpeed
        # once per step each (libsumo's simulationStep adds only step listeners, which are not used)
        sim = api.simulation
        self._step = getattr(ext, "simulation_step", api.simulationStep)
        self._get_time = getattr(ext, "simulation_getTime", sim.getTime)
        self._departed = getattr(ext, "simulation_getDepartedIDList", sim.getDepartedIDList)
        self._arrived = getattr(ext, "simulation_getArrivedIDList", sim.getArrivedIDList)
        self._lane_ids = api.lane.getLastStepVehicleIDs
        self._records: dict[str, VehicleRecord] = {}
        # Indexes over the records, kept by the transitions (the state lives in the record; SCHEDULED
        # and DRIVEN ones per road):
        self._inserting: dict[str, VehicleRecord] = {}  # INSERTING
        self._leaving: list[VehicleRecord] = []         # REMOVING
        self._routes: set[str] = set()   # routes added by `reenter`

    # ------------------------------------------------------------------ records
    @property
    def time_s(self) -> float:
        """SUMO's simulation time after the last step (s), rounded to 1 ns."""
        return self._time_s

    @property
    def api(self) -> ModuleType:
        """This run's libsumo (or traci) module, for the street-level queries of sumo/streets.py."""
        return self._api

    def state_of(self, vehicle_id: str) -> VehicleState | None:
        """A vehicle's state, or None if it is not one of ours (the adapter leaves it alone)."""
        rec = self._records.get(vehicle_id)
        return None if rec is None else rec.state

    def _record(self, vehicle_id: str, verb: Verb) -> VehicleRecord:
        rec = self._records.get(vehicle_id)
        if rec is None or rec.state not in LEGAL_FROM[verb]:
            check_transition(vehicle_id, None if rec is None else rec.state, verb)
        return rec

    # ------------------------------------------------------------------ insert and step
    def insert(self, vehicle_id: str, entrance: Entrance, depart_s: float, road: int = 0) -> None:
        """SUMO inserts this vehicle at `depart_s` on `entrance` (of lot `road`), behind the last
        vehicle there.

        It is given to SUMO during the step before its depart time, with the lane position
        computed then (`_entry_position`), and SUMO drives it from its insertion on."""
        self._schedule(VehicleRecord(vehicle_id, _S.SCHEDULED, len(self._records), self._roads[road],
                                     entrance=entrance, depart_s=float(depart_s)))

    def insert_on_route(self, vehicle_id: str, route_id: str, depart_s: float, road: int = 0) -> None:
        """SUMO inserts this vehicle (bound for lot `road`) at `depart_s` at the start of a route
        (known to SUMO) and drives it."""
        self._schedule(VehicleRecord(vehicle_id, _S.SCHEDULED, len(self._records), self._roads[road],
                                     route_id=route_id, depart_s=float(depart_s)))

    def _schedule(self, rec: VehicleRecord) -> None:
        if rec.vehicle_id in self._records:
            check_transition(rec.vehicle_id, self._records[rec.vehicle_id].state, Verb.INSERT)
        self._records[rec.vehicle_id] = rec
        road = rec.road
        insort(road.scheduled, rec, lo=road.next, key=lambda r: (r.depart_s, r.rank))

    def adopt(self, vehicle_id: str, road: int = 0, vehicle_class: str | None = None,
              route: Sequence[str] = ()) -> None:
        """A vehicle SUMO drives that is not ours becomes ours (DRIVEN), bound for lot `road`: a takeover
        candidate from now on. With `vehicle_class` it takes that class first (its type's own copy), and
        with `route` its stops are dropped and it drives that route from its current edge on."""
        if vehicle_id in self._records:
            check_transition(vehicle_id, self._records[vehicle_id].state, Verb.INSERT)
        veh = self._api.vehicle
        if vehicle_class is not None:
            veh.setVehicleClass(vehicle_id, vehicle_class)
        if route:
            for i in reversed(range(len(veh.getStops(vehicle_id)))):
                veh.replaceStop(vehicle_id, i, "")
            veh.setRoute(vehicle_id, list(route))
        rec = VehicleRecord(vehicle_id, _S.INSERTING, len(self._records), self._roads[road])
        self._records[vehicle_id] = rec
        self._inserting[vehicle_id] = rec
        self._start_driving(rec, self._get_distance(vehicle_id))

    def keep_lane(self, vehicle_id: str, type_id: str) -> None:
        """A vehicle SUMO drives for us changes no lane on SUMO's own initiative from now on, and takes
        the type `type_id` (the lot's roads: driveway.py)."""
        self._drive(vehicle_id, LANE_CHANGE_MODE_KEEP, type_id)

    def drive_as_sumo(self, vehicle_id: str, type_id: str) -> None:
        """A vehicle SUMO drives for us changes lanes as SUMO's own do from now on, and takes the type
        `type_id` (past the lot's roads, in the streets)."""
        self._drive(vehicle_id, LANE_CHANGE_MODE_SUMO, type_id)

    def _drive(self, vehicle_id: str, lane_change_mode: int, type_id: str) -> None:
        self._record(vehicle_id, Verb.DRIVE)
        veh = self._api.vehicle
        veh.setLaneChangeMode(vehicle_id, lane_change_mode)
        veh.setType(vehicle_id, type_id)

    def _add_due(self, road: _Road) -> None:
        """Give SUMO the vehicles of a lot that depart during the coming step, at the back of their lane.

        The position is computed here rather than with SUMO's departPos "last", which puts a vehicle
        at the lane's end whenever the lane happens to be empty at insertion. One that does not fit
        yet waits in SUMO's insertion backlog, retried every step at that position.
        """
        due = self._time_s + self._dt * 1.5
        veh = self._api.vehicle
        settings = road.settings
        scheduled = road.scheduled
        while road.next < len(scheduled) and scheduled[road.next].depart_s < due:
            rec = scheduled[road.next]
            road.next += 1
            if rec.state is not _S.SCHEDULED:
                continue  # removed before it was due
            entrance = rec.entrance
            if entrance is None:  # at the start of its route, where SUMO finds room
                veh.add(rec.vehicle_id, rec.route_id, typeID=settings.driven_type, depart=repr(rec.depart_s),
                        departLane="best", departPos="base", departSpeed="max")
                rec.state = _S.INSERTING
                self._inserting[rec.vehicle_id] = rec
                continue
            rec.planned_pos_m = pos = self._entry_position(entrance, settings.spacing_m)
            veh.add(rec.vehicle_id, settings.route_id, typeID=settings.driven_type, depart=repr(rec.depart_s),
                    departLane=str(entrance.lane_index), departPos=repr(pos),
                    departSpeed=repr(float(settings.depart_speed_mps)))
            veh.setLaneChangeMode(rec.vehicle_id, LANE_CHANGE_MODE_KEEP)
            rec.state = _S.INSERTING
            self._inserting[rec.vehicle_id] = rec

    def _entry_position(self, entrance: Entrance, spacing: float) -> float:
        """Front-bumper lane position for a new arrival on `entrance` (m): `spacing` behind every
        vehicle on the lane (ours or not) and every one of ours still waiting to be inserted there."""
        pos = entrance.entry_pos_m
        lane_pos = self._api.vehicle.getLanePosition
        for vid in self._lane_ids(entrance.lane_id):
            pos = min(pos, lane_pos(vid) - spacing)
        for rec in self._inserting.values():
            if rec.entrance is entrance:
                pos = min(pos, rec.planned_pos_m - spacing)
        return max(pos, self._shape.length_m)

    def step(self) -> None:
        """One simulationStep: inserts due vehicles first (every lot's: the further lots', then the
        first's), applies pending removals after."""
        for road in self._roads[1:]:
            self._add_due(road)
        self._add_due(self._roads[0])
        self._step()
        self._after_step()

    def _after_step(self) -> None:
        self._steps += 1
        # read once per step (callers ask often), without the float noise of repeated dt additions
        self._time_s = round(self._get_time(), 9)
        if self._leaving:
            for rec in self._leaving:
                self._api.vehicle.remove(rec.vehicle_id, REMOVE_PARKING)
                rec.state = _S.REMOVED
            self._leaving.clear()
        records = self._records
        for vid in self._departed():
            rec = records.get(vid)
            if rec is not None and rec.state is _INSERTING:  # others: not ours, left alone
                self._start_driving(rec)
        for vid in self._arrived():  # SUMO ended its route (SUMO alone, or handed back)
            rec = records.get(vid)
            if rec is not None:
                rec.road.driven.pop(vid, None)
                rec.state = _S.REMOVED

    def _start_driving(self, rec: VehicleRecord, odometer_m: float = 0.0) -> None:
        """INSERTING -> DRIVEN: SUMO inserted it. Its driving distance to the gate along its route
        (odometer 0 at insertion) and its top speed schedule its first takeover check."""
        vid = rec.vehicle_id
        del self._inserting[vid]
        rec.state = _DRIVEN
        road = rec.road
        road.driven[vid] = rec
        gate = road.settings.gate
        to_gate = self._driving_distance(vid, gate.edge_id, gate.pos_m)
        if to_gate == INVALID_DISTANCE:
            return  # the gate is not ahead on its route: never due
        rec.gate_odometer_m = to_gate + odometer_m
        rec.max_step_m = max(self._api.vehicle.getMaxSpeed(vid) * self._dt * (1.0 + 1e-9) + 1e-9, 1e-9)
        heapq.heappush(road.checks, (self._steps, rec.rank, rec))

    # ------------------------------------------------------------------ vehicles SUMO drives
    def _to_gate(self, rec: VehicleRecord) -> float:
        """Distance of the front bumper to the gate: SUMO's driving distance along the route at
        insertion less the odometer since (one getter; negative once past the gate). It equals
        SUMO's current driving distance to about 1e-13 m while the vehicle keeps its route; the
        reference runs and run folders are made with it, so it stays the one measure."""
        return rec.gate_odometer_m - self._get_distance(rec.vehicle_id)

    def due_for_takeover(self, line_m: float, road: int = 0) -> list[ApproachVehicle]:
        """Vehicles SUMO drives for lot `road` whose front is at most line_m before its gate (SUMO's
        driving distance along the vehicle's route, `getDrivingDistance`), nearest first.

        A vehicle is read only from the first step at which it could be there at its top speed,
        so a step reads about one distance per lane head standing at the line, whatever the
        traffic around (docs/sumo.md)."""
        lot = self._roads[road]
        heap = lot.checks
        now = self._steps
        if line_m != lot.line_m:  # a new line: check everyone now
            lot.line_m = line_m
            for i, (_, seq, rec) in enumerate(heap):
                heap[i] = (now, seq, rec)
            heapq.heapify(heap)
        due: list[tuple[VehicleRecord, float]] = []
        distance, edge, pos = self._driving_distance, lot.settings.gate.edge_id, lot.settings.gate.pos_m
        while heap and heap[0][0] <= now:
            _, seq, rec = heap[0]
            if rec.state is not _DRIVEN:
                heapq.heappop(heap)  # taken over or gone since it was scheduled
                continue
            # decided by SUMO's driving distance along the vehicle's current route
            route_m = distance(rec.vehicle_id, edge, pos)
            if route_m == INVALID_DISTANCE:  # past the gate
                route_m = self._to_gate(rec)
            slack = route_m - line_m
            if slack <= 0.0:
                due.append((rec, self._to_gate(rec)))
                wait = 1
            else:
                wait = int(slack / rec.max_step_m) or 1
            # one entry per vehicle, its sequence number its own: no two entries compare equal
            heapq.heapreplace(heap, (now + wait, seq, rec))
        return self._approach_vehicles(due) if due else []

    def approaching(self, road: int = 0) -> list[ApproachVehicle]:
        """Every vehicle SUMO drives for lot `road` (DRIVEN), nearest to its gate first."""
        return self._approach_vehicles([(rec, self._to_gate(rec)) for rec in self._roads[road].driven.values()])

    def _approach_vehicles(self, vehicles: Iterable[tuple[VehicleRecord, float]]) -> list[ApproachVehicle]:
        out = []
        front_m = self._shape.front_m
        for rec, to_gate in vehicles:
            last = rec.seen
            if last is not None and last.front_to_gate_m == to_gate:
                out.append(last)
                continue
            e = rec.entrance
            if e is not None and 0.0 <= to_gate <= e.straight_m:  # on its entrance lane's straight stretch
                back = to_gate + front_m
                h = e.gate_heading_rad
                pose = Pose2D(e.gate_x_m - back * math.cos(h), e.gate_y_m - back * math.sin(h), h)
            else:
                pose = self.pose_of(rec.vehicle_id)
            rec.seen = av = ApproachVehicle(rec.vehicle_id, pose, to_gate)
            out.append(av)
        out.sort(key=lambda v: (v.front_to_gate_m, self._records[v.vehicle_id].rank))
        return out

    def outside_distances(self, road: int = 0) -> list[tuple[str, float]]:
        """(vehicle, driving distance of its front to the gate) of every vehicle SUMO drives for lot
        `road`, in the order SUMO inserted them: cheaper than `approaching` when every one is needed."""
        to_gate = self._to_gate
        return [(vid, to_gate(rec)) for vid, rec in self._roads[road].driven.items()]

    # ------------------------------------------------------------------ take over, place, hand back
    def take_over(self, vehicle_id: str) -> None:
        """From now on the caller places this vehicle; SUMO neither moves nor checks it by minGap.

        A vehicle SUMO drives that is not ours yet (not inserted by us) becomes ours here."""
        rec = self._records.get(vehicle_id)
        veh = self._api.vehicle
        if rec is None:
            if vehicle_id not in veh.getIDList():
                check_transition(vehicle_id, None, Verb.TAKE_OVER)
            rec = self._records[vehicle_id] = VehicleRecord(vehicle_id, _S.HANDED_BACK, len(self._records),
                                                            self._roads[0])
        elif rec.state not in LEGAL_FROM[Verb.TAKE_OVER]:
            check_transition(vehicle_id, rec.state, Verb.TAKE_OVER)
        rec.road.driven.pop(vehicle_id, None)
        rec.seen = None
        rec.own_type = veh.getTypeID(vehicle_id)
        rec.own_speed_mode = veh.getSpeedMode(vehicle_id)
        rec.own_lane_change_mode = veh.getLaneChangeMode(vehicle_id)
        veh.setSpeedMode(vehicle_id, SPEED_MODE_PLACED)
        veh.setLaneChangeMode(vehicle_id, LANE_CHANGE_MODE_KEEP)
        veh.setType(vehicle_id, rec.road.settings.placed_type)
        rec.state = _S.TAKEN_OVER

    def place(self, vehicle_id: str, pose: Pose2D, on_lane: bool) -> None:
        """Put a taken-over vehicle at a rear-axle pose at the end of the next step.

        on_lane: it drives along its lane (on a straight piece SUMO moves it along the lane); else
        it maneuvers. Off the straight pieces it is placed exactly, off the road. Call once per
        step per placed vehicle.
        """
        rec = self._records.get(vehicle_id)
        if rec is None or rec.state not in _OURS_ON_ROAD:  # inlined _record: called for most vehicles each step
            rec = self._record(vehicle_id, Verb.PLACE)
        x, y, angle = pose_to_sumo(pose, self._shape)
        hit = rec.road.pieces.locate(x, y, pose.heading) if on_lane else None
        if hit is None:
            self._place_xy(rec, x, y, angle)
            return
        piece, pos = hit
        last_pos = rec.piece_pos_m
        runs = rec.placements + 1 if rec.piece is piece else 1
        rec.piece, rec.piece_pos_m, rec.placements = piece, pos, runs
        if runs > FAST_AFTER_PLACEMENTS:
            dt = self._dt
            speed = (pos - last_pos) / dt
            start = pos - speed * dt
            if speed >= 0.0 and start >= 0.0:
                if rec.state is _CRUISING and abs(rec.speed_mps - speed) < 1e-9 \
                        and abs(last_pos + speed * dt - pos) < 1e-6:
                    # Same piece, same speed, and SUMO's own step (speed mode 0: exactly speed * dt)
                    # takes it where it must be: no command needed.
                    rec.speed_mps = speed
                    return
                # Put it where it was and give it the speed that takes it to the new position in
                # this step, so followers see its true speed.
                self._move_to(vehicle_id, piece.lane_id, start)
                self._set_speed(vehicle_id, speed)
                rec.state = _CRUISING
                rec.speed_mps = speed
                return
        # The first placements on this piece go through moveToXY, which maps the vehicle and zeroes
        # its lateral offset and lateral speed (after a curve the front bumper is off the lane's
        # centre line; moveTo right after that misplaces it once).
        self._stop_cruising(rec)
        rec.state = _S.ON_LANE
        rec.moved_step = self._steps
        rec.road.move_to_xy(vehicle_id, "", -1, x, y, angle, KEEP_ROUTE_ON_LANE)

    def _stop_cruising(self, rec: VehicleRecord) -> None:
        if rec.state is _CRUISING:
            self._set_speed(rec.vehicle_id, -1.0)  # back to the speed moveToXY implies

    def exact_placements(self, poses: np.ndarray) -> list[tuple[float, float, float]]:
        """SUMO placements of rear-axle poses (M, 3) for `place_exact`: a maneuver's, converted once."""
        return poses_to_sumo(poses, self._shape)

    def place_exact(self, vehicle_id: str, placement: tuple[float, float, float]) -> None:
        """`place` of a maneuvering vehicle (off the lane) at a placement of `exact_placements`."""
        rec = self._records.get(vehicle_id)
        if rec is None or rec.state not in _OURS_ON_ROAD:
            rec = self._record(vehicle_id, Verb.PLACE)
        x, y, angle = placement
        self._place_xy(rec, x, y, angle)

    def _place_xy(self, rec: VehicleRecord, x: float, y: float, angle: float) -> None:
        self._stop_cruising(rec)
        rec.piece = None
        rec.state = _S.PLACED
        rec.moved_step = self._steps
        rec.road.move_to_xy(rec.vehicle_id, "", -1, x, y, angle, KEEP_ROUTE_FREE, OFF_ROAD_MATCH_M)

    def keeps_cruising(self, vehicle_id: str, moved_m: float) -> bool:
        """The cheap form of `place` for a vehicle that moved `moved_m` along its lane since its last
        placement: True if SUMO's own step already takes it there (it cruises on a straight piece at
        exactly that speed, and stays on the piece), so nothing needs to be sent; else False and
        the caller places it."""
        rec = self._records.get(vehicle_id)
        if rec is None:
            check_transition(vehicle_id, None, Verb.PLACE)
        if rec.state is not _CRUISING:
            return False
        speed = rec.speed_mps
        if moved_m == 0.0 and speed == 0.0:
            return True  # it stands where it stood
        if abs(speed * self._dt - moved_m) > 1e-9:
            return False
        pos = rec.piece_pos_m + moved_m
        if pos > rec.piece.end_m - 1e-6:
            return False  # it may leave the piece: let `place` locate it
        rec.piece_pos_m = pos
        return True

    def reenter(self, vehicle_id: str, route_id: str, edges: Sequence[str], lane_index: int, pos_m: float,
                speed_mps: float, type_id: str | None = None, road: int = 0) -> None:
        """A vehicle that is not on SUMO's road (it left it, or never was there) enters it now on a route of
        its own (added on first use) at a front-bumper lane position and speed, and SUMO drives it until
        its route ends (of type `type_id`, default the driven type). It never reaches the gate, so it is
        never due for takeover."""
        rec = self._records.get(vehicle_id)
        if rec is not None and rec.state is not _S.REMOVED:
            check_transition(vehicle_id, rec.state, Verb.INSERT)
        if route_id not in self._routes:
            self._api.route.add(route_id, list(edges))
            self._routes.add(route_id)
        veh = self._api.vehicle
        lot = self._roads[road]
        veh.add(vehicle_id, route_id, typeID=type_id or lot.settings.driven_type, depart="now",
                departLane=str(lane_index), departPos=repr(float(pos_m)), departSpeed=repr(float(speed_mps)))
        veh.setLaneChangeMode(vehicle_id, LANE_CHANGE_MODE_KEEP)
        rec = VehicleRecord(vehicle_id, _S.INSERTING, len(self._records), lot, planned_pos_m=float(pos_m))
        self._records[vehicle_id] = rec
        self._inserting[vehicle_id] = rec

    def hand_back(self, vehicle_id: str) -> None:
        """SUMO drives this vehicle again, with the type, speed mode and lane-change mode it had
        when it was taken over. It stays ours (HANDED_BACK) and can be taken over again."""
        rec = self._record(vehicle_id, Verb.HAND_BACK)
        veh = self._api.vehicle
        veh.setSpeed(vehicle_id, -1.0)
        veh.setType(vehicle_id, rec.own_type)
        veh.setSpeedMode(vehicle_id, rec.own_speed_mode)
        veh.setLaneChangeMode(vehicle_id, rec.own_lane_change_mode)
        rec.piece = None
        rec.state = _S.HANDED_BACK

    def remove(self, vehicle_id: str) -> None:
        """The vehicle leaves SUMO (a parked one leaves SUMO's road).

        If it was placed in this step it is shown there for that step and removed right after
        it: SUMO warns about removing a vehicle whose moveToXY is still pending.
        """
        rec = self._record(vehicle_id, Verb.REMOVE)
        rec.road.driven.pop(vehicle_id, None)
        self._inserting.pop(vehicle_id, None)
        if rec.state is _S.SCHEDULED:
            rec.state = _S.REMOVED  # SUMO never heard of it
        elif rec.moved_step == self._steps:
            rec.state = _S.REMOVING
            self._leaving.append(rec)
        else:
            self._api.vehicle.remove(vehicle_id, REMOVE_PARKING)
            rec.state = _S.REMOVED

    # ------------------------------------------------------------------ queries
    def expected_vehicles(self) -> int:
        """Vehicles on the road or still to be inserted (0 once every one has left the network)."""
        return self._api.simulation.getMinExpectedNumber() + sum(len(r.scheduled) - r.next for r in self._roads)

    def is_off_road(self, vehicle_id: str) -> bool:
        """Whether SUMO has this vehicle off its lanes (placed beside them by moveToXY)."""
        return self._api.vehicle.getLaneID(vehicle_id) == ""

    def pose_of(self, vehicle_id: str) -> Pose2D:
        """SUMO's current pose of any vehicle on the road, as a rear-axle pose."""
        x, y = self._get_position(vehicle_id)
        angle = self._get_angle(vehicle_id)
        rec = self._records.get(vehicle_id)
        frame = rec.road.frame if rec is not None else self._roads[0].frame
        if frame is not None:
            x, y, angle = frame.sumo_to_lot(x, y, angle)
        return sumo_to_pose(x, y, angle, self._shape)

    def counters(self) -> SumoCounters:
        """Collisions, teleports and emergency stops/brakings so far (SUMO's statistics)."""
        get = self._api.simulation.getParameter
        return SumoCounters(int(get("", "stats.safety.collisions")), int(get("", "stats.teleports.total")),
                            int(get("", "stats.safety.emergencyStops")),
                            int(get("", "stats.safety.emergencyBraking")))

    def close(self) -> None:
        """End the run (idempotent).

        A run that ends early (stalled, timed out) leaves vehicles of ours on the road: they are
        removed first, after one more step that applies pending moves, so that SUMO neither warns
        about them nor carries them into the next run of this process. Others are left alone.
        """
        if not self._closed:
            self._closed = True
            ours = [rec for rec in self._records.values() if rec.state in _ON_ROAD]
            if ours:
                if any(rec.moved_step == self._steps for rec in ours):
                    self._step()
                on_road = set(self._api.vehicle.getIDList())
                for vid in sorted(rec.vehicle_id for rec in ours if rec.vehicle_id in on_road):
                    self._api.vehicle.remove(vid, REMOVE_PARKING)
            self._api.close()
            self._warnings.collect()

    @property
    def unexpected_warnings(self) -> list[str]:
        """SUMO's warnings of the run but the expected one (messages.py), once closed; they also
        went to stderr."""
        return list(self._warnings.unexpected)
