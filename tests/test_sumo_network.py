"""The built SUMO network against the lot geometry (real netconvert and libsumo)."""

from __future__ import annotations

import json
import math
import re
import libsumo
import numpy as np
import pytest

from fleetpark_cosim.config import load_config
from fleetpark_cosim.layout import LaneId, build_lot
from fleetpark_cosim.paths import DEFAULT_CONFIG
from fleetpark_cosim.sumo.convert import sumo_to_center
from fleetpark_cosim.sumo.network import (NetworkError, build_network, ensure_network, input_hash,
                                          parking_area_id, route_edges, sumo_lane_index, turn_edge)

pytestmark = pytest.mark.sumo  # the fixture builds a network with netconvert; one test runs libsumo

TOL_M = 0.01


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    cfg = load_config(DEFAULT_CONFIG)
    cfg = cfg.with_overrides(sumo={"net_dir": str(tmp_path_factory.mktemp("net"))})
    lot = build_lot(cfg.lot)
    return cfg, lot, ensure_network(cfg, lot)


def _dist_to_polyline(points: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Exact distance of each point to a polyline (segments)."""
    a, b = poly[:-1], poly[1:]
    ab = b - a
    L2 = np.maximum((ab ** 2).sum(axis=1), 1e-18)
    ap = points[:, None, :] - a[None, :, :]
    t = np.clip((ap * ab[None]).sum(axis=2) / L2[None], 0.0, 1.0)
    closest = a[None] + t[..., None] * ab[None]
    return np.sqrt(((points[:, None, :] - closest) ** 2).sum(axis=2)).min(axis=1)


def _lane_shape(lane_id: str) -> np.ndarray:
    return np.array(libsumo.lane.getShape(lane_id), dtype=float)


def test_lane_shapes_follow_the_lane_paths(built) -> None:
    cfg, lot, net = built
    libsumo.start(["sumo", "--net-file", str(net.net), "--no-step-log", "true"])
    try:
        for lane in LaneId:
            path = lot.lane(lane)
            s = np.arange(-cfg.lot.approach_length_m, path.length + cfg.lot.exit_length_m + 0.005, 0.01)
            x, y, _ = path.pose_at(s)
            exact = np.stack([x, y], axis=1)
            k = sumo_lane_index(lane)
            lanes = [f"{e}_{k}" for e in route_edges(lot)]  # the network has no internal lanes
            assert not [i for i in libsumo.lane.getIDList() if i.startswith(":")]
            for lane_id in lanes:
                # every vertex SUMO uses lies on our centre line ...
                assert _dist_to_polyline(_lane_shape(lane_id), exact).max() < TOL_M, lane_id
            # ... and our centre line is covered by SUMO's lane shapes, without gaps
            probe = exact[::50]
            d = np.min([_dist_to_polyline(probe, _lane_shape(lane_id)) for lane_id in lanes], axis=0)
            assert d.max() < TOL_M, lane
            # the U-turn lanes: inner radius 4 m and outer 7 m around (33, 5.5) / (33, 10.5)
            turn = _lane_shape(f"{turn_edge(0)}_{k}")
            radius = cfg.lot.turns[0].inner_radius_m if lane is LaneId.LEFT else cfg.lot.turns[0].outer_radius_m
            low = turn[turn[:, 1] <= 5.5]
            np.testing.assert_allclose(np.hypot(low[:, 0] - 33.0, low[:, 1] - 5.5), radius, atol=TOL_M)
    finally:
        libsumo.close()


def test_parking_areas_hold_every_spot_once(built) -> None:
    _, lot, net = built
    text = net.parking.read_text()
    spaces = re.findall(r'<space x="([-\d.]+)" y="([-\d.]+)" width="3" length="5" angle="([\d.]+)"/>', text)
    assert len(spaces) == text.count("<space ") == len(lot.spots) == 88
    shape = load_config(DEFAULT_CONFIG).vehicle.shape
    centres = set()
    for x, y, angle in spaces:
        # SUMO parks a vehicle with its front bumper at the space and its angle = space angle + 180
        cx, cy, heading = sumo_to_center(float(x), float(y), float(angle) + 180.0, shape)
        centres.add((round(cx, 6), round(cy, 6)))
        assert abs(math.sin(heading)) == pytest.approx(1.0)  # long side along y
    assert centres == {(round(s.x_center, 6), round(s.y_center, 6)) for s in lot.spots}
    assert text.count("<parkingArea ") == 4
    assert f'id="{parking_area_id(lot.spots[0].section, 0)}" lane="lot_near_1"' in text


def test_stamp_skips_rebuild_and_changes_with_the_geometry(built, tmp_path) -> None:
    cfg, lot, net = built
    stamp = json.loads(net.stamp.read_text())
    assert stamp["input_hash"] == input_hash(cfg) == net.input_hash
    before = net.net.stat().st_mtime_ns
    again = ensure_network(cfg, lot)
    assert again == net and net.net.stat().st_mtime_ns == before
    longer = cfg.with_overrides(lot={"approach_length_m": 250.0}, sumo={"net_dir": str(tmp_path)})
    assert input_hash(longer) != input_hash(cfg)
    rebuilt = ensure_network(longer, build_lot(longer.lot))
    assert json.loads(rebuilt.stamp.read_text())["input_hash"] == input_hash(longer)
    assert 'shape="-283,0 -33,0"' in (rebuilt.directory / "lot.edg.xml").read_text()
    # settings the files do not depend on leave the hash alone
    assert input_hash(cfg.with_overrides(lot={"takeover_before_gate_m": 5.0})) == input_hash(cfg)


def test_committed_paper_network_is_current() -> None:
    from conftest import COMMITTED_PAPER_STAMP  # as checked out, before any test rebuilt it

    assert json.loads(COMMITTED_PAPER_STAMP)["input_hash"] == input_hash(load_config(DEFAULT_CONFIG))


def test_unrepresentable_uturn_is_a_clear_error(tmp_path) -> None:
    cfg = load_config(DEFAULT_CONFIG).with_overrides(
        lot={"turns": [{"inner_radius_m": 4.0, "outer_radius_m": 7.5, "area_width_m": 9.0}]})
    with pytest.raises(NetworkError, match=r"lot.turns\[0\].outer_radius_m: 7.5"):
        build_network(cfg, build_lot(cfg.lot), tmp_path)
