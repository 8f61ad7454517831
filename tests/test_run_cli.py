"""`fleetpark run` end to end: runs whose last capture batch is empty (exit code 0 and a whole run folder),
and a run that times out (its own exit code, its folder written)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from fleetpark_cosim.cli import EXIT_TIMEOUT, main as cli_main

pytestmark = pytest.mark.sumo

RUN_FILES = {"summary.json", "vehicles.csv", "spots.csv", "trajectories.parquet", "events.csv", "occupancy.npz"}


def _run(out: Path, *flags: str, code: int = 0) -> dict:
    assert cli_main(["run", "--out", str(out), *flags]) == code
    assert {p.name for p in out.iterdir()} >= RUN_FILES
    return json.loads((out / "summary.json").read_text())["results"]


def test_a_run_that_ends_on_a_capture_batch_boundary_writes_its_folder(tmp_path: Path) -> None:
    # 1954 loop steps and 47 extra t + dt entries (steps in which a vehicle parked) fill two capture
    # batches of at least 1000 entries to the end, so the batch left when the run ends is empty
    out = tmp_path / "fs"
    r = _run(out, "--policy", "fs", "--lanes", "2", "--headway", "2", "--seed", "1013", "--dp", "4")
    assert r["status"] == "completed" and r["n_parked"] == 48
    z = np.load(out / "occupancy.npz")
    steps = round(r["sim_time_s"] / 0.1)
    assert len(z["t_s"]) == steps > 1000
    np.testing.assert_allclose(z["t_s"], np.arange(1, steps + 1) * 0.1, atol=1e-9)
    traj = pd.read_parquet(out / "trajectories.parquet")
    assert set(traj.loc[traj["mode"] == "parked", "vehicle_id"]) == set(pd.read_csv(out / "vehicles.csv")["vehicle_id"])


def test_a_run_in_which_no_vehicle_arrives_before_the_time_limit_ends_as_timeout(tmp_path: Path) -> None:
    out = tmp_path / "late"
    r = _run(out, "--vehicles", "3", "--headway", "3000", "--seed", "1", code=EXIT_TIMEOUT)
    assert r["status"] == "timeout" and r["n_parked"] == 0 and r["mtt_s"] is None and r["mql"] == 0
    assert r["sim_time_s"] == pytest.approx(3600.0)
    assert len(np.load(out / "occupancy.npz")["t_s"]) == 36000
    assert len(pd.read_parquet(out / "trajectories.parquet")) == 0
    vehicles = pd.read_csv(out / "vehicles.csv")
    assert len(vehicles) == 3 and vehicles["parked_s"].isna().all() and (vehicles["arrival_s"] > 3600).all()
