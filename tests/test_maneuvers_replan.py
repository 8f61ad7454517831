"""Online re-plan: from a vehicle's pose mid-maneuver, around another vehicle, or an explicit failure."""

import importlib
import os
import subprocess
import sys

import numpy as np
import pytest

from fleetpark_cosim.config import load_config
from fleetpark_cosim.geometry import Pose2D, body_corners, polygons_overlap
from fleetpark_cosim.layout import LaneId, ParkPose, build_lot
from fleetpark_cosim.maneuvers import ManeuverCase, ManeuverError, ManeuverLibrary, place_maneuver, replan
from fleetpark_cosim.maneuvers.problem import SolverOptions
from fleetpark_cosim.paths import DEFAULT_CONFIG


@pytest.fixture(scope="module")
def world():
    cfg = load_config(DEFAULT_CONFIG)
    return cfg, build_lot(cfg.lot), ManeuverLibrary.load(cfg)


def _other_car(cfg, lot, spot, lane, ahead_m):
    aisle = lot.aisle(spot.section)
    x, y, h = aisle.to_world(lot.spot_local_x(spot) + ahead_m, aisle.lane_offset(lane), 0.0)
    return body_corners(float(x), float(y), float(h), cfg.vehicle.shape)


def test_replan_from_mid_maneuver_around_a_vehicle(world):
    cfg, lot, lib = world
    spot = lot.spot_at("far", 6, 1)                      # far aisle: rotated frame
    m = lib.get(ManeuverCase(LaneId.LEFT, spot.row_side(LaneId.LEFT), ParkPose.REVERSE))
    P = place_maneuver(m, lot, spot)
    start = Pose2D(*P[20])
    other = _other_car(cfg, lot, spot, LaneId.RIGHT, 9.0)
    res = replan(cfg, lot, start, spot, ParkPose.FORWARD, [other], max_iter=cfg.maneuvers.replan_max_iter)
    assert res.ok, res.reason
    assert res.poses[0] == pytest.approx([start.x, start.y, start.heading], abs=1e-4)
    assert res.t_s[0] == 0.0 and np.all(np.diff(res.t_s) > 0)
    last = body_corners(res.poses[-1, 0], res.poses[-1, 1], res.poses[-1, 2], cfg.vehicle.shape)
    r = spot.rect
    assert (last[:, 0] >= r.x_min - 1e-4).all() and (last[:, 0] <= r.x_max + 1e-4).all()
    assert (last[:, 1] >= r.y_min - 1e-4).all() and (last[:, 1] <= r.y_max + 1e-4).all()
    for b in body_corners(res.poses[:, 0], res.poses[:, 1], res.poses[:, 2], cfg.vehicle.shape):
        assert not polygons_overlap(b, other)


def test_blocked_spot_is_reported_not_raised(world):
    cfg, lot, lib = world
    spot = lot.spot_at("near", 10, 0)
    m = lib.get(ManeuverCase(LaneId.LEFT, spot.row_side(LaneId.LEFT), ParkPose.FORWARD))
    start = Pose2D(*place_maneuver(m, lot, spot)[0])
    r = spot.rect
    blocker = np.array([[r.x_min + 0.5, r.y_min + 1], [r.x_max - 0.5, r.y_min + 1],
                        [r.x_max - 0.5, r.y_max - 1], [r.x_min + 0.5, r.y_max - 1]])
    res = replan(cfg, lot, start, spot, ParkPose.FORWARD, [blocker], max_iter=cfg.maneuvers.replan_max_iter)
    assert not res.ok and res.poses is None and res.reason


def test_start_touching_an_obstacle_is_reported(world):
    cfg, lot, lib = world
    spot = lot.spot_at("near", 10, 0)
    m = lib.get(ManeuverCase(LaneId.LEFT, spot.row_side(LaneId.LEFT), ParkPose.REVERSE))
    start = Pose2D(*place_maneuver(m, lot, spot)[0])
    on_top = body_corners(start.x + 1.0, start.y, start.heading, cfg.vehicle.shape)
    res = replan(cfg, lot, start, spot, ParkPose.REVERSE, [on_top], max_iter=cfg.maneuvers.replan_max_iter)
    assert not res.ok and "start pose" in res.reason


def test_malformed_obstacle_is_a_clear_error(world):
    cfg, lot, lib = world
    spot = lot.spots[3]
    with pytest.raises(ManeuverError, match="replan obstacle 0"):
        replan(cfg, lot, Pose2D(0, 0, 0), spot, ParkPose.FORWARD, [np.zeros((2, 2))], 1.0)


def test_obstacles_outside_the_free_space_are_left_out_and_change_nothing(world):
    """Bodies in the other aisle or beyond the corridor cannot meet the maneuvering body: they
    are dropped, and the re-plan is the same with or without them."""
    cfg, lot, lib = world
    spot = lot.spot_at("far", 6, 1)
    m = lib.get(ManeuverCase(LaneId.LEFT, spot.row_side(LaneId.LEFT), ParkPose.REVERSE))
    start = Pose2D(*place_maneuver(m, lot, spot)[20])
    near = _other_car(cfg, lot, spot, LaneId.RIGHT, 9.0)                 # in the corridor: kept
    beyond = _other_car(cfg, lot, spot, LaneId.RIGHT, 25.0)              # past the corridor's end
    other_aisle = near - np.array([0.0, 16.0])                           # in the near aisle
    from fleetpark_cosim.maneuvers.cases import FrameGeometry, row_sign_of_spot_y
    from fleetpark_cosim.maneuvers.placement import points_to_maneuver_frame
    from fleetpark_cosim.maneuvers.replanning import reachable_obstacles

    geo = FrameGeometry.from_config(cfg)
    local = [points_to_maneuver_frame(lot, spot, p) for p in (near, beyond, other_aisle)]
    kept = reachable_obstacles(geo, row_sign_of_spot_y(spot.Y), local)
    assert len(kept) == 1 and np.array_equal(kept[0], local[0])
    limit = cfg.maneuvers.replan_max_iter
    alone = replan(cfg, lot, start, spot, ParkPose.FORWARD, [near], max_iter=limit)
    crowded = replan(cfg, lot, start, spot, ParkPose.FORWARD, [near, beyond, other_aisle], max_iter=limit)
    assert alone.ok and crowded.ok
    np.testing.assert_array_equal(alone.poses, crowded.poses)


def test_the_iteration_budget_decides_not_the_clock(world):
    cfg, lot, lib = world
    spot = lot.spot_at("far", 6, 1)
    m = lib.get(ManeuverCase(LaneId.LEFT, spot.row_side(LaneId.LEFT), ParkPose.REVERSE))
    start = Pose2D(*place_maneuver(m, lot, spot)[20])
    other = _other_car(cfg, lot, spot, LaneId.RIGHT, 9.0)
    starved = replan(cfg, lot, start, spot, ParkPose.FORWARD, [other], max_iter=3)
    assert not starved.ok and "Maximum_Iterations_Exceeded" in starved.reason
    a = replan(cfg, lot, start, spot, ParkPose.FORWARD, [other], max_iter=cfg.maneuvers.replan_max_iter)
    b = replan(cfg, lot, start, spot, ParkPose.FORWARD, [other], max_iter=cfg.maneuvers.replan_max_iter)
    np.testing.assert_array_equal(a.poses, b.poses)


def test_replan_hands_its_hessian_regularization_and_restoration_caps_to_ipopt(world, monkeypatch):
    """maneuvers.replan_max_hessian_perturbation and replan_max_resto_iter reach IPOPT's options (the
    library keeps IPOPT's defaults)."""
    replan_module = importlib.import_module("fleetpark_cosim.maneuvers.replanning")

    cfg, lot, _ = world
    cfg = cfg.with_overrides(maneuvers={"replan_max_hessian_perturbation": 1e9, "replan_max_resto_iter": 17})
    seen = []

    def capture(*args, options, **kwargs):
        seen.append(options)
        raise replan_module.SearchFailed("stop here")

    monkeypatch.setattr(replan_module, "solve_from", capture)
    spot = lot.spot_at("far", 6, 1)
    res = replan(cfg, lot, Pose2D(0.0, 0.0, 0.0), spot, ParkPose.FORWARD, [], max_iter=50)
    assert not res.ok and "stop here" in res.reason
    assert seen[0].max_hessian_perturbation == 1e9 and seen[0].max_iter == 50
    assert seen[0].ipopt()["ipopt.max_hessian_perturbation"] == 1e9
    assert seen[0].ipopt()["ipopt.max_resto_iter"] == 17
    assert SolverOptions().ipopt()["ipopt.max_hessian_perturbation"] == 1e20
    assert SolverOptions().ipopt()["ipopt.max_resto_iter"] == 3000000


# A deadlocked vehicle of FS(17), 2L, 1/lambda = 4 s, seed 1802160804, and the grid boxes of the 21
# others (x0, y0, x1, y1): a re-plan whose IPOPT iterates depend on OpenBLAS's thread count.
_HARD_START = (-16.5, 1.5, 0.0)
_HARD_SPOT = 7
_HARD_BOXES = [(0, 13, 6, 16), (-3, 0, 3, 3), (5, -3, 10, 0), (-6, -3, 0, 0), (-6, 15, 0, 19), (8, 0, 13, 3),
               (11, 13, 16, 16), (15, -3, 21, 0), (-16, -3, -11, 0), (18, 0, 24, 3), (18, 16, 24, 19),
               (26, -3, 31, 0), (27, 13, 33, 16), (-27, -3, -21, 0), (-28, 0, -23, 3), (29, 0, 34, 3),
               (29, 16, 35, 19), (36, -2, 41, 4), (36, 6, 38, 12), (38, 9, 42, 15), (-37, -3, -31, 0)]
_HARD_REPLAN = f"""
import hashlib, importlib
import numpy as np
from fleetpark_cosim.config import load_config
from fleetpark_cosim.geometry import Pose2D, Rect
from fleetpark_cosim.layout import ParkPose, build_lot
from fleetpark_cosim.maneuvers import replan
from fleetpark_cosim.paths import DEFAULT_CONFIG
solve = importlib.import_module("fleetpark_cosim.maneuvers.solve")
states = []
inner = solve.solve_maneuver
def keep(*a, **k):  # the optimizer's last iterate, which the re-plan's failure does not return
    r = inner(*a, **k)
    states.append(r.states)
    return r
solve.solve_maneuver = keep
cfg = load_config(DEFAULT_CONFIG)
lot = build_lot(cfg.lot)
spot = next(s for s in lot.spots if s.spot_id == {_HARD_SPOT})
boxes = [Rect(x0, x1, y0, y1).corners() for x0, y0, x1, y1 in {_HARD_BOXES!r}]
replan(cfg, lot, Pose2D(*{_HARD_START!r}), spot, ParkPose.REVERSE, boxes, max_iter=40)
print(hashlib.sha1(np.ascontiguousarray(states[0]).tobytes()).hexdigest())
"""


@pytest.mark.slow
def test_a_replan_is_the_same_whatever_openblas_thread_count_the_environment_sets():
    digests = []
    for threads in ("1", "4"):
        env = {**os.environ, "OPENBLAS_NUM_THREADS": threads}
        run = subprocess.run([sys.executable, "-c", _HARD_REPLAN], env=env, capture_output=True, text=True,
                             timeout=300)
        assert run.returncode == 0, run.stderr
        digests.append(run.stdout.strip().splitlines()[-1])
    assert digests[0] == digests[1]


def test_a_solve_whose_multipliers_pass_the_limit_ends_as_diverging(world):
    """maneuvers.replan_max_multiplier: the same re-plan succeeds under the default limit (its
    multipliers stay far below 1e9) and stops as diverging at its first iterate above a limit of 1."""
    cfg, lot, lib = world
    spot = lot.spot_at("far", 6, 1)
    m = lib.get(ManeuverCase(LaneId.LEFT, spot.row_side(LaneId.LEFT), ParkPose.REVERSE))
    start = Pose2D(*place_maneuver(m, lot, spot)[20])
    other = _other_car(cfg, lot, spot, LaneId.RIGHT, 9.0)
    assert cfg.maneuvers.replan_max_multiplier == 1e9
    ok = replan(cfg, lot, start, spot, ParkPose.FORWARD, [other], max_iter=cfg.maneuvers.replan_max_iter)
    assert ok.ok, ok.reason
    tight = cfg.with_overrides(maneuvers={"replan_max_multiplier": 1.0})
    stopped = replan(tight, lot, start, spot, ParkPose.FORWARD, [other], max_iter=cfg.maneuvers.replan_max_iter)
    assert not stopped.ok and stopped.reason == "optimizer: Diverging"
    np.testing.assert_array_equal(ok.poses, replan(cfg, lot, start, spot, ParkPose.FORWARD, [other],
                                                   max_iter=cfg.maneuvers.replan_max_iter).poses)
