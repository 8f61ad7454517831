"""Recordings of a real co-simulated run (SUMO in the loop): live stream and rebuild agree with the run folder."""

from __future__ import annotations

import os
import subprocess

import numpy as np
import pandas as pd
import pytest

from fleetpark_cosim.config import load_config
from fleetpark_cosim.run import run_scenario
from fleetpark_cosim.paths import DEFAULT_CONFIG
from fleetpark_cosim.recording import RecordingTarget, readback, record_run_dir, style

from test_recording_rrd import assert_shows, rerun_binary

pytestmark = pytest.mark.sumo


@pytest.fixture(scope="module")
def recorded_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("cosim_rec") / "run"
    cfg = load_config(DEFAULT_CONFIG).with_overrides(arrivals={"vehicles": 6, "mean_headway_s": 1.0},
                                                     run={"seed": 3})
    summary = run_scenario(cfg, out, record=RecordingTarget(path=out / "recording.rrd"))
    assert summary["results"]["status"] == "completed"
    rebuilt = record_run_dir(out, out / "rebuilt.rrd")
    return out, out / "recording.rrd", rebuilt


def test_live_recording_passes_rerun_verify(recorded_run):
    _, live, _ = recorded_run
    res = subprocess.run([rerun_binary(), "rrd", "verify", str(live)], capture_output=True, text=True,
                         timeout=60, env={**os.environ, "RERUN_ANALYTICS": "0"})
    assert res.returncode == 0, res.stdout + res.stderr


def test_live_recording_matches_the_trajectories_at_every_step(recorded_run):
    out, live, _ = recorded_run
    traj = pd.read_parquet(out / "trajectories.parquet")
    times = np.unique(traj["t_s"].to_numpy())
    # every vehicle at its pose and colour, and the parked ones still shown after their last row
    assert_shows(live, traj, np.append(times, times[-1] + 1.0))
    static = readback.entity_paths(live, static=True)
    assert {f"/{style.SPOTS}", f"/{style.LANES}", f"/{style.WALLS}"} <= static
    temporal = readback.entity_paths(live, static=False)
    assert {f"/{style.VEHICLES_ACTIVE}", f"/{style.VEHICLES_PARKED}", f"/{style.PLANS}"} <= temporal
    assert readback.plans_at(live, float(times[-1])) == []  # every vehicle parked: no plan left
    assert any(p.startswith("/view/") for p in readback.blueprint_entities(live))


def test_every_body_is_drawn_as_the_closed_rectangle_of_the_vehicle(recorded_run):
    out, live, _ = recorded_run
    cfg = load_config(DEFAULT_CONFIG)
    outlines = readback.vehicle_outlines(live)
    assert set(outlines) == set(pd.read_parquet(out / "trajectories.parquet")["vehicle_id"])
    for vid, strips in outlines.items():
        for pts in strips:
            assert pts.shape == (5, 2), vid
            np.testing.assert_allclose(pts[0], pts[-1], atol=1e-6)
            sides = np.linalg.norm(np.diff(pts, axis=0), axis=1)
            np.testing.assert_allclose(sorted(sides), sorted([cfg.vehicle.width_m] * 2 + [cfg.vehicle.length_m] * 2),
                                       atol=1e-4, err_msg=vid)


def test_record_afterwards_gives_the_same_poses_as_live(recorded_run):
    out, live, rebuilt = recorded_run
    traj = pd.read_parquet(out / "trajectories.parquet")
    a, b = readback.vehicle_poses(live), readback.vehicle_poses(rebuilt)
    times = np.unique(traj["t_s"].to_numpy())
    for vid in set(traj["vehicle_id"]):
        np.testing.assert_allclose(readback.latest_at(a, vid, times), readback.latest_at(b, vid, times),
                                   atol=1e-6, equal_nan=True, err_msg=vid)


def test_every_body_shows_the_colour_of_its_mode_at_every_step(recorded_run):
    from fleetpark_cosim.frames import Mode

    out, live, _ = recorded_run
    traj = pd.read_parquet(out / "trajectories.parquet")
    colors = readback.vehicle_colors(live)
    assert set(colors["vehicle_id"]) == set(traj["vehicle_id"])
    looks = 0
    for vid, rows in traj.groupby("vehicle_id"):
        g = colors[colors["vehicle_id"] == vid]
        idx = np.searchsorted(g["t_s"].to_numpy(), rows["t_s"].to_numpy() + 1e-6, side="right") - 1
        assert (idx >= 0).all(), vid  # a colour from the vehicle's first row on
        shown = g[["r", "g", "b"]].to_numpy()[idx]
        expected = np.array([style.VEHICLE_RGB[style.VehicleLook.of(Mode(m), bool(y))]
                             for m, y in zip(rows["mode"], rows["yielding"])])
        np.testing.assert_array_equal(shown, expected, err_msg=vid)
        looks = max(looks, len({tuple(c) for c in expected}))
    assert looks >= 3  # the run shows vehicles in several looks (outside, queuing, maneuvering, ...)
