"""The [rules] and [deadlock] sections: how the controller reads the paper's yield rules, and how it
resolves deadlocks (docs/model.md)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from .errors import ConfigError

RESOLUTION_STEPS = ("alternative", "replan", "proceed", "central")  # deadlock.resolve's steps


@dataclass(frozen=True)
class RulesConfig:
    """How the yield rules read the paper where its equations and Algorithm 2 differ (docs/model.md)."""

    # Algorithm 2 reserves the remaining maneuver B_M only of maneuvering vehicles whose own checks
    # hold ("clear"); eqs. (5b, 6b) read as every maneuvering vehicle's B_M ("all").
    reserve_maneuvers: Literal["clear", "all"] = "clear"
    # The point of a queuing vehicle that follows its lane centre line: the body centre (the body is
    # symmetric about the path, so a turn sweeps it evenly), or the rear axle (a car's kinematics:
    # the front swings outward in turns).
    queue_reference: Literal["body_center", "rear_axle"] = "body_center"

    def check(self) -> None:
        """Nothing beyond the choices themselves, which reading the table checks (build.py)."""


@dataclass(frozen=True)
class DeadlockConfig:
    """How deadlocks are resolved, and when a run that stays stuck ends."""

    # tried in this order, each over the vehicles in priority order: "proceed" for queuing vehicles,
    # "alternative" and "replan" for maneuvering ones, "central" (last resort) for the whole lot
    # (docs/model.md, "Deadlocks"); ("alternative",) is the authors' resolution
    resolve: tuple[str, ...] = ("proceed", "alternative", "replan", "central")
    stall_steps: int = 50                # no vehicle moved for this many steps after resolution: end the run
    # A vehicle given a new maneuver by a resolution goes first from then on: the others yield to
    # its remaining maneuver (eqs. 5b, 6b), so that the new maneuver is deadlock-free.
    priority_to_resolved: bool = True

    def check(self) -> None:
        """Known resolution steps, and a stall of at least one step."""
        for i, step in enumerate(self.resolve):
            if step not in RESOLUTION_STEPS:
                raise ConfigError(f"deadlock.resolve[{i}]: {step!r} is not 'alternative', 'replan', 'proceed' "
                                  "or 'central'")
        if self.stall_steps < 1:
            raise ConfigError(f"deadlock.stall_steps: must be at least 1, got {self.stall_steps}")
