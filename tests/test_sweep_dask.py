"""Sweeps on a real Dask cluster (a local scheduler with two worker processes, one thread each), and
the same cluster failing under a sweep: a worker or the scheduler killed mid-way.

Skipped where the optional `cluster` extra is not installed.
"""

from __future__ import annotations

import functools
import json
import os
import re
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest

from fleetpark_cosim.cli import main
from fleetpark_cosim.paths import CONFIG_DIR
from fleetpark_cosim.sweep import Policy, RunSpec, SweepConfig, SweepGrid, SweepOptions, read_results, run_sweep
from fleetpark_cosim.sweep import driver
from fleetpark_cosim.sweep.errors import EXIT_CLUSTER, ClusterError
from fleetpark_cosim.sweep.runner import execute, run_one

distributed = pytest.importorskip("dask.distributed")

import dask  # noqa: E402  (installed with distributed)

import test_sweep_run as local  # noqa: E402  (the local pool's fake runs, importable by the workers)

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def scheduler(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    os.environ["FLEETPARK_TEST_CRASH_FLAG"] = str(tmp_path_factory.mktemp("crash") / "crash")  # crash_execute
    # Dask gives up a run after its workers died twice (KilledWorker), as the local pool does
    # (one run at a time on a worker: none queued behind it, so a worker's death loses only its own run)
    with dask.config.set({"distributed.scheduler.allowed-failures": 1,
                          "distributed.scheduler.worker-saturation": 1.0}), \
            distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                     dashboard_address=None) as cluster:
        yield cluster.scheduler_address
    del os.environ["FLEETPARK_TEST_CRASH_FLAG"]


def boom_execute(spec: RunSpec) -> dict:
    """The fake runs, but one of them raises."""
    if spec.key == local.BOOM_KEY:
        raise RuntimeError("bad spot table")
    return local.fake_execute(spec)


def crash_execute(spec: RunSpec) -> dict:
    """The fake runs, but while the file FLEETPARK_TEST_CRASH_FLAG exists one of them kills its worker."""
    if spec.key == local.BOOM_KEY and Path(os.environ["FLEETPARK_TEST_CRASH_FLAG"]).exists():
        os.kill(os.getpid(), signal.SIGKILL)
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


def test_a_run_that_takes_its_workers_down_is_not_stored_and_the_same_sweep_runs_it_again(
        tmp_path: Path, scheduler: str) -> None:
    flag = Path(os.environ["FLEETPARK_TEST_CRASH_FLAG"])
    flag.touch()
    try:
        with pytest.raises(ClusterError) as lost:
            run_sweep(local.tiny_config(runs=3), tmp_path, scheduler=scheduler, execute_fn=crash_execute,
                      progress=False)
    finally:
        flag.unlink()
    message = str(lost.value)
    # the crashing run, and any other run Dask had queued on the worker both times it died, is lost
    found = re.match(rf"--scheduler {re.escape(scheduler)}: (\d+) runs? did not come back from the cluster "
                     rf"\(first (\S+): KilledWorker: ", message)
    assert found, message
    n_lost = int(found.group(1))
    assert 1 <= n_lost <= 2, message
    assert message.endswith(f"{6 - n_lost} of 6 runs are stored in {tmp_path / 'results'} ({6 - n_lost} by this "
                            f"call); run the same command again to run the other {n_lost}")
    rows = read_results(tmp_path)
    assert len(rows) == 6 - n_lost and local.BOOM_KEY not in set(rows["run_key"])
    assert (rows["status"] == "ok").all()
    again = run_sweep(local.tiny_config(runs=3), tmp_path, scheduler=scheduler, execute_fn=crash_execute,
                      progress=False)
    assert (again.skipped, again.ran, again.failed) == (6 - n_lost, n_lost, 0)
    rows = read_results(tmp_path)
    assert len(rows) == 6 and rows["run_key"].is_unique and (rows["status"] == "ok").all()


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


# ---------------------------------------------------------------- a cluster a test can break
RUN_S = "0.3"   # each slow run's length: a sweep of 16 runs on two workers lasts about 2.5 s
HELD_KEY = "is-dp1-1L-h2-per_step#1"


def wait_for(condition: Callable[[], bool], what: str, timeout_s: float = 60.0) -> None:
    deadline = time.monotonic() + timeout_s
    while not condition():
        assert time.monotonic() < deadline, f"timed out waiting for {what}"
        time.sleep(0.01)


class ProcessCluster:
    """`dask scheduler` and two `dask worker --nthreads 1` as processes of their own (each in its own
    process group, the worker's nanny with its worker), which a test can kill."""

    def __init__(self, folder: Path, env: dict[str, str]) -> None:
        folder.mkdir(parents=True, exist_ok=True)
        info = folder / "scheduler.json"
        self.scheduler = self._start(["distributed.cli.dask_scheduler", "--host", "127.0.0.1", "--port", "0",
                                      "--no-dashboard", "--scheduler-file", str(info)], env, folder / "scheduler.log")
        self.workers: list[subprocess.Popen] = []
        wait_for(lambda: info.exists() and info.stat().st_size > 0, "the scheduler to start")
        self.address = json.loads(info.read_text())["address"]
        self.workers = [self._start(["distributed.cli.dask_worker", self.address, "--nthreads", "1",
                                     "--no-dashboard"], env, folder / f"worker{i}.log") for i in range(2)]
        client = distributed.Client(self.address, timeout="30s", set_as_default=False)
        try:
            client.wait_for_workers(2, timeout=60)
        finally:
            client.close()

    @staticmethod
    def _start(module_args: list[str], env: dict[str, str], log: Path) -> subprocess.Popen:
        with open(log, "w") as out:
            return subprocess.Popen([sys.executable, "-m", *module_args], env=env, stdout=out,
                                    stderr=subprocess.STDOUT, start_new_session=True)

    @staticmethod
    def kill(proc: subprocess.Popen) -> None:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()

    def close(self) -> None:
        for proc in [*self.workers, self.scheduler]:
            self.kill(proc)


def cluster_env(tmp_path: Path, **extra: str) -> dict[str, str]:
    """The workers import the slow stand-in run function from this folder."""
    return {**os.environ, "PYTHONPATH": os.pathsep.join([str(local.TESTS_DIR), *sys.path]),
            "FLEETPARK_TEST_RUN_S": RUN_S, **extra}


@pytest.fixture
def clusters(tmp_path: Path) -> Iterator[Callable[..., ProcessCluster]]:
    """Start clusters on demand; every one started is killed at the end."""
    started: list[ProcessCluster] = []

    def start(**env: str) -> ProcessCluster:
        started.append(ProcessCluster(tmp_path / f"cluster{len(started)}", cluster_env(tmp_path, **env)))
        return started[-1]

    yield start
    for cluster in started:
        cluster.close()


def expected_row(spec: RunSpec) -> dict:
    return run_one(local.fake_execute, spec)


def assert_real_results(rows, config: SweepConfig) -> None:
    """Every row is its run's own result, once."""
    assert rows["run_key"].is_unique and (rows["status"] == "ok").all()
    specs = {s.key: s for s in config.grid.run_specs(config.load_base())}
    for row in rows.itertuples():
        want = expected_row(specs[row.run_key])
        assert (row.seed, row.mtt_s, row.mql, row.deadlocks) == \
            (want["seed"], want["mtt_s"], want["mql"], want["deadlocks"]), row.run_key


def test_a_worker_killed_mid_run_costs_that_run_one_more_try(tmp_path: Path, clusters) -> None:
    hold = tmp_path / "hold"
    hold.mkdir()
    cluster = clusters(FLEETPARK_TEST_HOLD_DIR=str(hold), FLEETPARK_TEST_HOLD_KEY=HELD_KEY)
    killed: list[int] = []

    def kill_the_held_run() -> None:  # its first try waits on its worker until this kills it
        wait_for(lambda: (hold / "held").exists(), "the held run to start")
        pid = int((hold / "held").read_text())
        os.kill(pid, signal.SIGKILL)
        killed.append(pid)

    killer = threading.Thread(target=kill_the_held_run, daemon=True)
    killer.start()
    config = local.tiny_config(runs=4)
    outcome = run_sweep(config, tmp_path / "sweep", scheduler=cluster.address, execute_fn=local.slow_execute,
                        progress=False)
    killer.join(timeout=5)
    assert killed, "the held run never started"
    rows = read_results(tmp_path / "sweep").set_index("run_key", drop=False)
    assert (outcome.total, outcome.ran, outcome.failed) == (8, 8, 0) and len(rows) == 8
    assert_real_results(rows, config)
    assert rows.loc[HELD_KEY, "attempts"] == 2                      # its try on the killed worker counts
    # and every run's tries are the ones it made: 1, or 2 for a run whose row died with that worker
    # before the sweep fetched it; a run only queued there had not started
    tries = [p.name.removeprefix("try-").rsplit("-", 2)[0] for p in hold.glob("try-*")]
    assert {key: tries.count(key) for key in rows.index} == rows["attempts"].to_dict()
    assert not rows.loc[HELD_KEY, "worker"].endswith(f":{killed[0]}")


SWEEP_CLI = ("import functools, sys, test_sweep_run as t, fleetpark_cosim.sweep.driver as d; "
             "from fleetpark_cosim.cli import main; "
             "d.run_sweep = functools.partial(d.run_sweep, execute_fn=t.slow_execute); "
             "sys.exit(main(sys.argv[1:]))")


def sweep_command(tmp_path: Path, address: str) -> list[str]:
    """`fleetpark sweep` of 16 slow runs, with the stand-in run function in place of the real one."""
    sweep_file = tmp_path / "sweep.toml"
    sweep_file.write_text(f"""[sweep]\nbase_config = "{CONFIG_DIR / 'paper.toml'}"\nrun_timeout_s = 0\n"""
                          "compact_every = 100\n\n[grid]\npolicies = [\"is\"]\nheadways_s = [2.0]\n"
                          "lanes = [1]\ndp = [0, 1]\nruns = 8\nseed = 7\n")
    return [sys.executable, "-c", SWEEP_CLI, "sweep", "--config", str(sweep_file), "--out",
            str(tmp_path / "sweep"), "--scheduler", address, "--no-progress"]


def test_a_lost_scheduler_ends_the_sweep_in_one_line_and_the_same_command_resumes(
        tmp_path: Path, clusters, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    first = clusters()
    env = cluster_env(tmp_path)
    results = tmp_path / "sweep" / "results"
    proc = subprocess.Popen(sweep_command(tmp_path, first.address), env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    try:
        # each finished run is one file until the sweep ends (compact_every = 100)
        wait_for(lambda: proc.poll() is not None or len(list(results.glob("part-*.parquet"))) >= 4,
                 "four stored runs")
        assert proc.poll() is None, "the sweep ended before its scheduler could be killed"
        first.kill(first.scheduler)
        out, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    lines = err.strip().splitlines()
    assert proc.returncode == EXIT_CLUSTER, err
    assert len(lines) == 1, err
    before = read_results(tmp_path / "sweep")
    assert lines[0].startswith(f"fleetpark: error: --scheduler {first.address}: lost the scheduler"), err
    assert f"{len(before)} of 16 runs are stored in {results}" in lines[0]
    assert lines[0].endswith(f"run the same command again to run the other {16 - len(before)}")
    assert 4 <= len(before) < 16
    config = SweepConfig(CONFIG_DIR / "paper.toml",
                         SweepGrid(policies=(Policy.IS,), headways_s=(2.0,), lanes=(1,), dp=(0, 1), runs=8, seed=7))
    assert_real_results(before, config)                              # no row of a run the cluster lost
    first.close()

    fresh = clusters()
    # the same command in this process (saves starting another one), against the fresh scheduler
    monkeypatch.setattr(driver, "run_sweep", functools.partial(run_sweep, execute_fn=local.slow_execute))
    assert main(sweep_command(tmp_path, fresh.address)[3:]) == 0
    assert f"{16 - len(before)} runs done (0 failed, 0 stalled), {len(before)} already done" in capsys.readouterr().out
    after = read_results(tmp_path / "sweep")
    assert len(after) == 16
    assert_real_results(after, config)
    kept = after.set_index("run_key").loc[before["run_key"], "worker"]
    assert list(kept) == list(before["worker"])                      # the stored runs were not run again
