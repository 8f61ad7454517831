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
from ..layout import LaneId, Lot
from .bridge import (ArrivalLike, check_sumo_settings, open_sumo, sumo_command)
from .convert import sumo_lane_index, sumo_to_center
from .network import (APPROACH_EDGE, ROUTE_ID, NetworkFiles, route_edges, VehicleTypeId, parking_area_id,
                      parking_xml)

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


def run_sumo_parking(cfg: ScenarioConfig, lot: Lot, net: NetworkFiles, arrivals: Sequence[ArrivalLike],
                     seed: int, occupied: frozenset[int] | None = None) -> dict:
    """One baseline run; returns the co-simulated run's metrics and a per-vehicle DataFrame.

    occupied: spot ids parked at the start; by default drawn from the seed exactly as a
    co-simulated run of that seed draws them.
    """
    check_sumo_settings(cfg)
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
        cmd = sumo_command(cfg, net, seed, additional=[str(parking), str(rerouter)],
                           extra=["--parking.maneuver", maneuver])
        api = open_sumo(cmd, gui=False)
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
        shape = cfg.vehicle.shape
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
                cx, cy, _ = sumo_to_center(x, y, veh.getAngle(vid), shape)
                rec["spot_id"] = int(np.argmin(np.hypot(spot_xy[:, 0] - cx, spot_xy[:, 1] - cy)))
                rec["parking_area"] = veh.getStops(vid, 1)[0].stoppingPlaceID
                n_parked += 1
            arrived = int(np.searchsorted(arrival_times, t + 1e-9, side="right"))
            mql = max(mql, arrived - n_entered)
        sim_time = round(api.simulation.getTime(), 9)
        get = api.simulation.getParameter
        collisions = int(get("", "stats.safety.collisions"))
        teleports = int(get("", "stats.teleports.total"))
    finally:
        api.close()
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
    }
