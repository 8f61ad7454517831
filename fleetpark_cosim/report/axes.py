"""The report of a sweep with further grid axes (`[grid.axes]`, e.g. peak rate and mean stay): one
row per setting, its run counts and the means of its metrics, as settings.csv and a table in report.md.
The per-dp figures of the paper's sweep do not apply to such grids."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

METRICS = ("mtt_s", "mql", "mean_time_to_leave_s", "p95_time_to_leave_s")


def has_axes(df: pd.DataFrame) -> bool:
    return "axes" in df.columns and bool(df["axes"].notna().any())


def axes_stats(df: pd.DataFrame) -> pd.DataFrame:
    """One row per setting (in setting-key order): its grid values, runs, ok runs, deadlocks, metric means."""
    rows = []
    for key, g in df.groupby("setting_key", sort=True):
        first = g.iloc[0]
        row = {"setting_key": key, "policy": first["policy"], "lanes": int(first["lanes"]),
               **json.loads(first["axes"] or "{}"), "runs": len(g), "ok": int((g["status"] == "ok").sum()),
               "deadlocks": int(g["deadlocks"].fillna(0).sum()),
               "deadlocks_unresolved": int(g["deadlocks_unresolved"].fillna(0).sum())}
        ok = g[g["status"] == "ok"]
        for m in METRICS:
            if m in g:
                row[f"{m}_mean"] = float(ok[m].astype(float).mean()) if len(ok) else float("nan")
        rows.append(row)
    return pd.DataFrame(rows)


def write_axes_report(df: pd.DataFrame, out_dir: Path, source: str) -> tuple[Path, pd.DataFrame]:
    stats = axes_stats(df)
    stats.to_csv(out_dir / "settings.csv", index=False)
    cols = [c for c in stats.columns if c != "setting_key"]
    lines = [f"# Sweep report: {source}", "", f"{len(df)} runs, {len(stats)} settings (means over the ok runs).", "",
             "| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for _, r in stats.iterrows():
        values = [r[c] for c in cols]
        lines.append("| " + " | ".join(f"{v:.2f}" if isinstance(v, float) else
                                        (json.dumps(v) if isinstance(v, list) else str(v)) for v in values) + " |")
    md = out_dir / "report.md"
    md.write_text("\n".join(lines) + "\n")
    return md, stats
