"""Placement of the committed maneuvers at every spot of the paper lot (both sections, both rows)."""

import math

import numpy as np
import pytest

from fleetpark_cosim.config import load_config
from fleetpark_cosim.geometry import body_corners, polygons_overlap
from fleetpark_cosim.layout import LaneId, ParkPose, RowSide, build_lot
from fleetpark_cosim.maneuvers import ManeuverCase, ManeuverError, ManeuverLibrary, place_maneuver
from fleetpark_cosim.paths import DEFAULT_CONFIG


@pytest.fixture(scope="module")
def world():
    cfg = load_config(DEFAULT_CONFIG)
    return cfg, build_lot(cfg.lot), ManeuverLibrary.load(cfg)


def _neighbours(lot, spot):
    return [s for s in lot.spots if s.section is spot.section and s.Y == spot.Y and abs(s.X - spot.X) == 1]


@pytest.mark.parametrize("lane", list(LaneId))
@pytest.mark.parametrize("pose", list(ParkPose))
def test_every_spot(world, lane, pose):
    cfg, lot, lib = world
    shape = cfg.vehicle.shape
    path = lot.lane(lane)
    for spot in lot.spots:
        if spot.spot_id in lot.always_occupied:
            continue   # never a target; see test_always_occupied_spots_start_in_the_u_turn
        m = lib.get(ManeuverCase(lane, spot.row_side(lane), pose))
        P = place_maneuver(m, lot, spot)
        assert P.shape == (m.n_samples, 3)
        # first pose: on the lane centre line, start_offset before the spot centre, heading along the lane
        s = path.s_of_x_in_aisle(lot.aisle(spot.section), spot.x_center) - cfg.maneuvers.start_offset_m
        x, y, h = (float(a[0]) for a in path.pose_at(s))
        assert P[0, :2] == pytest.approx([x, y], abs=1e-6)
        assert math.cos(P[0, 2] - h) == pytest.approx(1.0, abs=1e-9)
        # last pose: the whole body inside the spot
        r = spot.rect
        last = body_corners(P[-1, 0], P[-1, 1], P[-1, 2], shape)
        assert (last[:, 0] >= r.x_min - 1e-6).all() and (last[:, 0] <= r.x_max + 1e-6).all()
        assert (last[:, 1] >= r.y_min - 1e-6).all() and (last[:, 1] <= r.y_max + 1e-6).all()
        # facing into the spot (forward) or out of it (reverse)
        inward = np.array([spot.x_center, spot.y_center]) - np.array([spot.x_center, y])
        facing = np.array([math.cos(P[-1, 2]), math.sin(P[-1, 2])]) @ (inward / np.linalg.norm(inward))
        assert facing == pytest.approx(1.0 if pose is ParkPose.FORWARD else -1.0, abs=1e-6)
        # no sample's body overlaps a neighbouring spot
        bodies = body_corners(P[:, 0], P[:, 1], P[:, 2], shape)
        for nb in _neighbours(lot, spot):
            corners = nb.rect.corners()
            assert not any(polygons_overlap(b, corners, tol=1e-6) for b in bodies), (spot.spot_id, nb.spot_id)


def test_far_section_is_the_near_one_rotated(world):
    cfg, lot, lib = world
    m = lib.get(ManeuverCase(LaneId.LEFT, RowSide.OWN, ParkPose.REVERSE))
    near = lot.spot_at(lot.aisles[0].section, 5, 0)
    far = lot.spot_at(lot.aisles[1].section, 5, 0)
    a, b = place_maneuver(m, lot, near), place_maneuver(m, lot, far)
    c_near = np.array([near.x_center, lot.aisles[0].center_y])
    c_far = np.array([far.x_center, lot.aisles[1].center_y])
    # rotation by pi about each spot's aisle point
    assert (b[:, :2] - c_far) == pytest.approx(-(a[:, :2] - c_near), abs=1e-9)
    assert b[:, 2] - a[:, 2] == pytest.approx(np.full(len(a), math.pi), abs=1e-12)


def test_wrong_row_is_refused(world):
    cfg, lot, lib = world
    spot = lot.spots[0]
    wrong = RowSide.ACROSS if spot.row_side(LaneId.LEFT) is RowSide.OWN else RowSide.OWN
    with pytest.raises(ManeuverError, match="does not lead into spot"):
        place_maneuver(lib.get(ManeuverCase(LaneId.LEFT, wrong, ParkPose.FORWARD)), lot, spot)


def test_always_occupied_spots_start_in_the_u_turn(world):
    """The paper keeps the far spots right after the U-turn occupied: 6 m before them is still the turn."""
    cfg, lot, lib = world
    aisle_end = lot.aisle("near").x_end
    in_turn = {s.spot_id for s in lot.spots
               if s.x_center - lot.aisle(s.section).direction * cfg.maneuvers.start_offset_m > aisle_end}
    assert in_turn and in_turn == set(lot.always_occupied)
