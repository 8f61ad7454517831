"""One run of the SUMO-parking baseline, summarised like a co-simulated run (policy "sumo").

The same lot, initial occupancy and arrivals as the co-simulated run of the same seed
(`arrivals.run_streams`); SUMO chooses the parking areas and times the maneuvers itself
(`sumo/baseline.py`).
"""

from __future__ import annotations

import json
from pathlib import Path

from .arrivals import make_arrivals, run_streams
from .config import ScenarioConfig, to_dict
from .controller import RESOLUTIONS
from .layout import build_lot
from .sumo.baseline import run_sumo_parking
from .sumo.network import ensure_network


def run_baseline(cfg: ScenarioConfig, out_dir: Path | None = None) -> dict:
    """The baseline's summary.json dict (same keys as a co-simulated run's); vehicles.csv if out_dir."""
    lot = build_lot(cfg.lot)
    net = ensure_network(cfg, lot)
    arrivals = make_arrivals(cfg, run_streams(cfg.run.seed))
    result = run_sumo_parking(cfg, lot, net, arrivals, cfg.run.seed)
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
        out_dir = Path(out_dir)
        out_dir.mkdir(parents=True, exist_ok=True)
        result["vehicles"].to_csv(out_dir / "vehicles.csv", index=False, float_format="%.6f")
        (out_dir / "summary.json").write_text(json.dumps(summary, indent=2))
    return summary
