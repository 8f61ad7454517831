"""`fleetpark scenario build | picture`: the merged network of a config with a [scenario], and its picture."""

from __future__ import annotations

import argparse
from pathlib import Path

from ..config import ScenarioConfig
from ..outdir import ensure_writable_dir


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
    from ..errors import UsageError
    from ..config import load_config

    cfg = load_config(path)
    if cfg.scenario is None:
        raise UsageError(f"--config: {path} has no [scenario] section")
    return cfg


def _cmd_build(args: argparse.Namespace) -> int:
    from ..context import context_for  # the lot's context and the merge: only when a scenario is built
    from .prepare import prepare_scenario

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

    from ..errors import UsageError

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
    from ..context import context_for
    from ..errors import UsageError
    from .picture import draw_scenario
    from .prepare import prepare_scenario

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
