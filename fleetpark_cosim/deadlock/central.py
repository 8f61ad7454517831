"""The last-resort deadlock resolution "central": one vehicle at a time moves, all others frozen.

Used only when the configured resolutions before it (proceed, the alternative maneuver, a re-plan)
have all failed for a deadlock (docs/model.md, "Deadlocks"). It looks for a *driver*: a vehicle whose
whole remaining path to its spot (the rest of its lane, then its maneuver; or the rest of its
maneuver) overlaps no other vehicle's exact body. If none exists as the vehicles stand, it looks for
one vehicle whose body alone stands in some vehicle's path and that can *back out* along its own
path (its maneuver's samples, then its lane; `_back_states`), every pose clear of every other
body, until that path is clear; the fewest steps backed out win (the earliest-arrived driver on a
tie). Parked cars need no check: maneuvers never enter a spot other than their own, and a vehicle
backing out only goes where it has been.

The order then runs alone: the backing vehicle reverses to its chosen state, then the driver drives
to its spot, one step per simulation step, with every other vehicle frozen. Every pose of both (and
the motion between poses, sub-sampled) is checked against the exact rectangles of the frozen
bodies, so no two bodies overlap; with the others frozen, nothing can enter the checked path, so the
driver is certain to park: each order takes one vehicle out of the deadlock. Every step re-checks
the next pose against all current bodies, so a vehicle taken over meanwhile cannot be run into
(the order is given up instead, and the deadlock handling starts again).

This module only reads: it plans an order and checks each of its moves; the controller moves the
vehicles (controller.Controller._step_order), seen here through `LotView`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from ..agents import Agent, ExitLeg
from ..config import ScenarioConfig
from ..frames import Mode
from ..geometry import VehicleShape, any_polygons_overlap, body_at, body_corners

LANE_DS_M = 0.1        # sampling of a queuing vehicle's remaining lane path
SUBSAMPLES = 4         # poses checked per interval between two maneuver samples (corners cut between samples)
SUMO_MARGIN_M = 1.0    # a SUMO vehicle's front may pass the takeover line by one step before it is taken over
MAX_BACK_STEPS = 300   # at v_ref 120 m: further than any lane of the lot from the gate
NEAR_M = 5.2           # centre distance beyond which two 4.7 m x 2 m bodies cannot overlap (diagonal 5.1 m)


class LotView(Protocol):
    """What the central order reads of the controller: its settings and vehicles, nothing it could change."""

    @property
    def cfg(self) -> ScenarioConfig: ...

    @property
    def step_m(self) -> float:
        """How far a vehicle drives along its lane in one step (v_ref dt)."""

    @property
    def agents(self) -> Sequence[Agent]:
        """The active vehicles in priority order."""

    def maneuver_poses(self, agent: Agent) -> np.ndarray:
        """The playback poses (M, 3) of the library maneuver the vehicle drives into its spot from its lane."""


@dataclass(slots=True)
class CentralOrder:
    """One application: `backer` (if any) goes back through `back` (one state per step: a maneuver
    sample k >= 0, or k = -1 and an arc length s on its lane), then `driver` drives alone to its spot."""

    driver: Agent
    backer: Agent | None = None
    back: list[tuple[int, float]] = field(default_factory=list)
    done: int = 0          # states of `back` reached

    def describe(self) -> str:
        text = "central order: drives alone to its spot, the others frozen"
        if self.backer is not None:
            text += f", after {self.backer.vehicle_id} backs out {len(self.back)} steps along its own path"
        return text

    @property
    def backing(self) -> bool:
        return self.backer is not None and self.done < len(self.back)

    @property
    def mover(self) -> Agent:
        """The vehicle that moves in the order's next step: the backer until it is back far enough, then the driver."""
        if self.backing:
            assert self.backer is not None
            return self.backer
        return self.driver

    def pop_back_state(self) -> tuple[int, float] | None:
        """The backer's next state, counted as reached; None once it is back far enough (the driver's turn)."""
        if not self.backing:
            return None
        self.done += 1
        return self.back[self.done - 1]


def plan_order(ctl: LotView) -> CentralOrder | None:
    """The order that frees a vehicle's whole path with the fewest steps backed out, or None."""
    agents = ctl.agents
    shape = ctl.cfg.vehicle.shape
    bodies = {id(a): _body(a, shape) for a in agents}
    paths = {id(a): remaining_path(ctl, a) for a in agents}
    blockers: dict[int, list[Agent]] = {}
    for f in agents:  # priority order: the earliest-arrived free vehicle drives first
        blockers[id(f)] = [b for b in agents if b is not f and _hits(paths[id(f)], bodies[id(b)], shape)]
        if not blockers[id(f)]:
            return CentralOrder(f)
    best: tuple[int, int, CentralOrder] | None = None
    for rank, f in enumerate(agents):
        if len(blockers[id(f)]) != 1:
            continue
        b = blockers[id(f)][0]
        n = _back_out(ctl, b, paths[id(f)], [bodies[id(o)] for o in agents if o is not b], shape)
        if n is not None and (best is None or (len(n), rank) < best[:2]):
            best = (len(n), rank, CentralOrder(f, b, n))
    return best[2] if best is not None else None


def next_move_clear(ctl: LotView, order: CentralOrder) -> bool:
    """Whether the order's next move (its mover's next back-out state, or its next step forward), with the
    motion to it, overlaps no other vehicle's exact body."""
    shape = ctl.cfg.vehicle.shape
    mover = order.mover
    if order.backing:
        state = order.back[order.done]
        nxt = _subsample(np.stack([_pose_row(mover), _state_pose(mover, state)]))
    else:
        nxt = _next_poses(ctl, mover)
    others = [_body(a, shape) for a in ctl.agents if a is not mover]
    return not (others and any_polygons_overlap(body_corners(nxt[:, 0], nxt[:, 1], nxt[:, 2], shape),
                                                np.stack(others)))


def _back_out(ctl: LotView, b: Agent, path: np.ndarray, others: list[np.ndarray],
              shape: VehicleShape) -> list[tuple[int, float]] | None:
    """The fewest back-out states of `b` after which its body is clear of `path`, every pose on the
    way clear of `others`; None if it hits another body or the end of its way back first."""
    stack = np.stack(others) if others else np.zeros((0, 4, 2))
    states = _back_states(ctl, b)
    prev = _pose_row(b)
    for i, state in enumerate(states):
        pose = _state_pose(b, state)
        seg = _subsample(np.stack([prev, pose]))
        if any_polygons_overlap(body_corners(seg[:, 0], seg[:, 1], seg[:, 2], shape), stack):
            return None
        if not _hits(path, body_corners(pose[0], pose[1], pose[2], shape), shape):
            return states[:i + 1]
        prev = pose
    return None


def _back_states(ctl: LotView, b: Agent) -> list[tuple[int, float]]:
    """Where `b` can go backwards, one state per step: back through its maneuver's samples, then (if
    its maneuver starts on its lane) back along the lane at v_ref. Behind the takeover line stand
    vehicles SUMO drives, which the controller does not see: unless a vehicle the controller drives
    queues behind `b` on its lane (then the SUMO vehicles are behind that one, and the exact check
    against it bounds the way back), b's rear stays SUMO_MARGIN_M ahead of the takeover line."""
    states: list[tuple[int, float]] = []
    s = b.s
    if b.leaving and b.mode is Mode.MANEUVERING:  # back through its exit: to its spot, or where the exit was re-planned
        assert b.plan is not None
        return [(j, b.s_start) for j in range(b.plan.k - 1, -1, -1)]
    if b.mode is Mode.MANEUVERING:
        assert b.plan is not None
        states = [(j, b.s_start) for j in range(b.plan.k - 1, -1, -1)]
        start = np.asarray(b.plan.poses[0], dtype=float)
        on_lane = _lane_pose(b, b.s_start)
        if np.abs(start[:2] - on_lane[:2]).max() > 1e-6:  # a re-planned maneuver starts off its lane
            return states
        s = b.s_start
    s_min = -ctl.cfg.lot.takeover_before_gate_m + ctl.cfg.vehicle.shape.rear_m + b.ref_offset + SUMO_MARGIN_M
    if any(o is not b and o.mode is Mode.QUEUING and o.lane is b.lane and o.s < s for o in ctl.agents):
        s_min = -math.inf
    if b.leaving:  # a leaving vehicle joined its lane at the end of its exit: back to there, then the exit
        s_from = b.legs[b.leg_index].s_from
        while s - ctl.step_m >= s_from and len(states) < MAX_BACK_STEPS:
            s -= ctl.step_m
            states.append((-1, s))
        if s > s_from + 1e-9:
            states.append((-1, s_from))
        exit_poses = _exit_leg(b).poses
        return states + [(j, s_from) for j in range(len(exit_poses) - 2, -1, -1)]
    s_min = max(s_min, ctl.cfg.grid.footprint_s_min_m)  # the lane's footprint table starts there
    while s - ctl.step_m >= s_min and len(states) < MAX_BACK_STEPS:
        s -= ctl.step_m
        states.append((-1, s))
    return states


def _state_pose(b: Agent, state: tuple[int, float]) -> np.ndarray:
    """The rear-axle pose of `b` in a back-out state (Agent.back_to puts it there)."""
    k, s = state
    if k >= 0:
        if b.leaving:  # its exit's samples, also while it is on its lane leg after the exit
            return np.asarray(_exit_leg(b).poses[k], dtype=float)
        assert b.plan is not None
        return np.asarray(b.plan.poses[k], dtype=float)
    return _lane_pose(b, s)


def _exit_leg(b: Agent) -> ExitLeg:
    """A leaving vehicle's exit leg (the leg after its stand in its spot)."""
    leg = b.legs[1]
    assert isinstance(leg, ExitLeg), leg
    return leg


def _lane_pose(a: Agent, s: float) -> np.ndarray:
    return np.array(a.lane_path.pose_ahead_scalar(s, -a.ref_offset))


def _pose_row(a: Agent) -> np.ndarray:
    p = a.pose()
    return np.array([p.x, p.y, p.heading])


def remaining_path(ctl: LotView, a: Agent) -> np.ndarray:
    """Rear-axle poses (P, 3) the vehicle goes through until parked, motion between samples included."""
    if a.mode is Mode.MANEUVERING:
        assert a.plan is not None
        plan = _subsample(np.asarray(a.plan.poses[a.plan.k:], dtype=float))
        if not a.leaving:
            return plan
        return np.concatenate([plan, _lane_poses(a, a.s_start, _leaving_end(a))])
    s = np.append(np.arange(a.s, a.s_start, LANE_DS_M), a.s_start)
    lane = np.stack(a.lane_path.pose_ahead(s, -a.ref_offset), axis=1)
    if a.leaving:  # on its lane to the outlet: nothing after
        return lane
    return np.concatenate([lane, _subsample(np.asarray(ctl.maneuver_poses(a), dtype=float))])


def _next_poses(ctl: LotView, a: Agent) -> np.ndarray:
    """The poses of the vehicle's next step forward (the motion to its next pose, sub-sampled)."""
    if a.mode is Mode.MANEUVERING:
        assert a.plan is not None
        k = a.plan.k
        return _subsample(np.asarray(a.plan.poses[k:k + 2], dtype=float))
    end = min(a.s + ctl.step_m, a.s_start)
    lane = np.stack([_lane_pose(a, s) for s in np.linspace(a.s, end, SUBSAMPLES + 1)])
    if end < a.s_start - 1e-9 or a.leaving:
        return lane
    poses = ctl.maneuver_poses(a)  # it starts its maneuver this step
    return np.concatenate([lane, np.asarray(poses[:1], dtype=float)])


def _leaving_end(a: Agent) -> float:
    """The arc length at which a leaving vehicle on its exit leg hands over past the outlet."""
    leg = a.legs[a.leg_index + 1]
    return leg.s_to


def _lane_poses(a: Agent, s0: float, s1: float) -> np.ndarray:
    """Rear-axle poses along the vehicle's lane from s0 to s1 (the lane of its next leg)."""
    leg = a.legs[a.leg_index + 1]
    s = np.append(np.arange(s0, s1, LANE_DS_M), s1)
    return np.stack(leg.path.pose_ahead(s, -a.ref_offset), axis=1)


def _hits(path: np.ndarray, body: np.ndarray, shape: VehicleShape) -> bool:
    """Whether the exact body (4, 2) overlaps the vehicle's body at any pose of `path` (P, 3)."""
    c = body.mean(axis=0)
    near = np.hypot(path[:, 0] - c[0], path[:, 1] - c[1]) < NEAR_M + 3.7  # rear axle to body: < 3.7 m
    if not near.any():
        return False
    p = path[near]
    return any_polygons_overlap(body_corners(p[:, 0], p[:, 1], p[:, 2], shape), body[None])


def _body(a: Agent, shape: VehicleShape) -> np.ndarray:
    p = a.pose()
    return body_at(p.x, p.y, p.heading, shape)


def _subsample(poses: np.ndarray) -> np.ndarray:
    """Poses with SUBSAMPLES - 1 interpolated between each pair (headings unwrapped)."""
    if len(poses) < 2:
        return poses
    h = np.unwrap(poses[:, 2])
    t = np.linspace(0.0, len(poses) - 1, (len(poses) - 1) * SUBSAMPLES + 1)
    i = np.arange(len(poses))
    return np.stack([np.interp(t, i, poses[:, 0]), np.interp(t, i, poses[:, 1]), np.interp(t, i, h)], axis=1)


__all__ = ["CentralOrder", "LotView", "next_move_clear", "plan_order", "remaining_path"]
