"""Recordings of a small synthetic run: verified by `rerun rrd verify`, read back with Rerun's reader."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from fleetpark_cosim.config import load_config
from fleetpark_cosim.frames import Mode
from fleetpark_cosim.layout import build_lot
from fleetpark_cosim.paths import DEFAULT_CONFIG
from fleetpark_cosim.recording import RecordingError, RecordingTarget, RunRecorder, record_run_dir
from fleetpark_cosim.recording import readback, style
from fleetpark_cosim.recording.synthetic import synthetic_run, write_run_folder

N_VEHICLES = 4
N_STEPS = 420
POSE_ATOL = 1e-3  # the viewer stores positions as float32


def rerun_binary() -> str:
    """The `rerun` CLI shipped with rerun-sdk: next to the interpreter, else on PATH."""
    here = Path(sys.executable).parent / "rerun"
    found = str(here) if here.is_file() else shutil.which("rerun")
    if found is None:
        pytest.fail("the rerun binary of rerun-sdk was not found")
    return found


@pytest.fixture(scope="module")
def scenario():
    cfg = load_config(DEFAULT_CONFIG)
    return cfg, build_lot(cfg.lot)


@pytest.fixture(scope="module")
def synthetic(scenario):
    cfg, lot = scenario
    return synthetic_run(cfg, lot, N_VEHICLES, N_STEPS, seed=7)


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory, scenario, synthetic):
    cfg, _ = scenario
    return write_run_folder(synthetic, cfg, tmp_path_factory.mktemp("run") / "run_synthetic")


@pytest.fixture(scope="module")
def rebuilt(run_dir) -> Path:
    return record_run_dir(run_dir)


@pytest.fixture(scope="module")
def streamed(tmp_path_factory, scenario, synthetic) -> Path:
    """The same run streamed frame by frame through RunRecorder, as the co-simulation does."""
    cfg, lot = scenario
    g = synthetic.grid
    out = tmp_path_factory.mktemp("live") / "recording.rrd"
    rec = RunRecorder(cfg, lot, g.origin_x, g.origin_y, g.cell_m, g.nx, g.ny, RecordingTarget(path=out),
                      "run_synthetic", flush_steps=37)
    rec.log_static(synthetic.spots.assign(assigned_to=""))  # at the start no spot is assigned yet
    plans = list(synthetic.plans)
    for frame in synthetic.frames:
        while plans and plans[0].t_s <= frame.t_s:
            p = plans.pop(0)
            rec.log_plan(p.t_s, p.vehicle_id, p.path_xy)
        rec.log_step(frame)
    rec.close()
    return out


def test_synthetic_run_parks_every_vehicle(run_dir):
    # The fixture must exercise every mode and yielding, or the tests below prove little.
    traj = pd.read_parquet(run_dir / "trajectories.parquet")
    assert set(traj["mode"]) == {m.value for m in Mode}
    assert traj["yielding"].any()
    assert (traj.groupby("vehicle_id")["mode"].last() == "parked").all()


@pytest.mark.parametrize("which", ["rebuilt", "streamed"])
def test_rrd_passes_rerun_verify(which, request):
    path = request.getfixturevalue(which)
    env = {**os.environ, "RERUN_ANALYTICS": "0"}
    res = subprocess.run([rerun_binary(), "rrd", "verify", str(path)], capture_output=True, text=True,
                         timeout=60, env=env)
    assert res.returncode == 0, res.stdout + res.stderr


def test_one_entity_per_vehicle_with_its_pose_at_every_step(rebuilt, run_dir):
    traj = pd.read_parquet(run_dir / "trajectories.parquet")
    poses = readback.vehicle_poses(rebuilt)
    assert set(poses["vehicle_id"]) == set(traj["vehicle_id"])
    for vid, rows in traj.groupby("vehicle_id"):
        shown = readback.latest_at(poses, vid, rows["t_s"].to_numpy())
        expected = rows[["x", "y", "heading"]].to_numpy(float)
        np.testing.assert_allclose(shown, expected, atol=POSE_ATOL, err_msg=vid)
        # Nothing is shown for a vehicle before its first trajectory row.
        assert poses[poses["vehicle_id"] == vid]["t_s"].min() == pytest.approx(rows["t_s"].min())


def test_unchanged_poses_are_not_logged_again(rebuilt, run_dir):
    traj = pd.read_parquet(run_dir / "trajectories.parquet")
    poses = readback.vehicle_poses(rebuilt)
    # The synthetic vehicles stand still while yielding, so fewer poses than rows are logged.
    assert len(poses) < len(traj)


def test_static_lot_and_blueprint_are_present(rebuilt):
    static = readback.entity_paths(rebuilt, static=True)
    for path in (style.LOT, style.SPOTS, style.LANES, style.WALLS, style.GATES, style.PARKED_CARS, style.GRID):
        assert f"/{path}" in static
    temporal = readback.entity_paths(rebuilt, static=False)
    assert {f"/{style.GRID}", f"/{style.EVENTS}", f"/{style.STAT_MTT}"} <= temporal
    assert any(p.startswith("/view/") for p in readback.blueprint_entities(rebuilt))


def test_streamed_and_rebuilt_show_the_same_vehicle_poses(streamed, rebuilt, run_dir):
    traj = pd.read_parquet(run_dir / "trajectories.parquet")
    live, after = readback.vehicle_poses(streamed), readback.vehicle_poses(rebuilt)
    assert set(live["vehicle_id"]) == set(after["vehicle_id"])
    times = np.unique(traj["t_s"].to_numpy())
    for vid in set(traj["vehicle_id"]):
        np.testing.assert_allclose(readback.latest_at(live, vid, times), readback.latest_at(after, vid, times),
                                   atol=1e-6, equal_nan=True, err_msg=vid)


def test_record_to_other_file(run_dir, tmp_path):
    out = record_run_dir(run_dir, tmp_path / "other.rrd")
    assert out == tmp_path / "other.rrd" and out.stat().st_size > 0


def test_bad_inputs_raise_one_line_errors(tmp_path, run_dir):
    with pytest.raises(RecordingError, match="not a run folder"):
        record_run_dir(tmp_path)
    with pytest.raises(RecordingError, match="nowhere does not exist"):
        record_run_dir(run_dir, tmp_path / "nowhere" / "nowhere.rrd")
    with pytest.raises(RecordingError, match="'localhost:9876'"):
        RecordingTarget(connect="localhost:9876")
    with pytest.raises(RecordingError, match="out.txt"):
        RecordingTarget(path=tmp_path / "out.txt")
    with pytest.raises(RecordingError, match="give a file"):
        RecordingTarget()
