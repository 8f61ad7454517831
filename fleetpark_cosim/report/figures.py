"""The report's figures, each saved as PNG with the CSV of the numbers drawn next to it.

Uses matplotlib's object API (Figure + Agg canvas), not pyplot: no global figure state and no
display needed.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from .stats import METRIC_LABELS, best_dp

COLORS = {"rs": "tab:gray", "is": "tab:blue", "fs": "tab:orange", "sumo": "tab:green"}
NAMES = {"rs": "RS", "is": "IS", "fs": "FS", "sumo": "SUMO parking"}
LANE_STYLE = {1: "-", 2: "--"}


def _save(fig: Figure, data: pd.DataFrame, png: Path) -> Path:
    FigureCanvasAgg(fig)
    fig.savefig(png, dpi=120)
    data.to_csv(png.with_suffix(".csv"), index=False)
    return png


def metric_vs_dp(stats: pd.DataFrame, metric: str, lanes: int, playback: str, out_dir: Path) -> Path | None:
    """MTT or MQL against dp, one panel per arrival rate: IS and FS mean lines with their
    interquartile bands; RS (and SUMO's parking) as horizontal mean lines with their bands."""
    sel = stats[(stats["lanes"] == lanes) & (stats["playback"].isin([playback, "-"]))
                & stats[f"{metric}_mean"].notna()]
    if sel.empty or not (sel["policy"].isin(["is", "fs", "rs"])).any():
        return None
    headways = sorted(sel["mean_headway_s"].unique())
    fig = Figure(figsize=(4.0 * len(headways), 3.6), layout="constrained")
    axes = fig.subplots(1, len(headways), squeeze=False)[0]
    for ax, h in zip(axes, headways):
        g = sel[sel["mean_headway_s"] == h]
        for pol in ("is", "fs"):
            p = g[g["policy"] == pol].assign(dpn=lambda t: t["dp"].astype(int)).sort_values("dpn")
            if len(p):
                ax.plot(p["dpn"], p[f"{metric}_mean"], color=COLORS[pol], marker=".", label=f"{NAMES[pol]} mean")
                ax.fill_between(p["dpn"], p[f"{metric}_q25"], p[f"{metric}_q75"], color=COLORS[pol], alpha=0.2)
        for pol in ("rs", "sumo"):
            p = g[g["policy"] == pol]
            if len(p):
                r = p.iloc[0]
                ax.axhline(r[f"{metric}_mean"], color=COLORS[pol], label=f"{NAMES[pol]} mean")
                ax.axhspan(r[f"{metric}_q25"], r[f"{metric}_q75"], color=COLORS[pol], alpha=0.15)
        ax.set_title(f"1/λ = {h:g} s")
        ax.set_xlabel("Δp")
        ax.set_ylabel(METRIC_LABELS[metric])
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.suptitle(f"{METRIC_LABELS[metric]} against Δp, {lanes}L, {playback} playback (bands: interquartile range)")
    name = f"{metric.split('_')[0]}_vs_dp_{lanes}L_{playback}.png"
    return _save(fig, sel, out_dir / name)


def best_vs_headway(stats: pd.DataFrame, metric: str, playback: str, out_dir: Path) -> Path | None:
    """The best mean over dp (IS, FS) and the mean of RS / SUMO against 1/lambda; 1L solid, 2L dashed."""
    best = best_dp(stats, metric)
    best = best[best["playback"] == playback]
    fixed = stats[stats["policy"].isin(["rs", "sumo"]) & stats["playback"].isin([playback, "-"])
                  & stats[f"{metric}_mean"].notna()]
    data = pd.concat([best, fixed], ignore_index=True)
    if data.empty:
        return None
    fig = Figure(figsize=(6.4, 4.2), layout="constrained")
    ax = fig.subplots()
    for (pol, lanes), g in data.groupby(["policy", "lanes"]):
        g = g.sort_values("mean_headway_s")
        label = f"{NAMES.get(pol, pol)} {lanes}L" + (" (best Δp)" if pol in ("is", "fs") else "")
        color = COLORS.get(pol, "k")
        ax.plot(g["mean_headway_s"], g[f"{metric}_mean"], color=color,
                linestyle=LANE_STYLE.get(int(lanes), ":"), marker="o", label=label)
        # the mean can lie outside a skewed sample's interquartile range: draw the range itself
        ax.vlines(g["mean_headway_s"], g[f"{metric}_q25"], g[f"{metric}_q75"], color=color, alpha=0.5,
                  linestyle=LANE_STYLE.get(int(lanes), ":"))
    ax.set_xlabel("1/λ (s)")
    ax.set_ylabel(METRIC_LABELS[metric])
    ax.set_title(f"Best {METRIC_LABELS[metric]} over Δp, {playback} playback (bars: IQR)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    return _save(fig, data, out_dir / f"best_{metric.split('_')[0]}_vs_headway_{playback}.png")


def playback_comparison(stats: pd.DataFrame, metric: str, out_dir: Path) -> Path | None:
    """Per setting run with both playbacks: the mean under physical against the mean under per-step."""
    pairs = playback_pairs(stats, metric)
    if pairs.empty:
        return None
    fig = Figure(figsize=(5.0, 5.0), layout="constrained")
    ax = fig.subplots()
    for pol, g in pairs.groupby("policy"):
        ax.scatter(g["per_step"], g["physical"], color=COLORS.get(pol, "k"), s=14, label=NAMES.get(pol, pol))
    lo = min(pairs["per_step"].min(), pairs["physical"].min())
    hi = max(pairs["per_step"].max(), pairs["physical"].max())
    ax.plot([lo, hi], [lo, hi], color="k", linewidth=0.8, label="equal")
    ax.set_xlabel(f"per-step playback: mean {METRIC_LABELS[metric]}")
    ax.set_ylabel(f"physical playback: mean {METRIC_LABELS[metric]}")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    return _save(fig, pairs, out_dir / f"playback_{metric.split('_')[0]}.png")


def playback_pairs(stats: pd.DataFrame, metric: str) -> pd.DataFrame:
    """Settings (policy, dp, lanes, headway) with a mean under both playbacks, one row each."""
    keys = ["policy", "dp", "lanes", "mean_headway_s"]
    s = stats[stats["playback"].isin(["per_step", "physical"])]
    wide = s.pivot_table(index=keys, columns="playback", values=f"{metric}_mean", aggfunc="first")
    if not {"per_step", "physical"} <= set(wide.columns):
        return pd.DataFrame(columns=keys + ["per_step", "physical", "difference_pct"])
    wide = wide.dropna(subset=["per_step", "physical"]).reset_index()
    wide["difference_pct"] = 100.0 * (wide["physical"] - wide["per_step"]) / wide["per_step"]
    return wide[keys + ["per_step", "physical", "difference_pct"]]
