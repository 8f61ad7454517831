"""The values a sweep is made of: a setting (one point of the grid) and one run of it.

Both are frozen and picklable: a `RunSpec` is what travels to a worker process (or a Dask
worker) and it carries everything the run needs, including the base scenario config, so a
run's result depends on nothing but the spec.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum
from typing import Any

from ..config import ScenarioConfig


class Policy(str, Enum):
    """Allocation policies a sweep can run; SUMO is SUMO's own parking (the baseline)."""

    RS = "rs"
    IS = "is"
    FS = "fs"
    SUMO = "sumo"

    @property
    def uses_dp(self) -> bool:
        """Whether the search interval dp is a parameter of this policy."""
        return self in (Policy.IS, Policy.FS)

    @property
    def uses_playback(self) -> bool:
        """Whether the controller's maneuver playback applies (SUMO parks on its own)."""
        return self is not Policy.SUMO


class Playback(str, Enum):
    PER_STEP = "per_step"    # one stored maneuver sample per 0.1 s step (the paper)
    PHYSICAL = "physical"    # resampled to the optimizer's own time grid


class RunStatus(str, Enum):
    """How a run ended, as recorded in the results table."""

    OK = "ok"              # every vehicle parked
    FAILED = "failed"      # the run raised, its worker died twice, or it ended in an unknown state
    STALLED = "stalled"    # the run stopped before every vehicle parked (an unresolved deadlock)
    TIMEOUT = "timeout"    # the simulated-time limit was reached, or the wall-clock limit killed the run


@dataclass(frozen=True, order=True)
class Setting:
    """One point of the sweep grid. dp is None for RS and SUMO; playback is None for SUMO."""

    policy: Policy
    lanes: int
    mean_headway_s: float
    dp: int | None
    playback: Playback | None
    # further grid axes (SweepGrid.axes): ("section.field", value) pairs, lists as tuples
    extra: tuple[tuple[str, Any], ...] = ()

    @property
    def key(self) -> str:
        """A stable, readable id, e.g. 'is-dp3-2L-h2-per_step'."""
        parts = [self.policy.value]
        if self.dp is not None:
            parts.append(f"dp{self.dp}")
        parts.append(f"{self.lanes}L")
        parts.append(f"h{self.mean_headway_s:g}")
        if self.playback is not None:
            parts.append(self.playback.value)
        for name, value in self.extra:
            parts.append(f"{name.split('.')[-1]}{_value_text(value)}")
        return "-".join(parts)

    def overrides(self, seed: int) -> dict[str, dict[str, Any]]:
        """The `ScenarioConfig.with_overrides` sections that make the base config this setting's run.

        For SUMO the policy name is left as in the base config: the baseline ignores it and
        the config only knows the controller's policies.
        """
        policy: dict[str, Any] = {"lanes": self.lanes}
        if self.policy is not Policy.SUMO:
            policy["name"] = self.policy.value
        if self.dp is not None:
            policy["dp"] = self.dp
        sections: dict[str, dict[str, Any]] = {
            "policy": policy,
            "arrivals": {"mean_headway_s": float(self.mean_headway_s)},
            "run": {"seed": seed},
        }
        if self.playback is not None:
            sections["timing"] = {"playback": self.playback.value}
        for name, value in self.extra:
            section, key = name.split(".")
            sections.setdefault(section, {})[key] = list(value) if isinstance(value, tuple) else value
        return sections


def _value_text(value: Any) -> str:
    """A setting value in a setting key: 1800 for 1800.0, 40_70_40 for a list."""
    if isinstance(value, tuple):
        return "_".join(_value_text(v) for v in value)
    return f"{value:g}" if isinstance(value, float) else str(value)


@dataclass(frozen=True)
class RunSpec:
    """One run: a setting, its run index r within the setting, and the seed derived from (root, r)."""

    setting: Setting
    run_index: int
    seed: int
    root_seed: int
    base: ScenarioConfig

    @property
    def key(self) -> str:
        """Unique within a sweep: the resume logic skips runs whose key is in the results."""
        return f"{self.setting.key}#{self.run_index}"

    def config(self) -> ScenarioConfig:
        """The run's full scenario config (validated)."""
        return self.base.with_overrides(**self.setting.overrides(self.seed))
