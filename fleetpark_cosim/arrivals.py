"""A run's random draws, all from its one seed (SPEC "Runs, arrivals and metrics").

The seed is split with numpy's SeedSequence into one independent stream per purpose, so a
change in how one stream is used never shifts another (and, in sweeps, run r of every
setting sees the same lot occupancy, arrival draws, lane and pose draws: common random
numbers for paired comparisons).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from . import seed_streams
from .config import ScenarioConfig
from .layout import LaneId, ParkPose

STREAMS = seed_streams.PAPER_STREAMS


def run_streams(seed: int) -> dict[str, np.random.Generator]:
    """One generator per purpose, derived from the run's seed."""
    return seed_streams.paper_streams(seed)


@dataclass(frozen=True)
class Arrival:
    """One vehicle's demand: when it reaches the system, its lane and its final maneuver."""

    vehicle_id: str
    index: int       # arrival order, 0-based: the vehicle's priority (lower arrives earlier)
    t_s: float       # arrival at the system, on the simulation step grid
    lane: LaneId
    pose: ParkPose


def make_arrivals(cfg: ScenarioConfig, streams: dict[str, np.random.Generator]) -> list[Arrival]:
    """Poisson arrivals with exponential headways of mean cfg.arrivals.mean_headway_s.

    The first vehicle arrives one headway after t = 0. Times are rounded up to the step grid,
    the instant SUMO can insert the vehicle. Under 1L every vehicle takes the open lane; the
    lane draws are made in both cases so that 1L and 2L runs of one seed share the other draws.
    """
    arr = cfg.arrivals
    n = arr.vehicles
    unit_gaps = streams["arrivals"].exponential(1.0, size=n)
    times = np.cumsum(unit_gaps * arr.mean_headway_s)
    return arrivals_at(cfg, times, streams)


def arrivals_at(cfg: ScenarioConfig, times: Sequence[float], streams: dict[str, np.random.Generator]) -> list[Arrival]:
    """Vehicles arriving at `times` (s, ascending), rounded up to the step grid (never before the
    first step, nor before the previous vehicle), with their lanes and poses from the run's streams."""
    arr = cfg.arrivals
    dt = cfg.timing.dt_s
    n = len(times)
    lane_draws = streams["lanes"].random(n)
    pose_draws = streams["poses"].random(n)
    out = []
    last_step = 0
    for i in range(n):
        step = max(math.ceil(times[i] / dt - 1e-9), last_step, 1)
        last_step = step
        if cfg.policy.lanes == 1:
            lane = LaneId.LEFT if cfg.policy.one_lane == cfg.lot.lane_names[0] else LaneId.RIGHT
        else:
            lane = LaneId.LEFT if lane_draws[i] < arr.left_lane_probability else LaneId.RIGHT
        pose = ParkPose.FORWARD if pose_draws[i] < arr.forward_probability else ParkPose.REVERSE
        out.append(Arrival(f"v{i:03d}", i, round(step * dt, 9), lane, pose))
    return out
