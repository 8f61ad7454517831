"""The clearance computation and the check that catches corner cutting between samples."""

import math

import numpy as np
import pytest

from fleetpark_cosim.config import load_config
from fleetpark_cosim.geometry import Pose2D, body_corners
from fleetpark_cosim.maneuvers import FrameGeometry
from fleetpark_cosim.maneuvers.checks import run_checks
from fleetpark_cosim.maneuvers.collision import axis_separation, signed_distance
from fleetpark_cosim.maneuvers.model import midpoint_step, resimulate
from fleetpark_cosim.maneuvers.problem import Limits
from fleetpark_cosim.maneuvers.scene import truth_obstacles
from fleetpark_cosim.paths import DEFAULT_CONFIG

SQUARE = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])


def _body(x, y, h):
    from fleetpark_cosim.geometry import VehicleShape
    return body_corners(np.array([x]), np.array([y]), np.array([h]), VehicleShape(3.7, 1.0, 1.0))


def test_signed_distance_is_euclidean_at_a_corner():
    # body corner (front-left) at (3.7, 1.0); square with its corner at (4.7, 2.0): distance sqrt(2)
    d = signed_distance(_body(0.0, 0.0, 0.0), SQUARE + [4.7, 2.0])
    assert d[0] == pytest.approx(math.sqrt(2.0))
    # the separating-axis gap alone is only a lower bound there
    assert axis_separation(_body(0.0, 0.0, 0.0), SQUARE + [4.7, 2.0])[0] == pytest.approx(1.0)


def test_signed_distance_negative_is_penetration_depth():
    d = signed_distance(_body(0.0, 0.0, 0.0), SQUARE + [3.4, -0.5])   # 0.3 m into the front
    assert d[0] == pytest.approx(-0.3)


@pytest.fixture(scope="module")
def setting():
    cfg = load_config(DEFAULT_CONFIG)
    return cfg, FrameGeometry.from_config(cfg), Limits.from_vehicle(cfg.vehicle)


def test_corner_cut_between_samples_fails_the_check(setting):
    """A quarter turn at full steer in one interval: both samples clear, the front corner sweeps
    through the neighbouring spot in between."""
    cfg, geo, lim = setting
    radius = lim.wheelbase / math.tan(lim.max_steer)
    v = 2.0
    h = radius * (math.pi / 2) / v
    s0 = np.array([-radius, 4.0 - radius, 0.0, v])
    u = np.array([[lim.max_steer, 0.0]])
    fine, _ = resimulate(np.vstack([s0, s0]), u, h, lim.wheelbase, 400)
    s1 = fine[400]
    assert s1[:3] == pytest.approx([0.0, 4.0, math.pi / 2], abs=1e-6)   # parked, forward
    states = np.vstack([s0, s1])
    polys, _ = truth_obstacles(geo, 1)
    bodies = body_corners(states[:, 0], states[:, 1], states[:, 2], geo.shape)
    assert min(signed_distance(bodies, p).min() for p in polys) > 0.4, "the samples are clear"
    report = run_checks(states, u, h, Pose2D(*s0[:3]), Pose2D(*s1[:3]), 1, geo, lim, True)
    assert report.min_clearance_m < -0.3
    assert report.closest_obstacle in ("spot[target_row,+1]", "parked_car[+1]")
    assert any(f.startswith("clearance") for f in report.failures)


def test_a_clear_straight_drive_passes_the_clearance_check(setting):
    cfg, geo, lim = setting
    s0 = np.array([-5.0, 1.5, 0.0, 1.0])
    u = np.array([[0.0, 0.0]] * 5)
    states = [s0]
    for k in range(5):
        states.append(midpoint_step(states[-1], u[k], 0.5, lim.wheelbase))
    states = np.array(states)
    report = run_checks(states, u, 0.5, Pose2D(*s0[:3]), Pose2D(*states[-1, :3]), 1, geo, lim, True)
    assert report.min_clearance_m == pytest.approx(0.5)       # body side at y = 2.5, spots at y = 3
    assert report.passed


def test_fast_search_checker_agrees_with_the_exact_test(setting):
    from fleetpark_cosim.maneuvers.scene import optimization_scene
    from fleetpark_cosim.maneuvers.warmstart import CollisionChecker, collision_free
    cfg, geo, lim = setting
    pentagon = np.array([[0.0, 0.0], [1.0, -0.2], [1.5, 1.0], [0.5, 1.6], [-0.3, 0.8]])
    scene = optimization_scene(geo, -1).with_polygons([pentagon])
    rng = np.random.default_rng(7)
    poses = np.column_stack([rng.uniform(-10, 10, 5000), rng.uniform(-8, 8, 5000), rng.uniform(-4, 4, 5000)])
    fast = CollisionChecker(scene, geo.shape, 0.02).free(poses)
    exact = collision_free(poses, scene, geo.shape, 0.02)
    assert fast.sum() > 100 and (~fast).sum() > 100
    assert np.array_equal(fast, exact)
