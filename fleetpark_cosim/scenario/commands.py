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
        summary = run_street_scenario(cfg, out, record=target, no_fleet=args.no_fleet, gui=args.gui)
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
    if "n_handed_to_streets" in sc:  # vehicles that leave: their trips from the outlet to their destinations
        out = "n/a" if sc["mean_trip_out_s"] is None else f"{sc['mean_trip_out_s']:.1f} s"
        trip += f" | out {sc['n_reached_destination']}/{sc['n_handed_to_streets']} at destination (trip out {out})"
    line = (f"trip {trip} | queue {sc['max_queue_m']:.0f} m ({' '.join(sc['queue_edges']) or '-'}) | "
            f"background {bg['arrived']}/{bg['loaded']} arrived, time loss {bg['mean_time_loss_s']} s"
            + ("" if cost is None else f" ({cost:+.2f} s with the fleet)"))
    if "lots" in sc:  # several lots: the line above is the config's own lot's; each lot in brief
        line += " | lots: " + ", ".join(
            f"{name} at {r['junction']} {r['n_parked']}/{r['n_vehicles']} parked, MTT "
            f"{'n/a' if r['mtt_s'] is None else format(r['mtt_s'], '.1f') + ' s'}, queue {r['max_queue_m']:.0f} m"
            for name, r in sc["lots"].items())
    return line


def scenario_line(summary: dict, out: Path) -> str:
    bg = summary["results"]["scenario"]["background"]
    return (f"no fleet | background {bg['arrived']}/{bg['loaded']} arrived | mean travel time "
            f"{bg['mean_travel_time_s']} s | mean time loss {bg['mean_time_loss_s']} s | {out}")


def register(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("scenario", help="a lot inside a SUMO scenario: build its merged network, or draw it")
    verbs = p.add_subparsers(dest="verb", required=True, metavar="VERB")
    b = verbs.add_parser("build", help="build (or find) the merged network; print its .sumocfg for sumo-gui")
    b.add_argument("--config", type=Path, required=True, help="a config with a [scenario]")
    b.set_defaults(func=_cmd_build)
    d = verbs.add_parser("picture", help="draw the streets, the lot's roads and its spots into a PNG")
    d.add_argument("--config", type=Path, required=True)
    d.add_argument("--out", type=Path, required=True, help="PNG file")
    d.add_argument("--run", type=Path, help="a run folder of this config: its queue's edges drawn in red")
    d.set_defaults(func=_cmd_picture)


def _scenario_config(path: Path) -> ScenarioConfig:
    from ..cli import UsageError
    from ..config import load_config

    cfg = load_config(path)
    if cfg.scenario is None:
        raise UsageError(f"--config: {path} has no [scenario] section")
    return cfg


def _cmd_build(args: argparse.Namespace) -> int:
    cfg = _scenario_config(args.config)
    prepared = prepare_scenario(cfg, context_for(cfg).lot)
    m = prepared.merged
    print(f"merged network {m.input_hash} (lot at [{m.frame.x_m:g}, {m.frame.y_m:g}, {m.frame.rotation_deg:g}]); "
          f"sumo-gui -c {m.sumocfg}")
    return 0


def _cmd_picture(args: argparse.Namespace) -> int:
    import json

    from .picture import draw_scenario

    cfg = _scenario_config(args.config)
    ctx = context_for(cfg)
    prepared = prepare_scenario(cfg, ctx.lot)
    queue: set[str] = set()
    title = ""
    if args.run is not None:
        summary = json.loads((args.run / "summary.json").read_text())
        sc = summary["results"]["scenario"]
        queue = set(sc["queue_edges"])
        junctions = ", ".join([cfg.scenario.junction, *(m.junction for m in cfg.scenario.more_lots)])
        longest = max([sc["max_queue_m"], *(r["max_queue_m"] for r in sc.get("lots", {}).values())])
        title = (f"{'lots at junctions' if cfg.scenario.more_lots else 'lot at junction'} {junctions}; "
                 f"longest queue {longest:.0f} m (red: streets it reached)")
    from ..layout import build_lot

    if args.run is not None and "lots" in sc:  # every lot's queue
        queue = {e for r in sc["lots"].values() for e in r["queue_edges"]}
    more = [build_lot(c.lot) for c in prepared.configs[1:]]
    out = draw_scenario(cfg, ctx.lot, prepared.merged, ensure_writable_dir(args.out.parent, "--out") / args.out.name,
                        queue, title, more)
    print(out)
    return 0
