"""The bicycle model, its discretisation, the bound and pose checks (no lot, no solver)."""

import math

import numpy as np
import pytest

from fleetpark_cosim.geometry import Pose2D
from fleetpark_cosim.maneuvers.checks import bound_violation, pose_error
from fleetpark_cosim.maneuvers.model import dynamics_residual, midpoint_step, resimulate, rhs
from fleetpark_cosim.maneuvers.problem import Limits

L = 2.7


def test_straight_line_with_constant_acceleration_is_exact():
    s = np.array([1.0, 2.0, 0.3, 0.5])
    out = midpoint_step(s, np.array([0.0, 0.4]), 0.5, L)
    dist = 0.5 * 0.5 + 0.5 * 0.4 * 0.25          # v h + a h^2 / 2
    assert out[0] == pytest.approx(1.0 + dist * math.cos(0.3), abs=1e-12)
    assert out[1] == pytest.approx(2.0 + dist * math.sin(0.3), abs=1e-12)
    assert out[2] == pytest.approx(0.3)
    assert out[3] == pytest.approx(0.7)


def test_constant_steer_follows_the_turning_circle():
    steer, v = 0.5, 1.0
    radius = L / math.tan(steer)
    states = np.array([[0.0, 0.0, 0.0, v]])
    controls = np.array([[steer, 0.0]])
    fine, _ = resimulate(np.vstack([states, states]), controls, 3.0, L, 30)
    # rear axle on a circle of radius L / tan(steer) centred at (0, radius)
    r = np.hypot(fine[:, 0], fine[:, 1] - radius)
    assert np.allclose(r, radius, atol=1e-6)
    assert fine[30, 2] == pytest.approx(v * 3.0 / radius, rel=1e-9)


def test_reverse_turns_the_other_way():
    ds = rhs(np.array([0.0, 0.0, 0.0, -1.0]), np.array([0.3, 0.0]), L)
    assert ds[0] < 0 and ds[2] < 0


def test_dynamics_residual_zero_for_simulated_and_positive_for_perturbed():
    rng = np.random.default_rng(3)
    controls = np.column_stack([rng.uniform(-0.6, 0.6, 20), rng.uniform(-0.4, 0.4, 20)])
    states = [np.array([0.0, 0.0, 0.0, 0.0])]
    for u in controls:
        states.append(midpoint_step(states[-1], u, 0.3, L))
    states = np.array(states)
    assert dynamics_residual(states, controls, 0.3, L) < 1e-12
    states[7, 1] += 1e-4
    assert dynamics_residual(states, controls, 0.3, L) == pytest.approx(1e-4, rel=1e-3)


def test_bound_violation_finds_steer_rate_and_speed():
    lim = Limits(0.6, 0.4, -1.0, 2.0, 0.6, L)
    states = np.zeros((4, 4))
    controls = np.array([[0.0, 0.0], [0.1, 0.0], [0.2, 0.0]])
    assert bound_violation(states, controls, 0.2, lim) == 0.0          # 0.5 rad/s
    assert bound_violation(states, controls, 0.1, lim) == pytest.approx(0.4)   # 1.0 rad/s
    states[2, 3] = 2.3
    assert bound_violation(states, controls, 0.2, lim) == pytest.approx(0.3)


def test_pose_error_wraps_heading():
    assert pose_error(np.array([0.0, 0.0, math.pi / 2 + 2 * math.pi, 0.0]), Pose2D(0, 0, math.pi / 2)) < 1e-12
    assert pose_error(np.array([0.0, 3e-4, 0.0, 0.0]), Pose2D(0, 0, 0)) == pytest.approx(3e-4)
