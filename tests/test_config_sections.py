"""The config package: each section checks its own values, the checks across sections follow, and
the files a config names are read in a step of their own."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from fleetpark_cosim import config
from fleetpark_cosim.config import (ArrivalConfig, ConfigError, DeadlockConfig, DemandConfig, DeparturesConfig,
                                    GridConfig, LotConfig, ManeuverConfig, PolicyConfig, RulesConfig, RunConfig,
                                    ScenarioConfig, StreetScenarioConfig, SumoConfig, TimingConfig, VehicleConfig,
                                    check_files, load_config, validate)
from fleetpark_cosim.paths import DEFAULT_CONFIG

SECTIONS = [LotConfig, VehicleConfig, GridConfig, TimingConfig, ArrivalConfig, DemandConfig, DeparturesConfig,
            PolicyConfig, ManeuverConfig, DeadlockConfig, RulesConfig, SumoConfig, RunConfig]


@pytest.mark.parametrize("section", SECTIONS)
def test_every_sections_defaults_pass_its_own_check(section) -> None:
    section().check()


@pytest.mark.parametrize("section, changes, message", [
    (LotConfig, {"initially_free": 0}, "lot.initially_free: 0 is not in [1, 88]"),
    (VehicleConfig, {"min_speed_mps": 0.5}, "vehicle.min_speed_mps: must be negative"),
    (GridConfig, {"preview_steps": -1}, "grid.preview_steps: must be >= 0, got -1"),
    (TimingConfig, {"dt_s": 2.0}, "timing.dt_s: 2 s is longer than SUMO's driver reaction time tau"),
    (ArrivalConfig, {"forward_probability": 1.5}, "arrivals.forward_probability: must be in [0, 1], got 1.5"),
    (DemandConfig, {"stay": "csv"}, "demand.stay_csv: stay = \"csv\" needs the file of stays"),
    (DeparturesConfig, {"requests_until_s": -1.0}, "departures.requests_until_s: must be >= 0, got -1"),
    (PolicyConfig, {"lanes": 3}, "policy.lanes: must be 1 or 2, got 3"),
    (ManeuverConfig, {"min_samples": 1}, "maneuvers.min_samples: must be at least 2, got 1"),
    (DeadlockConfig, {"resolve": ("wait",)}, "deadlock.resolve[0]: 'wait' is not 'alternative'"),
    (SumoConfig, {"sigma": 2.0}, "sumo.sigma: must be in [0, 1], got 2.0"),
    (RunConfig, {"seed": -1}, "run.seed: -1 is not in [0, 2**63 - 1]"),
    (StreetScenarioConfig, {"net": "n.net.xml"}, "scenario.junction: name the network junction"),
])
def test_a_section_refuses_its_own_bad_value(section, changes, message: str) -> None:
    with pytest.raises(ConfigError) as err:
        section(**changes).check()
    assert message in str(err.value)


@pytest.mark.parametrize("section, changes, message", [
    ("vehicle", {"width_m": 3.0}, "lot.spot_width_m: 3.0 m spot is not wider than the 3.0 m vehicle"),
    ("policy", {"one_lane": "middle"}, "policy.one_lane: 'middle' is not a lane of the lot"),
    ("maneuvers", {"forward_inset_m": 6.0}, "maneuvers.forward_inset_m: 6.0 is not in [0, lot.spot_depth_m]"),
    ("sumo", {"depart_speed_mps": 5.0}, "sumo.depart_speed_mps: must be in [0, timing.v_ref_mps], got 5.0"),
    ("arrivals", {"mean_headway_s": 4000.0}, "arrivals.mean_headway_s: 4000 s is longer than timing.max_sim_time_s"),
])
def test_a_value_the_other_sections_refuse_passes_its_own_check(section: str, changes: dict, message: str) -> None:
    cfg = load_config(DEFAULT_CONFIG)
    part = dataclasses.replace(getattr(cfg, section), **changes)
    part.check()
    with pytest.raises(ConfigError) as err:
        validate(dataclasses.replace(cfg, **{section: part}))
    assert message in str(err.value)


def test_validation_reads_no_file_and_check_files_reads_the_stays(tmp_path: Path) -> None:
    cfg = dataclasses.replace(load_config(DEFAULT_CONFIG), base_dir=str(tmp_path),
                              demand=DemandConfig(stay="csv", stay_csv="stays.csv"))
    validate(cfg)  # the values are fine: the file is not looked at
    with pytest.raises(ConfigError, match="demand.stay_csv: CSV file not found: "):
        check_files(cfg)
    (tmp_path / "stays.csv").write_text("vehicle_id,stay_s\n" + "".join(f"v{i:03d},60\n" for i in range(48)))
    check_files(cfg)


def test_the_package_imports_no_module_above_it() -> None:
    """Sections, checks and loading depend on nothing of the project but geometry.py and paths.py."""
    root = Path(config.__file__).parent
    for path in root.glob("*.py"):
        text = path.read_text()
        above = [line for line in text.splitlines()
                 if line.startswith("from ..") and not line.startswith(("from ..geometry ", "from ..paths "))]
        assert above == [], path.name


def test_the_whole_config_defaults_are_valid() -> None:
    validate(ScenarioConfig())
