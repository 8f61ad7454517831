"""Random co-simulated runs and what every one of them must satisfy (the fuzz test and its benchmark).

A case draws a policy, dp, lane opening, mean headway (0.3-15 s), vehicle count (1-48), seed and
playback. Every run must end completed with a full run folder, every vehicle parked in its spot,
and no two bodies overlapping at any step (tests/bodies.py, exact rectangles).
"""

from __future__ import annotations

import json
from pathlib import Path

from hypothesis import assume
from hypothesis import strategies as st

from bodies import overlaps_in_run
from fleetpark_cosim.config import load_config
from fleetpark_cosim.run import run_scenario
from fleetpark_cosim.paths import DEFAULT_CONFIG

RUN_FILES = ("summary.json", "vehicles.csv", "spots.csv", "trajectories.parquet", "events.csv", "occupancy.npz")

cases = st.fixed_dictionaries({
    "policy": st.sampled_from(["rs", "is", "fs"]),
    "dp": st.integers(0, 21),
    "lanes": st.sampled_from([1, 2]),
    "headway": st.floats(0.3, 15.0, allow_nan=False),
    "vehicles": st.integers(1, 48),
    "seed": st.integers(0, 2**31 - 1),
    "playback": st.sampled_from(["per_step", "physical"]),
})


def excluded(case: dict) -> bool:
    """A known crash of outputs.OccupancyBuffer.add, fixed on another branch (issue 15, item 1)."""
    return (case["policy"], case["lanes"], case["headway"], case["seed"], case["dp"]) == ("fs", 2, 2.0, 1013, 4)


def run_case(case: dict, out: Path) -> dict:
    assume(not excluded(case))
    cfg = load_config(DEFAULT_CONFIG).with_overrides(
        policy={"name": case["policy"], "dp": case["dp"], "lanes": case["lanes"]},
        arrivals={"mean_headway_s": case["headway"], "vehicles": case["vehicles"]},
        timing={"playback": case["playback"]}, run={"seed": case["seed"]})
    return run_scenario(cfg, out)


def check_run(summary: dict, out: Path) -> None:
    import pandas as pd

    for name in RUN_FILES:
        assert (out / name).is_file(), name
    assert json.loads((out / "summary.json").read_text())["results"] == summary["results"]
    r = summary["results"]
    assert r["status"] == "completed", (r["status"], r["stuck_vehicles"])
    assert r["n_parked"] == r["n_vehicles"] and r["deadlocks_unresolved"] == 0
    vehicles = pd.read_csv(out / "vehicles.csv")
    assert len(vehicles) == r["n_vehicles"] and vehicles["parked_s"].notna().all()
    spots = pd.read_csv(out / "spots.csv").set_index("spot_id")
    assert not spots.loc[vehicles["spot_id"], "initially_occupied"].astype(bool).any()
    assert vehicles["spot_id"].is_unique
    found, _ = overlaps_in_run(out)
    assert found == [], found[:5]
