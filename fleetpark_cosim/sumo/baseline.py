"""The baseline: SUMO's own parking on the same lot, with the same arrivals, SUMO deciding everything.

The lot's free spots are SUMO parkingArea spaces (the initially occupied spots have no space, so
their capacity is gone); one parkingArea per row of a section. Every vehicle is given a parking
stop at the parkingArea next to its lane in the near section (the first one it passes), and a
rerouter on the approach and the lot edges offers all four parkingAreas as parkingAreaReroute
alternatives: when a vehicle's area is full, SUMO chooses another. SUMO's lane-change model may
change lanes to reach an area on the other lane. With --parking.maneuver SUMO times the entering
maneuver from the vehicle type's maneuverAngleTimes; the vehicle waits on the lane meanwhile.

Times (SPEC "Runs, arrivals and metrics"), read from SUMO after each step:
- t0 (arrival_s) is the arrival time of the demand, as in the co-simulated run; SUMO inserts
  the vehicle then (at the back of the queue or at the gate), or later if it does not fit yet
  (depart_s);
- enter_lot_s: the first step after which the vehicle is no longer on the approach;
- t_f (parked_s): the step after which SUMO reports the vehicle as starting to park
  (simulation.getParkingStartingVehiclesIDList), which with --parking.maneuver is the end of the
  entering maneuver, when SUMO moves the vehicle off the lane into its space.
MTT = mean(parked_s - arrival_s) over parked vehicles; MQL = max over steps of the number of
arrived vehicles not yet in the lot.

With `trace=True` (a run folder) every vehicle's pose is read from SUMO after each step, from its
insertion until it parks: mode outside on the approach, queuing in the lot, maneuvering from the
step at which it came to its last standstill before parking (SUMO's entering maneuver: the vehicle
stands on its lane next to its space), and one row parked in the space.
"""

from __future__ import annotations

import math
import tempfile
import time
from pathlib import Path
from typing import Sequence

import numpy as np
import pandas as pd

from ..allocation import initial_occupancy
from ..arrivals import run_streams
from ..config import ScenarioConfig
from ..frames import Event, EventKind, Mode
from ..geometry import VehicleShape, wrap_angle
from ..layout import LaneId, Lot
from .adapter import open_sumo
from .bridge import ArrivalLike, sumo_command
from .convert import sumo_to_center
from .messages import SumoWarnings
from .network import (APPROACH_EDGE, ROUTE_ID, NetworkFiles, route_edges, VehicleTypeId, parking_area_id,
                      parking_xml, sumo_lane_index)

PARK_FOREVER_S = 1.0e7   # stop duration: parked vehicles stay for the rest of the run


class BaselineError(ValueError):
    """A baseline run that cannot be set up (e.g. more vehicles than free spots)."""


def rerouter_xml(lot: Lot, areas: Sequence[str]) -> str:
    """A rerouter on the approach and the lot edges offering every parkingArea as an alternative."""
    edges = " ".join(route_edges(lot)[:-1])  # the approach and the lot's edges
    lines = ['<additional>', f'    <rerouter id="lot_parking_choice" edges="{edges}">',
             '        <interval begin="0" end="1e9">']
    lines += [f'            <parkingAreaReroute id="{a}"/>' for a in areas]
    lines += ['        </interval>', '    </rerouter>', '</additional>']
    return "\n".join(lines) + "\n"


class _Trace:
    """Every vehicle's body-centre pose after each step, and its maneuver start (trace=True)."""

    def __init__(self, shape: VehicleShape) -> None:
        self.shape = shape
        self.rows: list[tuple[float, str, float, float, float, bool]] = []  # t, id, x, y, heading, outside
        self.parked_rows: dict[str, tuple[float, float, float, float]] = {}  # id -> t, x, y, heading
        self.standstill_s: dict[str, float] = {}   # id -> start of its current standstill in the lot
        self.maneuver_start_s: dict[str, float] = {}

    def observe(self, api, t: float, on_approach: set[str], parked: set[str]) -> None:
        veh = api.vehicle
        for vid in veh.getIDList():
            if vid in parked:
                continue
            x, y = veh.getPosition(vid)
            cx, cy, h = sumo_to_center(x, y, veh.getAngle(vid), self.shape)
            outside = vid in on_approach
            self.rows.append((t, vid, cx, cy, h, outside))
            if outside or veh.getSpeed(vid) > 0.0:
                self.standstill_s.pop(vid, None)
            else:
                self.standstill_s.setdefault(vid, t)

    def parked(self, vid: str, t: float, x: float, y: float, angle: float) -> None:
        cx, cy, h = sumo_to_center(x, y, angle, self.shape)
        self.parked_rows[vid] = (t, cx, cy, h)
        self.maneuver_start_s[vid] = self.standstill_s.pop(vid, t)

    def frame(self) -> pd.DataFrame:
        """trajectories.parquet's rows (outputs.TRAJECTORY_COLUMNS), in time order."""
        starts = self.maneuver_start_s
        rows = [(t, vid, x, y, h, Mode.OUTSIDE.value if outside else
                 Mode.MANEUVERING.value if t >= starts.get(vid, math.inf) - 1e-9 else Mode.QUEUING.value)
                for t, vid, x, y, h, outside in self.rows]
        rows += [(t, vid, x, y, h, Mode.PARKED.value) for vid, (t, x, y, h) in self.parked_rows.items()]
        rows.sort(key=lambda r: (r[0], r[5] == Mode.PARKED.value))
        df = pd.DataFrame(rows, columns=["t_s", "vehicle_id", "x", "y", "heading", "mode"])
        df["heading"] = wrap_angle(df["heading"].to_numpy(dtype=float))
        df["yielding"] = False  # SUMO's car following has no yield rules
        return df


def run_sumo_parking(cfg: ScenarioConfig, lot: Lot, net: NetworkFiles, arrivals: Sequence[ArrivalLike],
                     seed: int, occupied: frozenset[int] | None = None, trace: bool = False) -> dict:
    """One baseline run; returns the co-simulated run's metrics and a per-vehicle DataFrame.

    occupied: spot ids parked at the start; by default drawn from the seed exactly as a
    co-simulated run of that seed draws them. trace: also return the run's trajectories and
    events (keys "trajectories", "events") and the initially occupied spots ("occupied").
    """
    t_wall = time.perf_counter()
    if occupied is None:
        occupied = initial_occupancy(lot, cfg.lot.initially_free, run_streams(seed)["occupancy"])
    free = {s.spot_id for s in lot.spots} - set(occupied)
    if len(arrivals) > len(free):
        raise BaselineError(f"arrivals.vehicles: {len(arrivals)} vehicles but only {len(free)} free spots")
    areas = [parking_area_id(a.section, Y) for a in lot.aisles for Y in a.rows
             if any(lot.spots[i].section == a.section and lot.spots[i].Y == Y for i in free)]
    dt = cfg.timing.dt_s
    with tempfile.TemporaryDirectory(prefix="fleetpark-baseline-") as tmp:
        parking = Path(tmp) / "free.parking.add.xml"
        parking.write_text(parking_xml(lot, cfg.vehicle.length_m, free))
        rerouter = Path(tmp) / "choice.rerouter.add.xml"
        rerouter.write_text(rerouter_xml(lot, areas))
        maneuver = "true" if cfg.sumo.parking_maneuver else "false"
        warnings = SumoWarnings(VehicleTypeId.PLACED.value)  # the expected action-step warning is not shown (sumo/messages.py)
        cmd = sumo_command(cfg, net, seed, additional=[str(parking), str(rerouter)],
                           extra=["--parking.maneuver", maneuver, *warnings.options()])
        try:
            api = open_sumo(cmd, gui=False)
        except BaseException:
            warnings.collect()
            raise
    shape = cfg.vehicle.shape
    tracer = _Trace(shape) if trace else None
    parked_ids: set[str] = set()
    try:
        veh = api.vehicle
        entry = lot.aisles[0].section
        first_area = {LaneId.LEFT: parking_area_id(entry, 0), LaneId.RIGHT: parking_area_id(entry, 1)}
        for a in arrivals:
            veh.add(a.vehicle_id, ROUTE_ID, typeID=VehicleTypeId.DRIVEN.value, depart=repr(float(a.t_s)),
                    departLane=str(sumo_lane_index(a.lane)), departPos="last",
                    departSpeed=repr(cfg.sumo.depart_speed_mps))
            target = first_area[a.lane] if first_area[a.lane] in areas else areas[0]
            veh.setParkingAreaStop(a.vehicle_id, target, duration=PARK_FOREVER_S)
        records = {a.vehicle_id: {"vehicle_id": a.vehicle_id, "lane": lot.lane_name(a.lane), "arrival_s": float(a.t_s),
                                  "depart_s": math.nan, "enter_lot_s": math.nan, "parked_s": math.nan,
                                  "parking_area": "", "spot_id": -1} for a in arrivals}
        arrival_times = np.array(sorted(float(a.t_s) for a in arrivals))
        on_approach: set[str] = set()
        n_entered = n_parked = mql = 0
        max_steps = int(round(cfg.timing.max_sim_time_s / dt))
        status = "completed"
        spot_xy = np.array([[s.x_center, s.y_center] for s in lot.spots])
        steps = 0
        while n_parked < len(arrivals):
            if steps >= max_steps:
                status = "timeout"
                break
            api.simulationStep()
            steps += 1
            t = round(api.simulation.getTime(), 9)
            for vid in api.simulation.getDepartedIDList():
                records[vid]["depart_s"] = t
                on_approach.add(vid)
            for vid in list(on_approach):
                if veh.getRoadID(vid) != APPROACH_EDGE:
                    on_approach.discard(vid)
                    records[vid]["enter_lot_s"] = t
                    n_entered += 1
            for vid in api.simulation.getParkingStartingVehiclesIDList():
                rec = records[vid]
                if not math.isnan(rec["parked_s"]):
                    continue
                rec["parked_s"] = t
                x, y = veh.getPosition(vid)
                angle = veh.getAngle(vid)
                cx, cy, _ = sumo_to_center(x, y, angle, shape)
                rec["spot_id"] = int(np.argmin(np.hypot(spot_xy[:, 0] - cx, spot_xy[:, 1] - cy)))
                rec["parking_area"] = veh.getStops(vid, 1)[0].stoppingPlaceID
                n_parked += 1
                parked_ids.add(vid)
                if tracer is not None:
                    tracer.parked(vid, t, x, y, angle)
            if tracer is not None:
                tracer.observe(api, t, on_approach, parked_ids)
            arrived = int(np.searchsorted(arrival_times, t + 1e-9, side="right"))
            mql = max(mql, arrived - n_entered)
        sim_time = round(api.simulation.getTime(), 9)
        get = api.simulation.getParameter
        collisions = int(get("", "stats.safety.collisions"))
        teleports = int(get("", "stats.teleports.total"))
    finally:
        api.close()
        warnings.collect()
    frame = pd.DataFrame([records[a.vehicle_id] for a in arrivals])
    parked = frame[frame["parked_s"].notna()]
    mtt = float((parked["parked_s"] - parked["arrival_s"]).mean()) if len(parked) else math.nan
    return {
        "policy": "sumo", "seed": seed, "status": status,
        "mtt_s": round(mtt, 6) if len(parked) else None, "mql": int(mql),
        "n_vehicles": len(arrivals), "n_parked": int(len(parked)),
        "sim_time_s": sim_time, "wall_time_s": round(time.perf_counter() - t_wall, 4),
        "collisions": collisions, "teleports": teleports,
        "parking_maneuver": cfg.sumo.parking_maneuver,
        "vehicles": frame,
        **(_traced(tracer, frame, lot, arrivals, occupied) if tracer is not None else {}),
    }


def _traced(tracer: _Trace, vehicles: pd.DataFrame, lot: Lot, arrivals: Sequence[ArrivalLike],
            occupied: frozenset[int]) -> dict:
    """The trace's outputs: trajectories, events (arrival, maneuver start, parking), maneuver starts."""
    vehicles["maneuver_start_s"] = [tracer.maneuver_start_s.get(v, math.nan) for v in vehicles["vehicle_id"]]
    events = [Event(float(a.t_s), a.vehicle_id, EventKind.ARRIVED, f"lane={lot.lane_name(a.lane)}") for a in arrivals]
    for row in vehicles.itertuples():
        if not math.isnan(row.parked_s):
            events.append(Event(row.maneuver_start_s, row.vehicle_id, EventKind.MANEUVER_START,
                                f"area={row.parking_area}"))
            events.append(Event(row.parked_s, row.vehicle_id, EventKind.PARKED, f"spot={row.spot_id}"))
    events.sort(key=lambda e: e.t_s)  # stable: arrival, maneuver start, parking within one step
    return {"trajectories": tracer.frame(), "events": events, "occupied": occupied}
