"""One maneuver from scratch: warm-start search, then the optimal-control problem, then the checks."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from ..config import ScenarioConfig
from ..geometry import Pose2D
from .cases import FrameGeometry, ManeuverError
from .checks import CheckReport, run_checks
from .problem import Limits, OcpResult, SolverOptions, solve_maneuver
from .scene import Scene
from .warmstart import SearchFailed, SearchSettings, WarmStart, hybrid_astar, time_path


MAX_REFINEMENTS = 3          # re-solves with tightened margins after a failed fine clearance check
REFINEMENT_BUFFER_M = 0.01   # added on top of the measured inter-sample shortfall (m)


@dataclass(frozen=True)
class Solution:
    """A solved and checked maneuver in the maneuver frame."""

    ocp: OcpResult
    warm: WarmStart
    checks: CheckReport
    warm_start_time_s: float
    tightening_m: float          # margin added to d_min at the samples to keep the fine clearance >= 0
    boundary_m: float            # distance of the samples before the goal from the back line


def search_bounds(geo: FrameGeometry) -> tuple[float, float, float, float]:
    """The heuristic grid of the warm-start search: the corridor and both rows (m)."""
    y = geo.lane_width + geo.spot_depth
    return (-geo.corridor_half_length, geo.corridor_half_length, -y, y)


def solve_from(cfg: ScenarioConfig, geo: FrameGeometry, start: Pose2D, goal: Pose2D, row_sign: int,
               scene: Scene, extra_polygons: list[np.ndarray] | None = None,
               search: SearchSettings = SearchSettings(), options: SolverOptions = SolverOptions(),
               samples: tuple[int, int] | None = None, initial_tightening_m: float = 0.0,
               initial_boundary_m: float = 0.0, max_multiplier: float = float("inf")) -> Solution:
    """Search, optimize and check; raises SearchFailed when no warm start exists.

    samples: (min, max) stored samples instead of the config's; initial_tightening_m: margin (m) added
    to d_min at the samples from the first solve on; initial_boundary_m: distance (m) the samples
    before the goal keep from the back line; max_multiplier: a solve whose constraint multipliers
    pass it ends as diverging (`solve_maneuver`).
    """
    lim = Limits.from_vehicle(cfg.vehicle)
    man = cfg.maneuvers
    if not 2 <= man.min_samples <= man.max_samples:
        raise ManeuverError(f"maneuvers.min_samples/max_samples: need 2 <= {man.min_samples} <= "
                            f"{man.max_samples}")
    if not (man.time_weight >= 0 and man.effort_weight >= 0 and man.time_weight + man.effort_weight > 0):
        raise ManeuverError(f"maneuvers.time_weight/effort_weight: need both >= 0 and one > 0, got "
                            f"{man.time_weight} and {man.effort_weight}")
    if not man.warm_start_sample_s > 0:
        raise ManeuverError(f"maneuvers.warm_start_sample_s: must be positive, got {man.warm_start_sample_s}")
    t0 = time.perf_counter()
    path = hybrid_astar(start, goal, scene, geo.shape, lim.wheelbase, lim.max_steer, search_bounds(geo),
                        search)
    n_min, n_max = samples if samples is not None else (man.min_samples, man.max_samples)
    warm = time_path(path, lim.max_speed, -lim.min_speed, lim.max_accel, n_min, n_max, man.warm_start_sample_s)
    t_ws = time.perf_counter() - t0
    # the goal heading in the same 2-pi branch as the warm start's end
    goal_u = Pose2D(goal.x, goal.y, float(warm.states[-1, 2]))
    start_u = Pose2D(start.x, start.y, float(warm.states[0, 2]))
    init = (warm.states, warm.controls, warm.h)
    tightening = initial_tightening_m
    boundary = initial_boundary_m
    for _ in range(MAX_REFINEMENTS + 1):
        ocp = solve_maneuver(start_u, goal_u, scene.tightened(tightening, boundary), geo.shape, lim, *init,
                             man.time_weight, man.effort_weight, options, max_multiplier)
        checks = run_checks(ocp.states, ocp.controls, ocp.h, start_u, goal_u, row_sign, geo, lim,
                            ocp.success, extra_polygons)
        shortfall = -checks.min_clearance_m
        over_line = -checks.boundary_margin_m
        if not ocp.success or checks.passed or (shortfall <= 0 and over_line <= 0):
            break
        # the body cut a corner between samples: keep that much more distance at the samples
        if shortfall > 0:
            tightening += shortfall + REFINEMENT_BUFFER_M
        if over_line > 0:
            boundary += over_line + REFINEMENT_BUFFER_M
        init = (ocp.states, ocp.controls, ocp.h)
    return Solution(ocp, warm, checks, t_ws, tightening, boundary)


__all__ = ["SearchFailed", "Solution", "search_bounds", "solve_from"]
