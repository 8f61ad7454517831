"""SUMO alone and SUMO's own parking (the baseline), with the real SUMO."""

from __future__ import annotations

import math

import pandas as pd
import pytest

from fleetpark_cosim.allocation import initial_occupancy
from fleetpark_cosim.arrivals import run_streams
from fleetpark_cosim.cli import main
from fleetpark_cosim.config import load_config
from fleetpark_cosim.layout import LaneId, build_lot
from fleetpark_cosim.outputs import VEHICLE_COLUMNS
from fleetpark_cosim.paths import DEFAULT_CONFIG
from fleetpark_cosim.sumo.alone import run_sumo_alone
from fleetpark_cosim.sumo.baseline import BaselineError, run_sumo_parking
from fleetpark_cosim.sumo.bridge import Arrival
from fleetpark_cosim.sumo.network import ensure_network


@pytest.fixture(scope="module")
def setup():
    cfg = load_config(DEFAULT_CONFIG)
    lot = build_lot(cfg.lot)
    return cfg, lot, ensure_network(cfg, lot)


@pytest.mark.sumo
def test_sumo_alone_drives_everyone_through_and_out(setup) -> None:
    cfg, lot, net = setup
    arrivals = [Arrival(f"v{i}", round(0.1 + 2.0 * i, 1), LaneId.LEFT if i % 2 else LaneId.RIGHT)
                for i in range(4)]
    res = run_sumo_alone(cfg, lot, net, arrivals, seed=2)
    # the last vehicle arrives at 6.1 s at the gate and drives the lot's edges and the exit at v_ref
    # (plus its start from rest); SUMO measures both lanes along the edge's centre line
    c = cfg.lot
    route = sum(a.columns for a in c.aisles) * c.spot_width_m + (math.pi * 5.5 + 5.0) + c.exit_length_m
    assert res.n_vehicles == 4
    assert res.steps == round(res.sim_time_s / cfg.timing.dt_s)
    assert 6.1 + route / cfg.timing.v_ref_mps < res.sim_time_s < 6.1 + route / cfg.timing.v_ref_mps + 5.0
    assert math.isfinite(res.start_wall_s) and math.isfinite(res.wall_time_s)  # recorded (their size is the machine's)


@pytest.mark.sumo
def test_baseline_parks_a_handful_of_vehicles_in_free_spots(setup) -> None:
    cfg, lot, net = setup
    seed = 11
    arrivals = [Arrival(f"b{i}", round(0.5 + 1.5 * i, 1), lane)
                for i, lane in enumerate([LaneId.LEFT, LaneId.RIGHT, LaneId.LEFT, LaneId.LEFT, LaneId.RIGHT])]
    res = run_sumo_parking(cfg, lot, net, arrivals, seed)
    df = res["vehicles"]
    occupied = initial_occupancy(lot, cfg.lot.initially_free, run_streams(seed)["occupancy"])
    assert res["status"] == "completed"
    assert res["n_parked"] == res["n_vehicles"] == 5
    assert (res["collisions"], res["teleports"]) == (0, 0)
    # every vehicle in its own spot, and only in spots that were free
    assert df["spot_id"].is_unique
    assert not set(df["spot_id"]) & set(occupied)
    assert (df["arrival_s"] <= df["enter_lot_s"]).all() and (df["enter_lot_s"] < df["parked_s"]).all()
    assert res["mtt_s"] == pytest.approx(float((df["parked_s"] - df["arrival_s"]).mean()))
    # the queue: the five arrive within 6.5 s, and SUMO's parking takes longer than that each
    assert 1 <= res["mql"] <= 4
    assert res["sim_time_s"] == pytest.approx(df["parked_s"].max())


def test_baseline_rejects_more_vehicles_than_free_spots(setup) -> None:
    cfg, lot, net = setup
    arrivals = [Arrival(f"x{i}", 0.1 * (i + 1), LaneId.LEFT) for i in range(3)]
    occupied = frozenset(s.spot_id for s in lot.spots[2:])
    with pytest.raises(BaselineError, match="3 vehicles but only 2 free spots"):
        run_sumo_parking(cfg, lot, net, arrivals, seed=0, occupied=occupied)


@pytest.mark.sumo
def test_a_baseline_run_folder_has_the_co_simulated_runs_files_but_the_grid(tmp_path, capfd) -> None:
    out = tmp_path / "sumo"
    assert main(["run", "--policy", "sumo", "--lanes", "2", "--vehicles", "8", "--seed", "3", "--out", str(out)]) == 0
    assert capfd.readouterr().err == ""  # SUMO's expected action-step warning is not shown
    assert sorted(p.name for p in out.iterdir()) == ["events.csv", "spots.csv", "summary.json",
                                                      "trajectories.parquet", "vehicles.csv"]
    cfg = load_config(DEFAULT_CONFIG)
    lot = build_lot(cfg.lot)
    vehicles = pd.read_csv(out / "vehicles.csv")
    assert list(vehicles.columns[:12]) == VEHICLE_COLUMNS and len(vehicles) == 8
    assert vehicles["parked_s"].notna().all() and vehicles["spot_id"].is_unique
    times = vehicles[["arrival_s", "enter_lot_s", "maneuver_start_s", "parked_s"]].to_numpy()
    assert (times[:, 0] <= times[:, 1]).all() and (times[:, 1] < times[:, 2]).all() and (times[:, 2] < times[:, 3]).all()
    spots = pd.read_csv(out / "spots.csv", keep_default_na=False).set_index("spot_id")
    for v in vehicles.itertuples():
        assert spots.loc[v.spot_id, "assigned_to"] == v.vehicle_id and not spots.loc[v.spot_id, "initially_occupied"]
        spot = lot.spots[v.spot_id]
        assert (v.section, v.X, v.Y) == (spot.section, spot.X, spot.Y)
    traj = pd.read_parquet(out / "trajectories.parquet")
    order = {"outside": 0, "queuing": 1, "maneuvering": 2, "parked": 3}
    for v in vehicles.itertuples():
        rows = traj[traj["vehicle_id"] == v.vehicle_id]
        assert rows["t_s"].iloc[0] == pytest.approx(v.depart_s) and rows["t_s"].is_monotonic_increasing
        assert rows["mode"].map(order).is_monotonic_increasing
        assert list(rows["mode"].iloc[[0, -1]]) == ["outside", "parked"]
        assert rows.loc[rows["mode"] == "maneuvering", "t_s"].min() == pytest.approx(v.maneuver_start_s)
        last = rows.iloc[-1]
        spot = lot.spots[v.spot_id]
        assert last["t_s"] == pytest.approx(v.parked_s)
        assert math.hypot(last["x"] - spot.x_center, last["y"] - spot.y_center) < 0.01  # centred in its spot
    events = pd.read_csv(out / "events.csv")
    assert events["kind"].value_counts().to_dict() == {"arrived": 8, "maneuver_start": 8, "parked": 8}
    assert events["t_s"].is_monotonic_increasing
