"""`fleetpark sweep`: run a grid of settings and seeds into a results folder."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from ..paths import CONFIG_DIR
from .errors import EXIT_CLUSTER, ClusterError, SweepError
from .grid import parse_float_list, parse_int_list, parse_playbacks, parse_policies
from .sweepfile import load_sweep_config

PAPER_SWEEP = CONFIG_DIR / "paper_sweep.toml"   # as `fleetpark run` defaults to configs/paper.toml


def register(subparsers: Any) -> None:
    """Add the `sweep` subcommand; its handler is `args.func(args) -> int` (exit code)."""
    p: argparse.ArgumentParser = subparsers.add_parser(
        "sweep", help="run a grid of settings x seeds (resumable)",
        description="Run every setting of a sweep config (or a sub-grid given by flags) for many seeds. "
                    "Rerun the same command to resume an interrupted sweep.")
    p.add_argument("--config", type=Path, default=PAPER_SWEEP,
                   help="sweep TOML (default: the paper's, configs/paper_sweep.toml)")
    p.add_argument("--out", required=True, help="sweep folder; results go to OUT/results")
    p.add_argument("--headways", help="mean inter-arrival times 1/lambda in s, e.g. 1,2,4,7")
    p.add_argument("--lanes", help="lane openings, e.g. 1,2")
    p.add_argument("--policies", help="e.g. rs,is,fs,sumo")
    p.add_argument("--dp", help="search intervals, e.g. 0-21 or 0,4,8")
    p.add_argument("--runs", type=int, help="runs per IS/FS/SUMO setting")
    p.add_argument("--rs-runs", type=int, help="runs per RS setting")
    p.add_argument("--playback", help="per_step,physical")
    p.add_argument("--seed", type=int, help="root seed of every run's seed")
    p.add_argument("--workers", type=int, help="local worker processes (default: all cores)")
    p.add_argument("--scheduler", help="Dask scheduler address (runs on the cluster instead)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=main)


def grid_overrides(args: argparse.Namespace) -> dict[str, Any]:
    """The grid fields given as flags."""
    out: dict[str, Any] = {}
    if args.headways is not None:
        out["headways_s"] = parse_float_list(args.headways, "headways")
    if args.lanes is not None:
        out["lanes"] = parse_int_list(args.lanes, "lanes")
    if args.policies is not None:
        out["policies"] = parse_policies(args.policies)
    if args.dp is not None:
        out["dp"] = parse_int_list(args.dp, "dp")
    if args.playback is not None:
        out["playback"] = parse_playbacks(args.playback)
    for name in ("runs", "rs_runs", "seed"):
        if getattr(args, name) is not None:
            out[name] = getattr(args, name)
    return out


def main(args: argparse.Namespace) -> int:
    from . import driver  # the runner and pandas: only when a sweep runs

    config = load_sweep_config(args.config).with_grid(**grid_overrides(args))
    results = Path(args.out) / "results"
    try:
        outcome = driver.run_sweep(config, args.out, workers=args.workers, scheduler=args.scheduler,
                            progress=not args.no_progress, command=sys.argv)
    except KeyboardInterrupt:
        print(f"sweep interrupted; finished runs are in {results}; "
              f"run the same command again to resume", file=sys.stderr)
        return 130
    except ClusterError as exc:  # not the user's mistake: the cluster failed; resumable
        print(f"fleetpark: error: {exc}", file=sys.stderr)
        return EXIT_CLUSTER
    print(f"{outcome.ran} runs done ({outcome.failed} failed, {outcome.stalled} stalled), "
          f"{outcome.skipped} already done, {outcome.total} in the sweep; results in {results}")
    return 0


__all__ = ["SweepError", "grid_overrides", "main", "register"]
