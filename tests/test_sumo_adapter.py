"""The SUMO adapter: its state transitions, the straight-piece table, the lot's mapping, and, with the
real SUMO, vehicles it does not control on the same road, takeover from the route, hand-back."""

from __future__ import annotations

import dataclasses
import math

import libsumo
import pytest

from fleetpark_cosim.config import load_config
from fleetpark_cosim.geometry import Pose2D
from fleetpark_cosim.layout import LaneId, build_lot
from fleetpark_cosim.paths import DEFAULT_CONFIG
from fleetpark_cosim.sumo.adapter import (LEGAL_FROM, StraightPiece, StraightPieces, SumoAdapter, Verb,
                                          VehicleState, VehicleStateError, check_transition)
from fleetpark_cosim.sumo.bridge import sumo_command
from fleetpark_cosim.sumo.convert import pose_to_sumo
from fleetpark_cosim.sumo.lot_mapping import build_lot_mapping, road_settings
from fleetpark_cosim.sumo.network import APPROACH_EDGE, EXIT_EDGE, ROUTE_ID, VehicleTypeId, aisle_edge, ensure_network

S = VehicleState


# ---------------------------------------------------------------------- transitions (no SUMO)

@pytest.mark.parametrize("verb, state", [(Verb.PLACE, S.DRIVEN), (Verb.PLACE, S.HANDED_BACK),
                                         (Verb.PLACE, S.REMOVED), (Verb.TAKE_OVER, S.TAKEN_OVER),
                                         (Verb.TAKE_OVER, S.INSERTING), (Verb.HAND_BACK, S.DRIVEN),
                                         (Verb.REMOVE, S.REMOVED), (Verb.REMOVE, S.REMOVING),
                                         (Verb.INSERT, S.DRIVEN)])
def test_an_illegal_transition_names_the_verb_the_vehicle_and_its_state(verb, state) -> None:
    with pytest.raises(VehicleStateError, match=rf"{verb.value}\('v7'\): the vehicle is {state.name}"):
        check_transition("v7", state, verb)


def test_a_vehicle_not_ours_is_refused_by_every_verb() -> None:
    for verb in Verb:
        with pytest.raises(VehicleStateError, match="not a vehicle of ours"):
            check_transition("bg", None, verb)


def test_the_legal_transitions() -> None:
    for state in (S.TAKEN_OVER, S.PLACED, S.ON_LANE, S.CRUISING):
        check_transition("v", state, Verb.PLACE)
        check_transition("v", state, Verb.HAND_BACK)
        check_transition("v", state, Verb.REMOVE)
    for state in (S.DRIVEN, S.HANDED_BACK):
        check_transition("v", state, Verb.TAKE_OVER)
    # a vehicle leaves SUMO once: nothing is legal after REMOVED
    assert all(S.REMOVED not in allowed for allowed in LEGAL_FROM.values())


# ---------------------------------------------------------------------- straight pieces (no SUMO)

def test_along_a_line_the_first_piece_holding_the_position_wins() -> None:
    pieces = StraightPieces([
        StraightPiece("a_0", 0.0, 1.5, 0.0, 100.0, 0.0, 100.0),   # ends at x = 0 (its reference point)
        StraightPiece("b_0", 0.0, 1.5, 0.0, 0.0, 0.0, 30.0),      # starts there
        StraightPiece("c_0", 30.0, -1.5, math.pi, 0.0, 4.7, 30.0),  # back the other way, after a curve
    ])
    assert pieces.locate(-10.0, 1.5, 0.0) == (pieces.pieces[0], 90.0)
    assert pieces.locate(0.0, 1.5, 0.0) == (pieces.pieces[0], 100.0)   # the gate itself: the first piece
    assert pieces.locate(12.5, 1.5, 0.0) == (pieces.pieces[1], 12.5)
    assert pieces.locate(31.0, 1.5, 0.0) is None                       # beyond both
    assert pieces.locate(12.5, 1.5 + 1e-3, 0.0) is None                # beside the centre line
    assert pieces.locate(12.5, 1.5, 0.01) is None                      # turned
    assert pieces.locate(12.5, 1.5, math.pi) is None                   # the wrong way
    assert pieces.locate(20.0, -1.5, math.pi) == (pieces.pieces[2], 10.0)
    assert pieces.locate(28.0, -1.5, -math.pi) is None                 # its back is still on the curve


def test_the_paper_lots_mapping() -> None:
    cfg = load_config(DEFAULT_CONFIG)
    lot = build_lot(cfg.lot)
    m = build_lot_mapping(cfg, lot)
    near, far = (a.section for a in lot.aisles)
    assert [p.lane_id for p in m.pieces] == [f"{e}_{i}" for e in (APPROACH_EDGE, aisle_edge(near), aisle_edge(far),
                                                                  EXIT_EDGE) for i in (1, 0)]
    assert m.sumo_lane(far, LaneId.LEFT) == f"{aisle_edge(far)}_1"
    assert m.aisle_lanes[f"{aisle_edge(near)}_0"] == (near, LaneId.RIGHT)
    assert m.gate.edge_id == aisle_edge(near) and m.gate.pos_m == 0.0
    table = StraightPieces(m.pieces)
    shape = cfg.vehicle.shape
    for lane in LaneId:
        e = m.entrances[lane]
        assert e.entry_pos_m == cfg.lot.approach_length_m - cfg.lot.takeover_before_gate_m
        path = lot.lane(lane)
        # a body along its lane: on the approach, the near aisle, in the U-turn (none), on the far aisle
        for s, lane_id, pos in ((-20.0, APPROACH_EDGE, cfg.lot.approach_length_m - 20.0),
                                (10.0, aisle_edge(near), 10.0), (path.length - 10.0, aisle_edge(far), None)):
            x, y, h = (float(v[0]) for v in path.pose_at(s - shape.front_m))
            hit = table.locate(*pose_to_sumo(Pose2D(x, y, h), shape)[:2], h)
            assert hit is not None and hit[0].lane_id.startswith(lane_id), (lane, s, hit)
            assert hit[0].lane_id.endswith("_1" if lane is LaneId.LEFT else "_0")
            if pos is not None:
                assert hit[1] == pytest.approx(pos)
        x, y, h = (float(v[0]) for v in path.pose_at(path.length / 2))  # the middle of the U-turn
        assert table.locate(*pose_to_sumo(Pose2D(x, y, h), shape)[:2], h) is None


# ---------------------------------------------------------------------- with the real SUMO

@pytest.fixture(scope="module")
def setup():
    cfg = load_config(DEFAULT_CONFIG)
    lot = build_lot(cfg.lot)
    net = ensure_network(cfg, lot)
    return cfg, lot, net, build_lot_mapping(cfg, lot)


def _adapter(cfg, net, mapping, seed: int = 4) -> SumoAdapter:
    return SumoAdapter(sumo_command(cfg, net, seed), road_settings(cfg, mapping))


BG_TYPE = "background"
BG_SPEED = 6.0   # faster than the fleet's v_ref: a type of its own


def _add_background(vid: str, lane_index: int, pos_m: float) -> None:
    """A plain SUMO vehicle on the approach route, of another vType, added behind the adapter's back."""
    if BG_TYPE not in libsumo.vehicletype.getIDList():
        libsumo.vehicletype.copy("DEFAULT_VEHTYPE", BG_TYPE)
        libsumo.vehicletype.setMaxSpeed(BG_TYPE, BG_SPEED)
        libsumo.vehicletype.setImperfection(BG_TYPE, 0.0)
    libsumo.vehicle.add(vid, ROUTE_ID, typeID=BG_TYPE, depart="0", departLane=str(lane_index),
                        departPos=repr(pos_m), departSpeed="max")


@pytest.mark.sumo
def test_vehicles_it_does_not_control_are_left_alone_and_ours_is_taken_over_at_the_line(setup, capfd) -> None:
    """Background traffic on both lanes of the approach, one vehicle just ahead of ours on its lane
    and one behind it: nothing raised, SUMO keeps driving them (type, speed and lane-change modes
    unchanged, free flow at their own speed; the one behind stops behind ours, held at the line,
    by SUMO's car following), and ours is
    taken over with its front at the takeover line, within one step of v_ref."""
    cfg, lot, net, mapping = setup
    line_m = cfg.lot.takeover_before_gate_m
    dt, v_ref = cfg.timing.dt_s, cfg.timing.v_ref_mps
    far_back = dataclasses.replace(mapping.entrances[LaneId.LEFT], entry_pos_m=320.0)  # drives up to the line
    adapter = _adapter(cfg, net, mapping)
    try:
        adapter.insert("ours", far_back, 0.1)
        _add_background("bg_ahead", far_back.lane_index, 340.0)
        _add_background("bg_behind", far_back.lane_index, 280.0)
        _add_background("bg_other", 0, 330.0)
        background = ("bg_ahead", "bg_behind", "bg_other")
        libsumo.vehicle.setLaneChangeMode("bg_behind", 0)  # the test's own choice: it stays in the lane
        lane_change_mode = {vid: libsumo.vehicle.getLaneChangeMode(vid) for vid in background}
        taken: dict[str, float] = {}
        held: Pose2D | None = None
        last_pos = {}
        for k in range(400):
            adapter.step()
            for vid in background:
                if vid not in libsumo.vehicle.getIDList():
                    continue
                assert adapter.state_of(vid) is None
                assert libsumo.vehicle.getTypeID(vid) == BG_TYPE
                assert libsumo.vehicle.getSpeedMode(vid) == 31          # SUMO's default: never set by us
                assert libsumo.vehicle.getLaneChangeMode(vid) == lane_change_mode[vid]
                if vid != "bg_behind" and k > 40:  # free flow: SUMO drives them at their own speed
                    assert libsumo.vehicle.getSpeed(vid) == pytest.approx(BG_SPEED)
                last_pos[vid] = libsumo.vehicle.getDistance(vid)
            assert all(v.vehicle_id == "ours" for v in adapter.approaching())
            for av in adapter.due_for_takeover(line_m + 1e-9):
                assert av.vehicle_id == "ours"
                route_m = libsumo.vehicle.getDrivingDistance("ours", mapping.gate.edge_id, 0.0)
                taken["to_gate"], taken["route"] = av.front_to_gate_m, route_m
                adapter.take_over("ours")
                held = av.pose
            if held is not None:
                adapter.place("ours", held, on_lane=True)
        assert taken, "ours was never due"
        # the front bumper at the takeover line, within one step of v_ref, by SUMO's own route distance
        assert line_m - v_ref * dt - 1e-9 <= taken["route"] <= line_m + 1e-9
        assert taken["to_gate"] == pytest.approx(taken["route"], abs=1e-9)
        shown = adapter.pose_of("ours")
        assert math.hypot(shown.x - held.x, shown.y - held.y) < 1e-3
        assert adapter.state_of("ours") is S.CRUISING   # held on the approach: SUMO keeps it there at speed 0
        # bg_ahead and bg_other drove on past the gate; bg_behind queues behind ours, by SUMO's car following
        assert libsumo.vehicle.getRoadID("bg_behind") == APPROACH_EDGE
        assert libsumo.vehicle.getSpeed("bg_behind") == pytest.approx(0.0, abs=1e-6)
        assert last_pos["bg_ahead"] > 400.0 - 340.0 + 20.0
        c = adapter.counters()
        assert (c.collisions, c.teleports) == (0, 0)
        with pytest.raises(VehicleStateError, match="not a vehicle of ours"):  # placing one needs take_over
            adapter.place("bg_behind", adapter.pose_of("bg_behind"), on_lane=True)
    finally:
        adapter.close()
    assert adapter.unexpected_warnings == []


@pytest.mark.sumo
def test_hand_back_gives_the_vehicle_to_sumo_again_and_verbs_out_of_turn_raise(setup) -> None:
    cfg, lot, net, mapping = setup
    adapter = _adapter(cfg, net, mapping)
    try:
        adapter.insert("a", mapping.entrances[LaneId.RIGHT], 0.1)
        with pytest.raises(VehicleStateError, match=r"place\('a'\): the vehicle is SCHEDULED"):
            adapter.place("a", Pose2D(0.0, 0.0, 0.0), on_lane=False)
        for _ in range(3):
            adapter.step()
        assert adapter.state_of("a") is S.DRIVEN
        with pytest.raises(VehicleStateError, match="DRIVEN"):
            adapter.hand_back("a")
        with pytest.raises(VehicleStateError, match="not a vehicle of ours"):
            adapter.take_over("nobody")
        adapter.take_over("a")
        pose = adapter.pose_of("a")
        for _ in range(5):  # held where it was taken over
            adapter.place("a", pose, on_lane=True)
            adapter.step()
        assert libsumo.vehicle.getTypeID("a") == VehicleTypeId.PLACED.value
        assert libsumo.vehicle.getSpeed("a") == pytest.approx(0.0, abs=1e-9)
        adapter.hand_back("a")
        assert adapter.state_of("a") is S.HANDED_BACK
        for _ in range(10):
            adapter.step()
            assert adapter.due_for_takeover(1e9) == []   # not a takeover candidate any more
        # SUMO drives it again, with its own type and speed mode: it accelerates by itself
        assert libsumo.vehicle.getTypeID("a") == VehicleTypeId.DRIVEN.value
        assert libsumo.vehicle.getSpeedMode("a") == 31
        assert libsumo.vehicle.getSpeed("a") > 1.0
        assert libsumo.vehicle.getDistance("a") > 0.5
        adapter.take_over("a")   # and it can be taken over again
        adapter.remove("a")
        assert adapter.state_of("a") is S.REMOVED and "a" not in libsumo.vehicle.getIDList()
        with pytest.raises(VehicleStateError, match=r"remove\('a'\): the vehicle is REMOVED"):
            adapter.remove("a")
    finally:
        adapter.close()


@pytest.mark.sumo
def test_a_vehicle_placed_in_the_step_it_is_removed_leaves_right_after_that_step(setup) -> None:
    cfg, lot, net, mapping = setup
    adapter = _adapter(cfg, net, mapping)
    try:
        adapter.insert("p", mapping.entrances[LaneId.LEFT], 0.1)
        for _ in range(3):
            adapter.step()
        adapter.take_over("p")
        pose = adapter.pose_of("p")
        adapter.place("p", Pose2D(pose.x + 0.5, pose.y + 3.0, pose.heading + 0.5), on_lane=False)
        adapter.remove("p")
        assert adapter.state_of("p") is S.REMOVING and "p" in libsumo.vehicle.getIDList()
        adapter.step()
        assert adapter.state_of("p") is S.REMOVED and "p" not in libsumo.vehicle.getIDList()
    finally:
        adapter.close()

