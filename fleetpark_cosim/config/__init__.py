"""Typed, validated scenario settings, loaded from configs/*.toml.

Every section of the TOML file maps to one frozen dataclass of its own module (lot.py, vehicle.py,
grid.py, timing.py, demand.py, policy.py, maneuvers.py, rules.py, sumo.py, run.py, street_scenario.py);
each field's comment says what it means and in which unit, and the dataclass's `check` refuses
impossible values of its own section. Loading (load.py, scenario_config.py) rejects unknown keys and
wrong types (build.py), then runs the sections' checks and those across sections (cross.py), then
reads the files the config names (the stays CSV) and checks the folders it writes to; every refusal
is a `ConfigError` that names the key, which the CLI turns into one line on stderr and exit code 2.

Relative paths in a config are relative to the config file's folder, never to the working
directory; a path starting with "@project/" is relative to the project's own folder, where its
committed files are (the defaults name the paper's maneuver library, the lot's network and the
project's logs/ and build/ that way, so a config works from any folder).
"""

from __future__ import annotations

from dataclasses import replace

from .build import to_dict
from .demand import MAX_VEHICLES, ArrivalConfig, DemandConfig, DeparturesConfig
from .errors import ConfigError
from .files import InputFileError, check_output_folder, existing_file, read_text
from .grid import GridConfig
from .load import load_config
from .lot import (MAX_COLUMNS, MAX_ROAD_M, PAPER_AISLES, ROW_SIDES, AisleConfig, LotConfig, SpotRef, TurnConfig,
                  aisle_direction)
from .maneuvers import ManeuverConfig
from .policy import PolicyConfig
from .rules import DeadlockConfig, RulesConfig
from .run import MAX_SEED, RunConfig
from .scenario_config import PROJECT_PREFIX, ScenarioConfig, check_files, from_dict, validate
from .street_scenario import DestinationConfig, MoreLotConfig, OriginConfig, StreetScenarioConfig
from .sumo import SumoConfig
from .timing import MAX_STEPS, SUMO_DEFAULT_TAU_S, TimingConfig
from .vehicle import VehicleConfig

__all__ = [
    "AisleConfig", "ArrivalConfig", "ConfigError", "DeadlockConfig", "DemandConfig", "DeparturesConfig",
    "DestinationConfig", "GridConfig", "InputFileError", "LotConfig", "MAX_COLUMNS", "MAX_ROAD_M", "MAX_SEED",
    "MAX_STEPS", "MAX_VEHICLES", "ManeuverConfig", "MoreLotConfig", "OriginConfig", "PAPER_AISLES",
    "PROJECT_PREFIX", "PolicyConfig", "ROW_SIDES", "RulesConfig", "RunConfig", "SUMO_DEFAULT_TAU_S",
    "ScenarioConfig", "SpotRef", "StreetScenarioConfig", "SumoConfig", "TimingConfig", "TurnConfig",
    "VehicleConfig", "aisle_direction", "check_files", "check_output_folder", "existing_file", "from_dict",
    "load_config", "read_text", "replace", "to_dict", "validate",
]
