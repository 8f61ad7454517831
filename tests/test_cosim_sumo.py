"""Integration: short runs co-simulated with the real SUMO (libsumo), checked from their run folders."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from bodies import overlaps_in_run
from fleetpark_cosim.config import load_config
from fleetpark_cosim.run import run_scenario
from fleetpark_cosim.geometry import VehicleShape, body_corners
from fleetpark_cosim.paths import DEFAULT_CONFIG
from fleetpark_cosim.sumo.adapter import SumoAdapter

pytestmark = pytest.mark.sumo


def short_config(**overrides):
    cfg = load_config(DEFAULT_CONFIG)
    return cfg.with_overrides(arrivals={"vehicles": 8, "mean_headway_s": 1.0}, **overrides)


@pytest.fixture(scope="module")
def run_1l(tmp_path_factory):
    out = tmp_path_factory.mktemp("run_1l")
    summary = run_scenario(short_config(run={"seed": 7}), out)
    return summary, out


@pytest.fixture(scope="module")
def run_2l(tmp_path_factory):
    out = tmp_path_factory.mktemp("run_2l")
    # every controlled vehicle mirrored in SUMO until it parks, against which the lean run below is compared
    summary = run_scenario(short_config(run={"seed": 11}, policy={"name": "fs", "dp": 2, "lanes": 2},
                                        sumo={"mirror_lot": True}), out)
    return summary, out


def center_corners(x, y, heading, shape: VehicleShape) -> np.ndarray:
    """Body corners from body-centre poses (the trajectories' convention)."""
    d = shape.center_offset_m
    return body_corners(np.asarray(x) - d * np.cos(heading), np.asarray(y) - d * np.sin(heading), heading, shape)


def assert_every_vehicle_parked_in_its_free_spot(summary, out):
    vehicles = pd.read_csv(out / "vehicles.csv")
    spots = pd.read_csv(out / "spots.csv").set_index("spot_id")
    r = summary["results"]
    assert r["status"] == "completed" and r["n_parked"] == r["n_vehicles"] == len(vehicles) == 8
    assert vehicles["spot_id"].is_unique
    for v in vehicles.itertuples():
        spot = spots.loc[v.spot_id]
        assert not spot.initially_occupied
        assert spot.assigned_to == v.vehicle_id
        assert v.arrival_s <= v.enter_lot_s <= v.maneuver_start_s < v.parked_s
    traj = pd.read_parquet(out / "trajectories.parquet")
    shape = load_config(DEFAULT_CONFIG).vehicle.shape
    last = traj.sort_values("t_s").groupby("vehicle_id").tail(1).set_index("vehicle_id")
    for v in vehicles.itertuples():
        row = last.loc[v.vehicle_id]
        assert row["mode"] == "parked" and row["t_s"] == pytest.approx(v.parked_s)
        spot = spots.loc[v.spot_id]
        corners = center_corners(row.x, row.y, row.heading, shape)
        assert (corners[:, 0] >= spot.x_center - spot.width / 2 - 1e-6).all()
        assert (corners[:, 0] <= spot.x_center + spot.width / 2 + 1e-6).all()
        assert (corners[:, 1] >= spot.y_center - spot.depth / 2 - 1e-6).all()
        assert (corners[:, 1] <= spot.y_center + spot.depth / 2 + 1e-6).all()
    mtt = (vehicles.parked_s - vehicles.arrival_s).mean()
    assert r["mtt_s"] == pytest.approx(mtt, abs=1e-6)


def assert_no_two_bodies_overlap(out):
    """Exact polygons at every step: moving vehicles with each other and with every parked car
    (tests/bodies.py, written apart from the package's geometry)."""
    found, checked = overlaps_in_run(out)
    assert found == []
    assert checked > 100  # the vehicles did come close to each other and to parked cars


def test_1l_run_parks_every_vehicle_in_its_assigned_free_spot(run_1l):
    assert_every_vehicle_parked_in_its_free_spot(*run_1l)


def test_1l_run_no_two_bodies_overlap(run_1l):
    assert_no_two_bodies_overlap(run_1l[1])


def test_2l_run_parks_every_vehicle_without_overlaps(run_2l):
    summary, out = run_2l
    assert_every_vehicle_parked_in_its_free_spot(summary, out)
    assert_no_two_bodies_overlap(out)
    lanes = set(pd.read_csv(out / "vehicles.csv")["lane"])
    assert lanes == {"inner", "outer"}


def test_sumo_saw_no_collision_and_no_teleport(run_1l, run_2l):
    for summary, _ in (run_1l, run_2l):
        r = summary["results"]
        assert r["sumo_collisions"] == 0 and r["sumo_teleports"] == 0


def test_trajectories_cover_each_vehicle_from_insertion_to_parking(run_1l):
    summary, out = run_1l
    traj = pd.read_parquet(out / "trajectories.parquet")
    vehicles = pd.read_csv(out / "vehicles.csv").set_index("vehicle_id")
    dt = load_config(DEFAULT_CONFIG).timing.dt_s
    assert traj["heading"].between(-np.pi, np.pi).all()
    for vid, rows in traj.groupby("vehicle_id"):
        t = rows["t_s"].to_numpy()
        assert np.allclose(np.diff(t), dt), vid          # a row at every step, no gaps
        assert t[0] >= vehicles.loc[vid, "arrival_s"] - 1e-9
        modes = rows["mode"].tolist()
        assert modes[-1] == "parked" and modes.count("parked") == 1
        order = {"outside": 0, "queuing": 1, "maneuvering": 2, "parked": 3}
        assert all(order[a] <= order[b] for a, b in zip(modes, modes[1:]))
    settings = json.loads((out / "summary.json").read_text())["settings"]
    assert settings["seed"] == 7 and settings["layout_id"] and settings["maneuver_library_id"]


def test_same_seed_gives_byte_identical_files(run_1l, tmp_path):
    """On one machine: every file but summary.json (which records the wall time), to the last byte."""
    _, out = run_1l
    again = tmp_path / "again"
    run_scenario(short_config(run={"seed": 7}), again)
    for name in ("vehicles.csv", "spots.csv", "events.csv", "trajectories.parquet", "occupancy.npz"):
        assert (out / name).read_bytes() == (again / name).read_bytes(), name


def test_without_mirroring_the_lot_vehicles_leave_sumo_early_and_the_run_is_the_same(run_2l, tmp_path,
                                                                                     monkeypatch):
    """sumo.mirror_lot = false takes vehicles out of SUMO before they park; nothing else changes."""
    _, out = run_2l
    left: dict[str, float] = {}
    remove = SumoAdapter.remove

    def noting_remove(self, vehicle_id):
        left[vehicle_id] = self.time_s
        remove(self, vehicle_id)

    monkeypatch.setattr(SumoAdapter, "remove", noting_remove)
    lean = tmp_path / "lean"
    run_scenario(short_config(run={"seed": 11}, policy={"name": "fs", "dp": 2, "lanes": 2},
                              sumo={"mirror_lot": False}), lean)
    for name in ("vehicles.csv", "spots.csv", "events.csv", "trajectories.parquet", "occupancy.npz"):
        assert (out / name).read_bytes() == (lean / name).read_bytes(), name
    vehicles = pd.read_csv(lean / "vehicles.csv").set_index("vehicle_id")
    assert set(left) == set(vehicles.index)
    for vid, row in vehicles.iterrows():   # out of SUMO at the latest one step into its maneuver
        assert left[vid] <= row["maneuver_start_s"] + 0.1 + 1e-9 < row["parked_s"], vid


def test_every_vehicle_appears_behind_the_takeover_line(run_1l, run_2l):
    """SUMO never inserts an arrival past the takeover line, even when its lane just emptied."""
    cfg = load_config(DEFAULT_CONFIG)
    line_x = cfg.lot.x_start_m - cfg.lot.takeover_before_gate_m
    half = cfg.vehicle.length_m / 2
    for _, out in (run_1l, run_2l):
        traj = pd.read_parquet(out / "trajectories.parquet").sort_values("t_s")
        first = traj.groupby("vehicle_id").head(1)  # outside, or queuing if taken over at once
        assert first["mode"].isin(["outside", "queuing"]).all()
        front_x = first["x"] + half * np.cos(first["heading"])
        assert (front_x <= line_x + 1e-6).all(), first[front_x > line_x + 1e-6]


# A 2L run where two lead vehicles stand at the takeover line in the same step: their
# admission order once followed Python's per-process string hashing (set iteration).
_TIE_RUN = "from fleetpark_cosim.config import load_config\n" \
           "from fleetpark_cosim.run import run_scenario\n" \
           "from fleetpark_cosim.paths import DEFAULT_CONFIG\n" \
           "cfg = load_config(DEFAULT_CONFIG).with_overrides(policy={'name': 'rs', 'lanes': 2}, " \
           "arrivals={'mean_headway_s': 4.0}, run={'seed': 175201521})\n" \
           "r = run_scenario(cfg, None)['results']\n" \
           "print(repr(r['mtt_s']), r['mql'])\n"


def test_run_without_a_folder_is_the_same_in_every_process():
    """The sweep's path (no run folder) gives one result whatever the process's hash seed,
    and the same as a run that writes its folder."""
    import os
    import subprocess
    import sys

    answers = set()
    for hash_seed in ("1", "2", "3"):
        env = {**os.environ, "PYTHONHASHSEED": hash_seed}
        done = subprocess.run([sys.executable, "-c", _TIE_RUN], env=env, capture_output=True, text=True,
                              check=True)
        answers.add(done.stdout.strip().splitlines()[-1])
    assert len(answers) == 1, answers
    cfg = load_config(DEFAULT_CONFIG).with_overrides(policy={"name": "rs", "lanes": 2},
                                                     arrivals={"mean_headway_s": 4.0}, run={"seed": 175201521})
    r = run_scenario(cfg, None)["results"]
    assert answers == {f"{r['mtt_s']!r} {r['mql']}"}


def test_an_error_inside_a_step_surfaces_and_the_finished_steps_are_kept(monkeypatch):
    from fleetpark_cosim.context import context_for
    from fleetpark_cosim.controller import Controller
    from fleetpark_cosim.cosim import CoSimulation
    from fleetpark_cosim.sumo.network import ensure_network

    cfg = short_config(run={"seed": 7})
    ctx = context_for(cfg)
    sim = CoSimulation(cfg, ctx, detailed=True)
    real_step, calls = Controller.step, []

    def failing_step(self, t_s):
        calls.append(t_s)
        if len(calls) == 120:  # after the capture took this step's poses, before its yielding flags
            raise RuntimeError("controller failed")
        return real_step(self, t_s)

    monkeypatch.setattr(Controller, "step", failing_step)
    with pytest.raises(RuntimeError, match="controller failed"):
        sim.run(ensure_network(cfg, ctx.lot))
    traj = sim.log.trajectories.to_frame()
    # every step before the failing one, and none of it
    assert traj["t_s"].max() == pytest.approx(calls[-2]) and len(traj) > 0
    assert sim.log.occupancy.t[0].size == 119
