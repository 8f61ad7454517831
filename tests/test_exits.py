"""Exit maneuvers: the committed exit library passes the parking maneuvers' checks, starts in the spot and
ends on the lane centre line at the lane's heading; a case re-solved from scratch passes too."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fleetpark_cosim.config import load_config
from fleetpark_cosim.geometry import body_corners
from fleetpark_cosim.layout import LaneId, ParkPose, RowSide
from fleetpark_cosim.maneuvers import ALL_CASES, FrameGeometry, ManeuverCase
from fleetpark_cosim.maneuvers.exits import (build_exit_case, check_exit, exit_end_pose, exit_geometry_hash,
                                             load_exits)
from fleetpark_cosim.maneuvers.library import library_geometry_hash
from fleetpark_cosim.paths import CONFIG_DIR

DAY = CONFIG_DIR / "day.toml"


@pytest.fixture(scope="module")
def cfg():
    return load_config(DAY)


@pytest.fixture(scope="module")
def exits(cfg):
    return load_exits(cfg)


def test_every_exit_passes_the_parking_checks(cfg, exits):
    for case in ALL_CASES:
        m = exits.get(case)
        report = check_exit(cfg, m)
        assert report.passed, (case.name, report.failures)
        assert report.substeps >= 10 and report.min_clearance_m >= 0.0 and report.bound_violation <= 1e-6
        assert report.boundary_margin_m >= -1e-9


def test_an_exit_starts_in_its_spot_and_ends_on_the_lane_centre_line_at_its_heading(cfg, exits):
    geo = FrameGeometry.from_config(cfg)
    for case in ALL_CASES:
        m = exits.get(case)
        # the first body lies inside the spot (maneuver frame: x in [-w/2, w/2], y in the row)
        body = body_corners(m.x[0], m.y[0], m.heading[0], geo.shape)
        y_near, y_far = geo.lane_width, geo.lane_width + geo.spot_depth
        ys = body[:, 1] * case.row_sign
        assert np.all(np.abs(body[:, 0]) <= geo.spot_width / 2 + 1e-9), case.name
        assert np.all((ys >= y_near - 1e-9) & (ys <= y_far + 1e-9)), case.name
        # the last pose: on the lane's centre line, heading along the driving direction, standing
        end = exit_end_pose(geo, case, cfg.departures.exit_offset_m)
        assert abs(m.y[-1] - geo.lane_y(case.lane)) < 1e-4 and abs(m.x[-1] - end.x) < 1e-4
        assert abs(math.remainder(m.heading[-1], 2 * math.pi)) < 1e-4
        assert abs(m.v[0]) < 1e-9 and abs(m.v[-1]) < 1e-9


def test_a_forward_parked_car_reverses_out_and_a_reverse_parked_one_drives_out(exits):
    for case in ALL_CASES:
        m = exits.get(case)
        first_motion = m.v[np.abs(m.v) > 1e-3][0]
        assert (first_motion < 0) == (case.pose is ParkPose.FORWARD), case.name


def test_the_exit_library_is_its_own_file_with_its_own_geometry(cfg, exits):
    assert exits.metadata["kind"] == "exit"
    assert exits.metadata["exit_offset_m"] == cfg.departures.exit_offset_m
    assert exits.geometry_hash == exit_geometry_hash(cfg) != library_geometry_hash(cfg)
    other = cfg.with_overrides(departures={"exit_offset_m": 7.0})
    assert exit_geometry_hash(other) != exit_geometry_hash(cfg)


def test_a_case_solved_from_scratch_passes_the_checks(cfg):
    case = ManeuverCase(LaneId.RIGHT, RowSide.ACROSS, ParkPose.REVERSE)
    m = build_exit_case(cfg, case)
    assert m.info.checks.passed, m.info.checks.failures
    assert check_exit(cfg, m).passed
