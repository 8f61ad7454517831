"""A sweep config file: the base scenario, the grid, and how the sweep runs.

```toml
[sweep]
base_config = "paper.toml"   # scenario TOML, relative to this file
run_timeout_s = 1800.0       # wall-clock limit of one run; 0 = none
compact_every = 200          # merge the small per-run Parquet files after this many

[grid]
policies = ["rs", "is", "fs"]
headways_s = [1, 2, 4, 7]
lanes = [1, 2]
dp = "0-21"                  # or a list of integers
runs = 100
rs_runs = 2200
playback = ["per_step"]
seed = 0

[scenario.sumo]              # optional: settings of the base scenario changed for this sweep,
mirror_lot = false           # one table per scenario section
```
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from ..config import ConfigError, ScenarioConfig, load_config
from .errors import SweepError
from .grid import SweepGrid


@dataclass(frozen=True)
class SweepOptions:
    """How runs are executed; not part of the sweep's identity except where noted."""

    run_timeout_s: float = 1800.0   # wall-clock limit per run (s), 0 = none; local workers only
    compact_every: int = 200        # per-run files merged into one after this many


@dataclass(frozen=True)
class SweepConfig:
    base_config: Path                          # absolute path of the scenario TOML
    grid: SweepGrid = field(default_factory=SweepGrid)
    options: SweepOptions = field(default_factory=SweepOptions)
    # [scenario] of the sweep file: section -> {field: value} applied to the base scenario
    scenario: dict[str, dict[str, Any]] = field(default_factory=dict)

    def load_base(self) -> ScenarioConfig:
        """The base scenario with the sweep's [scenario] settings, validated."""
        try:
            base = load_config(self.base_config)
        except ConfigError as exc:
            raise SweepError(f"base_config: {exc}") from None
        try:
            return base.with_overrides(**self.scenario) if self.scenario else base
        except ConfigError as exc:
            raise SweepError(f"[scenario] of the sweep: {exc}") from None

    def with_grid(self, **changes: Any) -> "SweepConfig":
        """A copy with some grid fields replaced (flags on the command line); validated."""
        return replace(self, grid=replace(self.grid, **changes))


def load_sweep_config(path: str | Path) -> SweepConfig:
    """Read and validate a sweep TOML file (see the module docstring)."""
    path = Path(path)
    if not path.is_file():
        raise SweepError(f"sweep config file not found: {path}")
    try:
        data = tomllib.loads(path.read_text())
    except tomllib.TOMLDecodeError as exc:
        raise SweepError(f"{path}: not valid TOML: {exc}") from None
    for key in data:
        if key not in ("sweep", "grid", "scenario"):
            raise SweepError(f"{path}: unknown table [{key}] (expected [sweep], [grid] and [scenario])")
    scenario = data.get("scenario", {})
    for section, values in scenario.items():
        if not isinstance(values, dict):
            raise SweepError(f"{path}: scenario.{section} must be a table of settings, got {values!r}")
    sweep = dict(data.get("sweep", {}))
    base = sweep.pop("base_config", None)
    if not isinstance(base, str):
        raise SweepError(f"{path}: sweep.base_config must name the scenario TOML file, got {base!r}")
    base_path = Path(base).expanduser()
    if not base_path.is_absolute():
        base_path = (path.resolve().parent / base_path).resolve()
    options = _options(sweep, path)
    grid = SweepGrid.from_dict(dict(data.get("grid", {})), where=f"{path}: grid")
    return SweepConfig(base_path, grid, options, scenario)


def _options(data: dict[str, Any], path: Path) -> SweepOptions:
    defaults = SweepOptions()
    kwargs: dict[str, Any] = {}
    for key, value in data.items():
        if key == "run_timeout_s":
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
                    or value < 0:
                raise SweepError(f"{path}: sweep.run_timeout_s must be a number >= 0, got {value!r}")
            kwargs[key] = float(value)
        elif key == "compact_every":
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise SweepError(f"{path}: sweep.compact_every must be an integer >= 1, got {value!r}")
            kwargs[key] = value
        else:
            raise SweepError(f"{path}: unknown key 'sweep.{key}'")
    return replace(defaults, **kwargs)
