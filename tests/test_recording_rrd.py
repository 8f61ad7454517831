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
from fleetpark_cosim.recording.from_run import load_run_folder, plan_calls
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
    assert set(traj["mode"]) == {m.value for m in Mode} - {Mode.EXITING.value, Mode.LEAVING.value}  # none leave
    assert traj["yielding"].any()
    assert (traj.groupby("vehicle_id")["mode"].last() == "parked").all()


@pytest.mark.parametrize("which", ["rebuilt", "streamed"])
def test_rrd_passes_rerun_verify(which, request):
    path = request.getfixturevalue(which)
    env = {**os.environ, "RERUN_ANALYTICS": "0"}
    res = subprocess.run([rerun_binary(), "rrd", "verify", str(path)], capture_output=True, text=True,
                         timeout=60, env=env)
    assert res.returncode == 0, res.stdout + res.stderr


def expected_shown(traj: pd.DataFrame, times: np.ndarray) -> pd.DataFrame:
    """What one entity per vehicle showed: each vehicle seen by then at its latest row."""
    rows = traj.sort_values("t_s", kind="stable")
    parts = []
    for vid, g in rows.groupby("vehicle_id"):
        idx = np.searchsorted(g["t_s"].to_numpy(), times + 1e-6, side="right") - 1
        ok = idx >= 0
        part = g.iloc[idx[ok]][["vehicle_id", "x", "y", "heading", "mode", "yielding"]].copy()
        part.insert(0, "t_s", times[ok])
        parts.append(part)
    return pd.concat(parts).sort_values(["vehicle_id", "t_s"], ignore_index=True)


def assert_shows(path: Path, traj: pd.DataFrame, times: np.ndarray) -> None:
    shown = readback.vehicles_at(path, times)
    expected = expected_shown(traj, times)
    # every vehicle from its first row on, also after its last (parked) row, and none before
    assert list(zip(shown["t_s"], shown["vehicle_id"])) == list(zip(expected["t_s"], expected["vehicle_id"]))
    np.testing.assert_allclose(shown[["x", "y"]].to_numpy(float), expected[["x", "y"]].to_numpy(float),
                               atol=POSE_ATOL)
    dh = np.angle(np.exp(1j * (shown["heading"].to_numpy(float) - expected["heading"].to_numpy(float))))
    np.testing.assert_allclose(dh, 0.0, atol=POSE_ATOL)
    rgb = np.array([style.VEHICLE_RGB[style.VehicleLook.of(Mode(m), bool(y))]
                    for m, y in zip(expected["mode"], expected["yielding"])])
    np.testing.assert_array_equal(shown[["r", "g", "b"]].to_numpy(int), rgb)


def test_every_vehicle_is_shown_at_its_pose_and_colour_at_every_step(rebuilt, run_dir):
    traj = pd.read_parquet(run_dir / "trajectories.parquet")
    times = np.unique(traj["t_s"].to_numpy())
    assert_shows(rebuilt, traj, np.append(times, times[-1] + 5.0))


def test_a_row_is_logged_only_when_what_it_shows_changes(rebuilt, run_dir):
    traj = pd.read_parquet(run_dir / "trajectories.parquet")
    by_t = {t: frozenset(zip(g["vehicle_id"], g["x"], g["y"], g["heading"], g["mode"], g["yielding"]))
            for t, g in traj.groupby("t_s")}
    contents = [by_t[t] for t in sorted(by_t)]
    active_changes = sum(a != b for a, b in zip([frozenset()] + contents, contents))
    # the parked entity changes when a vehicle seen before has no row any more (or again)
    ids = [frozenset(v for v, *_ in c) for c in contents]
    seen, held = set(), []
    for now in ids:
        held.append(frozenset(seen - now))
        seen |= now
    held_changes = sum(a != b for a, b in zip([frozenset()] + held, held))
    counts = readback.vehicle_row_counts(rebuilt)
    assert counts == {f"/{style.VEHICLES_ACTIVE}": active_changes, f"/{style.VEHICLES_PARKED}": held_changes}
    # one change per vehicle that parks, but the last: its parked row is the run's last
    assert held_changes == N_VEHICLES - 1


def test_plans_show_every_current_plan_until_the_vehicle_parks(rebuilt, synthetic, run_dir):
    traj = pd.read_parquet(run_dir / "trajectories.parquet")
    parked_at = traj[traj["mode"] == "parked"].groupby("vehicle_id")["t_s"].min()
    calls = plan_calls(load_run_folder(run_dir))
    times = sorted({c.t_s for c in calls} | set(parked_at) | {c.t_s + 0.05 for c in calls})
    for t in times:
        latest = {c.vehicle_id: c.path_xy for c in calls if c.t_s <= t + 1e-6}
        want = [xy for vid, xy in latest.items() if not parked_at.get(vid, np.inf) <= t + 1e-6]
        got = readback.plans_at(rebuilt, t)
        key = lambda xy: (len(xy), round(float(xy[0, 0]), 3), round(float(xy[0, 1]), 3))  # noqa: E731
        assert sorted(map(key, got)) == sorted(map(key, want)), t
        for a, b in zip(sorted(got, key=key), sorted(want, key=key)):
            np.testing.assert_allclose(a, b, atol=POSE_ATOL)
    assert readback.plans_at(rebuilt, float(traj["t_s"].max())) == []  # all parked: no plan drawn


def test_a_plan_before_the_plans_sent_is_refused(scenario, synthetic, tmp_path):
    cfg, lot = scenario
    g = synthetic.grid
    rec = RunRecorder(cfg, lot, g.origin_x, g.origin_y, g.cell_m, g.nx, g.ny,
                      RecordingTarget(path=tmp_path / "r.rrd"), "late_plan", flush_steps=10)
    rec.log_static(synthetic.spots)
    rec.log_plan(0.5, "v0", np.zeros((3, 2)))
    for frame in synthetic.frames[:20]:
        rec.log_step(frame)  # flushes after 10 steps: the plan at 0.5 s is sent
    with pytest.raises(RecordingError, match="time order"):
        rec.log_plan(0.2, "v1", np.zeros((3, 2)))
    rec.log_plan(synthetic.frames[19].t_s, "v1", np.zeros((3, 2)))  # at the latest step: fine
    rec.close()


def test_static_lot_and_blueprint_are_present(rebuilt):
    static = readback.entity_paths(rebuilt, static=True)
    for path in (style.LOT, style.SPOTS, style.LANES, style.WALLS, style.GATES, style.PARKED_CARS, style.GRID):
        assert f"/{path}" in static
    temporal = readback.entity_paths(rebuilt, static=False)
    assert {f"/{style.GRID}", f"/{style.EVENTS}", f"/{style.STAT_MTT}"} <= temporal
    assert any(p.startswith("/view/") for p in readback.blueprint_entities(rebuilt))


def test_streamed_and_rebuilt_show_the_same_vehicles(streamed, rebuilt, run_dir):
    # Streamed step by step (one batch per step, a flush every 37 steps): the rows carried over
    # between batches must give the same picture as one batch for the whole run.
    traj = pd.read_parquet(run_dir / "trajectories.parquet")
    times = np.unique(np.concatenate([traj["t_s"].to_numpy(), traj["t_s"].to_numpy() + 0.05]))
    live, after = readback.vehicles_at(streamed, times), readback.vehicles_at(rebuilt, times)
    pd.testing.assert_frame_equal(live, after, atol=1e-6)
    assert_shows(streamed, traj, times)


def test_the_grid_shows_each_steps_layers_as_one_code_per_cell(rebuilt, run_dir):
    run = load_run_folder(run_dir)
    t, images = readback.grid_images(rebuilt)
    assert len(t) and np.all(np.diff(t) > 0)  # one image per step that changed it
    n = run.grid.nx * run.grid.ny
    bits = {k: np.unpackbits(run.layers[k], axis=1, count=n) for k in ("bodies", "reach", "reserved")}
    expected = bits["bodies"] | (bits["reach"] << 1) | (bits["reserved"] << 2)  # B = 1, D = 2, B_M = 4
    shown = np.searchsorted(t, run.occupancy_t + 1e-6, side="right") - 1
    assert (shown >= 0).all()
    np.testing.assert_array_equal(images[shown], expected)
    assert len(t) < len(run.occupancy_t)  # an unchanged image is not sent again
    assert set(np.unique(images)) > {0, 1}


def test_series_draw_the_counts_of_every_step(streamed, synthetic):
    steps = np.array([f.t_s for f in synthetic.frames])
    for path, counts in ((style.STAT_OUTSIDE, [f.outside_queue for f in synthetic.frames]),
                         (style.STAT_IN_LOT, [f.in_lot for f in synthetic.frames]),
                         (style.STAT_PARKED, [f.parked for f in synthetic.frames])):
        t, v = readback.series(streamed, path)
        # the line through the points sent passes through every step's count ...
        np.testing.assert_allclose(np.interp(steps, t, v), counts, err_msg=path)
        assert t[0] == pytest.approx(steps[0]) and t[-1] == pytest.approx(steps[-1])
        # ... and a point inside a run of equal counts is not sent
        assert len(t) < len(steps) / 2, path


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
