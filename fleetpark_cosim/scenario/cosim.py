"""A co-simulated run of the lot inside the user's scenario (docs/scenarios.md).

The loop is the lot's (cosim.CoSimulation) with these differences:
- fleet vehicles enter the network at origin edges at their Poisson arrival times, and SUMO routes
  them through the streets to the lot; vehicles of the user's demand bound for the lot (a stop at
  one of its parkingAreas, or a type of scenario.fleet_vtypes) join the fleet when they depart;
- a fleet vehicle arrives (its task time starts) when it reaches the lot's approach, where it heads
  for its lane; it is taken over in the lane it is in;
- the run goes on after the last vehicle parked until the background has left the network;
- where vehicles leave, a vehicle past the outlet drives on through the streets to its destination
  (leaving.py), and the run goes on until it is there;
- it also logs the spillback, every fleet vehicle's trip (and trip out), and the background's trips.
"""

from __future__ import annotations

import tempfile
import xml.etree.ElementTree as ET
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd

from .. import seed_streams
from ..arrivals import Arrival
from ..capture import EXPLICIT
from ..config import ScenarioConfig
from ..context import LotContext
from ..agents import Agent
from ..cosim import CoSimulation, RunStatus
from ..fleet import ASKED_TO_LEAVE, FleetVehicle, Phase
from ..frames import Event, EventKind, Mode
from ..geometry import Pose2D
from ..layout import LaneId, ParkPose
from ..outputs import VehicleRecord
from ..sumo.adapter import RoadSettings, SumoAdapter
from ..sumo.lot_mapping import LotMapping, build_lot_mapping, road_settings
from ..sumo.network import APPROACH_EDGE, EXIT_EDGE, VehicleTypeId, aisle_edge, lane_from_sumo_index, lot_edges, sumo_lane_index
from ..sumo.seed import sumo_seed
from ..sumo.streets import Streets
from .errors import ScenarioError
from .leaving import ORIGINS_WITH_PIECEWISE_CHILD, TripsOut, assign_destinations, child_stream, draw_edges, exit_route_id
from .joiners import twin_type
from .measures import LoadedVehicles, SpillbackLog, background_summary, read_exit_trips, read_statistics, read_tripinfo
from .driveway import access_edge, access_edges, driveway_edges, egress_edge, exit_route_head, lot_route
from .merge import DRIVEWAY_TYPE, STREET_TYPE
from .prepare import PreparedScenario, scenario_command, statistics_path

_EXPECTED, _HANDED_BACK = Phase.EXPECTED, Phase.HANDED_BACK
TRIP_COLUMNS = ["vehicle_id", "origin", "depart_s", "arrival_s", "enter_lot_s", "parked_s", "street_s", "trip_s"]
# where vehicles leave, each trip goes on: the request to leave, the outlet, SUMO's insertion on the
# exit road and its arrival at the destination (docs/scenarios.md, "Vehicles that leave")
TRIP_OUT_COLUMNS = ["destination", "request_s", "outlet_s", "time_to_leave_s", "sumo_depart_s", "destination_s",
                    "trip_out_s", "arrival_edge", "trip_out_time_loss_s"]
BACKGROUND_BATCH_STEPS = 1000  # the recording's background positions go out in batches of steps


def origin_stream(seed: int, piecewise: bool = False) -> np.random.Generator:
    """The origins' own stream: one more child of the run seed's SeedSequence than arrivals.STREAMS,
    so that the lot's draws (occupancy, arrival times, lanes, poses) are those of the lot alone. A
    piecewise demand draws its arrival times from that child (demand.py): the origins then take
    the first child no stream uses."""
    if piecewise:
        return child_stream(seed, ORIGINS_WITH_PIECEWISE_CHILD)
    return seed_streams.origins(seed)


def draw_origins(origins: list[tuple[str, float]], n: int, seed: int, piecewise: bool = False) -> list[str]:
    return draw_edges(origins, n, origin_stream(seed, piecewise))


def prefixed_mapping(mapping: LotMapping, prefix: str) -> LotMapping:
    """A further lot's mapping: its SUMO lane and edge ids carry its prefix."""
    if not prefix:
        return mapping
    return LotMapping({lane: replace(e, lane_id=prefix + e.lane_id) for lane, e in mapping.entrances.items()},
                      replace(mapping.gate, edge_id=prefix + mapping.gate.edge_id),
                      tuple(replace(pc, lane_id=prefix + pc.lane_id) for pc in mapping.pieces),
                      {prefix + lane_id: key for lane_id, key in mapping.aisle_lanes.items()})


def route_id(origin: str, lane: LaneId) -> str:
    return f"fleet_from_{origin}_{lane.value}"


class StreetCoSimulation(CoSimulation):
    """One run of the lot in a wider network (module docstring)."""

    def __init__(self, cfg: ScenarioConfig, ctx: LotContext, prepared: PreparedScenario, detailed: bool,
                 recorder=None, gui: bool = False, site: int = 0) -> None:
        # which lot of the merged network this is: 0 the config's own, else one of scenario.more_lots,
        # whose SUMO ids (and vehicle ids) carry its prefix
        self.prefix, self.frame, self.parking = prepared.merged.site(site)
        # the scenario's own clock: arrivals start at its begin, and its end ends the run
        super().__init__(cfg, ctx, detailed, recorder, begin_s=prepared.user.begin_s, end_s=prepared.user.end_s,
                         vehicle_prefix=self.prefix)
        self.gui = gui  # SUMO in sumo-gui through traci (libsumo has no GUI), to watch the run live
        sc = cfg.scenario
        assert sc is not None
        self.prepared = prepared
        self.junction = sc.junction if site == 0 else prepared.configs[0].scenario.more_lots[site - 1].junction
        vehicles = self.vehicles   # the fleet: arrivals, those parked at the start, and those that join it
        origins = draw_origins(prepared.lot_origins[site], len(self.arrivals), cfg.run.seed,
                               cfg.demand.profile == "piecewise")
        for a, origin in zip(self.arrivals, origins):
            vehicles[a.vehicle_id].origin = origin
        # vehicles that leave (docs/scenarios.md): where each drives to, and its trip there
        self.trips_out = TripsOut()
        if self.day is not None:
            start = [p.vehicle_id for p in self.day.parked_at_start]
            destinations = assign_destinations({a.vehicle_id: vehicles[a.vehicle_id].origin for a in self.arrivals},
                                               start, prepared.destinations, prepared.lot_origins[site], cfg.run.seed)
            for vid, dest in destinations.items():
                vehicles[vid].destination = dest
        # (destination, lane on the exit road) -> the route from the exit road there
        self._exit_routes: dict[tuple[str, LaneId], list[str]] = {}
        # handed to SUMO and not yet in the streets (on the exit road, then the egress road): SUMO keeps
        # their lanes
        self._handed: dict[str, FleetVehicle] = {}
        for fv in self.vehicles.values():
            fv.row.arrival_s = None            # set when it reaches the approach
        self.spillback = SpillbackLog(sc.queue_gap_m, cfg.vehicle.length_m, cfg.lot.takeover_before_gate_m)
        self._sample_every = max(1, round(sc.queue_sample_s / cfg.timing.dt_s))
        # vehicles of scenario.fleet_vtypes join the config's own lot, whatever their stops
        # (SUMO loads them as their fleet-class twins, joiners.py)
        self._lot_vtypes = {twin_type(t) for t in sc.fleet_vtypes} if site == 0 else set()
        self._vtypes_elsewhere = set() if site == 0 else {twin_type(t) for t in sc.fleet_vtypes}
        self._lot_areas: set[str] = set()
        self._lot_edges = {self.prefix + e.edge_id for e in lot_edges(ctx.lot)}
        self._driveway = driveway_edges(ctx.lot, self.prefix)
        self._approach = self.prefix + APPROACH_EDGE
        self._accesses = access_edges(self.prefix)
        self._first_aisle = self.prefix + aisle_edge(self.entrance_aisle.section)
        self._tmp = tempfile.TemporaryDirectory(prefix="fleetpark-scenario-")
        self.tripinfo = Path(self._tmp.name) / "tripinfo.xml"
        self.loaded = LoadedVehicles()
        self.persons: dict = {}
        self.all_fleet: set[str] = set()   # every lot's fleet (set when the run ends)
        self.background = pd.DataFrame()
        self.streets: Streets | None = None
        self.other_fleets: tuple[dict[str, FleetVehicle], ...] = ()  # the other lots' fleets in the same SUMO
        #                                                              (run_together)
        self._background_t: list[float] = []        # the recording's background steps not sent yet
        self._background_xy: list[np.ndarray] = []

    @property
    def records_streets(self) -> bool:
        """The first lot's recording draws the streets and the background (once for every lot)."""
        return self.road == 0

    # ------------------------------------------------------------------ SUMO
    def road_settings(self) -> RoadSettings:
        """This lot's part of the run's one SUMO adapter: its gate, pieces, frame and types."""
        cfg, p = self.cfg, self.prefix
        mapping = prefixed_mapping(build_lot_mapping(cfg, self.ctx.lot, self.prepared.lefthand), p)
        return replace(road_settings(cfg, mapping), driven_type=p + STREET_TYPE,
                       placed_type=p + VehicleTypeId.PLACED.value, frame=self.frame)

    def attach(self, adapter: SumoAdapter, road: int) -> None:
        """This lot on the run's SUMO, as the adapter's road `road`: its routes and its fleet given to SUMO.
        Road 0's loop steps SUMO; the other lots' loops step after it on the same step."""
        self.bridge, self.road, self.steps_sumo = adapter, road, road == 0
        p = self.prefix
        self.streets = streets = Streets(adapter.api)
        self.loaded.note(streets.loaded(), streets.vehicle_class)   # those SUMO loaded as it started
        # a vehicle's lane is its route's branch of the driveway (driveway.py); under 1L every
        # arrival's lane is the open one
        lot = self.ctx.lot
        vehicles = self.vehicles
        for origin, lane in sorted({(vehicles[a.vehicle_id].origin, a.lane) for a in self.arrivals}):
            edges = streets.route_edges(origin, p + access_edge(lane), p + STREET_TYPE)
            if not edges:
                raise ScenarioError(f"scenario.origins: no route from {origin!r} to the lot")
            streets.add_route(p + route_id(origin, lane), edges + lot_route(lot, p, lane)[1:])
        for a in sorted(self.arrivals, key=lambda a: a.t_s):
            adapter.insert_on_route(a.vehicle_id, p + route_id(vehicles[a.vehicle_id].origin, a.lane), a.t_s,
                                    road=road)
        for dest in sorted({fv.destination for fv in vehicles.values() if fv.destination is not None}):
            for lane in LaneId:
                edges = streets.route_edges(p + egress_edge(lane), dest, p + STREET_TYPE)
                if not edges:
                    raise ScenarioError(f"scenario.destinations: no route from the lot to {dest!r}")
                self._exit_routes[(dest, lane)] = exit_route_head(p, lane) + edges[1:]
        self._lot_areas = {el.attrib["id"] for el in ET.parse(self.parking).getroot().iter("parkingArea")}
        if self.recorder is not None:
            self._log_static_spots()
            if self.records_streets:
                self.recorder.log_streets(self._street_lanes())

    def run(self, net=None) -> None:
        """This lot alone in the scenario (`net` is the lot-alone run's and unused: the merged network
        is the prepared scenario's)."""
        run_together([self])

    def _busy(self) -> bool:
        """The lot's work, and until the background has left the network."""
        return super()._busy() or self.bridge.expected_vehicles() > 0

    def end(self) -> None:
        """After SUMO closed: the last captured steps, and the run's status and waits."""
        if self.capture is not None:
            self.capture.drop_unfinished_step()
            self._hand_over_capture()
        if self.recorder is not None and self.records_streets:
            self._send_background()
        if self.status is RunStatus.COMPLETED and self.n_parked < len(self.arrivals):
            self.status = RunStatus.TIMEOUT
        for vid, wait_s in self.controller.active_waits_s().items():
            self.vehicles[vid].row.wait_s = wait_s

    def note_trips(self, background: pd.DataFrame, persons: dict, fleet: set[str], tripinfo: Path) -> None:
        """After the run: the background's trips and persons (every lot's fleet left out), and this
        lot's trips out as SUMO's tripinfo `tripinfo` has them."""
        self.background, self.persons, self.all_fleet = background, persons, fleet
        if self.trips_out.trips:
            self.trips_out.sumo = read_exit_trips(tripinfo, set(self.trips_out.trips), self.prefix + EXIT_EDGE)

    # ------------------------------------------------------------------ arrivals through the streets
    def _note_arrivals(self, t: float, events: list[Event]) -> None:
        """Vehicles of the user's demand bound for the lot join the fleet when they depart; a fleet
        vehicle arrives at the lot when it is first seen on the approach."""
        streets = self.streets
        assert streets is not None
        vehicles = self.vehicles
        self.loaded.note(streets.loaded(), streets.vehicle_class)
        if self._lot_vtypes or self._lot_areas:
            for vid in streets.departed():
                if vid in vehicles:
                    continue
                vtype = streets.type_of(vid)
                if vtype in self._lot_vtypes or (vtype not in self._vtypes_elsewhere
                                                 and any(s in self._lot_areas for s in streets.stops_at(vid))):
                    self._join_fleet(vid, t)
        for access in self._accesses:
            for vid in streets.on_edge(access):
                fv = vehicles.get(vid)
                if fv is not None and not fv.keeps_lane:
                    fv.keeps_lane = True
                    self.bridge.keep_lane(vid, self.prefix + DRIVEWAY_TYPE)   # no lane changes (driveway.py)
        for vid in streets.on_edge(self._approach):
            fv = vehicles.get(vid)
            if fv is not None and fv.phase is _EXPECTED:   # it arrives: its priority its order of arrival here
                fv.phase = Phase.OUTSIDE
                fv.arrival = replace(fv.arrival, index=self.n_arrived)
                fv.row.arrival_s = t
                events.append(Event(t, vid, EventKind.ARRIVED, f"lane={self.ctx.lot.lane_name(fv.lane)}"))
                self.n_arrived += 1
        if self.trips_out.driving:  # vehicles that left the lot, on their way to their destinations
            arrived = streets.arrived()
            self.trips_out.note(t, streets.departed(), arrived)
            for vid in arrived:
                fv = vehicles.get(vid)
                if fv is not None and fv.phase is _HANDED_BACK:
                    fv.phase = Phase.GONE
        if self._handed:
            self._past_exit_road()
        if self.day is not None:
            self.controller.set_outside_bits(self._exit_road_bits())
        if round(t / self.cfg.timing.dt_s) % self._sample_every == 0:
            self._sample_queue(t)
        if self.recorder is not None and self.records_streets:
            frame = self.frame
            xy = [frame.point_to_lot(x, y) for x, y in streets.positions((vehicles, *self.other_fleets))]
            self._background_t.append(t)
            self._background_xy.append(np.array(xy, dtype=float).reshape(-1, 2))
            if len(self._background_t) >= BACKGROUND_BATCH_STEPS:
                self._send_background()

    def _join_fleet(self, vid: str, t: float) -> None:
        """A vehicle of the user's demand bound for the lot: routed there from where it departs, ours
        from now on; its lane and pose drawn like an arrival's, from a stream of its own (the run seed
        and its index), so the lot's arrivals keep their draws. Once the fleet would outnumber the
        free spots, a vehicle bound for the lot stays background."""
        streets = self.streets
        if len(self.arrivals) >= self.cfg.lot.initially_free:
            return  # no free spot left for it: it stays background
        here = streets.road(vid)
        i = len(self.arrivals)
        draw = seed_streams.street_vehicle(self.cfg.run.seed, i).random(2)
        arr = self.cfg.arrivals
        lane = LaneId.LEFT if (self.cfg.policy.lanes == 2 and draw[0] < arr.left_lane_probability) or \
            (self.cfg.policy.lanes == 1 and self.cfg.policy.one_lane == self.cfg.lot.lane_names[0]) else LaneId.RIGHT
        edges = streets.route_edges(here, self.prefix + access_edge(lane), self.prefix + STREET_TYPE)
        if not edges:
            return  # no way to the lot from where it starts: it stays background
        # the lot's roads allow the fleet's class alone
        self.bridge.adopt(vid, self.road, self.cfg.scenario.fleet_vclass,
                          edges + lot_route(self.ctx.lot, self.prefix, lane)[1:])
        pose = ParkPose.FORWARD if draw[1] < arr.forward_probability else ParkPose.REVERSE
        a = Arrival(vid, i, t, lane, pose)
        self.arrivals.append(a)
        fv = self.vehicles[vid] = FleetVehicle(vid, VehicleRecord(vid, None, self.ctx.lot.lane_name(lane), pose.value),
                                               self.prefix, arrival=a, origin=here)
        if self.capture is not None:
            fv.capture_lane = self.capture.lane_index[lane]

    def _before_takeover(self, vehicle_id: str) -> None:
        """Its lane is the one SUMO has it in, its priority its order of arrival at the approach (set
        there; one taken over before it was seen there comes after those that were)."""
        streets = self.streets
        vid = vehicle_id
        fv = self.vehicles[vid]
        lane = lane_from_sumo_index(streets.lane_index(vid), self.prepared.lefthand) if streets.road(vid) in (
            self._approach, self._first_aisle) else fv.lane
        index = self.n_arrived if fv.phase is _EXPECTED else fv.arrival.index
        fv.arrival = replace(fv.arrival, lane=lane, index=index)

    def _admit(self, vehicle_id: str, pose: Pose2D, t: float, events: list[Event]) -> None:
        """As the lot's, in the lane SUMO had the vehicle in (its record and capture lane follow)."""
        super()._admit(vehicle_id, pose, t, events)
        fv = self.vehicles[vehicle_id]
        fv.row.lane = self.ctx.lot.lane_name(fv.lane)
        if self.capture is not None:
            fv.capture_lane = self.capture.lane_index[fv.lane]

    def _hand_to_sumo(self, agent: Agent, front_m: float, speed_mps: float, t_s: float) -> None:
        """A vehicle past the outlet enters the exit road on its route to its destination; SUMO drives
        it there (on the exit road in its lane, then as it drives its own: `_past_exit_road`)."""
        vid = agent.vehicle_id
        fv = self.vehicles[vid]
        dest = fv.destination
        self.bridge.reenter(vid, exit_route_id(dest, self.prefix, agent.lane), self._exit_routes[(dest, agent.lane)],
                            sumo_lane_index(agent.lane, self.prepared.lefthand), front_m, speed_mps,
                            type_id=self.prefix + DRIVEWAY_TYPE, road=self.road)
        self.trips_out.handed(vid, dest, t_s)
        fv.on_exit_road, fv.standing = True, agent.pose()
        self._handed[vid] = fv

    def _exit_road_bits(self) -> int:
        """The grid cells of the vehicles SUMO has (or is about to insert) on the exit road: the lot's
        leaving vehicles keep clear of them (the exit road may be full back to the outlet)."""
        trips, poses = self.trips_out.trips, []
        for fv in self._handed.values():
            if fv.on_exit_road:
                inserted = trips[fv.id].sumo_depart_s is not None
                poses.append(self.bridge.pose_of(fv.id) if inserted else fv.standing)
        if not poses:
            return 0
        out = 0
        for bits in self.ctx.grid.bits_of_bodies(np.array([[p.x, p.y, p.heading] for p in poses]), self.shape):
            out |= bits
        return out

    def _past_exit_road(self) -> None:
        """A vehicle that left the lot keeps its lane on the exit road, where the lot's leaving vehicles
        behind it (which SUMO does not see) may be on the other lane, and on the egress road; in the
        streets SUMO changes its lanes as it does its own, and it teleports as they do."""
        exit_edge, road, trips, handed = self.prefix + EXIT_EDGE, self.streets.road, self.trips_out.trips, self._handed
        for fv in list(handed.values()):
            vid = fv.id
            trip = trips[vid]
            if fv.on_exit_road:
                if trip.sumo_depart_s is None or (trip.arrived_s is None and road(vid) == exit_edge):
                    continue   # not inserted yet, or still on the exit road
                fv.on_exit_road = False
            if trip.arrived_s is not None:
                del handed[vid]
                continue
            here = road(vid)
            if here not in self._driveway and not here.startswith(":"):   # a street (not a junction's lane)
                del handed[vid]
                self.bridge.drive_as_sumo(vid, self.prefix + STREET_TYPE)

    def _send_background(self) -> None:
        self.recorder.log_background(np.array(self._background_t), self._background_xy)
        self._background_t, self._background_xy = [], []

    def _street_lanes(self) -> list[np.ndarray]:
        """Every lane of the merged network but the lot's own, in the lot's frame (for the recording)."""
        from .merge import read_merged, street_lanes

        return street_lanes(read_merged(self.prepared.merged), self.frame, self._lot_edges)

    def _sample_queue(self, t: float) -> None:
        streets = self.streets
        halting = [(to_gate, streets.road(vid)) for vid, to_gate in self.bridge.outside_distances(self.road)
                   if to_gate >= 0.0 and streets.speed(vid) < 0.1]
        self.spillback.sample(t, halting)

    def _capture_outside(self, t: float) -> None:
        """As the lot's, but only fleet vehicles that reached the approach, at SUMO's poses, and
        vehicles that left the lot while they are on its exit road (or wait to be inserted there)."""
        cap = self.capture
        rows = cap.rows
        vehicles, exit_edge, road = self.vehicles, self.prefix + EXIT_EDGE, self.streets.road
        n = 0
        for vid, _ in self.bridge.outside_distances(self.road):
            phase = vehicles[vid].phase
            left = phase in ASKED_TO_LEAVE
            if (phase is not _EXPECTED and not left) or (left and road(vid) == exit_edge):
                rows.append((t, vid, Mode.OUTSIDE, self.bridge.pose_of(vid), EXPLICIT, 0.0))
                n += 1
        trips = self.trips_out.trips
        for fv in self._handed.values():  # handed over, waiting for SUMO to insert it where it stands
            if fv.on_exit_road and trips[fv.id].sumo_depart_s is None:
                rows.append((t, fv.id, Mode.OUTSIDE, fv.standing, EXPLICIT, 0.0))
                n += 1
        cap.yielding.extend([False] * n)

    # ------------------------------------------------------------------ results
    def trips_frame(self) -> pd.DataFrame:
        """A row per fleet vehicle (and, where vehicles leave, per vehicle parked at the start); where
        vehicles leave, each row goes on with the trip out (TRIP_OUT_COLUMNS)."""
        rows = []
        for a in self.arrivals:
            r = self.vehicles[a.vehicle_id].row
            street = None if r.arrival_s is None else round(r.arrival_s - a.t_s, 9)
            trip = None if r.parked_s is None else round(r.parked_s - a.t_s, 9)
            rows.append((a.vehicle_id, self.vehicles[a.vehicle_id].origin, a.t_s, r.arrival_s, r.enter_lot_s, r.parked_s,
                         street, trip))
        if self.day is None:
            return pd.DataFrame(rows, columns=TRIP_COLUMNS)
        rows += [(p.vehicle_id, None, None, None, None, None, None, None) for p in self.day.parked_at_start]
        for i, row in enumerate(rows):
            vid = row[0]
            fv, out = self.vehicles[vid], self.trips_out.trips.get(vid)
            r = fv.row
            arrived = out.arrived_s if out is not None else None
            trip_out = None if arrived is None else round(arrived - out.handed_s, 9)
            edge, loss = self.trips_out.sumo.get(vid, (None, None))
            rows[i] = row + (fv.destination, r.request_s, r.outlet_s, r.time_to_leave_s,
                             out.sumo_depart_s if out is not None else None, arrived, trip_out, edge, loss)
        return pd.DataFrame(rows, columns=TRIP_COLUMNS + TRIP_OUT_COLUMNS)

    def summary(self, wall_time_s: float) -> dict:
        out = super().summary(wall_time_s)
        trips = self.trips_frame()
        done = trips.trip_s.dropna()
        bg = background_summary(self.background, self.loaded.background(self.all_fleet), self.persons)
        frame = self.frame
        out["settings"]["scenario"] = {"junction": self.junction,
                                       "placement": [frame.x_m, frame.y_m, frame.rotation_deg],
                                       "placement_auto": self.prepared.merged.auto_placed and self.prefix == "",
                                       "merged_network": self.prepared.merged.input_hash,
                                       "sumo_seed": sumo_seed(self.cfg.run.seed),
                                       "begin_s": self.begin_s, "end_s": self.end_s}
        out["results"]["scenario"] = {
            "mean_trip_s": round(float(done.mean()), 6) if len(done) else None,
            "max_queue_m": self.spillback.max_queue_m(),
            "queue_edges": sorted(self.spillback.edges),
            "spilled_into_streets": bool(self.spillback.edges - self._driveway),
            "background": bg,
        }
        if self.day is not None:
            out["results"]["scenario"].update(self.trips_out.results())
        return out


def open_sumo(sims: list[StreetCoSimulation]) -> SumoAdapter:
    """The run's one SUMO for every lot of `sims` (the first lot's command line: the merged scenario),
    each lot attached as a road of its adapter."""
    lead = sims[0]
    cmd = scenario_command(lead.cfg, lead.prepared, lead.cfg.run.seed, lead.tripinfo, gui=lead.gui)
    try:
        adapter = SumoAdapter(cmd, [s.road_settings() for s in sims], gui=lead.gui)
    except Exception as exc:  # SUMO refused the scenario (its message says why)
        raise ScenarioError(f"scenario: SUMO could not load the scenario: {' '.join(str(exc).split())[:300]}") \
            from None
    try:
        for k, sim in enumerate(sims):
            sim.attach(adapter, k)
    except ScenarioError:
        adapter.close()
        raise
    return adapter


def run_together(sims: list[StreetCoSimulation]) -> None:
    """One or several lots in one SUMO: each step is the first lot's loop step (SUMO advances), then
    the others' (their controllers)."""
    lead = sims[0]
    for s in sims:
        s.other_fleets = tuple(o.vehicles for o in sims if o is not s)
    adapter = open_sumo(sims)
    try:
        while any(s._busy() for s in sims):
            if adapter.time_s >= lead.until_s - 1e-9:
                for s in sims:
                    if CoSimulation._busy(s):
                        s.status = RunStatus.TIMEOUT
                break
            stalled = [s for s in sims if s.step()]
            if stalled:
                for s in stalled:
                    s.status = RunStatus.STALLED
                break
    finally:
        for s in sims:
            s.sim_time_s = adapter.time_s - lead.begin_s
            s.sumo_counters = adapter.counters()
        adapter.close()
        for s in sims:
            s.end()
    fleet = set().union(*(s.vehicles for s in sims))
    # the one SUMO's tripinfo (the first lot's command line named it)
    background = read_tripinfo(lead.tripinfo, fleet)
    persons = read_statistics(statistics_path(lead.tripinfo))
    for s in sims:
        s.note_trips(background, persons, fleet, lead.tripinfo)
    for s in sims:
        s._tmp.cleanup()
