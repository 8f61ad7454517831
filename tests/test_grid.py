"""The occupancy grid and footprint tables against independent exact geometry.

The oracle clips the polygon against each cell square (Sutherland-Hodgman) and keeps the
cells whose intersection has positive area: a different algorithm from the grid's
separating-axis test, so agreement is evidence, not repetition.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from fleetpark_cosim.config import ConfigError, load_config
from fleetpark_cosim.geometry import VehicleShape, body_corners
from fleetpark_cosim.grid import (Grid, GridError, ManeuverFootprints, PathFootprints, bits_from_cells,
                                  cells_of_bits, lane_footprints, preview_distance_m, union_except,
                                  union_prefix, union_suffix)
from fleetpark_cosim.layout import LaneId, Lot, build_lot
from fleetpark_cosim.paths import DEFAULT_CONFIG

AREA_EPS = 1e-12   # m^2: an intersection smaller than this is a touch


# --------------------------------------------------------------------------- oracle

def _clip(poly: list[tuple[float, float]], axis: int, bound: float, keep_below: bool) -> list:
    """Clip a polygon by the half-plane coordinate[axis] <= bound (or >=)."""
    out = []
    n = len(poly)
    for k in range(n):
        p, q = poly[k], poly[(k + 1) % n]
        pin = p[axis] <= bound if keep_below else p[axis] >= bound
        qin = q[axis] <= bound if keep_below else q[axis] >= bound
        if pin:
            out.append(p)
        if pin != qin:
            t = (bound - p[axis]) / (q[axis] - p[axis])
            out.append((p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])))
    return out


def _area(poly: list) -> float:
    if len(poly) < 3:
        return 0.0
    return 0.5 * abs(sum(p[0] * q[1] - q[0] * p[1] for p, q in zip(poly, poly[1:] + poly[:1])))


def oracle_cells(grid: Grid, poly: np.ndarray) -> set[int]:
    """Cells whose square meets the polygon with positive area, by clipping each candidate cell."""
    pts = [tuple(map(float, p)) for p in poly]
    d = grid.cell_m
    xs, ys = poly[:, 0], poly[:, 1]
    ix_range = range(max(0, int(math.floor((xs.min() - grid.origin_x) / d)) - 1),
                     min(grid.nx, int(math.floor((xs.max() - grid.origin_x) / d)) + 2))
    iy_range = range(max(0, int(math.floor((ys.min() - grid.origin_y) / d)) - 1),
                     min(grid.ny, int(math.floor((ys.max() - grid.origin_y) / d)) + 2))
    out = set()
    for iy in iy_range:
        y0 = grid.origin_y + iy * d
        for ix in ix_range:
            x0 = grid.origin_x + ix * d
            c = _clip(pts, 0, x0, False)
            c = _clip(c, 0, x0 + d, True) if c else c
            c = _clip(c, 1, y0, False) if c else c
            c = _clip(c, 1, y0 + d, True) if c else c
            if _area(c) > AREA_EPS:
                out.add(iy * grid.nx + ix)
    return out


def body_poly(pose: tuple[float, float, float], shape: VehicleShape) -> np.ndarray:
    return body_corners(pose[0], pose[1], pose[2], shape)


# --------------------------------------------------------------------------- fixtures

@pytest.fixture(scope="module")
def cfg():
    return load_config(DEFAULT_CONFIG)


@pytest.fixture(scope="module")
def lot(cfg) -> Lot:
    return build_lot(cfg.lot)


@pytest.fixture(scope="module")
def grid(lot) -> Grid:
    return Grid.for_lot(lot, 1.0)


@pytest.fixture(scope="module")
def shape(cfg) -> VehicleShape:
    return cfg.vehicle.shape


# --------------------------------------------------------------------------- the grid

def test_for_lot_covers_bounds_on_integer_lines(lot, grid):
    b = lot.bounds
    assert (grid.origin_x, grid.origin_y, grid.cell_m) == (b.x_min, b.y_min, 1.0)
    assert grid.origin_x + grid.nx >= b.x_max and grid.origin_y + grid.ny >= b.y_max
    assert (grid.nx, grid.ny) == (87, 32)
    for spot in lot.spots:  # every spot line is a cell line
        for v, o in ((spot.rect.x_min, grid.origin_x), (spot.rect.x_max, grid.origin_x),
                     (spot.rect.y_min, grid.origin_y), (spot.rect.y_max, grid.origin_y)):
            assert (v - o) == int(v - o)


def test_for_lot_other_cell_sizes_cover_bounds(lot):
    for d in (0.5, 0.3, 2.5):
        g = Grid.for_lot(lot, d)
        b = lot.bounds
        assert g.origin_x <= b.x_min < g.origin_x + d and g.origin_y <= b.y_min < g.origin_y + d
        assert g.origin_x + g.nx * d >= b.x_max - 1e-9 and g.origin_y + g.ny * d >= b.y_max - 1e-9


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf")])
def test_for_lot_rejects_bad_cell_size(lot, bad):
    with pytest.raises(GridError, match=str(bad)):
        Grid.for_lot(lot, bad)


def test_mask_round_trip_and_orientation(grid):
    rng = np.random.default_rng(1)
    mask = rng.random((grid.ny, grid.nx)) < 0.3
    bits = grid.from_mask(mask)
    assert np.array_equal(grid.to_mask(bits), mask)
    assert bits == bits_from_cells(np.flatnonzero(mask.ravel()))
    # Row 0 is the lowest y: the cell containing the lot's lower-left corner point is bit 0.
    low_left = grid.to_mask(1)
    assert low_left[0, 0] and low_left.sum() == 1
    top_right = grid.to_mask(1 << (grid.n_cells - 1))
    assert top_right[grid.ny - 1, grid.nx - 1]


def test_mask_rejects_bad_input(grid):
    with pytest.raises(GridError, match=str(grid.n_cells)):
        grid.to_mask(1 << grid.n_cells)
    with pytest.raises(GridError, match="-5"):
        grid.to_mask(-5)
    with pytest.raises(GridError, match=r"\(3, 4\)"):
        grid.from_mask(np.zeros((3, 4), dtype=bool))


# --------------------------------------------------------------------------- bitset helpers

def test_bits_from_cells_matches_naive():
    rng = np.random.default_rng(2)
    cells = rng.integers(0, 5000, size=800)
    naive = 0
    for c in cells.tolist():
        naive |= 1 << c
    assert bits_from_cells(cells) == naive
    assert bits_from_cells(set(cells.tolist())) == naive
    assert bits_from_cells(iter(cells.tolist())) == naive
    assert bits_from_cells([]) == 0
    assert set(cells_of_bits(naive).tolist()) == set(cells.tolist())
    with pytest.raises(GridError, match="-3"):
        bits_from_cells([4, -3])


def test_union_suffix_matches_naive():
    rng = np.random.default_rng(3)
    bits = [int(rng.integers(0, 2**62)) << int(rng.integers(0, 300)) for _ in range(40)]
    out = union_suffix(bits)
    for k in range(len(bits)):
        naive = 0
        for b in bits[k:]:
            naive |= b
        assert out[k] == naive
    assert union_suffix([]) == []


def test_union_prefix_and_except_match_naive():
    rng = np.random.default_rng(7)
    bits = [1 << int(c) for c in rng.integers(0, 200, size=30)]
    pre, exc = union_prefix(bits), union_except(bits)
    for k in range(len(bits)):
        p = e = 0
        for j, b in enumerate(bits):
            p |= b if j <= k else 0
            e |= b if j != k else 0
        assert pre[k] == p and exc[k] == e
    assert union_except([5]) == [0] and union_except([]) == [] and union_prefix([]) == []
    # bodies that share cells: a cell of k's own is in out[k] only if another body has it too
    overlapping = [int(b) for b in rng.integers(1, 1 << 40, size=9)]
    for k, e in enumerate(union_except(overlapping)):
        naive = 0
        for j, b in enumerate(overlapping):
            naive |= b if j != k else 0
        assert e == naive


# --------------------------------------------------------------------------- rasterising

def test_axis_aligned_body_on_cell_lines_covers_only_its_cells():
    g = Grid(0.0, 0.0, 1.0, 10, 10)
    shape = VehicleShape(front_m=3.0, rear_m=1.0, half_width_m=1.0)
    for heading, expect in ((0.0, {(ix, iy) for ix in range(3, 7) for iy in range(4, 6)}),
                            (math.pi / 2, {(ix, iy) for ix in range(3, 5) for iy in range(4, 8)}),
                            (math.pi, {(ix, iy) for ix in range(1, 5) for iy in range(4, 6)}),
                            (-math.pi / 2, {(ix, iy) for ix in range(3, 5) for iy in range(2, 6)})):
        bits = g.bits_of_bodies(np.array([[4.0, 5.0, heading]]), shape)[0]
        got = {(c % g.nx, c // g.nx) for c in cells_of_bits(bits).tolist()}
        assert got == expect, heading


def test_touching_edge_or_corner_does_not_count():
    g = Grid(0.0, 0.0, 1.0, 6, 6)
    square = np.array([[1.0, 1.0], [3.0, 1.0], [3.0, 3.0], [1.0, 3.0]])
    assert g.cells_of_polygon(square).tolist() == [7, 8, 13, 14]
    # A diamond whose left vertex touches x = 2 exactly covers nothing left of that line.
    diamond = np.array([[2.0, 2.5], [3.0, 1.5], [4.0, 2.5], [3.0, 3.5]])
    cells = set(g.cells_of_polygon(diamond).tolist())
    assert cells == oracle_cells(g, diamond)
    assert all(c % g.nx >= 2 for c in cells)
    # A triangle touching the corner (2, 2) from the lower left does not cover cell (2, 2).
    tri = np.array([[0.5, 0.5], [2.0, 0.5], [2.0, 2.0]])
    assert 2 * g.nx + 2 not in set(g.cells_of_polygon(tri).tolist())
    assert set(g.cells_of_polygon(tri).tolist()) == oracle_cells(g, tri)


def test_parked_car_covers_exactly_its_spot(lot, grid, shape):
    for spot in lot.spots:
        spot_cells = set(grid.cells_of_polygon(spot.rect.corners()).tolist())
        assert len(spot_cells) == 15
        assert spot_cells == oracle_cells(grid, spot.rect.corners())
        d = shape.center_offset_m
        poses = np.array([[spot.x_center, spot.y_center - d, math.pi / 2],    # facing +y
                          [spot.x_center, spot.y_center + d, -math.pi / 2]])  # facing -y
        for bits in grid.bits_of_bodies(poses, shape):
            assert set(cells_of_bits(bits).tolist()) == spot_cells, spot


def test_random_polygons_match_oracle():
    g = Grid(-5.0, -5.0, 1.0, 10, 10)
    rng = np.random.default_rng(4)
    for _ in range(150):
        c = rng.uniform(-6, 6, size=2)
        k = int(rng.integers(3, 8))
        ang = np.sort(rng.uniform(0, 2 * math.pi, size=k))
        r = rng.uniform(0.2, 3.0)
        poly = np.stack([c[0] + r * np.cos(ang), c[1] + r * np.sin(ang)], axis=1)
        assert set(g.cells_of_polygon(poly).tolist()) == oracle_cells(g, poly)
        assert g.bits_of_polygon(poly) == bits_from_cells(oracle_cells(g, poly))


def test_rotated_bodies_in_the_u_turn_match_oracle(lot, grid, shape):
    for path in lot.lanes:
        s = np.linspace(60.0, 66.0 + path.pieces[1].length * 2 + 8.0, 97)
        x, y, h = path.pose_at(s)
        poses = np.stack([x, y, h], axis=1)
        for pose, bits in zip(poses, grid.bits_of_bodies(poses, shape)):
            assert set(cells_of_bits(bits).tolist()) == oracle_cells(grid, body_poly(pose, shape))


def test_maneuver_like_poses_match_oracle(lot, grid, shape):
    rng = np.random.default_rng(5)
    spot = lot.spots[30]
    poses = np.stack([rng.uniform(spot.x_center - 6, spot.x_center + 6, 120),
                      rng.uniform(spot.y_center - 8, spot.y_center + 3, 120),
                      rng.uniform(-math.pi, math.pi, 120)], axis=1)
    for pose, bits in zip(poses, grid.bits_of_bodies(poses, shape)):
        assert set(cells_of_bits(bits).tolist()) == oracle_cells(grid, body_poly(pose, shape))


def test_parts_outside_the_grid_are_dropped(shape):
    g = Grid(0.0, 0.0, 1.0, 4, 4)
    poses = np.array([[-0.5, 2.0, 0.0],      # rear hangs out to the left
                      [-20.0, -20.0, 0.3]])  # entirely outside
    a, b = g.bits_of_bodies(poses, shape)
    assert a == bits_from_cells(oracle_cells(g, body_poly(poses[0], shape)))
    assert a and a >> g.n_cells == 0
    assert b == 0


def test_bad_poses_and_polygons_are_rejected(grid, shape):
    with pytest.raises(GridError, match=r"\(4,\)"):
        grid.bits_of_bodies(np.zeros(4), shape)
    with pytest.raises(GridError, match="nan"):
        grid.bits_of_bodies(np.array([[0.0, float("nan"), 0.0]]), shape)
    with pytest.raises(GridError, match=r"\(2, 2\)"):
        grid.cells_of_polygon(np.zeros((2, 2)))


# --------------------------------------------------------------------------- lane tables

@pytest.mark.parametrize("ds", [0.05, 0.1])
def test_path_body_contains_exact_body_within_interval(lot, grid, shape, ds):
    """Over the U-turn (and the straights around it) for both lanes: every exact body at 21
    sub-samples of an interval is inside body(i), and so is the union of the end bodies."""
    for path in lot.lanes:
        turn_end = 66.0 + sum(p.length for p in path.pieces[1:-1])
        table = PathFootprints(grid, path, shape, 62.0, turn_end + 4.0, ds)
        sub = np.linspace(-0.5, 0.5, 21)
        s = (table.s[:, None] + ds * sub[None, :]).ravel()
        x, y, h = path.pose_at(s)
        exact = grid.bits_of_bodies(np.stack([x, y, h], axis=1), shape)
        for i in range(len(table)):
            b = table.body(i)
            for e in exact[21 * i: 21 * i + 21]:
                assert e & ~b == 0, (path.lane, float(table.s[i]))


def test_path_body_on_straight_is_tight(lot, grid, shape):
    """On a straight piece the body is exactly the union of the end bodies (no growth)."""
    path = lot.lane(LaneId.LEFT)
    table = PathFootprints(grid, path, shape, 10.0, 20.0, 0.1)
    for i in range(len(table)):
        s0, s1 = table.s[i] - 0.05, table.s[i] + 0.05
        x, y, h = path.pose_at(np.array([s0, s1]))
        a, b = grid.bits_of_bodies(np.stack([x, y, h], axis=1), shape)
        assert table.body(i) == a | b


def test_path_table_covers_approach(lot, grid, shape):
    path = lot.lane(LaneId.RIGHT)
    table = PathFootprints(grid, path, shape, -15.0, 0.0, 0.1)
    assert table.s[0] == -15.0 and table.s[-1] >= 0.0
    # At s = -15 the body (rear axle at x = -48) reaches x = -44.3: the cell column x in [-45, -44].
    cells = cells_of_bits(table.body(0))
    assert len(cells) and set((cells % grid.nx).tolist()) == {0}


def test_index_nearest_and_clipped(lot, grid, shape):
    table = PathFootprints(grid, lot.lane(LaneId.LEFT), shape, 0.0, 10.0, 0.1)
    assert len(table) == 101
    assert table.index(0.0) == 0 and table.index(0.04) == 0 and table.index(0.06) == 1
    assert table.index(5.0) == 50 and table.index(-3.0) == 0 and table.index(99.0) == 100
    with pytest.raises(GridError, match="nan"):
        table.index(float("nan"))


def test_reach_equals_naive_union(lot, grid, shape):
    table = PathFootprints(grid, lot.lane(LaneId.RIGHT), shape, 50.0, 120.0, 0.1)
    rng = np.random.default_rng(6)
    pairs = [(0, 0), (0, len(table) - 1), (3, 258), (3, 259), (10, 700)]
    for _ in range(200):
        i = int(rng.integers(0, len(table)))
        j = min(len(table) - 1, i + int(rng.integers(0, 300)))
        pairs.append((i, j))
    for i, j in pairs:
        naive = 0
        for k in range(i, j + 1):
            naive |= table.body(k)
        assert table.reach(i, j) == naive, (i, j)
    with pytest.raises(GridError, match=r"reach\(5, 4\)"):
        table.reach(5, 4)
    with pytest.raises(GridError, match=str(len(table))):
        table.reach(0, len(table))


def test_queue_reach_is_d_of_eq5(cfg, lot, grid, shape):
    horizon = preview_distance_m(cfg.grid.preview_steps, cfg.timing.v_ref_mps, cfg.timing.dt_s)
    assert horizon == pytest.approx(6.0)
    tables = lane_footprints(grid, lot, shape, cfg.grid.footprint_s_min_m, cfg.grid.footprint_ds_m)
    t = tables[LaneId.LEFT]
    assert t.queue_reach(20.0, horizon, 100.0) == t.reach(t.index(20.0), t.index(26.0))
    assert t.queue_reach(20.0, horizon, 23.0) == t.reach(t.index(20.0), t.index(23.0))
    # D contains the body now and the body 6 m ahead, and covers cells neither body does.
    x, y, h = t.path.pose_at(np.array([20.0, 26.0]))
    now, ahead = grid.bits_of_bodies(np.stack([x, y, h], axis=1), shape)
    d = t.queue_reach(20.0, horizon, 100.0)
    assert now & ~d == 0 and ahead & ~d == 0 and d & ~(now | ahead)
    assert tables[LaneId.RIGHT].s[-1] >= lot.lane(LaneId.RIGHT).length


def test_body_and_reach_is_body_and_reach_of_the_indices(cfg, lot, grid, shape):
    tables = lane_footprints(grid, lot, shape, cfg.grid.footprint_s_min_m, cfg.grid.footprint_ds_m)
    rng = np.random.default_rng(3)
    for t in tables.values():
        # spans from a single entry to beyond the sparse table's levels, and both table ends
        for s, length in [(t.s_min - 5.0, 2.0), (t.s[-1], 0.0), *zip(rng.uniform(t.s_min, t.s[-1], 200),
                                                                        rng.choice([0.0, 0.04, 6.0, 30.0], 200))]:
            i, j = t.index(s), t.index(s + length)
            assert t.body_and_reach(s, s + length) == (t.body(i), t.reach(i, j)), (s, length)
        with pytest.raises(GridError, match="nan"):
            t.body_and_reach(float("nan"), 0.0)


def test_path_table_rejects_bad_ranges(lot, grid, shape):
    path = lot.lane(LaneId.LEFT)
    with pytest.raises(GridError, match="ds = 0"):
        PathFootprints(grid, path, shape, 0.0, 1.0, 0.0)
    with pytest.raises(GridError, match="s_max = -1"):
        PathFootprints(grid, path, shape, 0.0, -1.0, 0.1)


# --------------------------------------------------------------------------- maneuver tables

def test_maneuver_footprints_body_and_remaining(lot, grid, shape):
    spot = lot.spot_at(lot.spots[0].section, 3, 0)
    # A reverse-parking-like sweep: from the lane into the spot with the heading turning 90 deg.
    n = 66
    t = np.linspace(0.0, 1.0, n)
    x = spot.x_center + 6.0 * (1 - t) ** 2
    y = (spot.y_center - 4.5) * (1 - t) + (spot.y_center + shape.center_offset_m - 0.0) * t
    h = -math.pi / 2 * t
    poses = np.stack([x, y, h], axis=1)
    m = ManeuverFootprints(grid, poses, shape)
    assert len(m) == n and m.body == grid.bits_of_bodies(poses, shape)
    for k in (0, 17, n - 1):
        assert set(cells_of_bits(m.body[k]).tolist()) == oracle_cells(grid, body_poly(poses[k], shape))
        naive = 0
        for b in m.body[k:]:
            naive |= b
        assert m.remaining[k] == naive
    assert m.remaining[-1] == m.body[-1]
    with pytest.raises(GridError, match=r"\(0, 3\)|at least one"):
        ManeuverFootprints(grid, np.zeros((0, 3)), shape)


def test_path_body_contains_exact_body_on_fine_grid_with_long_intervals(lot, shape):
    """On a 0.25 m grid with ds = 0.5 m the union of the two end bodies misses cells in the
    U-turn (the outer front corner swings out between them); body(i) must not."""
    g = Grid.for_lot(lot, 0.25)
    path = lot.lane(LaneId.RIGHT)
    turn_end = 66.0 + sum(p.length for p in path.pieces[1:-1])
    ds = 0.5
    table = PathFootprints(g, path, shape, 64.0, turn_end + 2.0, ds)
    sub = np.linspace(-0.5, 0.5, 41)
    s = (table.s[:, None] + ds * sub[None, :]).ravel()
    x, y, h = path.pose_at(s)
    exact = g.bits_of_bodies(np.stack([x, y, h], axis=1), shape)
    naive_misses = 0
    for i in range(len(table)):
        inside = exact[41 * i: 41 * i + 41]
        swept = 0
        for e in inside:
            swept |= e
        assert swept & ~table.body(i) == 0, float(table.s[i])
        naive_misses += swept & ~(inside[0] | inside[-1]) != 0
    assert naive_misses > 0  # the case is a real test of the construction


def test_config_rejects_bad_footprint_spacing(cfg):
    with pytest.raises(ConfigError, match="grid.footprint_ds_m"):
        cfg.with_overrides(grid={"footprint_ds_m": 0.0})
