"""The warm-start search checks nodes in batches: the same search as checking one node at a time."""

from __future__ import annotations

import numpy as np
import pytest

import fleetpark_cosim.maneuvers.solve as solve_module
import fleetpark_cosim.maneuvers.warmstart as warmstart
from fleetpark_cosim.config import load_config
from fleetpark_cosim.geometry import Pose2D, body_corners
from fleetpark_cosim.layout import LaneId, ParkPose, build_lot
from fleetpark_cosim.maneuvers import ManeuverCase, ManeuverLibrary, place_maneuver, replan
from fleetpark_cosim.paths import DEFAULT_CONFIG


@pytest.fixture(scope="module")
def searches():
    """The arguments of the warm-start searches of two re-plans: one finds a path, one exhausts
    its search space (the spot's mouth is narrowed to a gap the rear axle passes, not the body)."""
    cfg = load_config(DEFAULT_CONFIG)
    lot, lib = build_lot(cfg.lot), ManeuverLibrary.load(cfg)
    calls = []
    real = solve_module.hybrid_astar

    def record(*args, **kwargs):
        calls.append((args, kwargs))
        return real(*args, **kwargs)

    solve_module.hybrid_astar = record
    try:
        spot = lot.spot_at("far", 6, 1)
        m = lib.get(ManeuverCase(LaneId.LEFT, spot.row_side(LaneId.LEFT), ParkPose.REVERSE))
        start = Pose2D(*place_maneuver(m, lot, spot)[20])
        aisle = lot.aisle(spot.section)
        x, y, h = aisle.to_world(lot.spot_local_x(spot) + 9.0, aisle.lane_offset(LaneId.RIGHT), 0.0)
        other = body_corners(float(x), float(y), float(h), cfg.vehicle.shape)
        assert replan(cfg, lot, start, spot, ParkPose.FORWARD, [other], max_iter=cfg.maneuvers.replan_max_iter).ok
        spot = lot.spot_at("near", 10, 0)
        m = lib.get(ManeuverCase(LaneId.LEFT, spot.row_side(LaneId.LEFT), ParkPose.FORWARD))
        start = Pose2D(*place_maneuver(m, lot, spot)[0])
        r = spot.rect
        mouth = r.y_max - 0.3 if abs(start.y - r.y_max) < abs(start.y - r.y_min) else r.y_min + 0.3
        cx, gap = (r.x_min + r.x_max) / 2.0, 0.8  # either side of a 1.6 m gap across the mouth
        posts = [np.array([[a, mouth - 0.2], [b, mouth - 0.2], [b, mouth + 0.2], [a, mouth + 0.2]])
                 for a, b in ((r.x_min - 0.5, cx - gap), (cx + gap, r.x_max + 0.5))]
        res = replan(cfg, lot, start, spot, ParkPose.FORWARD, posts, max_iter=cfg.maneuvers.replan_max_iter)
        assert not res.ok
    finally:
        solve_module.hybrid_astar = real
    return calls


def _outcome(args, kwargs):
    try:
        path = warmstart.hybrid_astar(*args, **kwargs)
    except warmstart.SearchFailed as e:
        return ("failed", str(e))
    return ("found", path.expansions, path.poses.tobytes(), path.gear.tobytes(), path.steer.tobytes())


def test_batched_checks_give_the_search_of_single_checks(searches, monkeypatch) -> None:
    outcomes = {}
    for batch in (1, warmstart.CHECK_BATCH):
        monkeypatch.setattr(warmstart, "CHECK_BATCH", batch)
        outcomes[batch] = [_outcome(a, k) for a, k in searches]
    assert outcomes[1] == outcomes[warmstart.CHECK_BATCH]
    kinds = [o[0] for o in outcomes[1]]
    assert "found" in kinds
    assert ("failed", "the search space was exhausted without reaching the goal") in outcomes[1]
