"""Sweeps end to end on local worker processes, with small stand-in run functions.

The stand-ins return a summary computed from the run's seed and setting, so the results
table can be checked value by value; the real co-simulation is not the point here.
"""

from __future__ import annotations

import math
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pandas as pd
import pytest

from fleetpark_cosim.paths import CONFIG_DIR
from fleetpark_cosim.sweep import (Policy, RunSpec, SweepConfig, SweepError, SweepGrid, SweepOptions,
                                   read_results, run_seed, run_sweep)

TESTS_DIR = Path(__file__).resolve().parent
BOOM_KEY = "is-dp1-1L-h2-per_step#1"


def fake_mtt(spec: RunSpec) -> float:
    return 30.0 + spec.seed % 1000 / 100.0 + (spec.setting.dp or 0)


def block_until_orphaned() -> None:
    """A run that never ends on its own: the worker waits until the main process is gone, then exits
    (its parent changes), or until the pool kills it."""
    parent = os.getppid()
    while os.getppid() == parent:
        time.sleep(0.01)
    os._exit(0)


def count_start(count_dir: str) -> int:
    """Record that a run started (one file per run) and return how many have started so far."""
    starts = Path(count_dir)
    n = len(list(starts.glob("start-*"))) + 1
    (starts / f"start-{n}").touch()
    return n


def fake_execute(spec: RunSpec) -> dict:
    """A deterministic summary; BOOM_KEY raises; with FLEETPARK_TEST_COUNT_DIR (one worker), the run
    after the first FLEETPARK_TEST_BLOCK_AFTER never ends."""
    count_dir = os.environ.get("FLEETPARK_TEST_COUNT_DIR")
    if count_dir and count_start(count_dir) > int(os.environ["FLEETPARK_TEST_BLOCK_AFTER"]):
        block_until_orphaned()
    if spec.key == BOOM_KEY and os.environ.get("FLEETPARK_TEST_BOOM") == "1":
        raise RuntimeError("bad spot table")
    marker_dir = os.environ.get("FLEETPARK_TEST_DIE_ONCE")
    if marker_dir and spec.run_index == 0 and spec.setting.dp == 0:
        marker = Path(marker_dir) / "died"
        if not marker.exists():
            marker.write_text(str(os.getpid()))
            os.kill(os.getpid(), signal.SIGKILL)
    if os.environ.get("FLEETPARK_TEST_HANG_KEY") == spec.key:
        block_until_orphaned()
    return {
        "settings": {"layout_id": "lot-test", "maneuver_library_id": "lib-test"},
        "results": {"mtt_s": fake_mtt(spec), "mql": float(spec.run_index), "n_vehicles": 48, "n_parked": 48,
                    "deadlocks": spec.run_index, "deadlocks_unresolved": 0, "sim_time_s": 120.0,
                    "wall_time_s": 0.01, "status": "completed", "stuck_vehicles": []},
    }


def slow_execute(spec: RunSpec) -> dict:
    """fake_execute after FLEETPARK_TEST_RUN_S seconds, so that a sweep can be broken mid-way. With
    FLEETPARK_TEST_HOLD_DIR, every try leaves a file `try-KEY-PID-N` there, and the first try of the
    run FLEETPARK_TEST_HOLD_KEY writes its process id to HOLD_DIR/held and waits to be killed (at
    most a minute)."""
    hold_dir = os.environ.get("FLEETPARK_TEST_HOLD_DIR")
    if hold_dir:
        tries = Path(hold_dir)
        (tries / f"try-{spec.key}-{os.getpid()}-{time.monotonic_ns()}").touch()
        if spec.key == os.environ["FLEETPARK_TEST_HOLD_KEY"]:
            try:
                os.close(os.open(tries / "first-try", os.O_CREAT | os.O_EXCL))
            except FileExistsError:
                pass  # a later try runs as every other run does
            else:
                time.sleep(0.2)  # the try's start has reached the scheduler long before the kill
                (tries / "held.tmp").write_text(str(os.getpid()))
                os.replace(tries / "held.tmp", tries / "held")
                time.sleep(60)
    time.sleep(float(os.environ.get("FLEETPARK_TEST_RUN_S", "0")))
    return fake_execute(spec)


def tiny_config(runs: int = 2, dp: tuple[int, ...] = (0, 1)) -> SweepConfig:
    grid = SweepGrid(policies=(Policy.IS,), headways_s=(2.0,), lanes=(1,), dp=dp, runs=runs, seed=7)
    return SweepConfig(CONFIG_DIR / "paper.toml", grid, SweepOptions(run_timeout_s=0, compact_every=3))


def test_tiny_sweep_end_to_end(tmp_path: Path) -> None:
    outcome = run_sweep(tiny_config(), tmp_path, workers=2, execute_fn=fake_execute, progress=False)
    assert (outcome.total, outcome.ran, outcome.failed, outcome.skipped) == (4, 4, 0, 0)
    df = pd.read_parquet(tmp_path / "results")
    assert len(df) == 4 and df["run_key"].is_unique
    assert set(df["setting_key"]) == {"is-dp0-1L-h2-per_step", "is-dp1-1L-h2-per_step"}
    assert (df["status"] == "ok").all() and (df["run_status"] == "completed").all()
    for _, row in df.iterrows():
        assert row["seed"] == run_seed(7, int(row["run_index"]))
        assert row["mtt_s"] == pytest.approx(30.0 + row["seed"] % 1000 / 100.0 + row["dp"])
        assert row["deadlocks"] == row["run_index"] and row["layout_id"] == "lot-test"
        assert math.isfinite(row["worker_wall_s"])  # recorded (its size is the machine's)
    # common random numbers: run r has the same seed in both settings, different runs differ
    seeds = df.groupby("run_index")["seed"].nunique()
    assert (seeds == 1).all() and df.loc[df.run_index == 0, "seed"].iloc[0] != df.loc[df.run_index == 1, "seed"].iloc[0]
    # one merged file at the end, no per-run files left behind
    assert len(list((tmp_path / "results").glob("*.parquet"))) == 1
    # running it again does nothing
    again = run_sweep(tiny_config(), tmp_path, workers=1, execute_fn=fake_execute, progress=False)
    assert (again.skipped, again.ran) == (4, 0) and len(read_results(tmp_path)) == 4


def test_a_run_that_raises_is_recorded_failed_and_the_others_finish(tmp_path: Path,
                                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("FLEETPARK_TEST_BOOM", "1")
    outcome = run_sweep(tiny_config(runs=3), tmp_path, workers=1, execute_fn=fake_execute, progress=False)
    assert (outcome.ran, outcome.failed) == (6, 1)
    df = read_results(tmp_path).set_index("run_key")
    bad = df.loc[BOOM_KEY]
    assert bad["status"] == "failed" and "RuntimeError: bad spot table" in bad["error"]
    assert pd.isna(bad["mtt_s"])
    others = df.drop(index=BOOM_KEY)
    assert (others["status"] == "ok").all() and others["mtt_s"].notna().all() and others["error"].isna().all()


def test_resume_after_the_main_process_is_killed(tmp_path: Path) -> None:
    out = tmp_path / "sweep"
    starts = tmp_path / "starts"
    starts.mkdir()
    script = textwrap.dedent(f"""
        import test_sweep_run as t
        from fleetpark_cosim.sweep import run_sweep
        run_sweep(t.tiny_config(runs=6), {str(out)!r}, workers=1, execute_fn=t.fake_execute, progress=False)
    """)
    # One worker: runs 1-3 finish, run 4 never does. The pool hands a worker its next run only after
    # it recorded the last one's row, so once run 4 has started the store holds exactly 3 rows.
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(TESTS_DIR), *sys.path]),
           "FLEETPARK_TEST_COUNT_DIR": str(starts), "FLEETPARK_TEST_BLOCK_AFTER": "3"}
    proc = subprocess.Popen([sys.executable, "-c", script], env=env)
    try:
        while len(list(starts.glob("start-*"))) < 4:
            assert proc.poll() is None, "the sweep ended before it could be killed"
            time.sleep(0.01)
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
    finally:
        if proc.poll() is None:
            proc.kill()
    before = read_results(out)
    assert len(before) == 3 and before["run_key"].is_unique
    outcome = run_sweep(tiny_config(runs=6), out, workers=2, execute_fn=fake_execute, progress=False)
    after = read_results(out)
    assert outcome.skipped == len(before) and outcome.ran == 12 - len(before)
    assert len(after) == 12 and after["run_key"].is_unique and (after["status"] == "ok").all()
    kept = after.set_index("run_key").loc[before["run_key"], "worker"]
    assert list(kept) == list(before["worker"])  # the runs from before the kill were not redone


def test_a_killed_worker_is_replaced_and_its_run_redone(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("FLEETPARK_TEST_DIE_ONCE", str(tmp_path))
    out = tmp_path / "sweep"
    outcome = run_sweep(tiny_config(), out, workers=1, execute_fn=fake_execute, progress=False)
    assert (tmp_path / "died").exists() and (outcome.ran, outcome.failed) == (4, 0)
    df = read_results(out).set_index("run_key")
    assert df.loc["is-dp0-1L-h2-per_step#0", "attempts"] == 2
    assert (df["status"] == "ok").all() and len(df) == 4


def test_a_run_over_the_time_limit_is_killed_as_timeout(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("FLEETPARK_TEST_HANG_KEY", "is-dp1-1L-h2-per_step#0")
    cfg = tiny_config()
    # the hanging run never ends by itself; the others take milliseconds, far below the limit
    cfg = SweepConfig(cfg.base_config, cfg.grid, SweepOptions(run_timeout_s=2.0, compact_every=3))
    outcome = run_sweep(cfg, tmp_path, workers=2, execute_fn=fake_execute, progress=False)
    df = read_results(tmp_path).set_index("run_key")
    assert df.loc["is-dp1-1L-h2-per_step#0", "status"] == "timeout"
    assert "run_timeout_s" in df.loc["is-dp1-1L-h2-per_step#0", "error"]
    assert outcome.failed == 1 and (df.drop(index="is-dp1-1L-h2-per_step#0")["status"] == "ok").all()


def test_a_different_grid_into_the_same_folder_is_refused(tmp_path: Path) -> None:
    run_sweep(tiny_config(runs=1), tmp_path, workers=1, execute_fn=fake_execute, progress=False)
    with pytest.raises(SweepError, match=r"different sweep \(grid.runs: saved 1, now 2\)"):
        run_sweep(tiny_config(runs=2), tmp_path, workers=1, execute_fn=fake_execute, progress=False)
    assert len(read_results(tmp_path)) == 2
