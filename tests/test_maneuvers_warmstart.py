"""The warm-start search: the compiled search is the Python search (tests/warm_search_reference.py), batched
checks there give the search of single checks, and the heuristic's free space is exact."""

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

import warm_search_reference as reference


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


def _outcome(search, args, kwargs):
    try:
        path = search(*args, **kwargs)
    except warmstart.SearchFailed as e:
        return ("failed", str(e)), None
    return ("found", path.expansions, len(path.poses)), path


def test_the_compiled_search_is_the_python_search(searches) -> None:
    """Same outcome, failure message, expansion count and path. The poses are compared to 1e-9 m, not
    to the bit: the Python search's collision checks take numpy's cos, the kernel's the C library's."""
    kinds = []
    for args, kwargs in searches:
        (expected, ref_path) = _outcome(reference.hybrid_astar, args, kwargs)
        (got, path) = _outcome(warmstart.hybrid_astar, args, kwargs)
        assert got == expected
        kinds.append(got[0])
        if path is not None:
            np.testing.assert_allclose(path.poses, ref_path.poses, rtol=0.0, atol=1e-9)
            np.testing.assert_array_equal(path.gear, ref_path.gear)
            np.testing.assert_array_equal(path.steer, ref_path.steer)
    assert "found" in kinds and "failed" in kinds


def test_batched_checks_give_the_search_of_single_checks(searches, monkeypatch) -> None:
    outcomes = {}
    for batch in (1, reference.CHECK_BATCH):
        monkeypatch.setattr(reference, "CHECK_BATCH", batch)
        outcomes[batch] = []
        for a, k in searches:
            kind, path = _outcome(reference.hybrid_astar, a, k)
            outcomes[batch].append(kind if path is None else
                                   kind + (path.poses.tobytes(), path.gear.tobytes(), path.steer.tobytes()))
    assert outcomes[1] == outcomes[reference.CHECK_BATCH]
    kinds = [o[0] for o in outcomes[1]]
    assert "found" in kinds
    assert ("failed", "the search space was exhausted without reaching the goal") in outcomes[1]


def _clearance_reference(p: np.ndarray, scene) -> float:
    """Signed distance of point p to the nearest obstacle (negative inside), one obstacle at a time."""
    d = min((hp.b - float(np.dot(hp.a, p)) for hp in scene.half_planes), default=np.inf)
    for poly in scene.polygons:
        edges = [(poly[i], poly[(i + 1) % len(poly)]) for i in range(len(poly))]
        inside = max(float(np.dot(p - a, np.array([(b - a)[1], -(b - a)[0]]) / np.linalg.norm(b - a)))
                     for a, b in edges)
        if inside < 0:
            d = min(d, inside)
            continue
        for a, b in edges:
            t = min(max(float(np.dot(p - a, b - a) / np.dot(b - a, b - a)), 0.0), 1.0)
            d = min(d, float(np.linalg.norm(p - (a + t * (b - a)))))
    return d


def test_the_heuristic_free_space_is_the_points_clear_of_every_obstacle(searches) -> None:
    """`_points_clear` measures a polygon only from the points near it: the same answer as measuring
    every point against every obstacle, on points of the two re-plans' scenes and at the clearance
    the heuristic uses, a negative one and none."""
    rng = np.random.default_rng(3)
    for args, _ in searches:
        scene = args[2]
        corners = np.concatenate([np.asarray(p) for p in scene.polygons])
        near = corners[rng.integers(len(corners), size=300)] + rng.normal(scale=0.7, size=(300, 2))
        wide = rng.uniform(corners.min(axis=0) - 8.0, corners.max(axis=0) + 8.0, size=(300, 2))
        points = np.concatenate([near, wide])
        reference = np.array([_clearance_reference(p, scene) for p in points])
        for clearance in (0.6, 0.0, -0.1):
            clear = warmstart._points_clear(points, scene, clearance)
            np.testing.assert_array_equal(clear, reference >= clearance)
            assert clear.any() and not clear.all()
