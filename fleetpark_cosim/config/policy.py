"""The [policy] section: how spots are chosen (docs/allocation.md) and which lanes are open."""

from __future__ import annotations

from dataclasses import dataclass

from .errors import ConfigError

POLICIES = ("rs", "is", "fs", "sumo")  # the paper's three, and SUMO's own parking (the baseline)


@dataclass(frozen=True)
class PolicyConfig:
    """How spots are chosen, and which lanes are open."""

    name: str = "is"                     # rs | is | fs | sumo (SUMO's own parking, the baseline), or
                                         # "module:attribute" of a user policy
    dp: int = 4                          # search interval Delta p (IS, FS)
    lanes: int = 1                       # lanes open: 1 (1L) or 2 (2L)
    one_lane: str = "left"               # the lane open under 1L, by its name in lot.lane_names

    def check(self) -> None:
        """A known policy (a user policy is imported when the run is set up) and 1 or 2 lanes; the
        search interval and the open lane against the lot: cross.py."""
        if self.name not in POLICIES and ":" not in self.name:
            raise ConfigError(f"policy.name: {self.name!r} is not rs, is, fs, sumo or 'module:attribute'")
        if self.lanes not in (1, 2):
            raise ConfigError(f"policy.lanes: must be 1 or 2, got {self.lanes}")
