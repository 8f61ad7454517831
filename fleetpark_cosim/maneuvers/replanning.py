"""Online re-plan for deadlock resolution: the library's optimizer from a vehicle's current pose.

The problem is the library's (same model, bounds, free space and checks) in the maneuver frame of
the target spot, with other vehicles' bodies as extra OBCA obstacles: into the spot (`replan`), or
for a leaving vehicle out of it to its exit's end on the lane (`replan_exit`, the end of exits.py).
The vehicle is assumed to stand (v = 0) at its start pose, as it does in a deadlock. The work is
bounded by counts, not by wall time (the search's expansions, IPOPT's iterations, the refinement
re-solves), so a re-plan gives the same answer under any load; on another processor its poses
differ in their last bits (docs/results.md, "Reproducibility"). `maneuvers.replan_max_hessian_perturbation`
caps IPOPT's inertia-correction regularization: an iteration that needs more goes to the restoration
phase; `maneuvers.replan_max_multiplier` and `maneuvers.replan_max_resto_iter` end a solve that
diverges or stays in the restoration phase (both fail fast).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from ..config import ScenarioConfig
from ..geometry import Pose2D, wrap_angle
from ..layout import LaneId, Lot, ParkPose, Spot
from .cases import FrameGeometry, ManeuverError, row_sign_of_spot_y
from .exits import exit_end_pose_on
from .problem import SolverOptions
from .placement import points_to_maneuver_frame, pose_to_maneuver_frame, to_world
from .scene import optimization_scene
from .solve import SearchFailed, solve_from
from .warmstart import SearchSettings

# a coarser, greedier search than the library's: a re-plan must answer within about a second
REPLAN_SEARCH = SearchSettings(step_m=1.0, check_spacing_m=0.34, heuristic_weight=3.0)
# the library's builds needed up to 0.047 m more than d_min at the samples to keep the fine clearance
# >= 0; a re-plan starts tightened, so that it seldom needs the refinement re-solves
INITIAL_TIGHTENING_M = 0.04
INITIAL_BOUNDARY_M = 0.01   # the same for the back line (the samples before the goal)
# the library's sampling times are 0.28-0.33 s; a re-plan's motion between samples is kept as fine, so
# that the same tightening covers it (a coarser grid cuts corners by tens of centimetres)
REPLAN_H_MAX_S = 0.35


@dataclass(frozen=True)
class ReplanResult:
    """ok: a checked maneuver was found; poses (N, 3) world rear-axle x, y, heading; t_s (N,) from 0."""

    ok: bool
    poses: np.ndarray | None
    t_s: np.ndarray | None
    reason: str
    wall_time_s: float = 0.0


def _convex_ccw(poly: np.ndarray, i: int) -> np.ndarray:
    p = np.asarray(poly, dtype=float)
    if p.ndim != 2 or p.shape[1] != 2 or len(p) < 3 or not np.isfinite(p).all():
        raise ManeuverError(f"replan obstacle {i}: expected a (k >= 3, 2) array of finite points, got "
                            f"shape {p.shape}")
    e = np.roll(p, -1, axis=0) - p
    cross = e[:, 0] * np.roll(e[:, 1], -1) - e[:, 1] * np.roll(e[:, 0], -1)
    if (cross < -1e-12).all():
        p, cross = p[::-1].copy(), -cross
    if not (cross >= -1e-12).all() or cross.sum() <= 0:
        raise ManeuverError(f"replan obstacle {i}: the polygon is not convex")
    return p


def reachable_obstacles(geo: FrameGeometry, row_sign: int, polys: list[np.ndarray]) -> list[np.ndarray]:
    """The obstacles (maneuver frame) the body can come near: those reaching into the free space's box.

    The body's corners are held inside the corridor, the other row's edge and the back line
    (`optimization_scene`), so a polygon wholly outside that box, by more than d_min, is never
    within d_min of the body and its constraints are redundant; leaving it out keeps the problem
    small when many vehicles stand in the lot.
    """
    d = geo.safety_distance + 1e-3
    lo_y, hi_y = (-geo.lane_width, geo.lane_width + geo.spot_depth)
    if row_sign < 0:
        lo_y, hi_y = -hi_y, -lo_y
    L = geo.corridor_half_length
    return [p for p in polys
            if p[:, 0].min() <= L + d and p[:, 0].max() >= -L - d
            and p[:, 1].min() <= hi_y + d and p[:, 1].max() >= lo_y - d]


def replan(cfg: ScenarioConfig, lot: Lot, start: Pose2D, spot: Spot, pose: ParkPose,
           obstacles: list[np.ndarray], max_iter: int) -> ReplanResult:
    """A new maneuver from world pose `start` into `spot` ending in `pose`, avoiding `obstacles`.

    obstacles: convex world polygons (k, 2). Returns ok=False with a reason when no checked maneuver
    is found within max_iter IPOPT iterations (and the search's expansion limit); raises
    ManeuverError only for malformed input.
    """
    geo = FrameGeometry.from_config(cfg)
    return _replan_to(cfg, lot, geo, start, spot, geo.end_pose(row_sign_of_spot_y(spot.Y), pose), obstacles,
                      max_iter)


def replan_exit(cfg: ScenarioConfig, lot: Lot, start: Pose2D, spot: Spot, lane: LaneId,
                obstacles: list[np.ndarray], max_iter: int) -> ReplanResult:
    """A new exit from world pose `start` (a leaving vehicle on its way out of `spot`) to where the
    library's exits onto `lane` end (on its centre line, departures.exit_offset_m past the spot centre,
    at the lane's heading), avoiding `obstacles`; otherwise as `replan`."""
    geo = FrameGeometry.from_config(cfg)
    return _replan_to(cfg, lot, geo, start, spot, exit_end_pose_on(geo, lane, cfg.departures.exit_offset_m),
                      obstacles, max_iter)


def _replan_to(cfg: ScenarioConfig, lot: Lot, geo: FrameGeometry, start: Pose2D, spot: Spot, goal: Pose2D,
               obstacles: list[np.ndarray], max_iter: int) -> ReplanResult:
    """A checked maneuver from world pose `start` to `goal` (the maneuver frame of `spot`)."""
    t0 = time.perf_counter()
    if max_iter < 1:
        raise ManeuverError(f"replan max_iter: must be at least 1, got {max_iter}")
    polys_world = [_convex_ccw(p, i) for i, p in enumerate(obstacles)]
    row_sign = row_sign_of_spot_y(spot.Y)
    local_start = pose_to_maneuver_frame(lot, spot, start)
    local_start = Pose2D(local_start.x, local_start.y, float(wrap_angle(local_start.heading)))
    polys = reachable_obstacles(geo, row_sign, [points_to_maneuver_frame(lot, spot, p) for p in polys_world])
    scene = optimization_scene(geo, row_sign).with_polygons(polys)

    def fail(reason: str) -> ReplanResult:
        return ReplanResult(False, None, None, reason, time.perf_counter() - t0)

    try:
        sol = solve_from(cfg, geo, local_start, goal, row_sign, scene, polys, search=REPLAN_SEARCH,
                         options=SolverOptions(h_max_s=REPLAN_H_MAX_S, max_iter=max_iter,
                                               max_hessian_perturbation=cfg.maneuvers.replan_max_hessian_perturbation,
                                               max_resto_iter=cfg.maneuvers.replan_max_resto_iter),
                         initial_tightening_m=INITIAL_TIGHTENING_M, initial_boundary_m=INITIAL_BOUNDARY_M,
                         # a diverging solve fails at once; the next resolution (central) takes over
                         max_multiplier=cfg.maneuvers.replan_max_multiplier,
                         # one sample count for every re-plan, so the compiled problem is reused
                         samples=(cfg.maneuvers.max_samples, cfg.maneuvers.max_samples))
    except SearchFailed as exc:
        return fail(f"warm-start search: {exc}")
    if not sol.ocp.success:
        return fail(f"optimizer: {sol.ocp.status}")
    if not sol.checks.passed:
        return fail("checks failed: " + "; ".join(sol.checks.failures))
    s = sol.ocp.states
    wx, wy, wh = to_world(lot, spot, s[:, 0], s[:, 1], s[:, 2])
    t = sol.ocp.h * np.arange(len(s))
    return ReplanResult(True, np.stack([wx, wy, wh], axis=1), t, "ok", time.perf_counter() - t0)
