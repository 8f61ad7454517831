"""`fleetpark report DIR`: figures, CSVs and report.md from a sweep folder's results (or a day's run folder)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from .bootstrap import BootstrapSettings


def register(subparsers: Any) -> None:
    """Add the `report` subcommand; its handler is `args.func(args) -> int` (exit code)."""
    p: argparse.ArgumentParser = subparsers.add_parser(
        "report", help="figures and report.md from a sweep folder",
        description="Write the sweep's figures (PNG, with the CSV behind each) and report.md.")
    p.add_argument("dir", type=Path, help="sweep folder (the --out of fleetpark sweep), or the run folder of a "
                                          "scenario where vehicles leave (its day report)")
    p.add_argument("--out", type=Path, help="report folder (default: DIR/report)")
    p.add_argument("--bootstrap", type=int, default=BootstrapSettings.resamples,
                   help="bootstrap resamples per confidence interval")
    p.add_argument("--seed", type=int, default=BootstrapSettings.seed, help="seed of the bootstrap")
    p.set_defaults(func=main)


def main(args: argparse.Namespace) -> int:
    from .build import ReportError, make_report  # matplotlib: only when a report is made

    if args.bootstrap < 100:
        raise ReportError(f"--bootstrap: at least 100 resamples, got {args.bootstrap}")
    if args.seed < 0:
        raise ReportError(f"--seed: must be >= 0, got {args.seed}")
    from .day import is_day_run, make_day_report

    if is_day_run(args.dir):  # a run folder where vehicles leave: its day report
        print(make_day_report(args.dir, args.out))
        return 0
    report = make_report(args.dir, args.out, BootstrapSettings(resamples=args.bootstrap, seed=args.seed))
    print(f"{report.report_md} ({len(report.figures)} figures)")
    return 0
