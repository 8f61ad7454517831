"""The libsumo bridge with the real SUMO: insertion, the outside queue, take-over and placement."""

from __future__ import annotations

import math

import libsumo
import pytest

from fleetpark_cosim.config import ConfigError, load_config
from fleetpark_cosim.agents import queue_reference_offset
from fleetpark_cosim.geometry import Pose2D
from fleetpark_cosim.layout import LaneId, build_lot
from fleetpark_cosim.paths import DEFAULT_CONFIG
from fleetpark_cosim.sumo.adapter import SumoAdapter
from fleetpark_cosim.sumo.bridge import Arrival, open_lot_sumo
from fleetpark_cosim.sumo.network import ensure_network

POS_TOL_M = 1e-3


@pytest.fixture(scope="module")
def setup():
    cfg = load_config(DEFAULT_CONFIG)
    lot = build_lot(cfg.lot)
    return cfg, lot, ensure_network(cfg, lot)


def _same_pose(a: Pose2D, b: Pose2D) -> bool:
    return (math.hypot(a.x - b.x, a.y - b.y) < POS_TOL_M
            and abs(math.remainder(a.heading - b.heading, 2 * math.pi)) < 1e-6)


def _assert_no_sumo_warnings(bridge: SumoAdapter, capfd) -> None:
    """Once closed: SUMO warned about nothing but the expected (sumo/messages.py)."""
    err = capfd.readouterr().err
    assert "Warning" not in err, err
    assert bridge.unexpected_warnings == []


def _hold_first_and_queue(cfg, lot, net, arrivals, steps):
    """Take over the first vehicle at the takeover line and hold it there; SUMO queues the rest."""
    bridge = open_lot_sumo(cfg, lot, net, arrivals, seed=3)
    held: dict[str, Pose2D] = {}
    for _ in range(steps):
        bridge.step()
        for av in bridge.approaching():
            if av.vehicle_id == arrivals[0].vehicle_id and av.front_to_gate_m <= cfg.lot.takeover_before_gate_m:
                bridge.take_over(av.vehicle_id)
                held[av.vehicle_id] = av.pose
        for vid, pose in held.items():
            bridge.place(vid, pose, on_lane=True)
    return bridge, held


@pytest.mark.sumo
def test_arrivals_queue_in_their_lanes_behind_a_held_vehicle(setup) -> None:
    cfg, lot, net = setup
    lanes = [LaneId.LEFT, LaneId.LEFT, LaneId.RIGHT, LaneId.LEFT, LaneId.RIGHT, LaneId.LEFT]
    arrivals = [Arrival(f"q{i}", round(0.1 + 0.5 * i, 1), lane) for i, lane in enumerate(lanes)]
    bridge, held = _hold_first_and_queue(cfg, lot, net, arrivals, steps=400)
    try:
        outside = bridge.approaching()
        assert [v.vehicle_id for v in outside if v.vehicle_id in held] == []
        by_id = {v.vehicle_id: v for v in outside}
        assert set(by_id) == {a.vehicle_id for a in arrivals[1:]}
        # everyone stays in the lane it arrived in (SUMO lane 1 = inner, 0 = outer)
        for a in arrivals[1:]:
            assert libsumo.vehicle.getLaneIndex(a.vehicle_id) == (1 if a.lane is LaneId.LEFT else 0)
            v = by_id[a.vehicle_id]
            assert _same_pose(v.pose, bridge.pose_of(a.vehicle_id))  # what SUMO itself reports
            if v.front_to_gate_m > 0:  # on the approach: on the lane's centre line, heading +x
                assert v.pose.y == pytest.approx(1.5 if a.lane is LaneId.LEFT else -1.5, abs=1e-6)
                assert v.pose.heading == pytest.approx(0.0, abs=1e-9)
                assert v.pose.x + cfg.vehicle.shape.front_m + v.front_to_gate_m == pytest.approx(cfg.lot.x_start_m)
        inner = [by_id[a.vehicle_id] for a in arrivals[1:] if a.lane is LaneId.LEFT]
        outer = [by_id[a.vehicle_id] for a in arrivals[1:] if a.lane is LaneId.RIGHT]
        # the inner queue stands behind the held vehicle, in arrival order, at least minGap apart
        fronts = [held["q0"].x + cfg.vehicle.shape.front_m] + [v.pose.x + cfg.vehicle.shape.front_m for v in inner]
        gaps = [fronts[i] - cfg.vehicle.length_m - fronts[i + 1] for i in range(len(fronts) - 1)]
        assert all(g >= cfg.sumo.min_gap_m - 0.05 for g in gaps), gaps
        assert all(g <= cfg.sumo.min_gap_m + 1.0 for g in gaps), gaps  # a queue, not scattered cars
        # the outer lane was free: its vehicles drove on into the lot past the gate
        assert all(v.front_to_gate_m < 0 for v in outer)
        c = bridge.counters()
        assert (c.collisions, c.teleports) == (0, 0)
    finally:
        bridge.close()


@pytest.mark.sumo
def test_first_arrival_is_inserted_at_the_gate(setup) -> None:
    cfg, lot, net = setup
    bridge = open_lot_sumo(cfg, lot, net, [Arrival("g0", 0.5, LaneId.RIGHT)], seed=1)
    try:
        seen = []
        for _ in range(6):
            bridge.step()
            seen.append((round(bridge.time_s, 6), [v.front_to_gate_m for v in bridge.approaching()]))
        first = next((t, d) for t, d in seen if d)
        # inserted by the step that starts at its arrival time: seen when that step has ended
        assert first[0] == pytest.approx(0.5 + cfg.timing.dt_s)
        assert 0.0 <= first[1][0] <= cfg.lot.takeover_before_gate_m
    finally:
        bridge.close()


@pytest.mark.sumo
def test_placed_poses_along_the_lane_and_off_the_road_are_what_sumo_reports(setup, capfd) -> None:
    """Two vehicles driven along the inner lane 0.5 m apart (far below minGap) through the U-turn,
    then one maneuvers off the road into a spot beside the lane while the other passes it."""
    cfg, lot, net = setup
    arrivals = [Arrival("a", 0.1, LaneId.LEFT), Arrival("b", 0.2, LaneId.LEFT)]
    bridge = open_lot_sumo(cfg, lot, net, arrivals, seed=5)
    path = lot.lane(LaneId.LEFT)
    shape = cfg.vehicle.shape
    gap = 0.5
    try:
        for _ in range(3):
            bridge.step()
        assert {v.vehicle_id for v in bridge.approaching()} == {"a", "b"}
        for v in bridge.approaching():
            bridge.take_over(v.vehicle_id)
        s_a = -shape.front_m
        ds = cfg.timing.v_ref_mps * cfg.timing.dt_s
        mismatches = []
        s_end = path.length - 20.0
        while s_a < s_end:
            s_b = s_a - shape.length_m - gap
            placed = {}
            for vid, s in (("a", s_a), ("b", s_b)):
                x, y, h = path.pose_at(s)
                placed[vid] = Pose2D(float(x[0]), float(y[0]), float(h[0]))
                bridge.place(vid, placed[vid], on_lane=True)
            bridge.step()
            for vid, pose in placed.items():
                if not _same_pose(bridge.pose_of(vid), pose):
                    mismatches.append((vid, s_a, bridge.pose_of(vid), pose))
            s_a += ds
        assert mismatches == []
        # a leaves the lane: a straight-line sweep from its lane pose into the far-section spot beside it
        spot = min((sp for sp in lot.spots if sp.section == "far" and sp.Y == 0),
                   key=lambda sp: abs(sp.x_center - float(path.pose_at(s_a)[0][0]) + 3.0))
        x0, y0, h0 = (float(v[0]) for v in path.pose_at(s_a))
        goal = Pose2D(spot.x_center, spot.y_center + shape.center_offset_m, -math.pi / 2)  # forward in
        n = 30
        for i in range(1, n + 1):
            f = i / n
            pose_a = Pose2D(x0 + f * (goal.x - x0), y0 + f * (goal.y - y0), h0 + f * (goal.heading - h0))
            bridge.place("a", pose_a, on_lane=False)
            s_b = min(s_b + ds, path.length + 10.0)
            x, y, h = path.pose_at(s_b)
            pose_b = Pose2D(float(x[0]), float(y[0]), float(h[0]))
            bridge.place("b", pose_b, on_lane=True)
            bridge.step()
            assert _same_pose(bridge.pose_of("a"), pose_a)
            assert _same_pose(bridge.pose_of("b"), pose_b)
        assert libsumo.vehicle.getLaneID("a") == ""  # off the road for SUMO
        bridge.place("a", pose_a, on_lane=False)  # the loop places, then removes the parked vehicle
        bridge.remove("a")
        bridge.place("b", pose_b, on_lane=True)
        bridge.step()
        assert "a" not in libsumo.vehicle.getIDList()
        c = bridge.counters()
        assert (c.collisions, c.teleports, c.emergency_stops, c.emergency_braking) == (0, 0, 0, 0)
    finally:
        bridge.close()
    _assert_no_sumo_warnings(bridge, capfd)


@pytest.mark.parametrize("reference", ["rear_axle", "body_center"])
@pytest.mark.parametrize("lane", list(LaneId))
@pytest.mark.sumo
def test_cruising_vehicles_are_where_the_controller_puts_them_without_commands(setup, capfd, lane,
                                                                               reference) -> None:
    """The loop's cheap path: a vehicle that keeps its speed on a straight piece (standing still
    included) is not sent anything, yet SUMO shows it at the controller's pose every step, through
    stops, restarts and the U-turn. The point that follows the lane's centre line is the rear axle
    or, as in the paper scenario, the body centre (rules.queue_reference): then the body is already
    straight while its back is still in the U-turn."""
    cfg, lot, net = setup
    cfg = cfg.with_overrides(rules={"queue_reference": reference})
    offset = queue_reference_offset(cfg)
    bridge = open_lot_sumo(cfg, lot, net, [Arrival("c", 0.1, lane)], seed=2)
    path = lot.lane(lane)
    ds = cfg.timing.v_ref_mps * cfg.timing.dt_s
    try:
        for _ in range(3):
            bridge.step()
        bridge.take_over("c")
        s, k, skipped, mismatches = -cfg.vehicle.shape.front_m, 0, 0, []
        while s < path.length - 10.0:
            moved = 0.0 if k % 40 >= 30 else ds  # drive 30 steps, stand 10
            s += moved
            x, y, h = (float(v[0]) for v in path.pose_at(s))
            pose = Pose2D(x - offset * math.cos(h), y - offset * math.sin(h), h)
            if bridge.keeps_cruising("c", moved):
                skipped += 1
            else:
                bridge.place("c", pose, on_lane=True)
            bridge.step()
            shown = bridge.pose_of("c")
            if not _same_pose(shown, pose):
                mismatches.append((k, s, shown, pose))
            k += 1
        assert mismatches == []
        assert skipped > k / 2  # the fast path did most of the work
        c = bridge.counters()
        assert (c.collisions, c.teleports, c.emergency_stops, c.emergency_braking) == (0, 0, 0, 0)
    finally:
        bridge.close()
    _assert_no_sumo_warnings(bridge, capfd)


@pytest.mark.sumo
def test_overlapping_placed_bodies_are_counted_as_a_collision(setup) -> None:
    """The collision check stays on: bodies placed 1 m into each other are a collision."""
    cfg, lot, net = setup
    bridge = open_lot_sumo(cfg, lot, net, [Arrival("a", 0.1, LaneId.RIGHT), Arrival("b", 0.2, LaneId.RIGHT)], seed=5)
    path = lot.lane(LaneId.RIGHT)
    try:
        for _ in range(3):
            bridge.step()
        for v in bridge.approaching():
            bridge.take_over(v.vehicle_id)
        for k in range(5):
            for vid, s in (("a", 10.0), ("b", 10.0 - cfg.vehicle.length_m + 1.0)):
                x, y, h = path.pose_at(s)
                bridge.place(vid, Pose2D(float(x[0]), float(y[0]), float(h[0])), on_lane=True)
            bridge.step()
        assert bridge.counters().collisions >= 1
    finally:
        bridge.close()


def test_bad_sumo_settings_are_named() -> None:
    cfg = load_config(DEFAULT_CONFIG)
    with pytest.raises(ConfigError, match="sumo.sigma: must be in \\[0, 1\\], got 1.5"):
        cfg.with_overrides(sumo={"sigma": 1.5})
    with pytest.raises(ConfigError, match="sumo.depart_speed_mps"):
        cfg.with_overrides(sumo={"depart_speed_mps": -1.0})
