"""The scenario's pure parts: the lot's frame, the queue's chain, the placement geometry, the config section."""

from __future__ import annotations

import math

import numpy as np
import pytest

from fleetpark_cosim.config import ConfigError, load_config, to_dict
from fleetpark_cosim.paths import CONFIG_DIR, DEFAULT_CONFIG
from fleetpark_cosim.sumo.frame import LotFrame
from fleetpark_cosim.scenario.measures import SpillbackLog
from fleetpark_cosim.scenario.placement import beyond, leaving_direction, rounded, segment_distances
from fleetpark_cosim.sumo.convert import heading_to_sumo_angle


@pytest.mark.parametrize("rotation", [0.0, 30.0, 90.0, -135.0])
def test_the_frame_maps_poses_there_and_back(rotation: float) -> None:
    frame = LotFrame(298.0, -41.5, rotation)
    rng = np.random.default_rng(3)
    for x, y, heading in rng.uniform([-80, -20, -math.pi], [80, 40, math.pi], size=(50, 3)):
        angle = float(heading_to_sumo_angle(heading))
        nx, ny, na = frame.sumo_to_net(x, y, angle)
        # the network's compass angle is the heading turned by the rotation
        assert na == pytest.approx(float(heading_to_sumo_angle(frame.heading_to_net(heading))), abs=1e-9)
        # distances are kept, and the way back is exact to rounding
        assert math.hypot(nx - frame.x_m, ny - frame.y_m) == pytest.approx(math.hypot(x, y))
        bx, by, ba = frame.sumo_to_lot(nx, ny, na)
        assert (bx, by) == pytest.approx((x, y), abs=1e-9)
        assert (ba - angle + 180.0) % 360.0 - 180.0 == pytest.approx(0.0, abs=1e-9)


def test_a_quarter_turn_points_the_lots_x_axis_north() -> None:
    frame = LotFrame(10.0, 20.0, 90.0)
    assert frame.point_to_net(1.0, 0.0) == pytest.approx((10.0, 21.0))
    assert frame.sumo_to_net(0.0, 0.0, 90.0)[2] == pytest.approx(0.0)  # east in the lot is north
    assert LotFrame().is_identity and not frame.is_identity


def test_the_queue_is_the_chain_of_halting_vehicles_from_the_gate() -> None:
    log = SpillbackLog(gap_m=30.0, body_m=4.7, takeover_m=7.0)
    # a chain from the takeover line back into a street, then a vehicle too far behind to belong to it
    # (a front 30 m or less behind the back of the one before still belongs to it)
    log.sample(1.0, [(7.0, "approach"), (14.2, "approach"), (21.4, "approach"), (50.0, "lot_access"),
                     (80.0, "B0B1"), (200.0, "A0B0"), (100.0, ":B1_3")])
    t, length, n, edges = log.rows[-1]
    assert (n, length) == (6, pytest.approx(100.0 + 4.7))
    assert edges.split() == ["approach", "lot_access", "B0B1"]   # junction-internal lanes left out
    # no halting vehicle near the gate: no queue, even if vehicles halt further back (a red light)
    log.sample(2.0, [(80.0, "B0B1"), (87.2, "B0B1")])
    assert log.rows[-1][1:3] == (0.0, 0)
    assert log.max_queue_m() == pytest.approx(104.7) and log.edges == {"approach", "lot_access", "B0B1"}


def test_segment_distances_are_zero_where_segments_cross() -> None:
    p0, p1 = np.array([[-5.0, 2.0], [-5.0, 8.0]]), np.array([[15.0, 2.0], [15.0, 8.0]])
    q0, q1 = np.array([[0.0, 0.0]]), np.array([[0.0, 5.0]])
    d = segment_distances(p0, p1, q0, q1)
    assert d[0, 0] == 0.0                              # crosses it
    assert d[1, 0] == pytest.approx(3.0)               # passes 3 m above its end


def test_a_rounded_corner_is_an_arc_tangent_to_both_legs() -> None:
    pts = np.array(rounded([(0.0, 0.0), (20.0, 0.0), (20.0, 20.0)], 10.0, 3.0))
    centre = np.array([10.0, 10.0])                    # radius 10 fits: each leg is 20 m
    arc = pts[1:-1]
    assert np.allclose(np.hypot(*(arc - centre).T), 10.0)
    assert np.allclose(arc[0], (10.0, 0.0)) and np.allclose(arc[-1], (20.0, 10.0))
    # legs too short for the radius: a smaller one; too short for the least radius: none
    tight = np.array(rounded([(0.0, 0.0), (4.0, 0.0), (4.0, 4.0)], 10.0, 3.0))
    assert np.allclose(np.hypot(*(tight[1:-1] - (0.0, 4.0)).T), 4.0)
    assert rounded([(0.0, 0.0), (2.0, 0.0), (2.0, 2.0)], 10.0, 3.0) is None


def test_the_roads_leave_between_the_streets_towards_the_lot() -> None:
    legs = [0.0, math.pi / 2, math.pi, -math.pi / 2, 0.0, math.pi]   # a cross, each street both ways
    assert leaving_direction(legs, math.radians(30.0)) == pytest.approx(math.radians(45.0))
    assert leaving_direction(legs, math.radians(200.0)) == pytest.approx(math.radians(225.0))
    # a narrow gap (20 degrees) is passed over for the nearest wide one
    narrow = [0.0, math.radians(20.0), math.pi]
    assert leaving_direction(narrow, math.radians(10.0)) == pytest.approx(math.radians(100.0))


def test_beyond_cuts_a_polyline_where_it_leaves_a_circle() -> None:
    out = beyond(np.array([[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]]), np.zeros(2), 5.0)
    assert np.allclose(out, [[5.0, 0.0], [10.0, 0.0], [10.0, 10.0]])


def test_a_lot_alone_has_no_scenario_section_in_its_summary_config() -> None:
    assert "scenario" not in to_dict(load_config(DEFAULT_CONFIG))
    town = load_config(CONFIG_DIR / "town.toml")
    assert to_dict(town)["scenario"]["junction"] == "B1"
    assert town.with_overrides(arrivals={"vehicles": 10}).scenario == town.scenario


def test_a_scenario_config_with_sumos_own_parking_is_refused() -> None:
    with pytest.raises(ConfigError, match="policy.name"):
        load_config(CONFIG_DIR / "town.toml").with_overrides(policy={"name": "sumo"})


def test_two_lots_split_the_fleet_by_share_or_by_the_nearest_lot() -> None:
    from fleetpark_cosim.context import context_for
    from fleetpark_cosim.scenario.lots import split_vehicles
    from fleetpark_cosim.scenario.prepare import prepare_scenario

    assert split_vehicles(48, [1.0, 1.0]) == [24, 24] and split_vehicles(10, [2.0, 1.0]) == [7, 3]
    cfg = load_config(CONFIG_DIR / "town_two_lots.toml")
    by_share = prepare_scenario(cfg, context_for(cfg).lot)
    assert [c.arrivals.vehicles for c in by_share.configs] == [24, 24]
    assert [c.arrivals.mean_headway_s for c in by_share.configs] == [12.0, 12.0]   # 6 s thinned by half
    assert by_share.configs[1].run.seed != by_share.configs[0].run.seed == cfg.run.seed
    nearest = prepare_scenario(cfg.with_overrides(scenario={"assign": "nearest"}), context_for(cfg).lot)
    # the north-east corner (D3C3, 362 m against 719 m) goes to C2; A0B0 (375 against 733 m) and A3A2
    # (547 against 561 m) to B1, and D0D1 too (556 m to either: a tie goes to the earlier lot)
    assert [[e for e, _ in per] for per in nearest.lot_origins] == [["A0B0", "A3A2", "D0D1"], ["D3C3"]]
    assert [c.arrivals.vehicles for c in nearest.configs] == [36, 12]
