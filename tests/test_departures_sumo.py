"""Vehicles that leave, with the real SUMO: one vehicle parks, leaves and its spot goes to the next
arrival; a busy day in which every vehicle that asked to leave left, no two bodies overlap, and the
same seed gives the same files."""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from bodies import overlaps_in_run
from fleetpark_cosim.config import load_config
from fleetpark_cosim.run import run_scenario
from fleetpark_cosim.paths import CONFIG_DIR

pytestmark = pytest.mark.sumo
DAY = CONFIG_DIR / "day.toml"
FILES = ("vehicles.csv", "spots.csv", "events.csv", "trajectories.parquet", "occupancy.npz")


def test_a_vehicle_parks_leaves_and_the_next_arrival_gets_its_spot(tmp_path: Path) -> None:
    stays = tmp_path / "stays.csv"
    stays.write_text("vehicle_id,stay_s\nv000,20\nv001,100000\n")
    cfg = load_config(DAY).with_overrides(
        lot={"initially_free": 1}, demand={"profile": "constant", "times_s": [], "rates_per_h": [], "stay": "csv",
                                           "stay_csv": str(stays), "initial_departures": "none"},
        arrivals={"vehicles": 2}, timing={"max_sim_time_s": 900.0}, departures={"requests_until_s": 0.0})
    out = tmp_path / "run"
    summary = run_scenario(cfg, out)
    r = summary["results"]
    assert r["status"] == "completed" and r["n_parked"] == 2 and r["n_departure_requests"] == 1 and r["n_left"] == 1
    v = pd.read_csv(out / "vehicles.csv").set_index("vehicle_id")
    first, second = v.loc["v000"], v.loc["v001"]
    assert first["spot_id"] == second["spot_id"]          # the lot's only free spot, twice
    assert first["request_s"] == pytest.approx(first["parked_s"] + 20.0, abs=0.1)
    assert first["request_s"] <= first["exit_start_s"] < first["spot_freed_s"] < first["outlet_s"]
    assert first["time_to_leave_s"] == pytest.approx(first["outlet_s"] - first["request_s"])
    # the second waited at the takeover line until the spot was free, then parked in it
    assert second["arrival_s"] < first["spot_freed_s"] <= second["enter_lot_s"] < second["parked_s"]
    assert np.isnan(second["request_s"])
    events = pd.read_csv(out / "events.csv")
    assert set(events.loc[events["leaving"], "vehicle_id"]) == {"v000"}
    kinds = list(events.loc[events["vehicle_id"] == "v000", "kind"])
    assert kinds.index("parked") < kinds.index("departure_requested") < kinds.index("exit_start") \
        < kinds.index("spot_freed") < kinds.index("left")
    # after the outlet SUMO drives it on along the exit road (away from the lot, -x in the paper's lot)
    traj = pd.read_parquet(out / "trajectories.parquet")
    mine = traj[traj["vehicle_id"] == "v000"]
    assert set(mine["mode"]) >= {"maneuvering", "parked", "exiting", "leaving", "outside"}
    after = mine[mine["t_s"] > first["outlet_s"] + 0.05]
    assert len(after) > 10 and np.all(np.diff(after["x"].to_numpy()) < 0) and after["x"].max() < -33.0
    assert overlaps_in_run(out)[0] == []
    # the day report: occupancy and time to leave over the run, from the run folder
    from fleetpark_cosim.cli import main
    assert main(["report", str(out)]) == 0
    occupancy = pd.read_csv(out / "report" / "occupancy.csv")
    assert list(occupancy["spots_held"]) == r["occupancy"]["spots_held"]
    assert occupancy["spots_held"].iloc[0] == 79 and occupancy["spots_held"].max() == 80 and (out / "report" / "day.png").stat().st_size > 10_000
    leave = pd.read_csv(out / "report" / "time_to_leave.csv")
    assert list(leave["vehicle_id"]) == ["v000"] and leave["time_to_leave_s"].iloc[0] == first["time_to_leave_s"]
    # the snapshot while it exits shows it in the exiting colour
    from matplotlib.image import imread
    from fleetpark_cosim.recording import style
    from fleetpark_cosim.recording.snapshot import draw_snapshot
    def pink_pixels(t: float) -> int:
        pixels = (imread(draw_snapshot(out, t, tmp_path / f"at{t}.png"))[:, :, :3] * 255).round()
        return int((np.abs(pixels - np.array(style.VEHICLE_RGB[style.VehicleLook.EXITING])).max(axis=-1) < 40).sum())
    # a 4.7 m x 2 m body is hundreds of pixels; the legend's marker is the same at both times
    assert pink_pixels(float(first["exit_start_s"]) + 1.0) > pink_pixels(float(first["parked_s"]) + 1.0) + 200


def _busy_day() -> object:
    """Half an hour at 150 arrivals per hour, ten-minute stays, both lanes: leaving and arriving
    vehicles meet often, with deadlocks that the central order resolves for leaving vehicles."""
    return load_config(DAY).with_overrides(
        demand={"end_s": 1800.0, "times_s": [0.0], "rates_per_h": [150.0], "stay_mean_s": 600.0,
                "initial_stay_max_s": 900.0},
        departures={"requests_until_s": 1800.0}, timing={"max_sim_time_s": 2700.0},
        policy={"name": "is", "lanes": 2}, run={"seed": 3})


def test_the_busy_day_lets_every_vehicle_leave_without_overlaps_and_repeats_itself(tmp_path: Path) -> None:
    cfg = _busy_day()
    a, b = tmp_path / "a", tmp_path / "b"
    summary = run_scenario(cfg, a)
    r = summary["results"]
    assert r["status"] == "completed" and r["n_parked"] == r["n_vehicles"] > 60
    assert r["n_departure_requests"] == r["n_left"] > 60
    assert r["deadlocks"] > 0 and r["deadlocks_unresolved"] == 0
    v = pd.read_csv(a / "vehicles.csv")
    asked = v[v["request_s"].notna()]
    assert asked["outlet_s"].notna().all() and (asked["time_to_leave_s"] > 0).all()
    assert r["mean_time_to_leave_s"] == pytest.approx(asked["time_to_leave_s"].mean(), abs=1e-6)
    assert sum(r["throughput_out_per_h"]) == r["n_left"]
    events = pd.read_csv(a / "events.csv")
    assert (events.loc[events["kind"] == "resolved", "leaving"]).any()  # deadlocks with leaving vehicles
    found, checked = overlaps_in_run(a)
    assert checked > 1000 and found == []
    run_scenario(cfg, b)
    for f in FILES:
        assert hashlib.sha256((a / f).read_bytes()).digest() == hashlib.sha256((b / f).read_bytes()).digest(), f


def test_a_leaving_vehicle_backs_into_its_exit_for_the_central_order(tmp_path: Path) -> None:
    """FS under 1L, seed 1: a leaving vehicle just out of its exit and a vehicle maneuvering across its
    lane hold each other, and re-plans fail; the central order backs the leaving vehicle into its exit
    (without that back-out the run stalled)."""
    cfg = _busy_day().with_overrides(policy={"name": "fs", "lanes": 1}, run={"seed": 1})
    out = tmp_path / "run"
    r = run_scenario(cfg, out)["results"]
    assert r["status"] == "completed" and r["deadlocks_central"] >= 1 and r["n_left"] == r["n_departure_requests"]
    events = pd.read_csv(out / "events.csv").fillna("")
    leaving = set(pd.read_csv(out / "vehicles.csv").query("request_s == request_s")["vehicle_id"])
    orders = events[(events["kind"] == "resolved") & events["detail"].str.startswith("central order")]
    backers = {d.split("after ")[1].split(" ")[0] for d in orders["detail"] if "backs out" in d}
    assert backers & leaving
    assert overlaps_in_run(out)[0] == []


def test_a_leaving_vehicle_in_a_deadlock_gets_a_re_planned_exit(tmp_path: Path) -> None:
    """IS under 2L at 300 arrivals per hour and five-minute stays, seed 3: a leaving vehicle standing in its
    spot is in a deadlock of thirteen vehicles; its exit is re-planned from where it stands (as a parking
    vehicle's maneuver is), it drives the new exit out of its spot onto its lane and leaves, and the run
    completes without overlaps."""
    cfg = load_config(CONFIG_DIR / "day_busy.toml")
    out = tmp_path / "run"
    r = run_scenario(cfg, out)["results"]
    assert r["status"] == "completed" and r["deadlocks_unresolved"] == 0
    assert r["n_left"] == r["n_departure_requests"] and r["deadlocks_replan"] >= 1
    events = pd.read_csv(out / "events.csv").fillna("")
    replanned = events[(events["kind"] == "resolved") & events["leaving"]
                       & events["detail"].str.startswith("re-planned exit")]
    assert len(replanned) >= 1
    vid, t = replanned["vehicle_id"].iloc[0], float(replanned["t_s"].iloc[0])
    mine = events[events["vehicle_id"] == vid]
    after = list(mine.loc[mine["t_s"] > t, "kind"])
    assert after.index("exit_start") < after.index("spot_freed") < after.index("left")
    # the new exit ends where its lane leg begins: no jump from one step to the next
    traj = pd.read_parquet(out / "trajectories.parquet")
    path = traj[(traj["vehicle_id"] == vid) & (traj["t_s"] >= t)
                & traj["mode"].isin(["exiting", "leaving"])].sort_values("t_s")
    step_m = cfg.timing.v_ref_mps * cfg.timing.dt_s
    assert set(path["mode"]) == {"exiting", "leaving"}
    assert np.hypot(np.diff(path["x"]), np.diff(path["y"])).max() <= step_m + 0.05
    assert overlaps_in_run(out)[0] == []
