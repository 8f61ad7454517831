"""A sweep over a [scenario] config: every run in the town, recorded in the results table as the same
run made alone."""

from __future__ import annotations

import pytest

from fleetpark_cosim.config import load_config
from fleetpark_cosim.run import run_scenario
from fleetpark_cosim.paths import CONFIG_DIR
from fleetpark_cosim.sweep import Policy, SweepConfig, SweepGrid, read_results, run_seed, run_sweep

pytestmark = pytest.mark.sumo   # the sweep's workers start SUMO


def test_a_sweep_over_the_town_records_each_run_as_it_runs_alone(tmp_path) -> None:
    grid = SweepGrid(policies=(Policy.IS, Policy.FS), headways_s=(6.0,), lanes=(2,), dp=(4,), runs=1, rs_runs=1,
                     seed=1)
    outcome = run_sweep(SweepConfig(base_config=CONFIG_DIR / "town.toml", grid=grid), tmp_path / "sweep",
                        workers=2, progress=False)
    assert outcome is not None
    rows = read_results(tmp_path / "sweep").sort_values("policy")
    assert list(rows.policy) == ["fs", "is"] and (rows.status == "ok").all() and (rows.n_parked == 48).all()
    base = load_config(CONFIG_DIR / "town.toml").with_overrides(scenario={"compare_no_fleet": False})
    for row in rows.itertuples():
        alone = run_scenario(base.with_overrides(policy={"name": row.policy, "dp": 4, "lanes": 2},
                                                 arrivals={"mean_headway_s": 6.0},
                                                 run={"seed": run_seed(1, 0)}), None)["results"]
        assert row.seed == run_seed(1, 0)
        assert (row.mtt_s, row.mql, row.deadlocks) == (alone["mtt_s"], alone["mql"], alone["deadlocks"])
