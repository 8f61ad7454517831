"""`fleetpark run` of a config with a [scenario]: its line (the CLI's run command checks, builds and
writes it); `fleetpark scenario build | picture`."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..config import ScenarioConfig
from ..context import context_for
from ..outdir import ensure_writable_dir
from .prepare import prepare_scenario


def run_line(summary: dict, out: Path, no_fleet: bool) -> str:
    """What `fleetpark run` prints for a run of a config with a [scenario] (or its traffic alone)."""
    from ..cli import summary_line

    return scenario_line(summary, out) if no_fleet else summary_line(summary, out) + " | " + street_line(summary)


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
    where = summary["settings"].get("scenario", {})
    if where.get("placement_auto"):  # scenario.placement = "auto": where the search put the lot
        line += f" | lot at [{', '.join(f'{v:g}' for v in where['placement'])}] (auto)"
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
    how = ", found by scenario.placement = \"auto\"" if m.auto_placed else ""
    print(f"merged network {m.input_hash} (lot at [{m.frame.x_m:g}, {m.frame.y_m:g}, {m.frame.rotation_deg:g}]"
          f"{how}); sumo-gui -c {m.sumocfg}")
    return 0


def _run_summary(run: Path) -> dict:
    """summary.json of a run folder of a [scenario] config (`scenario picture --run`)."""
    import json

    from ..cli import UsageError

    path = run / "summary.json"
    if not path.is_file():
        raise UsageError(f"--run: {run} is not a run folder (no summary.json)")
    try:
        summary = json.loads(path.read_bytes())
        summary["results"]["scenario"]["queue_edges"]
    except (OSError, ValueError, KeyError, TypeError):
        raise UsageError(f"--run: {run} is not the run folder of a [scenario] config") from None
    return summary


def _cmd_picture(args: argparse.Namespace) -> int:
    from ..cli import UsageError
    from .picture import draw_scenario

    if args.out.is_dir() or args.out.suffix.lower() != ".png":
        raise UsageError(f"--out: {args.out} is {'a folder' if args.out.is_dir() else 'not a .png file'}; "
                         f"give the PNG file to write")
    cfg = _scenario_config(args.config)
    summary = _run_summary(args.run) if args.run is not None else None
    ctx = context_for(cfg)
    prepared = prepare_scenario(cfg, ctx.lot)
    queue: set[str] = set()
    title = ""
    if summary is not None:
        sc = summary["results"]["scenario"]
        queue = set(sc["queue_edges"])
        junctions = ", ".join([cfg.scenario.junction, *(m.junction for m in cfg.scenario.more_lots)])
        longest = max([sc["max_queue_m"], *(r["max_queue_m"] for r in sc.get("lots", {}).values())])
        title = (f"{'lots at junctions' if cfg.scenario.more_lots else 'lot at junction'} {junctions}; "
                 f"longest queue {longest:.0f} m (red: streets it reached)")
    from ..layout import build_lot

    if summary is not None and "lots" in sc:  # every lot's queue
        queue = {e for r in sc["lots"].values() for e in r["queue_edges"]}
    more = [build_lot(c.lot) for c in prepared.configs[1:]]
    out = draw_scenario(cfg, ctx.lot, prepared.merged, ensure_writable_dir(args.out.parent, "--out") / args.out.name,
                        queue, title, more)
    print(out)
    return 0
