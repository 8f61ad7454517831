"""Build a sweep report: statistics, figures with their CSVs, and report.md."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from ..outdir import ensure_writable_dir
from ..sweep.errors import SweepError
from ..sweep.rows import COLUMNS
from ..sweep.store import read_results
from . import figures
from .axes import has_axes, write_axes_report
from .markdown import write_report
from .stats import METRICS, BootstrapSettings, improvements, setting_stats


class ReportError(SweepError):
    """Nothing to report on, or a results table without the expected columns."""


@dataclass(frozen=True)
class Report:
    out_dir: Path
    report_md: Path
    figures: tuple[Path, ...]
    stats: pd.DataFrame
    improvements: pd.DataFrame


def make_report(sweep_dir: str | Path, out_dir: str | Path | None = None,
                boot: BootstrapSettings = BootstrapSettings()) -> Report:
    """The report of the sweep folder `sweep_dir` (its results table), written to `out_dir`
    (default: `sweep_dir`/report)."""
    sweep_dir = Path(sweep_dir)
    df = read_results(sweep_dir)
    out = ensure_writable_dir(Path(out_dir) if out_dir is not None else sweep_dir / "report", "--out")
    return report_from_table(df, out, boot, source=str(sweep_dir / "results"))


def report_from_table(df: pd.DataFrame, out_dir: Path, boot: BootstrapSettings = BootstrapSettings(),
                      source: str = "results table") -> Report:
    """The report of a results table (rows as the sweep writes them)."""
    missing = [c for c in ("policy", "dp", "lanes", "mean_headway_s", "playback", "run_index", "status",
                           "mtt_s", "mql", "deadlocks", "deadlocks_unresolved") if c not in df.columns]
    if missing:
        raise ReportError(f"{source}: missing columns {', '.join(missing)} (expected {len(COLUMNS)} columns)")
    if df.empty:
        raise ReportError(f"{source}: no runs to report on")
    # Rows in a canonical order, not the order runs finished in: sums (means) then take their
    # terms in the same order, and every number written is the same to the last digit.
    df = df.sort_values(["policy", "lanes", "mean_headway_s", "playback", "dp", "run_index"],
                        na_position="first", kind="stable").reset_index(drop=True)
    out_dir.mkdir(parents=True, exist_ok=True)
    if has_axes(df):  # further grid axes: one table of the settings, no per-dp figures
        md, axes_table = write_axes_report(df, out_dir, source)
        return Report(out_dir, md, (), axes_table, pd.DataFrame())
    stats = setting_stats(df)
    stats.to_csv(out_dir / "settings.csv", index=False)
    impr = pd.concat([improvements(df, stats, m, boot) for m in METRICS], ignore_index=True)
    impr.to_csv(out_dir / "improvement_over_rs.csv", index=False)
    made: list[Path | None] = []
    playbacks = sorted(p for p in stats["playback"].unique() if p != "-") or ["-"]
    for metric in METRICS:
        for pb in playbacks:
            for lanes in sorted(stats["lanes"].unique()):
                made.append(figures.metric_vs_dp(stats, metric, int(lanes), pb, out_dir))
            made.append(figures.best_vs_headway(stats, metric, pb, out_dir))
        made.append(figures.playback_comparison(stats, metric, out_dir))
    figs = tuple(p for p in made if p is not None)
    pairs = {m: figures.playback_pairs(stats, m) for m in METRICS}
    report_md = out_dir / "report.md"
    write_report(report_md, df, stats, impr, pairs, list(figs), boot, source)
    return Report(out_dir, report_md, figs, stats, impr)
