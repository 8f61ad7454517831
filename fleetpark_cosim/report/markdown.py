"""report.md: the tables of a sweep's statistics, and links to the figures."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Iterable, Sequence

import pandas as pd

from .stats import METRIC_LABELS, BootstrapSettings, best_dp


def fmt(value: object, digits: int = 3) -> str:
    """Numbers as the report prints them (the tests read them back with the same rule)."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "n/a"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, (int,)) or (isinstance(value, float) and value.is_integer() and abs(value) < 1e15
                                     and digits == 0):
        return str(int(value))
    if isinstance(value, float):
        return f"{value:.{digits}f}"
    return str(value)


def table(headers: Sequence[str], rows: Iterable[Sequence[object]]) -> list[str]:
    out = ["| " + " | ".join(headers) + " |", "|" + "|".join("---" for _ in headers) + "|"]
    out += ["| " + " | ".join(fmt(v) if not isinstance(v, str) else v for v in r) + " |" for r in rows]
    return out + [""]


def write_report(path: Path, df: pd.DataFrame, stats: pd.DataFrame, impr: pd.DataFrame,
                 pairs: dict[str, pd.DataFrame], figures: list[Path], boot: BootstrapSettings,
                 source: str) -> None:
    """Write report.md next to the figures."""
    lines = ["# Sweep report", "", f"Results: `{source}`", ""]
    counts = df["status"].value_counts()
    lines += [f"{len(df)} runs in {len(stats)} settings: "
              + ", ".join(f"{counts.get(s, 0)} {s}" for s in ("ok", "failed", "stalled", "timeout")) + ".",
              "MTT and MQL statistics are over the runs that finished (status ok); IQR = q75 - q25.",
              "deadlocks: steps in which every vehicle in the lot yields (counted once per standstill); "
              "by proceed / alternative / re-plan / central order: the resolution that got it moving; unresolved: runs it ended.",
              f"Bootstrap: {boot.resamples} resamples, {100 * boot.confidence:g}% percentile intervals, "
              f"seed {boot.seed}.", ""]
    lines += ["## Per setting", ""]
    headers = ["policy", "dp", "lanes", "1/λ (s)", "playback", "runs", "ok", "failed", "stalled", "deadlocks",
               "by proceed", "by alternative", "by re-plan", "by central order", "unresolved", "MTT mean", "MTT median", "MTT IQR", "MQL mean", "MQL median", "MQL IQR"]
    lines += table(headers, ([r.policy, r.dp, str(r.lanes), f"{r.mean_headway_s:g}", r.playback, str(r.runs),
                              str(r.ok), str(r.failed), str(r.stalled), str(r.deadlocks),
                              str(r.deadlocks_proceed), str(r.deadlocks_alternative), str(r.deadlocks_replan), str(r.deadlocks_central),
                              str(r.deadlocks_unresolved), r.mtt_s_mean, r.mtt_s_median, r.mtt_s_iqr,
                              r.mql_mean, r.mql_median, r.mql_iqr] for r in stats.itertuples()))
    for metric in ("mtt_s", "mql"):
        lines += [f"## Best dp by mean {METRIC_LABELS[metric]}", ""]
        best = best_dp(stats, metric)
        lines += table(["policy", "lanes", "1/λ (s)", "playback", "best dp", "mean", "median", "IQR"],
                       ([r.policy, str(r.lanes), f"{r.mean_headway_s:g}", r.playback, r.dp,
                         getattr(r, f"{metric}_mean"), getattr(r, f"{metric}_median"),
                         getattr(r, f"{metric}_iqr")] for r in best.itertuples()))
    lines += ["## Improvement over RS", "",
              "100 x (mean RS - mean policy) / mean RS at the policy's best dp, in percent (positive = better "
              "than RS). Paired by run index where both have finished runs of that index (common random "
              "numbers). The best dp is chosen on the same data, so the interval is optimistic for it.", ""]
    lines += table(["metric", "policy", "best dp", "lanes", "1/λ (s)", "playback", "improvement %", "CI low %",
                    "CI high %", "pairs", "paired"],
                   ([METRIC_LABELS[r.metric], r.policy, r.dp, str(r.lanes), f"{r.mean_headway_s:g}", r.playback,
                     r.improvement_pct, r.ci_low_pct, r.ci_high_pct, str(r.n_pairs), "yes" if r.paired else "no"]
                    for r in impr.itertuples()))
    for metric, p in pairs.items():
        if p.empty:
            continue
        lines += [f"## Playback: physical against per-step ({METRIC_LABELS[metric]})", ""]
        lines += table(["policy", "dp", "lanes", "1/λ (s)", "per-step mean", "physical mean", "difference %"],
                       ([r.policy, r.dp, str(r.lanes), f"{r.mean_headway_s:g}", r.per_step, r.physical,
                         r.difference_pct] for r in p.itertuples()))
    lines += ["## Figures", ""]
    lines += [f"![{f.stem}]({f.name}) (data: [{f.with_suffix('.csv').name}]({f.with_suffix('.csv').name}))"
              for f in figures]
    path.write_text("\n".join(lines) + "\n")
