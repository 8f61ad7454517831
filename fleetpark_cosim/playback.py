"""How a stored maneuver becomes one pose per simulation step (SPEC "Playback").

per_step: one stored sample per PER_STEP_S (0.1 s), the authors' setting, in which their step
was 0.1 s; a maneuver of N samples takes (N - 1) x 0.1 s, faster than the optimizer's own time
grid. At the paper's step that is one sample per step; at another step the samples are resampled
at that pace, so that a maneuver takes the same time and moves no faster whatever the step.
physical: the poses resampled on the optimizer's time grid t_s at the simulation step dt,
so the maneuver lasts its optimized duration.
"""

from __future__ import annotations

import math

import numpy as np

PER_STEP = "per_step"
PHYSICAL = "physical"
PER_STEP_S = 0.1   # the authors' step: per_step playback shows one stored sample per this much time


def playback_poses(poses: np.ndarray, t_s: np.ndarray, mode: str, dt_s: float) -> np.ndarray:
    """Poses (M, 3) to replay one per step, from stored poses (N, 3) at sample times t_s (N,)."""
    poses = np.asarray(poses, dtype=float)
    if mode == PER_STEP:
        if abs(dt_s - PER_STEP_S) < 1e-12:
            return poses.copy()
        t_s = np.arange(len(poses)) * PER_STEP_S   # the samples at the authors' pace, resampled at dt
    elif mode != PHYSICAL:
        raise ValueError(f"timing.playback: {mode!r} is not '{PER_STEP}' or '{PHYSICAL}'")
    t_s = np.asarray(t_s, dtype=float)
    duration = float(t_s[-1] - t_s[0])
    n_steps = max(1, math.ceil(duration / dt_s - 1e-9))
    t = t_s[0] + np.minimum(np.arange(n_steps + 1) * dt_s, duration)
    heading = np.unwrap(poses[:, 2])
    out = np.column_stack([np.interp(t, t_s, poses[:, 0]), np.interp(t, t_s, poses[:, 1]),
                           np.interp(t, t_s, heading)])
    out[-1] = poses[-1]  # end exactly parked
    return out
