"""The results store: atomic appends, merges, and recovery from a merge cut short."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from fleetpark_cosim.config import load_config
from fleetpark_cosim.paths import CONFIG_DIR
from fleetpark_cosim.sweep import Policy, ResultsStore, SweepError, SweepGrid, read_results
from fleetpark_cosim.sweep.rows import failed_row, row_from_summary


def _rows(n: int) -> list[dict]:
    grid = SweepGrid(policies=(Policy.RS,), headways_s=(2.0,), lanes=(1,), rs_runs=n, seed=3)
    specs = grid.run_specs(load_config(CONFIG_DIR / "paper.toml"))
    summary = {"results": {"mtt_s": 40.0, "mql": 2, "status": "completed", "stuck_vehicles": ["v1", "v2"]}}
    return [row_from_summary(s, summary) if s.run_index % 2 else failed_row(s, "boom") for s in specs]


def test_appends_merge_every_n_and_read_back(tmp_path: Path) -> None:
    rows = _rows(7)
    with ResultsStore(tmp_path, compact_every=3) as store:
        for row in rows:
            store.append(row)
        files = sorted(p.name for p in (tmp_path / "results").glob("*.parquet"))
        assert len(files) == 3 and sum(f.startswith("merged-") for f in files) == 2  # 3+3 merged, 1 single
        store.consolidate()
        assert len(list((tmp_path / "results").glob("*.parquet"))) == 1
        assert store.finished_keys() == {r["run_key"] for r in rows}
    df = read_results(tmp_path).set_index("run_key")
    assert len(df) == 7
    assert df.loc["rs-1L-h2-per_step#1", "stuck_vehicles"] == 2 and df.loc["rs-1L-h2-per_step#1", "status"] == "ok"
    assert df.loc["rs-1L-h2-per_step#0", "error"] == "boom"


def test_a_merge_cut_short_after_its_commit_is_finished_on_open(tmp_path: Path) -> None:
    rows = _rows(4)
    with ResultsStore(tmp_path, compact_every=100) as store:
        for row in rows:
            store.append(row)
    results, staging = tmp_path / "results", tmp_path / ".staging"
    parts = sorted(results.glob("part-*.parquet"))
    # what a merge leaves when the process dies right after its commit: merged file and journal in
    # staging, two of the replaced files already deleted
    with ResultsStore(tmp_path / "scratch", compact_every=100) as other:
        for row in rows:
            other.append(row)
        other.compact()
    merged = next((tmp_path / "scratch" / "results").glob("merged-*.parquet"))
    shutil.copy(merged, staging / merged.name)
    (staging / (merged.name + ".json")).write_text(json.dumps({"merged": merged.name,
                                                               "replaces": [p.name for p in parts]}))
    for p in parts[:2]:
        p.unlink()
    (staging / "part-half-written.parquet").write_bytes(b"PAR1 not finished")
    with ResultsStore(tmp_path) as store:
        assert store.finished_keys() == {r["run_key"] for r in rows}
    df = read_results(tmp_path)
    assert len(df) == 4 and df["run_key"].is_unique
    assert list(staging.iterdir()) == []


def test_an_uncommitted_merge_is_dropped(tmp_path: Path) -> None:
    rows = _rows(2)
    with ResultsStore(tmp_path) as store:
        for row in rows:
            store.append(row)
    (tmp_path / ".staging" / "merged-x.parquet").write_bytes(b"partial")
    with ResultsStore(tmp_path) as store:
        assert len(store.read()) == 2
    assert list((tmp_path / ".staging").iterdir()) == []


def test_a_second_writer_is_refused(tmp_path: Path) -> None:
    with ResultsStore(tmp_path):
        with pytest.raises(SweepError, match="another sweep is writing to this folder"):
            ResultsStore(tmp_path).open()
