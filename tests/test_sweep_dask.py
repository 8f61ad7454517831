"""Sweeps on a real Dask cluster (a local scheduler with two worker processes, one thread each).

Skipped where the optional `cluster` extra is not installed.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from fleetpark_cosim.paths import CONFIG_DIR
from fleetpark_cosim.sweep import Policy, RunSpec, SweepConfig, SweepGrid, SweepOptions, read_results, run_sweep
from fleetpark_cosim.sweep.runner import execute, run_one

distributed = pytest.importorskip("dask.distributed")

import test_sweep_run as local  # noqa: E402  (the local pool's fake runs, importable by the workers)

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def scheduler():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        yield cluster.scheduler_address


def boom_execute(spec: RunSpec) -> dict:
    """The fake runs, but one of them raises."""
    if spec.key == local.BOOM_KEY:
        raise RuntimeError("bad spot table")
    return local.fake_execute(spec)


def test_a_dask_sweep_records_what_the_local_pool_does(tmp_path: Path, scheduler: str) -> None:
    on_dask = run_sweep(local.tiny_config(runs=3), tmp_path / "dask", scheduler=scheduler,
                        execute_fn=local.fake_execute, progress=False)
    run_sweep(local.tiny_config(runs=3), tmp_path / "local", workers=2, execute_fn=local.fake_execute,
              progress=False)
    assert (on_dask.total, on_dask.ran, on_dask.failed) == (6, 6, 0)
    cols = ["run_key", "seed", "status", "mtt_s", "mql"]
    dask_rows = read_results(tmp_path / "dask").sort_values("run_key")[cols].reset_index(drop=True)
    local_rows = read_results(tmp_path / "local").sort_values("run_key")[cols].reset_index(drop=True)
    assert dask_rows.equals(local_rows)
    assert read_results(tmp_path / "dask")["worker"].nunique() == 2   # both workers took runs
    again = run_sweep(local.tiny_config(runs=3), tmp_path / "dask", scheduler=scheduler,
                      execute_fn=local.fake_execute, progress=False)
    assert (again.skipped, again.ran) == (6, 0)


def test_a_run_that_raises_on_a_dask_worker_is_a_failed_row(tmp_path: Path, scheduler: str) -> None:
    outcome = run_sweep(local.tiny_config(runs=3), tmp_path, scheduler=scheduler, execute_fn=boom_execute,
                        progress=False)
    rows = read_results(tmp_path).set_index("run_key")
    assert (outcome.ran, outcome.failed) == (6, 1)
    assert rows.loc[local.BOOM_KEY, "status"] == "failed"
    assert "RuntimeError: bad spot table" in rows.loc[local.BOOM_KEY, "error"]
    assert (rows.drop(local.BOOM_KEY)["status"] == "ok").all()


@pytest.mark.sumo
def test_real_co_simulated_runs_on_dask_match_runs_in_this_process(tmp_path: Path, scheduler: str) -> None:
    grid = SweepGrid(policies=(Policy.IS,), headways_s=(2.0,), lanes=(1, 2), dp=(3,), runs=1, seed=11)
    config = SweepConfig(CONFIG_DIR / "paper.toml", grid, SweepOptions(run_timeout_s=0, compact_every=50))
    outcome = run_sweep(config, tmp_path, scheduler=scheduler, execute_fn=execute, progress=False)
    assert (outcome.ran, outcome.failed) == (2, 0)
    rows = read_results(tmp_path).set_index("run_key")
    for spec in grid.run_specs(config.load_base()):
        here = run_one(execute, spec)
        for key in ("status", "mtt_s", "mql", "n_parked", "deadlocks", "sim_time_s"):
            assert rows.loc[spec.key, key] == here[key], (spec.key, key)
