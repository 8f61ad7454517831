"""The report from a small fixture results table: figures exist, report.md matches pandas."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from fleetpark_cosim.report import BootstrapSettings, report_from_table
from fleetpark_cosim.sweep.rows import COLUMNS


def fixture_table() -> pd.DataFrame:
    """2 lane openings x 2 headways x (RS 6 runs, IS/FS dp 0-2 with 4 runs, SUMO 4 runs), seeded values."""
    rng = np.random.default_rng(5)
    rows = []
    for lanes in (1, 2):
        for h in (2.0, 4.0):
            settings = [("rs", None, 6), ("sumo", None, 4)] + [(p, d, 4) for p in ("is", "fs") for d in (0, 1, 2)]
            for policy, dp, runs in settings:
                for r in range(runs):
                    row = {c: None for c in COLUMNS}
                    row.update(policy=policy, dp=dp, lanes=lanes, mean_headway_s=h, run_index=r,
                               playback=None if policy == "sumo" else "per_step",
                               status="ok", mtt_s=float(rng.normal(60 - 5 * (dp or 0) * (policy == "fs"), 8)),
                               mql=float(rng.integers(0, 10)), deadlocks=int(rng.integers(0, 2)),
                               deadlocks_unresolved=0)
                    rows.append(row)
    df = pd.DataFrame(rows)
    df.loc[(df.policy == "is") & (df.dp == 1) & (df.run_index == 3), ["status", "mtt_s", "mql"]] = \
        ["failed", None, None]
    df.loc[(df.policy == "fs") & (df.dp == 2) & (df.run_index == 0) & (df.lanes == 2), "status"] = "stalled"
    return df


def md_table(text: str, heading: str) -> pd.DataFrame:
    """The first markdown table after `heading` in report.md, as strings."""
    block = text.split(heading, 1)[1]
    start = block.index("|")
    lines = block[start:block.index("\n\n", start)].splitlines()
    cells = [[c.strip() for c in line.strip("|").split("|")] for line in lines]
    header, rows = cells[0], cells[2:]
    return pd.DataFrame(rows, columns=header)


@pytest.fixture(scope="module")
def report(tmp_path_factory: pytest.TempPathFactory):
    out = tmp_path_factory.mktemp("report")
    return report_from_table(fixture_table(), out, BootstrapSettings(resamples=400, seed=3))


def test_figures_and_their_csvs_exist(report) -> None:
    names = {p.name for p in report.figures}
    for metric in ("mtt", "mql"):
        assert {f"{metric}_vs_dp_1L_per_step.png", f"{metric}_vs_dp_2L_per_step.png",
                f"best_{metric}_vs_headway_per_step.png"} <= names
    for png in report.figures:
        assert png.stat().st_size > 5000 and png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
        assert len(pd.read_csv(png.with_suffix(".csv"))) > 0
    csv = pd.read_csv(report.out_dir / "mtt_vs_dp_1L_per_step.csv")
    assert set(csv["policy"]) == {"rs", "is", "fs", "sumo"} and set(csv["lanes"]) == {1}
    assert not any("playback_" in n for n in names)  # only one playback was run


def test_per_setting_numbers_match_pandas(report) -> None:
    df = fixture_table()
    text = report.report_md.read_text()
    t = md_table(text, "## Per setting")
    assert len(t) == 2 * 2 * 8
    for _, row in t.iterrows():
        sel = df[(df.policy == row["policy"]) & (df.lanes == int(row["lanes"]))
                 & (df.mean_headway_s == float(row["1/λ (s)"]))]
        sel = sel[sel.dp.isna()] if row["dp"] == "-" else sel[sel.dp == int(row["dp"])]
        ok = sel[sel.status == "ok"]
        assert int(row["runs"]) == len(sel) and int(row["ok"]) == len(ok)
        assert int(row["failed"]) == (sel.status == "failed").sum()
        assert int(row["stalled"]) == (sel.status == "stalled").sum()
        assert int(row["deadlocks"]) == sel.deadlocks.sum()
        assert float(row["MTT mean"]) == pytest.approx(ok.mtt_s.mean(), abs=5e-4)
        assert float(row["MTT median"]) == pytest.approx(ok.mtt_s.median(), abs=5e-4)
        assert float(row["MTT IQR"]) == pytest.approx(ok.mtt_s.quantile(.75) - ok.mtt_s.quantile(.25), abs=5e-4)
        assert float(row["MQL mean"]) == pytest.approx(ok.mql.mean(), abs=5e-4)


def test_best_dp_and_improvement_match_pandas(report) -> None:
    df = fixture_table()
    ok = df[df.status == "ok"]
    text = report.report_md.read_text()
    best = md_table(text, "## Best dp by mean MTT (s)")
    impr = md_table(text, "## Improvement over RS")
    impr = impr[impr["metric"] == "MTT (s)"]
    assert len(best) == 2 * 2 * 2 and len(impr) == len(best)
    for _, row in best.iterrows():
        g = ok[(ok.policy == row["policy"]) & (ok.lanes == int(row["lanes"]))
               & (ok.mean_headway_s == float(row["1/λ (s)"]))]
        means = g.groupby("dp").mtt_s.mean()
        assert int(row["best dp"]) == means.idxmin()
        assert float(row["mean"]) == pytest.approx(means.min(), abs=5e-4)
        x = g[g.dp == means.idxmin()].set_index("run_index").mtt_s
        rs = ok[(ok.policy == "rs") & (ok.lanes == int(row["lanes"]))
                & (ok.mean_headway_s == float(row["1/λ (s)"]))].set_index("run_index").mtt_s
        common = x.index.intersection(rs.index)
        expected = 100 * (rs[common].mean() - x[common].mean()) / rs[common].mean()
        i = impr[(impr.policy == row["policy"]) & (impr.lanes == row["lanes"])
                 & (impr["1/λ (s)"] == row["1/λ (s)"])].iloc[0]
        assert float(i["improvement %"]) == pytest.approx(expected, abs=5e-4)
        assert int(i["pairs"]) == len(common) and i["paired"] == "yes"
        assert float(i["CI low %"]) <= float(i["improvement %"]) <= float(i["CI high %"])
        assert float(i["CI low %"]) < float(i["CI high %"])


def test_the_bootstrap_is_seeded(tmp_path: Path, report) -> None:
    again = report_from_table(fixture_table(), tmp_path / "a", BootstrapSettings(resamples=400, seed=3))
    other = report_from_table(fixture_table(), tmp_path / "b", BootstrapSettings(resamples=400, seed=4))
    pd.testing.assert_frame_equal(again.improvements, report.improvements)
    assert not np.allclose(other.improvements["ci_low_pct"], report.improvements["ci_low_pct"])


def test_the_report_does_not_depend_on_the_order_runs_finished_in(tmp_path: Path, report) -> None:
    shuffled = fixture_table().sample(frac=1.0, random_state=11).reset_index(drop=True)
    again = report_from_table(shuffled, tmp_path / "s", BootstrapSettings(resamples=400, seed=3))
    pd.testing.assert_frame_equal(again.improvements, report.improvements)
    csvs = sorted(p.name for p in report.report_md.parent.glob("*.csv"))
    assert "settings.csv" in csvs and len(csvs) > 3
    for name in csvs:   # to the last digit: means summed in the same order
        assert (tmp_path / "s" / name).read_bytes() == (report.report_md.parent / name).read_bytes(), name


@pytest.mark.filterwarnings("error")
def test_an_rs_mean_of_zero_gives_no_percentage_and_no_warning() -> None:
    from fleetpark_cosim.report.stats import improvement_over_rs

    rows = []
    for policy, dp, values in (("rs", None, [0.0, 0.0, 0.0, 2.0]), ("is", 1, [1.0, 1.0, 1.0, 1.0])):
        for r, v in enumerate(values):
            row = {c: None for c in COLUMNS}
            row.update(policy=policy, dp=dp, lanes=1, mean_headway_s=7.0, run_index=r, playback="per_step",
                       status="ok", mtt_s=50.0, mql=v, deadlocks=0, deadlocks_unresolved=0)
            rows.append(row)
    df = pd.DataFrame(rows)
    boot = BootstrapSettings(resamples=400, seed=3)
    res = improvement_over_rs(df, "is", "1", 1, 7.0, "per_step", "mql", boot)
    # RS's mean 0.5 gives -100 %; resamples that drew only RS zeros are left out of the interval,
    # so it is finite (at most +50 %: RS's mean is at most 2, IS's is 1)
    assert res["improvement_pct"] == pytest.approx(-100.0)
    assert np.isfinite(res["ci_low_pct"]) and res["ci_low_pct"] <= res["ci_high_pct"] <= 50.0
    zero = improvement_over_rs(df[df.run_index < 3], "is", "1", 1, 7.0, "per_step", "mql", boot)
    assert np.isnan(zero["improvement_pct"]) and np.isnan(zero["ci_low_pct"]) and np.isnan(zero["ci_high_pct"])
