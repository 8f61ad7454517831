"""One run of the SUMO-parking baseline, summarised like a co-simulated run (policy "sumo").

The same lot, initial occupancy and arrivals as the co-simulated run of the same seed
(`arrivals.run_streams`); SUMO chooses the parking areas and times the maneuvers itself
(`sumo/baseline.py`). Its run folder has the files of a co-simulated run's but occupancy.npz
(the grid layers are the controller's; SUMO's parking uses no grid).
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from .arrivals import make_arrivals, run_streams
from .config import ScenarioConfig, to_dict
from .controller import RESOLUTIONS
from .layout import Lot, ParkPose, build_lot
from .outputs import VEHICLE_COLUMNS, events_frame, spots_frame, write_run_folder
from .sumo.baseline import run_sumo_parking
from .sumo.network import ensure_network

BASELINE_VEHICLE_COLUMNS = [*VEHICLE_COLUMNS, "depart_s", "parking_area"]


def run_baseline(cfg: ScenarioConfig, out_dir: Path | None = None) -> dict:
    """The baseline's summary.json dict (same keys as a co-simulated run's); its run folder if out_dir."""
    lot = build_lot(cfg.lot)
    net = ensure_network(cfg, lot)
    arrivals = make_arrivals(cfg, run_streams(cfg.run.seed))
    result = run_sumo_parking(cfg, lot, net, arrivals, cfg.run.seed, trace=out_dir is not None)
    settings = {
        "policy": "sumo", "dp": None, "lanes": cfg.policy.lanes, "mean_headway_s": cfg.arrivals.mean_headway_s,
        "seed": cfg.run.seed, "n_vehicles": cfg.arrivals.vehicles, "playback": None,
        "layout_id": lot.geometry_id(), "maneuver_library_id": None,
        "parking_maneuver": cfg.sumo.parking_maneuver, "config": to_dict(cfg),
    }
    results = {
        "mtt_s": result["mtt_s"], "mql": result["mql"], "n_vehicles": result["n_vehicles"],
        "n_parked": result["n_parked"], "deadlocks": 0, "deadlocks_unresolved": 0,
        **{f"deadlocks_{how}": 0 for how in RESOLUTIONS},
        "sim_time_s": result["sim_time_s"], "wall_time_s": result["wall_time_s"], "status": result["status"],
        "stuck_vehicles": [], "sumo_collisions": result["collisions"], "sumo_teleports": result["teleports"],
    }
    summary = {"settings": settings, "results": results}
    if out_dir is not None:
        vehicles = baseline_vehicles_frame(result["vehicles"], lot)
        assigned = {int(s): v for s, v in zip(vehicles["spot_id"], vehicles["vehicle_id"]) if not pd.isna(s)}
        write_run_folder(Path(out_dir), summary, vehicles, spots_frame(lot, result["occupied"], assigned),
                         result["trajectories"], events_frame(result["events"]), occupancy=None)
    return summary


def baseline_vehicles_frame(raw: pd.DataFrame, lot: Lot) -> pd.DataFrame:
    """vehicles.csv of a baseline run: a co-simulated run's columns, then SUMO's insertion time and
    parking area. pose: SUMO parks every car facing away from the lane (its spaces' angle,
    docs/sumo.md); wait_s (time spent yielding) is empty: SUMO's car following has no yield rules."""
    df = raw.copy()
    df["spot_id"] = df["spot_id"].where(df["spot_id"] >= 0).astype("Int64")
    spots = {s.spot_id: s for s in lot.spots}
    parked = df["spot_id"].notna()
    df["section"] = [spots[int(i)].section if ok else None for i, ok in zip(df["spot_id"], parked)]
    df["X"] = pd.array([spots[int(i)].X if ok else None for i, ok in zip(df["spot_id"], parked)], dtype="Int64")
    df["Y"] = pd.array([spots[int(i)].Y if ok else None for i, ok in zip(df["spot_id"], parked)], dtype="Int64")
    df["pose"] = [ParkPose.FORWARD.value if ok else None for ok in parked]
    df["wait_s"] = float("nan")
    df["parking_area"] = df["parking_area"].where(parked, "")
    return df[BASELINE_VEHICLE_COLUMNS]
