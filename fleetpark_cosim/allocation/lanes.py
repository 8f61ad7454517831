"""Lane opening (paper Sec. IV-A: 1L or 2L) and a lane's preferred row Y_0."""

from __future__ import annotations

import numpy as np

from ..config import PolicyConfig
from ..layout import ROW_Y, LaneId
from .errors import AllocationError


def choose_lane(cfg: PolicyConfig, left_probability: float, rng: np.random.Generator,
                lane_names: tuple[str, ...] = ("left", "right")) -> LaneId:
    """The driving lane of an arriving vehicle.

    1L (cfg.lanes == 1): always cfg.one_lane (a name of `lane_names`: the left lane's, the right
    lane's), and no random draw. 2L: the left lane with probability `left_probability` (SPEC: 0.5),
    else the right lane; one draw of `rng`.
    """
    if cfg.lanes == 1:
        if cfg.one_lane not in lane_names:
            raise AllocationError(f"policy.one_lane: {cfg.one_lane!r} is not one of {', '.join(lane_names)}")
        return LaneId.LEFT if cfg.one_lane == lane_names[0] else LaneId.RIGHT
    if cfg.lanes != 2:
        raise AllocationError(f"policy.lanes: must be 1 or 2, got {cfg.lanes!r}")
    if not 0.0 <= left_probability <= 1.0:
        raise AllocationError(f"arrivals.left_lane_probability: must be in [0, 1], got {left_probability!r}")
    return LaneId.LEFT if rng.random() < left_probability else LaneId.RIGHT


def preferred_row(lane: LaneId) -> int:
    """Y_0 of a vehicle on `lane`: the row next to it (left -> 0, right -> 1)."""
    return ROW_Y[lane]
