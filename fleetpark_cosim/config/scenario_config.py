"""The whole config: its sections, how config paths resolve, and the steps that make a checked
config from a table: build it (build.py), validate its values (each section's `check`, then the
checks across sections, cross.py), then check the files it names (`check_files`)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..paths import PROJECT_ROOT
from .build import build, to_dict
from .cross import (check_arrivals_fit, check_maneuvers_fit, check_policy_fits, check_scenario_fits,
                    check_sumo_fits, check_vehicle_fits_lot)
from .demand import ArrivalConfig, DemandConfig, DeparturesConfig
from .files import check_output_folder
from .grid import GridConfig
from .lot import LotConfig
from .maneuvers import ManeuverConfig
from .policy import PolicyConfig
from .rules import DeadlockConfig, RulesConfig
from .run import RunConfig
from .stays import read_stays_csv
from .street_scenario import StreetScenarioConfig
from .sumo import SumoConfig
from .timing import TimingConfig
from .vehicle import VehicleConfig

PROJECT_PREFIX = "@project/"   # a config path relative to the project's own folder (ScenarioConfig.resolve_path)


@dataclass(frozen=True)
class ScenarioConfig:
    """A whole config: one field per TOML section, and the folder its relative paths start from."""

    lot: LotConfig = field(default_factory=LotConfig)
    vehicle: VehicleConfig = field(default_factory=VehicleConfig)
    grid: GridConfig = field(default_factory=GridConfig)
    timing: TimingConfig = field(default_factory=TimingConfig)
    arrivals: ArrivalConfig = field(default_factory=ArrivalConfig)
    policy: PolicyConfig = field(default_factory=PolicyConfig)
    maneuvers: ManeuverConfig = field(default_factory=ManeuverConfig)
    deadlock: DeadlockConfig = field(default_factory=DeadlockConfig)
    rules: RulesConfig = field(default_factory=RulesConfig)
    sumo: SumoConfig = field(default_factory=SumoConfig)
    run: RunConfig = field(default_factory=RunConfig)
    demand: DemandConfig = field(default_factory=DemandConfig)
    departures: DeparturesConfig = field(default_factory=DeparturesConfig)
    scenario: StreetScenarioConfig | None = None  # the lot inside the user's SUMO scenario; None: alone
    base_dir: str = "."                  # folder of the config file; set by the loader

    @property
    def has_departures(self) -> bool:
        """Whether vehicles leave in this scenario (the paper's: no)."""
        return self.demand.has_departures

    def resolve_path(self, value: str) -> Path:
        """A config path made absolute: relative to the config file's folder, or, starting with
        "@project/", to the project's own folder (where its committed files are: the defaults)."""
        if value.startswith(PROJECT_PREFIX):
            return (PROJECT_ROOT / value[len(PROJECT_PREFIX):]).resolve()
        p = Path(value).expanduser()
        return p if p.is_absolute() else (Path(self.base_dir) / p).resolve()

    def with_overrides(self, **sections: dict[str, Any]) -> "ScenarioConfig":
        """A copy with some fields replaced, e.g. with_overrides(policy={"dp": 3}); validated."""
        data = to_dict(self)
        for name, values in sections.items():
            data.setdefault(name, {}).update(values)
        base = data.pop("base_dir")
        return from_dict(data, base_dir=base)


def from_dict(data: dict[str, Any], base_dir: str = ".") -> ScenarioConfig:
    """A config from its TOML table, validated and with the files it names checked; relative paths
    resolve against `base_dir`."""
    cfg = build(ScenarioConfig, {**data, "base_dir": base_dir})
    validate(cfg)
    check_files(cfg)
    return cfg


def validate(cfg: ScenarioConfig) -> None:
    """Reject impossible values with a message naming the key: each section's own, and after the
    sections they relate, the checks across sections. No file is read here."""
    cfg.lot.check()
    cfg.vehicle.check()
    check_vehicle_fits_lot(cfg.vehicle, cfg.lot)
    cfg.grid.check()
    cfg.timing.check()
    cfg.arrivals.check()
    cfg.demand.check()
    cfg.departures.check()
    check_arrivals_fit(cfg.arrivals, cfg.demand, cfg.lot, cfg.timing)
    cfg.policy.check()
    check_policy_fits(cfg.policy, cfg.lot, cfg.demand)
    cfg.maneuvers.check()
    check_maneuvers_fit(cfg.maneuvers, cfg.lot)
    cfg.deadlock.check()
    cfg.rules.check()
    cfg.run.check()
    cfg.sumo.check()
    check_sumo_fits(cfg.sumo, cfg.timing)
    if cfg.scenario is not None:
        cfg.scenario.check()
        check_scenario_fits(cfg.policy)


def check_files(cfg: ScenarioConfig) -> None:
    """The files a validated config names: the stays CSV is read (its numbers, and under a constant
    rate a stay for every vehicle), and the folders it writes to must be folders or makeable."""
    dem = cfg.demand
    if dem.stay == "csv":
        # the constant-rate arrivals' ids (arrivals.py); a rate profile's are known only when drawn
        ids = [f"v{i:03d}" for i in range(cfg.arrivals.vehicles)] if dem.profile == "constant" else []
        read_stays_csv(cfg.resolve_path(dem.stay_csv), ids)
    check_output_folder(cfg.resolve_path(cfg.sumo.net_dir), "sumo.net_dir")
    check_output_folder(cfg.resolve_path(cfg.sumo.net_cache_dir), "sumo.net_cache_dir")
    if cfg.scenario is not None:
        check_output_folder(cfg.resolve_path(cfg.scenario.build_dir), "scenario.build_dir")
