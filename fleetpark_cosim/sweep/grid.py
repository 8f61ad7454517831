"""The sweep grid: which settings and how many runs of each, parsed from TOML or from flags.

Flags use comma lists and integer ranges: `--dp 0-21`, `--dp 0,2,4-8`, `--headways 1,2,4,7`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Iterable, Sequence

from ..config import MAX_SEED, ConfigError, ScenarioConfig
from .errors import SweepError
from .seeds import run_seed
from .spec import Playback, Policy, RunSpec, Setting

MAX_DP = 21  # the paper's largest search interval; the lot's column count bounds it further


@dataclass(frozen=True)
class SweepGrid:
    """Settings and run counts. `runs` applies to IS, FS and SUMO settings, `rs_runs` to RS."""

    policies: tuple[Policy, ...] = (Policy.RS, Policy.IS, Policy.FS)
    headways_s: tuple[float, ...] = (1.0, 2.0, 4.0, 7.0)   # mean inter-arrival times 1/lambda
    lanes: tuple[int, ...] = (1, 2)
    dp: tuple[int, ...] = tuple(range(MAX_DP + 1))
    runs: int = 100
    rs_runs: int = 2200
    playback: tuple[Playback, ...] = (Playback.PER_STEP,)
    seed: int = 0                                           # root seed of every run's seed
    # further axes: ("section.field" of the scenario config, its values), e.g. ("demand.stay_mean_s",
    # (1800.0, 3600.0)) or ("demand.rates_per_h", ((40.0, 70.0), (40.0, 100.0))); [grid.axes] in TOML
    axes: tuple[tuple[str, tuple[Any, ...]], ...] = ()

    def __post_init__(self) -> None:
        for name in ("policies", "headways_s", "lanes", "dp", "playback"):
            values = getattr(self, name)
            if not values:
                raise SweepError(f"{name}: the list is empty")
            if len(set(values)) != len(values):
                raise SweepError(f"{name}: repeated values in {list(_plain(v) for v in values)}")
        for h in self.headways_s:
            if not (math.isfinite(h) and h > 0):
                raise SweepError(f"headways: {h:g} is not a positive number of seconds")
        for n in self.lanes:
            if n not in (1, 2):
                raise SweepError(f"lanes: {n} is not 1 or 2")
        for d in self.dp:
            if not 0 <= d <= MAX_DP:
                raise SweepError(f"dp: {d} is not in 0-{MAX_DP}")
        for name in ("runs", "rs_runs"):
            if getattr(self, name) < 1:
                raise SweepError(f"{name}: must be at least 1, got {getattr(self, name)}")
        if not 0 <= self.seed <= MAX_SEED:
            raise SweepError(f"seed: {self.seed} is not in [0, 2**63 - 1]")
        for name, values in self.axes:
            if name.count(".") != 1 or not all(name.split(".")):
                raise SweepError(f"axes: '{name}' is not 'section.field' of the scenario config")
            if name in FIXED_AXES:
                raise SweepError(f"axes: '{name}' is a grid list of its own ({FIXED_AXES[name]})")
            if not values:
                raise SweepError(f"axes.{name}: the list is empty")
            if len(set(values)) != len(values):
                raise SweepError(f"axes.{name}: repeated values")

    def settings(self) -> list[Setting]:
        """Every setting of the grid, in a stable order."""
        out: list[Setting] = []
        for lanes in self.lanes:
            for h in self.headways_s:
                for policy in self.policies:
                    playbacks: Sequence[Playback | None] = self.playback if policy.uses_playback else (None,)
                    dps: Sequence[int | None] = self.dp if policy.uses_dp else (None,)
                    for pb in playbacks:
                        for d in dps:
                            for extra in self._axis_points():
                                out.append(Setting(policy, lanes, float(h), d, pb, extra))
        return out

    def _axis_points(self) -> list[tuple[tuple[str, Any], ...]]:
        """Every combination of the further axes' values (one empty point without axes)."""
        points: list[tuple[tuple[str, Any], ...]] = [()]
        for name, values in self.axes:
            points = [p + ((name, v),) for p in points for v in values]
        return points

    def runs_of(self, setting: Setting) -> int:
        return self.rs_runs if setting.policy is Policy.RS else self.runs

    def run_specs(self, base: ScenarioConfig) -> list[RunSpec]:
        """Every run, ordered by run index first so that a partial sweep covers every setting."""
        settings = self.settings()
        columns = base.lot.max_columns
        for d in self.dp:
            if d >= columns and any(s.policy.uses_dp for s in settings):
                raise SweepError(f"dp: {d} is not below the lot's {columns} columns")
        if Policy.SUMO in self.policies and (base.has_departures or base.demand.profile != "constant"):
            raise SweepError("policies: sumo (SUMO's own parking) models arrivals at a constant rate only; the base "
                             "scenario has a [demand] profile, stays or departures")
        for point in self._axis_points():  # every axis value must make a valid scenario
            if point:
                try:
                    base.with_overrides(**Setting(Policy.RS, 1, 1.0, None, None, point).overrides(0))
                except ConfigError as exc:
                    raise SweepError(f"axes: {exc}") from None
        specs: list[RunSpec] = []
        longest = max(self.runs_of(s) for s in settings)
        for r in range(longest):
            seed = run_seed(self.seed, r)
            for s in settings:
                if r < self.runs_of(s):
                    specs.append(RunSpec(s, r, seed, self.seed, base))
        return specs

    def to_dict(self) -> dict[str, Any]:
        """Plain values (JSON-able), the form saved in the sweep folder."""
        axes = {"axes": {name: [list(v) if isinstance(v, tuple) else v for v in values]
                         for name, values in self.axes}} if self.axes else {}
        return {
            **axes,
            "policies": [p.value for p in self.policies],
            "headways_s": [float(h) for h in self.headways_s],
            "lanes": list(self.lanes),
            "dp": list(self.dp),
            "runs": self.runs,
            "rs_runs": self.rs_runs,
            "playback": [p.value for p in self.playback],
            "seed": self.seed,
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any], where: str = "sweep") -> "SweepGrid":
        """Build from TOML/JSON values; unknown keys and wrong types raise SweepError."""
        known = set(cls().to_dict()) | {"axes"}
        for key in data:
            if key not in known:
                raise SweepError(f"{where}: unknown key '{key}'")
        kwargs: dict[str, Any] = {}
        if "policies" in data:
            kwargs["policies"] = tuple(_policy(v) for v in _list(data["policies"], "policies"))
        if "headways_s" in data:
            kwargs["headways_s"] = tuple(_number(v, "headways_s") for v in _list(data["headways_s"], "headways_s"))
        if "lanes" in data:
            kwargs["lanes"] = tuple(_integer(v, "lanes") for v in _list(data["lanes"], "lanes"))
        if "dp" in data:
            raw = data["dp"]
            kwargs["dp"] = parse_int_list(raw, "dp") if isinstance(raw, str) else \
                tuple(_integer(v, "dp") for v in _list(raw, "dp"))
        if "playback" in data:
            kwargs["playback"] = tuple(_playback(v) for v in _list(data["playback"], "playback"))
        for name in ("runs", "rs_runs", "seed"):
            if name in data:
                kwargs[name] = _integer(data[name], name)
        if "axes" in data:
            axes = data["axes"]
            if not isinstance(axes, dict):
                raise SweepError(f"{where}: axes must be a table of 'section.field' = [values], got {axes!r}")
            kwargs["axes"] = tuple((str(k), tuple(_hashable(v) for v in _list(vals, f"axes.{k}")))
                                   for k, vals in axes.items())
        return cls(**kwargs)


# --------------------------------------------------------------------------- parsing flags

def parse_int_list(text: str, name: str) -> tuple[int, ...]:
    """'0-3,7' -> (0, 1, 2, 3, 7). Ranges are inclusive."""
    out: list[int] = []
    for item in _items(text, name):
        cut = item.find("-", 1)  # a leading '-' is a sign, not a range
        if cut > 0:
            lo_s, hi_s = item[:cut], item[cut + 1:]
            lo, hi = _int_text(lo_s, name, item), _int_text(hi_s, name, item)
            if hi < lo:
                raise SweepError(f"--{name}: range '{item}' runs backwards")
            out.extend(range(lo, hi + 1))
        else:
            out.append(_int_text(item, name, item))
    return tuple(out)


def parse_float_list(text: str, name: str) -> tuple[float, ...]:
    """'1,2,4.5' -> (1.0, 2.0, 4.5)."""
    out = []
    for item in _items(text, name):
        try:
            out.append(float(item))
        except ValueError:
            raise SweepError(f"--{name}: '{item}' is not a number") from None
    return tuple(out)


def parse_policies(text: str) -> tuple[Policy, ...]:
    return tuple(_policy(item) for item in _items(text, "policies"))


def parse_playbacks(text: str) -> tuple[Playback, ...]:
    return tuple(_playback(item) for item in _items(text, "playback"))


def _items(text: str, name: str) -> list[str]:
    items = [t.strip() for t in text.split(",")]
    if not text.strip() or any(not t for t in items):
        raise SweepError(f"--{name}: '{text}' is not a comma-separated list")
    return items


def _int_text(text: str, name: str, item: str) -> int:
    try:
        return int(text.strip())
    except ValueError:
        raise SweepError(f"--{name}: '{item}' is not an integer or a range like 0-21") from None


def _policy(value: Any) -> Policy:
    try:
        return Policy(str(value).strip().lower())
    except ValueError:
        raise SweepError(f"policies: '{value}' is not one of {', '.join(p.value for p in Policy)}") from None


def _playback(value: Any) -> Playback:
    try:
        return Playback(str(value).strip().lower().replace("-", "_"))
    except ValueError:
        raise SweepError(f"playback: '{value}' is not one of {', '.join(p.value for p in Playback)}") from None


def _list(value: Any, name: str) -> Iterable[Any]:
    if not isinstance(value, (list, tuple)):
        raise SweepError(f"{name}: expected a list, got {value!r}")
    return value


def _integer(value: Any, name: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise SweepError(f"{name}: expected an integer, got {value!r}")
    return value


def _number(value: Any, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise SweepError(f"{name}: expected a number, got {value!r}")
    return float(value)


# scenario fields that are grid lists of their own
FIXED_AXES = {"policy.name": "policies", "policy.dp": "dp", "policy.lanes": "lanes",
              "arrivals.mean_headway_s": "headways_s", "timing.playback": "playback", "run.seed": "seed"}


def _hashable(value: Any) -> Any:
    """A TOML value as a grid value: lists become tuples."""
    return tuple(_hashable(v) for v in value) if isinstance(value, list) else value


def _plain(value: Any) -> Any:
    return value.value if isinstance(value, (Policy, Playback)) else value
