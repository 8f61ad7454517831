"""The committed lots other than the paper's, co-simulated end to end with the real SUMO."""

from __future__ import annotations

import pandas as pd
import pytest

from fleetpark_cosim.config import load_config
from fleetpark_cosim.run import run_scenario
from fleetpark_cosim.paths import DEFAULT_CONFIG
from test_cosim_sumo import assert_no_two_bodies_overlap

pytestmark = pytest.mark.sumo
CONFIGS = DEFAULT_CONFIG.parent


def _run(name: str, out, **overrides) -> tuple[dict, pd.DataFrame]:
    cfg = load_config(CONFIGS / name).with_overrides(**overrides)
    summary = run_scenario(cfg, out)
    return summary, pd.read_csv(out / "vehicles.csv")


@pytest.mark.slow
def test_the_serpentine_parks_every_vehicle_in_all_three_aisles_without_overlaps(tmp_path) -> None:
    summary, vehicles = _run("serpentine.toml", tmp_path / "run", arrivals={"vehicles": 30},
                             policy={"name": "rs", "lanes": 2}, run={"seed": 3})
    r = summary["results"]
    assert r["status"] == "completed" and r["n_parked"] == 30
    assert set(vehicles["section"]) == {"south", "middle", "north"}
    assert set(vehicles["lane"]) == {"left", "right"}
    assert r["sumo_collisions"] == 0 and r["sumo_teleports"] == 0
    assert_no_two_bodies_overlap(tmp_path / "run")


@pytest.mark.parametrize("name", ["single_aisle.toml", "paper_30.toml"])
def test_the_other_lots_park_every_vehicle(tmp_path, name) -> None:
    summary, vehicles = _run(name, tmp_path / "run", policy={"lanes": 2}, run={"seed": 5})
    r = summary["results"]
    assert r["status"] == "completed" and r["n_parked"] == r["n_vehicles"] == len(vehicles)
    assert (vehicles["parked_s"] > vehicles["maneuver_start_s"]).all()
    assert r["sumo_collisions"] == 0 and r["sumo_teleports"] == 0


def test_a_serpentine_run_is_recorded_and_drawn(tmp_path) -> None:
    """The recording and the snapshot of a lot other than the paper's show its vehicles where they were."""
    import numpy as np

    from fleetpark_cosim.recording import RecordingTarget, readback
    from fleetpark_cosim.recording.snapshot import main as snapshot_main
    from test_recording_rrd import POSE_ATOL

    out = tmp_path / "run"
    cfg = load_config(CONFIGS / "serpentine.toml").with_overrides(arrivals={"vehicles": 8})
    summary = run_scenario(cfg, out, record=RecordingTarget(path=out / "recording.rrd"))
    assert summary["results"]["status"] == "completed"
    traj = pd.read_parquet(out / "trajectories.parquet")
    poses = readback.vehicle_poses(out / "recording.rrd")
    assert set(poses["vehicle_id"]) == set(traj["vehicle_id"])
    for vid, rows in traj.groupby("vehicle_id"):
        shown = readback.latest_at(poses, vid, rows["t_s"].to_numpy())
        np.testing.assert_allclose(shown, rows[["x", "y", "heading"]].to_numpy(float), atol=POSE_ATOL, err_msg=vid)
    png = tmp_path / "lot.png"
    snapshot_main([str(out), str(png)])
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 20000
