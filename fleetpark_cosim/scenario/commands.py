"""`fleetpark run` of a config with a [scenario]: checked and built before the run folder exists."""

from __future__ import annotations

import argparse
import shutil
from pathlib import Path

from ..config import ScenarioConfig
from ..context import context_for
from ..outdir import ensure_writable_dir
from .errors import ScenarioError
from .prepare import prepare_scenario


def run_scenario_command(cfg: ScenarioConfig, args: argparse.Namespace, out: Path) -> int:
    from ..cli import summary_line
    from .cosim import run_street_scenario

    prepare_scenario(cfg, context_for(cfg).lot)  # bad input fails here, before anything is written
    existed = Path(out).exists()
    out = ensure_writable_dir(out)
    target = None
    if args.record or args.spawn or args.connect:
        from ..recording import RecordingTarget

        target = RecordingTarget(path=(out / "recording.rrd") if args.record else None, spawn=args.spawn,
                                 connect=args.connect)
    try:
        summary = run_street_scenario(cfg, out, record=target, no_fleet=args.no_fleet)
    except ScenarioError:
        if not existed:
            shutil.rmtree(out, ignore_errors=True)
        raise
    print(scenario_line(summary, out) if args.no_fleet else summary_line(summary, out) + " | " + street_line(summary))
    return 0


def street_line(summary: dict) -> str:
    sc = summary["results"]["scenario"]
    bg = sc["background"]
    cost = sc.get("lot_cost", {}).get("extra_mean_time_loss_s")
    trip = "n/a" if sc["mean_trip_s"] is None else f"{sc['mean_trip_s']:.1f} s"
    return (f"trip {trip} | queue {sc['max_queue_m']:.0f} m ({' '.join(sc['queue_edges']) or '-'}) | "
            f"background {bg['arrived']}/{bg['loaded']} arrived, time loss {bg['mean_time_loss_s']} s"
            + ("" if cost is None else f" ({cost:+.2f} s with the fleet)"))


def scenario_line(summary: dict, out: Path) -> str:
    bg = summary["results"]["scenario"]["background"]
    return (f"no fleet | background {bg['arrived']}/{bg['loaded']} arrived | mean travel time "
            f"{bg['mean_travel_time_s']} s | mean time loss {bg['mean_time_loss_s']} s | {out}")
