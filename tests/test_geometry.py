"""The many-against-many overlap test against the pairwise separating-axis test it replaces."""

from __future__ import annotations

import numpy as np

from fleetpark_cosim.geometry import Rect, VehicleShape, any_polygons_overlap, body_corners, polygons_overlap

SHAPE = VehicleShape(front_m=3.7, rear_m=1.0, half_width_m=1.0)


def test_agrees_with_the_pairwise_test_on_random_bodies() -> None:
    rng = np.random.default_rng(7)
    overlapping = 0
    for _ in range(2000):
        na, nb = rng.integers(1, 6), rng.integers(1, 5)
        a = body_corners(rng.uniform(0, 20, na), rng.uniform(0, 10, na), rng.uniform(-3.2, 3.2, na), SHAPE)
        b = body_corners(rng.uniform(0, 20, nb), rng.uniform(0, 10, nb), rng.uniform(-3.2, 3.2, nb), SHAPE)
        expected = any(polygons_overlap(p, q) for p in a for q in b)
        overlapping += expected
        assert any_polygons_overlap(a, b) == expected
    assert 200 < overlapping < 1800   # both outcomes are exercised


def test_touching_edges_do_not_overlap_and_containment_does() -> None:
    left = Rect(0.0, 2.0, 0.0, 1.0).corners()[None]
    touching = Rect(2.0, 4.0, 0.0, 1.0).corners()[None]
    inside = Rect(0.5, 1.0, 0.25, 0.5).corners()[None]
    assert not any_polygons_overlap(left, touching)
    assert any_polygons_overlap(left, inside) and any_polygons_overlap(inside, left)
    # one overlapping pair among several is enough
    assert any_polygons_overlap(np.concatenate([touching, left]), np.concatenate([touching + 10.0, inside]))


def test_no_polygons_on_either_side_is_no_overlap() -> None:
    one = Rect(0.0, 1.0, 0.0, 1.0).corners()[None]
    assert not any_polygons_overlap(one[:0], one)
    assert not any_polygons_overlap(one, one[:0])


def test_a_swept_body_against_bodies_near_and_far_agrees_with_the_pairwise_test() -> None:
    """60 poses along an arc (a swept body, as the "proceed" resolution checks) against bodies
    scattered around it: only pairs whose circumscribed circles meet are tested exactly, with the
    same answer as testing every pair."""
    rng = np.random.default_rng(11)
    t = np.linspace(0.0, 6.0, 60)
    swept = body_corners(5.0 + t, 5.0 + 0.3 * t, np.full(60, 0.3), SHAPE)
    outcomes = set()
    for _ in range(300):
        nb = int(rng.integers(1, 8))
        b = body_corners(rng.uniform(0, 18, nb), rng.uniform(0, 12, nb), rng.uniform(-3.2, 3.2, nb), SHAPE)
        expected = any(polygons_overlap(p, q) for p in swept for q in b)
        assert any_polygons_overlap(swept, b) == expected
        assert any_polygons_overlap(b, swept) == expected
        outcomes.add(expected)
    assert outcomes == {True, False}
