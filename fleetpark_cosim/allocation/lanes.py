"""Lane opening (paper Sec. IV-A: 1L or 2L) and a lane's preferred row Y_0."""

from __future__ import annotations

import numpy as np

from ..config import PolicyConfig
from ..layout import LaneId
from .errors import AllocationError


def choose_lane(cfg: PolicyConfig, inner_probability: float, rng: np.random.Generator) -> LaneId:
    """The driving lane of an arriving vehicle.

    1L (cfg.lanes == 1): always cfg.one_lane, and no random draw. 2L: the inner lane with
    probability `inner_probability` (SPEC: 0.5), else the outer lane; one draw of `rng`.
    """
    if cfg.lanes == 1:
        try:
            return LaneId(cfg.one_lane)
        except ValueError:
            raise AllocationError(f"policy.one_lane: {cfg.one_lane!r} is not 'inner' or 'outer'") from None
    if cfg.lanes != 2:
        raise AllocationError(f"policy.lanes: must be 1 or 2, got {cfg.lanes!r}")
    if not 0.0 <= inner_probability <= 1.0:
        raise AllocationError(f"arrivals.inner_lane_probability: must be in [0, 1], got {inner_probability!r}")
    return LaneId.INNER if rng.random() < inner_probability else LaneId.OUTER


def preferred_row(lane: LaneId) -> int:
    """Y_0 of a vehicle on `lane`: the row next to it (inner -> 0, outer -> 1)."""
    return 0 if lane is LaneId.INNER else 1
