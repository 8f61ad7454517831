"""Kinematic bicycle model, rear-axle reference (SPEC "Vehicle"), in numpy and CasADi.

State s = (x, y, heading, v) in m, m, rad, m/s; control u = (steer, accel) in rad, m/s^2, held
constant over a sample interval. The optimizer's discretisation is the explicit midpoint rule.
"""

from __future__ import annotations

import sys
from typing import Any

import numpy as np


def rhs(state: Any, control: Any, wheelbase: float) -> Any:
    """ds/dt; works on numpy arrays (..., 4) / (..., 2) and on CasADi column vectors."""
    ca = sys.modules.get("casadi")  # a CasADi value exists only once CasADi is imported (by a problem)
    if ca is not None and isinstance(state, (ca.SX, ca.MX, ca.DM)):
        th, v = state[2], state[3]
        d, a = control[0], control[1]
        return ca.vertcat(v * ca.cos(th), v * ca.sin(th), v * ca.tan(d) / wheelbase, a)
    s = np.asarray(state, dtype=float)
    u = np.asarray(control, dtype=float)
    th, v = s[..., 2], s[..., 3]
    return np.stack([v * np.cos(th), v * np.sin(th), v * np.tan(u[..., 0]) / wheelbase, u[..., 1]], axis=-1)


def midpoint_step(state: Any, control: Any, h: Any, wheelbase: float) -> Any:
    """One explicit midpoint step of length h (s)."""
    k1 = rhs(state, control, wheelbase)
    return state + h * rhs(state + 0.5 * h * k1, control, wheelbase)


def rk4_step(state: np.ndarray, control: np.ndarray, h: float, wheelbase: float) -> np.ndarray:
    k1 = rhs(state, control, wheelbase)
    k2 = rhs(state + 0.5 * h * k1, control, wheelbase)
    k3 = rhs(state + 0.5 * h * k2, control, wheelbase)
    k4 = rhs(state + h * k3, control, wheelbase)
    return state + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)


def dynamics_residual(states: np.ndarray, controls: np.ndarray, h: float, wheelbase: float) -> float:
    """Largest |s[k+1] - midpoint_step(s[k], u[k], h)| over samples and components."""
    pred = midpoint_step(states[:-1], controls, h, wheelbase)
    return float(np.abs(states[1:] - pred).max()) if len(controls) else 0.0


def resimulate(states: np.ndarray, controls: np.ndarray, h: float, wheelbase: float,
               substeps: int) -> tuple[np.ndarray, float]:
    """The continuous motion between samples: from each sample, `substeps` RK4 steps with its control.

    Returns the fine states (N * (substeps + 1), 4), each interval from its start sample to the end
    of its continuous motion, and the largest position gap (m) between that end and the next stored
    sample (the discretisation error).
    """
    cur = states[:-1].copy()
    out = [cur.copy()]
    dt = h / substeps
    for _ in range(substeps):
        cur = rk4_step(cur, controls, dt, wheelbase)
        out.append(cur.copy())
    fine = np.stack(out, axis=1).reshape(-1, 4)
    gap = float(np.linalg.norm(cur[:, :2] - states[1:, :2], axis=-1).max()) if len(controls) else 0.0
    return fine, gap
