"""Leaving vehicles without SUMO: a placed exit frees its spot when the body is out, ends where its lane
leg starts; a re-planned exit ends there too; the leaving vehicle's legs and priority."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fleetpark_cosim.config import load_config
from fleetpark_cosim.agents import queue_reference_offset
from fleetpark_cosim.departures import ExitManeuvers, exit_end_s, first_sample_out_of
from fleetpark_cosim.geometry import Pose2D, any_polygons_overlap, body_corners
from fleetpark_cosim.grid import Grid
from fleetpark_cosim.layout import LaneId, ParkPose, build_lot
from fleetpark_cosim.maneuvers.exits import load_exits
from fleetpark_cosim.paths import CONFIG_DIR


@pytest.fixture(scope="module")
def cfg():
    return load_config(CONFIG_DIR / "day.toml")


@pytest.fixture(scope="module")
def exits(cfg):
    return load_exits(cfg)


def test_a_placed_exit_frees_its_spot_when_the_body_is_out_and_ends_where_its_lane_leg_starts(cfg, exits):
    lot = build_lot(cfg.lot)
    grid = Grid.for_lot(lot, cfg.grid.cell_m)
    placed = ExitManeuvers(cfg, lot, grid, exits)
    spot = lot.spot_at("far", 5, 1)
    poses, fps, free_k = placed.placed(spot, LaneId.RIGHT, ParkPose.FORWARD)
    rect = spot.rect.corners()[None]
    bodies = body_corners(poses[:, 0], poses[:, 1], poses[:, 2], cfg.vehicle.shape)
    assert 0 < free_k == first_sample_out_of(poses, spot, cfg)
    assert any_polygons_overlap(bodies[free_k - 1:free_k], rect)
    assert not any(any_polygons_overlap(bodies[k:k + 1], rect) for k in range(free_k, len(poses)))
    s = exit_end_s(cfg, lot, spot, LaneId.RIGHT)
    lane_pose = lot.lane(LaneId.RIGHT).pose_ahead_scalar(s, -queue_reference_offset(cfg))
    assert np.allclose(poses[-1, :2], lane_pose[:2], atol=1e-4)
    assert abs(math.remainder(poses[-1, 2] - lane_pose[2], 2 * math.pi)) < 1e-4
    assert len(fps) == len(poses)



def test_a_re_planned_exit_ends_where_the_library_exit_does_and_frees_its_spot_once_out_for_good(cfg, exits):
    """From the parked pose of a reverse-parked car, with nothing in the way, the exit re-plan (the
    deadlock resolution's) ends on the lane where the library's exit and the lane leg begin."""
    lot = build_lot(cfg.lot)
    placed = ExitManeuvers(cfg, lot, Grid.for_lot(lot, cfg.grid.cell_m), exits)
    spot = lot.spot_at("far", 5, 1)
    library, _, _ = placed.placed(spot, LaneId.RIGHT, ParkPose.REVERSE)
    new = placed.replan(Pose2D(*library[0]), spot, LaneId.RIGHT, [])
    assert new.ok and new.poses is not None and new.footprints is not None
    assert np.allclose(new.poses[0], library[0], atol=1e-6)
    assert np.allclose(new.poses[-1, :2], library[-1, :2], atol=1e-3)
    assert math.isclose(math.remainder(new.poses[-1, 2] - library[-1, 2], 2 * math.pi), 0.0, abs_tol=1e-3)
    rect = spot.rect.corners()[None]
    bodies = body_corners(new.poses[:, 0], new.poses[:, 1], new.poses[:, 2], cfg.vehicle.shape)
    k = new.free_k
    assert 0 < k and any_polygons_overlap(bodies[k - 1:k], rect)
    assert not any(any_polygons_overlap(bodies[j:j + 1], rect) for j in range(k, len(new.poses)))

def _controller(cfg):
    from fleetpark_cosim.allocation import LotState, make_policy
    from fleetpark_cosim.context import context_for
    from fleetpark_cosim.controller import Controller

    ctx = context_for(cfg)
    spot = ctx.lot.spot_at("far", 5, 1)
    state = LotState(ctx.lot, frozenset({spot.spot_id}))
    ctl = Controller(cfg, ctx.lot, ctx.grid, ctx.paths, ctx.maneuvers,
                     make_policy(cfg.policy, ctx.lot, np.random.default_rng(0)), state, ctx.exits)
    return ctx, ctl, spot


@pytest.mark.parametrize("priority", ["leaving", "arriving"])
def test_the_priority_setting_puts_leaving_vehicles_before_or_after_arriving_ones(cfg, priority) -> None:
    c = cfg.with_overrides(departures={"priority": priority})
    _, ctl, spot = _controller(c)
    ctl.admit("v000", 0, LaneId.LEFT, ParkPose.FORWARD, -5.0, 0.0)
    ctl.request_departure("p001", spot, ParkPose.FORWARD, None, 0, 0.0)
    order = [a.vehicle_id for a in ctl.agents]
    assert order == (["p001", "v000"] if priority == "leaving" else ["v000", "p001"])


def test_a_leaving_vehicle_alone_exits_frees_its_spot_and_passes_the_outlet(cfg) -> None:
    from fleetpark_cosim.departures import handover_s
    from fleetpark_cosim.frames import EventKind, Mode

    ctx, ctl, spot = _controller(cfg)
    agent, _ = ctl.request_departure("p001", spot, ParkPose.REVERSE, None, 0, 0.0)
    assert ctl.lot_state.is_taken(spot.spot_id)
    modes, kinds, t = [], [], 0.0
    while ctl.agents:
        t = round(t + cfg.timing.dt_s, 9)
        out = ctl.step(t)
        modes.append(agent.mode)
        kinds += [e.kind for e in out.events]
        if any(e.kind is EventKind.SPOT_FREED for e in out.events):  # freed as the body left the spot
            assert not ctl.lot_state.is_taken(spot.spot_id)
            assert agent.plan.k == first_sample_out_of(agent.plan.poses, spot, cfg)
        elif EventKind.SPOT_FREED not in kinds:
            assert ctl.lot_state.is_taken(spot.spot_id)
        assert t < 300
    assert out.left == [agent] and kinds.index(EventKind.EXIT_START) < kinds.index(EventKind.SPOT_FREED) \
        < kinds.index(EventKind.LEFT)
    assert not ctl.lot_state.is_taken(spot.spot_id)
    assert Mode.MANEUVERING in modes and Mode.QUEUING in modes
    assert agent.s == pytest.approx(handover_s(cfg, ctx.lot, LaneId.RIGHT))


def test_the_exit_lane_is_the_rows_own_or_the_arrival_lane(cfg) -> None:
    from fleetpark_cosim.departures import exit_lane

    lot = build_lot(cfg.lot)
    right_row = lot.spot_at("far", 5, 1)
    assert exit_lane(cfg, right_row, LaneId.LEFT) is LaneId.RIGHT            # "own": next to the row
    arrival = cfg.with_overrides(departures={"exit_lane": "arrival"})
    assert exit_lane(arrival, right_row, LaneId.LEFT) is LaneId.LEFT         # the lane it came in on
    assert exit_lane(arrival, right_row, None) is LaneId.RIGHT               # parked at the start: own


def test_spots_whose_exit_would_end_in_the_u_turn_must_stay_occupied(cfg) -> None:
    from fleetpark_cosim.config import ConfigError
    from fleetpark_cosim.departures import check_exitable_spots

    check_exitable_spots(cfg, build_lot(cfg.lot))  # configs/day.toml lists them
    fewer = cfg.with_overrides(lot={"always_occupied": [dict(section="far", X=x, Y=y) for x in (20, 21)
                                                         for y in (0, 1)]})
    with pytest.raises(ConfigError, match=r"4 spots cannot be left .* section = \"near\", X = 0, Y = 0"):
        check_exitable_spots(fewer, build_lot(fewer.lot))
