"""Statistics of a sweep's results table: per setting, best dp, improvement over RS.

MTT and MQL statistics are over the runs that finished (status ok): a stalled or failed run
has no complete MTT. Failures, stalls and deadlocks are counted separately per setting.
"""

from __future__ import annotations

import zlib

import numpy as np
import pandas as pd

from ..controller import RESOLUTIONS
from .bootstrap import BootstrapSettings

SETTING_COLUMNS = ["policy", "dp", "lanes", "mean_headway_s", "playback"]
GROUP_COLUMNS = ["lanes", "mean_headway_s", "playback"]   # what RS and IS/FS are compared within
METRICS = ("mtt_s", "mql")
METRIC_LABELS = {"mtt_s": "MTT (s)", "mql": "MQL (vehicles)"}
POLICY_ORDER = ["rs", "is", "fs", "sumo"]


def normalise(df: pd.DataFrame) -> pd.DataFrame:
    """A copy with the key columns in comparable form ('-' for a missing dp or playback)."""
    out = df.copy()
    out["dp"] = out["dp"].astype("Float64").astype(object).where(out["dp"].notna(), None)
    out["dp"] = out["dp"].map(lambda v: "-" if v is None else str(int(v)))
    out["playback"] = out["playback"].astype(object).where(out["playback"].notna(), "-").astype(str)
    out["policy"] = out["policy"].astype(str)
    return out


def setting_stats(df: pd.DataFrame) -> pd.DataFrame:
    """One row per setting: run counts, failures, deadlocks, and mean/median/quartiles of MTT and MQL."""
    d = normalise(df)
    rows = []
    for key, g in d.groupby(SETTING_COLUMNS, sort=False):
        ok = g[g["status"] == "ok"]
        row = dict(zip(SETTING_COLUMNS, key))
        row.update(
            runs=len(g),
            ok=len(ok),
            failed=int(g["status"].isin(["failed", "timeout"]).sum()),
            stalled=int((g["status"] == "stalled").sum()),
            deadlocks=int(g["deadlocks"].fillna(0).sum()),
            runs_with_deadlock=int((g["deadlocks"].fillna(0) > 0).sum()),
            deadlocks_unresolved=int(g["deadlocks_unresolved"].fillna(0).sum()),
            **{f"deadlocks_{how}": int(g[f"deadlocks_{how}"].fillna(0).sum()) if f"deadlocks_{how}" in g else 0
               for how in RESOLUTIONS},
        )
        for m in METRICS:
            v = ok[m].dropna().astype(float)
            q25, q75 = (v.quantile(0.25), v.quantile(0.75)) if len(v) else (np.nan, np.nan)
            row.update({f"{m}_mean": v.mean(), f"{m}_median": v.median(), f"{m}_q25": q25,
                        f"{m}_q75": q75, f"{m}_iqr": q75 - q25})
        rows.append(row)
    out = pd.DataFrame(rows)
    if out.empty:
        return out
    out["_p"] = out["policy"].map(lambda p: POLICY_ORDER.index(p) if p in POLICY_ORDER else len(POLICY_ORDER))
    out["_dp"] = out["dp"].map(lambda v: -1 if v == "-" else int(v))
    out = out.sort_values(["lanes", "mean_headway_s", "playback", "_p", "_dp"]).drop(columns=["_p", "_dp"])
    return out.reset_index(drop=True)


def best_dp(stats: pd.DataFrame, metric: str) -> pd.DataFrame:
    """For IS and FS in each (lanes, headway, playback): the dp with the lowest mean of `metric`."""
    tuned = stats[stats["policy"].isin(["is", "fs"])].dropna(subset=[f"{metric}_mean"])
    if tuned.empty:
        return tuned.iloc[0:0]
    idx = tuned.groupby(GROUP_COLUMNS + ["policy"], sort=False)[f"{metric}_mean"].idxmin()
    return tuned.loc[idx].reset_index(drop=True)


def improvement_over_rs(df: pd.DataFrame, policy: str, dp: str, lanes: int, headway: float, playback: str,
                        metric: str, boot: BootstrapSettings) -> dict:
    """Improvement of a setting over RS in the same (lanes, headway, playback), in percent of RS's mean.

    100 * (mean_RS - mean_X) / mean_RS, over finished runs. Paired by run index where both have
    finished runs with the same index (common random numbers); otherwise the two samples are
    resampled independently. The percentile interval comes from `boot.resamples` resamples seeded
    by (boot.seed, the setting).
    """
    d = normalise(df)
    ok = d[(d["status"] == "ok") & (d["lanes"] == lanes) & (d["mean_headway_s"] == headway)
           & (d["playback"] == playback)]
    # In run-index order: the resamples must not depend on the order the runs finished in.
    x = ok[(ok["policy"] == policy) & (ok["dp"] == dp)].set_index("run_index")[metric].dropna().sort_index()
    rs = ok[ok["policy"] == "rs"].set_index("run_index")[metric].dropna().sort_index()
    key = f"{policy}-{dp}-{lanes}-{headway:g}-{playback}-{metric}"
    rng = np.random.default_rng(np.random.SeedSequence(boot.seed, spawn_key=(zlib.crc32(key.encode()),)))
    common = x.index.intersection(rs.index).sort_values()
    out = {"n_x": len(x), "n_rs": len(rs), "n_pairs": len(common), "paired": len(common) >= 2}
    if len(x) == 0 or len(rs) == 0:
        return {**out, "improvement_pct": np.nan, "ci_low_pct": np.nan, "ci_high_pct": np.nan}
    if out["paired"]:
        xa, ra = x.loc[common].to_numpy(float), rs.loc[common].to_numpy(float)
        point = _pct(ra.mean(), xa.mean())
        picks = rng.integers(0, len(common), size=(boot.resamples, len(common)))
        draws = _pct(ra[picks].mean(axis=1), xa[picks].mean(axis=1))
    else:
        xa, ra = x.to_numpy(float), rs.to_numpy(float)
        point = _pct(ra.mean(), xa.mean())
        xm = xa[rng.integers(0, len(xa), size=(boot.resamples, len(xa)))].mean(axis=1)
        rm = ra[rng.integers(0, len(ra), size=(boot.resamples, len(ra)))].mean(axis=1)
        draws = _pct(rm, xm)
    alpha = (1.0 - boot.confidence) / 2.0
    # resamples in which RS's mean is 0 have no relative improvement: the interval is over the others
    lo, hi = np.nanquantile(draws, [alpha, 1.0 - alpha]) if np.isfinite(draws).any() else (np.nan, np.nan)
    return {**out, "improvement_pct": float(point), "ci_low_pct": float(lo), "ci_high_pct": float(hi)}


def improvements(df: pd.DataFrame, stats: pd.DataFrame, metric: str, boot: BootstrapSettings) -> pd.DataFrame:
    """Improvement over RS of IS and FS at their best dp (by mean `metric`) in every group with RS."""
    rows = []
    for _, b in best_dp(stats, metric).iterrows():
        res = improvement_over_rs(df, b["policy"], b["dp"], int(b["lanes"]), float(b["mean_headway_s"]),
                                  b["playback"], metric, boot)
        rows.append({"metric": metric, **{c: b[c] for c in SETTING_COLUMNS}, **res})
    return pd.DataFrame(rows)


def _pct(rs_mean: np.ndarray | float, x_mean: np.ndarray | float) -> np.ndarray | float:
    """100 (RS - X) / RS; NaN where RS's mean is 0 (e.g. no queue at all): no relative change exists."""
    rs, x = np.asarray(rs_mean, dtype=float), np.asarray(x_mean, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.where(rs != 0.0, 100.0 * (rs - x) / rs, np.nan)
    return out if out.ndim else float(out)
