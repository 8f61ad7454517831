"""Co-simulated runs chosen for their deadlocks: each resolution on a real run, checked for overlaps.

The runs are settings of the results sweep (docs/results.md) whose published results
(docs/results/paper_resolutions/results.parquet: the sweep with deadlock.resolve = ["proceed", "alternative", "replan"]) say which resolutions they need: a 2L run that the paper's
resolutions leave stalled, and a finished run of over 1000 steps that uses proceed, the
alternative maneuver and a re-plan. Overlaps are checked on exact rectangles by tests/bodies.py,
which shares no code with the controller or its grid.
"""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest

from bodies import overlaps_in_run
from run_compare import value_differences
from fleetpark_cosim.config import load_config
from fleetpark_cosim.run import run_scenario
from fleetpark_cosim.paths import DEFAULT_CONFIG

pytestmark = pytest.mark.sumo

RESULTS = Path(__file__).resolve().parents[1] / "docs" / "results" / "paper_resolutions" / "results.parquet"
PAPER_RESOLUTIONS = ["proceed", "alternative", "replan"]
# FS(1), 2L, 1/lambda = 4 s: v021 and v023 block each other in the far section after the U-turn;
# the alternative and both re-plans fail (stalled in the published sweep, 46 of 48 parked)
STALLS = {"policy": {"name": "fs", "dp": 1, "lanes": 2}, "arrivals": {"mean_headway_s": 4.0},
          "run": {"seed": 2078861726}}
# IS(3), 2L, 1/lambda = 4 s: one deadlock cleared by each of proceed, the alternative and a re-plan
MIXED = {"policy": {"name": "is", "dp": 3, "lanes": 2}, "arrivals": {"mean_headway_s": 4.0},
         "run": {"seed": 1971161591}}
RUN_FILES = ("summary.json", "vehicles.csv", "spots.csv", "trajectories.parquet", "events.csv", "occupancy.npz")


def _run(tmp_path_factory, name: str, overrides: dict, resolve: list[str] | None = None):
    cfg = load_config(DEFAULT_CONFIG).with_overrides(**overrides)
    if resolve is not None:
        cfg = cfg.with_overrides(deadlock={"resolve": resolve})
    out = tmp_path_factory.mktemp(name)
    return run_scenario(cfg, out), out


def _published(overrides: dict) -> pd.Series:
    d = pd.read_parquet(RESULTS)
    p = overrides["policy"]
    row = d[(d.policy == p["name"]) & (d.dp == p["dp"]) & (d.lanes == p["lanes"])
            & (d.mean_headway_s == overrides["arrivals"]["mean_headway_s"]) & (d.seed == overrides["run"]["seed"])]
    assert len(row) == 1
    return row.iloc[0]


def _resolved(out: Path) -> pd.DataFrame:
    ev = pd.read_csv(out / "events.csv")
    return ev[ev["kind"] == "resolved"]


@pytest.fixture(scope="module")
def stalled_with_paper(tmp_path_factory):
    return _run(tmp_path_factory, "paper", STALLS, PAPER_RESOLUTIONS)


@pytest.fixture(scope="module")
def central(tmp_path_factory):
    return _run(tmp_path_factory, "central", STALLS)


@pytest.fixture(scope="module")
def mixed(tmp_path_factory):
    return _run(tmp_path_factory, "mixed", MIXED)


def test_the_chosen_run_stalls_with_the_papers_resolutions(stalled_with_paper):
    summary, _ = stalled_with_paper
    r = summary["results"]
    assert r["status"] == "stalled" and r["deadlocks_unresolved"] == 1
    assert r["n_parked"] == _published(STALLS)["n_parked"] == 46


def test_the_central_order_completes_the_run_that_stalls(central):
    summary, out = central
    r = summary["results"]
    assert r["status"] == "completed" and r["n_parked"] == r["n_vehicles"] == 48
    assert r["deadlocks_unresolved"] == 0 and r["deadlocks_central"] >= 1
    assert r["deadlocks"] == sum(r[f"deadlocks_{h}"] for h in ("proceed", "alternative", "replan", "central",
                                                               "unresolved"))
    details = _resolved(out)["detail"].tolist()
    assert any(d.startswith("central order") and "backs out" in d for d in details)
    assert json.loads((out / "summary.json").read_text())["results"]["deadlocks_central"] == r["deadlocks_central"]


def test_the_vehicles_parked_before_the_stall_keep_their_times(stalled_with_paper, central):
    """The last resort acts only where the others gave up: until then the two runs are the same."""
    a = pd.read_csv(stalled_with_paper[1] / "vehicles.csv").set_index("vehicle_id")
    b = pd.read_csv(central[1] / "vehicles.csv").set_index("vehicle_id")
    done = a["parked_s"].notna()
    assert done.sum() == 46
    pd.testing.assert_series_equal(a.loc[done, "parked_s"], b.loc[done, "parked_s"])


def test_no_two_bodies_overlap_in_the_central_order_run(central):
    found, checked = overlaps_in_run(central[1])
    assert found == [] and checked > 1000


@pytest.mark.slow
def test_mixed_run_uses_proceed_alternative_and_replan_without_overlaps(mixed):
    summary, out = mixed
    r = summary["results"]
    assert r["sim_time_s"] > 100.0                       # more than 1000 steps
    assert r["deadlocks_proceed"] >= 1 and r["deadlocks_alternative"] >= 1 and r["deadlocks_replan"] >= 1
    assert r["deadlocks_central"] == 0                   # the earlier resolutions were enough
    details = _resolved(out)["detail"].tolist()
    assert any(d.startswith("proceeds") for d in details)
    assert any(d.startswith("alternative maneuver") for d in details)
    assert any(d.startswith("re-planned maneuver") for d in details)
    assert all((out / f).is_file() for f in RUN_FILES)
    found, checked = overlaps_in_run(out)
    assert found == [] and checked > 1000


def test_mixed_run_gives_the_published_result(mixed):
    """A run that finished before the central order existed finishes the same with it."""
    r = mixed[0]["results"]
    pub = _published(MIXED)
    assert r["status"] == "completed" and pub["status"] == "ok"
    assert value_differences("results", r, pub, ("mtt_s", "mql", "deadlocks", "deadlocks_proceed",
                                                 "deadlocks_alternative", "deadlocks_replan")) == []


# FS(20), 2L, 1/lambda = 4 s: two vehicles bound for column 20 of the near section (maneuvers that
# start before the gate) block each other; the one still at its maneuver start must back out past
# the gate, towards the vehicle queuing behind it
AT_THE_GATE = {"policy": {"name": "fs", "dp": 20, "lanes": 2}, "arrivals": {"mean_headway_s": 4.0},
               "run": {"seed": 268709610}}


@pytest.fixture(scope="module")
def at_the_gate(tmp_path_factory):
    return _run(tmp_path_factory, "gate", AT_THE_GATE)


def test_a_deadlock_at_the_gate_is_cleared_by_backing_out_past_it(at_the_gate):
    summary, out = at_the_gate
    r = summary["results"]
    assert _published(AT_THE_GATE)["status"] == "stalled"
    assert r["status"] == "completed" and r["n_parked"] == 48 and r["deadlocks_central"] >= 1
    central = [d for d in _resolved(out)["detail"] if d.startswith("central order")]
    assert central and "v025 backs out" in central[0]
    traj = pd.read_parquet(out / "trajectories.parquet")
    v025 = traj[traj["vehicle_id"] == "v025"].sort_values("t_s")
    assert (v025["x"].diff() < -1e-6).any()          # it did drive backwards
    found, checked = overlaps_in_run(out)
    assert found == [] and checked > 1000
