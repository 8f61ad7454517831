"""Checks every stored or re-planned maneuver must pass (they fail the build).

IPOPT success; dynamics residual; start and end pose errors; all bounds; and clearance >= 0
against the true geometry (every other spot of both rows, the parked neighbours at their real
positions, the back lines of both rows) on a re-simulation with `substeps` RK4 sub-steps per
sample, because the optimizer's constraints hold only at the samples.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..geometry import Pose2D, body_corners, wrap_angle
from .cases import FrameGeometry
from .collision import half_plane_margin, signed_distance
from .scene import truth_half_planes, truth_obstacles

if TYPE_CHECKING:
    from .problem import Limits


@dataclass(frozen=True)
class CheckTolerances:
    """Pass thresholds (SI units)."""

    dynamics_residual: float = 1e-6
    pose_error: float = 1e-4             # m and rad
    bounds: float = 1e-6                 # on steer (rad), accel (m/s^2), speed (m/s), steer rate (rad/s)
    clearance_m: float = 0.0
    substeps: int = 10                   # re-simulation sub-steps per sample (at least 10)


@dataclass(frozen=True)
class CheckReport:
    """Measured values and the list of failed checks (empty: passed)."""

    solver_success: bool
    dynamics_residual: float
    start_error: float
    end_error: float
    bound_violation: float
    min_clearance_m: float
    closest_obstacle: str
    boundary_margin_m: float
    discretisation_gap_m: float
    substeps: int
    failures: tuple[str, ...]

    @property
    def passed(self) -> bool:
        return not self.failures

    def to_dict(self) -> dict:
        d = asdict(self)
        d["failures"] = list(self.failures)
        return d

    @classmethod
    def from_dict(cls, d: dict) -> "CheckReport":
        return cls(**{**d, "failures": tuple(d["failures"])})


def pose_error(state: np.ndarray, pose: Pose2D) -> float:
    """Largest of the position error (m) and the heading error (rad, modulo 2 pi)."""
    return max(float(np.hypot(state[0] - pose.x, state[1] - pose.y)),
               abs(float(wrap_angle(state[2] - pose.heading))))


def bound_violation(states: np.ndarray, controls: np.ndarray, h: float, lim: Limits) -> float:
    """Largest amount (SI units) by which any bound is exceeded (0 if all hold)."""
    v = states[:, 3]
    parts = [np.abs(controls[:, 0]) - lim.max_steer, np.abs(controls[:, 1]) - lim.max_accel,
             lim.min_speed - v, v - lim.max_speed]
    if len(controls) > 1:
        parts.append(np.abs(np.diff(controls[:, 0])) / h - lim.max_steer_rate)
    return float(max(0.0, max(float(p.max()) for p in parts)))


def clearance(fine_states: np.ndarray, geo: FrameGeometry, polygons: list[np.ndarray],
              names: list[str]) -> tuple[float, str, float]:
    """Minimum signed distance (m) to the polygons, the closest one's name, and the back-line margin (m)."""
    bodies = body_corners(fine_states[:, 0], fine_states[:, 1], fine_states[:, 2], geo.shape)
    lo, hi = bodies.min(axis=1), bodies.max(axis=1)                   # (P, 2) bounding boxes
    # box-to-box distance is a lower bound of the true distance: visit the nearest polygons first
    # and skip those that cannot be closer than the best found
    bounds = []
    for poly in polygons:
        gap = np.maximum(np.maximum(poly.min(axis=0) - hi, lo - poly.max(axis=0)), 0.0)
        bounds.append(float(np.hypot(gap[:, 0], gap[:, 1]).min()))
    best, best_name = np.inf, ""
    for i in np.argsort(bounds):
        if bounds[i] >= best:
            break
        d = float(signed_distance(bodies, polygons[i]).min())
        if d < best:
            best, best_name = d, names[i]
    margin = min(float(half_plane_margin(bodies, hp).min()) for hp in truth_half_planes(geo))
    return best, best_name, margin


def run_checks(states: np.ndarray, controls: np.ndarray, h: float, start: Pose2D, goal: Pose2D,
               row_sign: int, geo: FrameGeometry, lim: Limits, solver_success: bool,
               extra_polygons: list[np.ndarray] | None = None,
               tol: CheckTolerances = CheckTolerances()) -> CheckReport:
    """All checks on one maneuver (maneuver frame). extra_polygons: other vehicles' bodies (re-plan)."""
    from .model import dynamics_residual, resimulate  # CasADi: only when a maneuver is checked

    res = dynamics_residual(states, controls, h, lim.wheelbase)
    e0, e1 = pose_error(states[0], start), pose_error(states[-1], goal)
    bv = bound_violation(states, controls, h, lim)
    substeps = max(10, tol.substeps)
    fine, gap = resimulate(states, controls, h, lim.wheelbase, substeps)
    polys, names = truth_obstacles(geo, row_sign)
    extra = list(extra_polygons or [])
    polys = polys + extra
    names = names + [f"obstacle[{i}]" for i in range(len(extra))]
    clr, closest, margin = clearance(fine, geo, polys, names)
    failures = []
    if not solver_success:
        failures.append("solver")
    if not res <= tol.dynamics_residual:
        failures.append(f"dynamics residual {res:.1e}")
    if not e0 <= tol.pose_error:
        failures.append(f"start error {e0:.1e}")
    if not e1 <= tol.pose_error:
        failures.append(f"end error {e1:.1e}")
    if not bv <= tol.bounds:
        failures.append(f"bounds exceeded by {bv:.1e}")
    if not clr >= tol.clearance_m:
        failures.append(f"clearance {clr:.3f} m to {closest}")
    if not margin >= -1e-9:
        failures.append(f"beyond a back line by {-margin:.3f} m")
    return CheckReport(bool(solver_success), res, e0, e1, bv, clr, closest, margin, gap, substeps,
                       tuple(failures))
