"""The compiled overlap test decides every case as the numpy formulation it replaced, to the last bit:
on random bodies, on bodies a hair from touching, and on the grid's cell boxes."""

from __future__ import annotations

import numpy as np

from fleetpark_cosim import jit
from fleetpark_cosim.geometry import Rect, VehicleShape, any_polygons_overlap, body_corners

import overlap_reference as reference

SHAPE = VehicleShape(front_m=3.7, rear_m=1.0, half_width_m=1.0)


def _bodies(rng: np.random.Generator, n: int, spread: float) -> np.ndarray:
    return body_corners(rng.uniform(0, spread, n), rng.uniform(0, spread / 2, n), rng.uniform(-3.2, 3.2, n), SHAPE)


def test_random_swept_bodies_against_neighbours() -> None:
    rng = np.random.default_rng(11)
    outcomes = []
    for _ in range(3000):
        a, b = _bodies(rng, int(rng.integers(1, 70)), 80.0), _bodies(rng, int(rng.integers(1, 6)), 80.0)
        expected = reference.any_polygons_overlap(a, b)
        assert any_polygons_overlap(a, b) == expected
        assert any_polygons_overlap(b, a) == expected
        outcomes.append(expected)
    assert 300 < sum(outcomes) < 2700


def test_bodies_a_hair_from_touching() -> None:
    """Neighbours moved by less, about and more than the test's tolerance away from touching, in
    both directions along and across, at headings on and off the grid's axes."""
    outcomes = []
    for heading in (0.0, np.pi / 2, 0.3, -2.1):
        c, s = np.cos(heading), np.sin(heading)
        a = body_corners(np.array([3.0]), np.array([4.0]), np.array([heading]), SHAPE)
        for along, across in ((SHAPE.length_m, 0.0), (0.0, 2 * SHAPE.half_width_m)):
            for eps in (-1e-8, -2e-9, -1e-9, -5e-10, 0.0, 5e-10, 1e-9, 2e-9, 1e-8):
                d_along, d_across = along + (eps if along else 0.0), across + (eps if across else 0.0)
                x = 3.0 + c * d_along - s * d_across
                y = 4.0 + s * d_along + c * d_across
                b = body_corners(np.array([x]), np.array([y]), np.array([heading]), SHAPE)
                expected = reference.any_polygons_overlap(a, b)
                assert any_polygons_overlap(a, b) == expected, (heading, along, across, eps)
                outcomes.append(expected)
    assert any(outcomes) and not all(outcomes)


def test_grid_cell_boxes_and_other_polygons() -> None:
    """Boxes on the integer cell lines (the re-plan's obstacles), and polygons other than four-cornered."""
    rng = np.random.default_rng(5)
    boxes = np.stack([Rect(x, x + w, y, y + h).corners() for x, y, w, h in
                      rng.integers(0, 12, size=(40, 4)).astype(float) + [0, 0, 1, 1]])
    triangle = np.array([[0.0, 0.0], [3.0, 0.0], [0.0, 3.0]])
    hexagon = np.array([[np.cos(t) + 5.0, np.sin(t) + 5.0] for t in np.linspace(0, 2 * np.pi, 7)[:-1]])
    for _ in range(500):
        a = _bodies(rng, int(rng.integers(1, 30)), 12.0)
        for b in (boxes[rng.integers(0, 40, size=3)], (triangle + rng.uniform(0, 8, 2))[None],
                  (hexagon + rng.uniform(-4, 4, 2))[None]):
            assert any_polygons_overlap(a, b) == reference.any_polygons_overlap(a, b)
            assert any_polygons_overlap(b, a) == reference.any_polygons_overlap(b, a)


def test_a_kernel_numba_cannot_cache_is_compiled_in_the_process() -> None:
    """A function with no source file gives numba no place for its cache (as a read-only install
    and home would): it is compiled all the same, not refused."""
    ns: dict = {}
    exec("def twice(a):\n    return 2.0 * a\n", ns)
    assert jit.compiled(ns["twice"])(1.5) == 3.0
