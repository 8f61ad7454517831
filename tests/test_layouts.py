"""Every committed lot: its geometry, its reachability from the lanes, and a bad description's error."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from fleetpark_cosim.agents import queue_reference_offset
from fleetpark_cosim.config import ConfigError, load_config
from fleetpark_cosim.context import context_for
from fleetpark_cosim.controller import maneuver_start_s
from fleetpark_cosim.geometry import body_corners, polygons_overlap, wrap_angle
from fleetpark_cosim.layout import LaneId, build_lot
from fleetpark_cosim.maneuvers import ManeuverCase, place_maneuver
from fleetpark_cosim.layout import ParkPose
from fleetpark_cosim.paths import DEFAULT_CONFIG

CONFIGS = Path(DEFAULT_CONFIG).parent
LAYOUTS = ["paper.toml", "serpentine.toml", "single_aisle.toml", "paper_30.toml"]


def rect_corners(r) -> np.ndarray:
    return np.array([[r.x_min, r.y_min], [r.x_max, r.y_min], [r.x_max, r.y_max], [r.x_min, r.y_max]])


@pytest.fixture(scope="module", params=LAYOUTS)
def layout(request):
    cfg = load_config(CONFIGS / request.param)
    return cfg, build_lot(cfg.lot)


def test_spots_overlap_neither_each_other_nor_the_lanes(layout) -> None:
    cfg, lot = layout
    assert len(lot.spots) == cfg.lot.n_spots
    corners = [rect_corners(s.rect) for s in lot.spots]
    for i in range(len(corners)):
        for j in range(i + 1, len(corners)):
            assert not polygons_overlap(corners[i], corners[j]), (lot.spots[i], lot.spots[j])
    w = cfg.lot.lane_width_m
    for aisle in lot.aisles:  # the two lanes of every aisle: a band 2 w wide along its length
        band = np.array([[aisle.x_low, aisle.center_y - w], [aisle.x_high, aisle.center_y - w],
                         [aisle.x_high, aisle.center_y + w], [aisle.x_low, aisle.center_y + w]])
        assert not any(polygons_overlap(band, c) for c in corners), aisle.section


def test_lane_paths_are_continuous_in_position_and_heading(layout) -> None:
    _, lot = layout
    for path in lot.lanes:
        joints = np.cumsum([p.length for p in path.pieces])[:-1]
        for s in joints:
            x, y, h = path.pose_at(np.array([s - 1e-7, s + 1e-7]))
            assert math.hypot(x[1] - x[0], y[1] - y[0]) < 1e-6, (path.lane, s)
            assert abs(wrap_angle(h[1] - h[0])) < 1e-6, (path.lane, s)
        # the lane passes every aisle along its driving direction, at its side's offset
        for aisle in lot.aisles:
            s0, s1 = path.aisle_span(aisle.section)
            x, y, h = path.pose_at(np.array([s0, s1]))
            np.testing.assert_allclose(x, [aisle.x_start, aisle.x_end], atol=1e-9)
            np.testing.assert_allclose(y, aisle.center_y + aisle.direction * aisle.lane_offset(path.lane), atol=1e-9)


def test_every_spot_that_may_be_free_is_reached_by_a_maneuver_from_its_lane(layout) -> None:
    cfg, lot = layout
    ctx = context_for(cfg)
    ref = queue_reference_offset(cfg)
    shape = cfg.vehicle.shape
    b = lot.bounds
    checked = 0
    for spot in lot.spots:
        if spot.spot_id in lot.always_occupied:
            continue
        for lane in LaneId:
            path = lot.lane(lane)
            s_start = maneuver_start_s(lot, lane, spot, cfg.maneuvers.start_offset_m, ref)
            x, y, h = (float(v[0]) for v in path.pose_at(s_start))
            queue_pose = (x - ref * math.cos(h), y - ref * math.sin(h), h)
            for pose in ParkPose:
                m = ctx.maneuvers.library.get(ManeuverCase(lane, spot.row_side(lane), pose))
                world = place_maneuver(m, lot, spot)
                # the maneuver starts where the lane leaves the vehicle, and ends in the spot
                np.testing.assert_allclose(world[0, :2], queue_pose[:2], atol=1e-9)
                assert abs(wrap_angle(world[0, 2] - queue_pose[2])) < 1e-9
                end = body_corners(world[-1, 0], world[-1, 1], world[-1, 2], shape)
                r = spot.rect
                assert (end[:, 0] >= r.x_min - 1e-6).all() and (end[:, 0] <= r.x_max + 1e-6).all()
                assert (end[:, 1] >= r.y_min - 1e-6).all() and (end[:, 1] <= r.y_max + 1e-6).all()
                bodies = body_corners(world[:, 0], world[:, 1], world[:, 2], shape)
                assert bodies[..., 0].min() >= b.x_min and bodies[..., 0].max() <= b.x_max
                assert bodies[..., 1].min() >= b.y_min and bodies[..., 1].max() <= b.y_max
                checked += 1
    assert checked == 4 * (len(lot.spots) - len(lot.always_occupied))


def test_a_spot_after_a_u_turn_must_be_listed_as_occupied() -> None:
    cfg = load_config(DEFAULT_CONFIG)
    cfg = cfg.with_overrides(lot={"always_occupied": []})
    with pytest.raises(ConfigError, match=r'lot.always_occupied: 4 spots cannot be reached .*"far", X = 20, Y = 0'):
        context_for(cfg)


def _cli_error(tmp_path: Path, lot_toml: str) -> subprocess.CompletedProcess:
    cfg = tmp_path / "bad.toml"
    cfg.write_text(lot_toml)
    return subprocess.run([sys.executable, "-m", "fleetpark_cosim.cli", "run", "--config", str(cfg),
                           "--out", str(tmp_path / "out")], capture_output=True, text=True)


SERPENTINE = (CONFIGS / "serpentine.toml").read_text()


@pytest.mark.parametrize("change,needle", [
    # turns that cannot join their aisles: a radius too large for the gap between them
    (("inner_radius_m = 4.0\nouter_radius_m = 7.0", "inner_radius_m = 7.0\nouter_radius_m = 10.0", 1),
     "lot.turns[0]: radii 7.0 / 10.0 m cannot join aisles 'south' and 'middle', 16 m apart"),
    # spots that overlap: the middle aisle's rows run into the south aisle's
    (("center_y_m = 16.0", "center_y_m = 12.0", 1), "lot.aisles[1].center_y_m: 12.0 m puts aisle 'middle'"),
    # an entrance that leads nowhere: no aisle has a row of spots
    (("columns = 20\n", "columns = 20\nrows = []\n", 3), "lot.aisles: no aisle has a row of spots"),
    # rows too shallow for the vehicle
    (("spot_depth_m = 5.0", "spot_depth_m = 4.5", 1), "lot.spot_depth_m: 4.5 m spot is not deeper than the 4.7 m"),
    # a turn too many
    (("[[lot.turns]]", "[[lot.turns]]\n[[lot.turns]]", 1), "lot.turns: 3 turns for 3 aisles"),
])
def test_a_bad_layout_is_one_line_naming_the_value(tmp_path, change, needle) -> None:
    old, new, count = change
    assert SERPENTINE.count(old) >= count
    result = _cli_error(tmp_path, SERPENTINE.replace(old, new, count))
    assert result.returncode == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0], result.stderr
    assert not (tmp_path / "out").exists()
