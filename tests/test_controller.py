"""The controller alone (no SUMO): eq. (1) stepping, the yield rules 5a/5b/6a/6b, deadlocks.

Maneuvers here are synthetic pose sequences, built to put a vehicle's remaining maneuver
exactly where a scene needs it; the library's real maneuvers are tested in test_maneuvers_*.
"""

from __future__ import annotations

import numpy as np
import pytest

from fleetpark_cosim.allocation import AssignmentRequest, LotState
from fleetpark_cosim.config import load_config
from fleetpark_cosim.commands import CommandKind, VehicleCommand
from fleetpark_cosim.agents import LaneLeg, ManeuverLeg, ManeuverPlan, Replanned, StandLeg
from fleetpark_cosim.controller import Controller, maneuver_start_s, queue_shape
from fleetpark_cosim.frames import EventKind, Mode
from fleetpark_cosim.geometry import Pose2D, body_corners, polygons_overlap
from fleetpark_cosim.grid import Grid, ManeuverFootprints, PathFootprints
from fleetpark_cosim.layout import LaneId, ParkPose, build_lot
from fleetpark_cosim.paths import DEFAULT_CONFIG


@pytest.fixture(scope="module")
def world():
    cfg = load_config(DEFAULT_CONFIG)
    lot = build_lot(cfg.lot)
    grid = Grid.for_lot(lot, cfg.grid.cell_m)
    # The rear axle follows the lane here, so scene positions read directly as rear-axle x = s - 33.
    cfg = cfg.with_overrides(rules={"queue_reference": "rear_axle"})
    paths = {lane: PathFootprints(grid, lot.lane(lane), queue_shape(cfg), -20.0, lot.lane(lane).length, 0.05)
             for lane in LaneId}
    return cfg, lot, grid, paths


class FixedSpots:
    """A policy that hands out spots from a dict vehicle_id -> spot."""

    name = "fixed"

    def __init__(self, spots):
        self.spots = spots

    def assign(self, request: AssignmentRequest, view):
        return self.spots[request.vehicle_id]


class ScriptedManeuvers:
    """Maneuvers as straight-line pose sequences through given waypoints (rear axle, world frame)."""

    def __init__(self, grid, shape, lot, start_offset, shapes_by_pose, replan_result=None):
        self.grid, self.shape, self.lot = grid, shape, lot
        self.start_offset = start_offset
        self.shapes_by_pose = shapes_by_pose  # pose -> function(start (x, y, h), spot) -> waypoints
        self.replan_result = replan_result
        self.replans = 0

    def _poses(self, waypoints, n_per_leg=10):
        pts = []
        for a, b in zip(waypoints[:-1], waypoints[1:]):
            for u in np.linspace(0, 1, n_per_leg, endpoint=False):
                pts.append([a[i] + u * (b[i] - a[i]) for i in range(3)])
        pts.append(list(waypoints[-1]))
        return np.array(pts)

    def placed(self, spot, lane, pose):
        path = self.lot.lane(lane)
        s0 = maneuver_start_s(self.lot, lane, spot, self.start_offset)
        start = path.pose_at_scalar(s0)
        poses = self._poses(self.shapes_by_pose[pose](start, spot))
        return poses, ManeuverFootprints(self.grid, poses, self.shape)

    def replan(self, start, spot, pose, obstacles):
        self.replans += 1
        if self.replan_result is None:
            return Replanned(None, None, "infeasible")
        poses = self._poses(self.replan_result((start.x, start.y, start.heading), spot))
        return Replanned(poses, ManeuverFootprints(self.grid, poses, self.shape))


def into_spot(start, spot):
    """Forward-ish: drive to the spot and turn in (stays ahead of the start)."""
    x, y, h = start
    return [start, (spot.x_center, y, h), (spot.x_center, spot.y_center - 1.5, np.pi / 2)]


def back_then_in(start, spot):
    """Reverses 6 m along the lane first (over whatever queues behind), then goes in."""
    x, y, h = start
    return [start, (x - 6.0, y, h), (spot.x_center, y, h), (spot.x_center, spot.y_center - 1.5, np.pi / 2)]


def make_controller(world, spots, shapes=None, replan_result=None):
    cfg, lot, grid, paths = world
    shapes = shapes or {ParkPose.FORWARD: into_spot, ParkPose.REVERSE: into_spot}
    source = ScriptedManeuvers(grid, cfg.vehicle.shape, lot, cfg.maneuvers.start_offset_m, shapes, replan_result)
    state = LotState(lot, frozenset())
    return Controller(cfg, lot, grid, paths, source, FixedSpots(spots), state), source


def near_spot(lot, column_x):
    """The near-aisle inner-side spot (Y = 0) whose centre is at world x = column_x."""
    return next(s for s in lot.spots if s.section == "near" and s.Y == 0 and s.x_center == column_x)


def yields(outcome, vehicle_id):
    return [e for e in outcome.events if e.kind is EventKind.YIELD and e.vehicle_id == vehicle_id]


def test_eq1_free_vehicle_moves_v_ref_dt_per_step(world):
    cfg, lot, _, _ = world
    spot = near_spot(lot, 19.5)
    ctl, _ = make_controller(world, {"a": spot})
    agent, _ = ctl.admit("a", 0, LaneId.LEFT, ParkPose.FORWARD, -5.0, 0.0)
    for k in range(10):
        ctl.step(k * 0.1)
    assert agent.mode is Mode.QUEUING
    assert agent.s == pytest.approx(-5.0 + 10 * cfg.timing.v_ref_mps * cfg.timing.dt_s)


def test_queuing_vehicle_reaches_maneuver_start_exactly_and_parks(world):
    _, lot, _, _ = world
    spot = near_spot(lot, -22.5)
    ctl, _ = make_controller(world, {"a": spot})
    agent, _ = ctl.admit("a", 0, LaneId.LEFT, ParkPose.FORWARD, -5.0, 0.0)
    parked_at = None
    for k in range(200):
        out = ctl.step(k * 0.1)
        if agent.mode is Mode.MANEUVERING and agent.plan.k == 0:
            x, y, h = agent.plan.poses[0]
            assert x == pytest.approx(spot.x_center - 6.0)
            assert agent.s == pytest.approx(agent.s_start)
        if out.parked:
            parked_at = k
            break
    assert parked_at is not None
    assert agent.mode is Mode.PARKED and not ctl.agents


def test_5a_queuing_vehicle_yields_to_body_ahead_and_goes_when_clear(world):
    _, lot, _, _ = world
    far = near_spot(lot, 31.5)
    far2 = near_spot(lot, 28.5)
    ctl, _ = make_controller(world, {"a": far, "b": far2})
    ctl.admit("a", 0, LaneId.LEFT, ParkPose.FORWARD, 10.0, 0.0)
    b, _ = ctl.admit("b", 1, LaneId.LEFT, ParkPose.FORWARD, 3.0, 0.0)   # D(b) reaches a's rear (s = 9)
    a = ctl.agents[0]
    a.s_start = a.s  # hold a in place: it is at its (pretend) maneuver start
    out = ctl.step(0.0)
    assert [e.rule for e in yields(out, "b")] == ["5a"] and yields(out, "b")[0].other_vehicle_id == "a"
    assert b.s == 3.0

    ctl2, _ = make_controller(world, {"a": far, "b": far2})
    ctl2.admit("a", 0, LaneId.LEFT, ParkPose.FORWARD, 10.0, 0.0)
    b2, _ = ctl2.admit("b", 1, LaneId.LEFT, ParkPose.FORWARD, -5.0, 0.0)  # D(b) ends 2.9 m short of a
    out2 = ctl2.step(0.0)
    assert not yields(out2, "b")
    assert b2.s == pytest.approx(-4.6)


def _maneuvering(ctl, vehicle_id, index, spot, lane=LaneId.LEFT, pose=ParkPose.FORWARD):
    agent, _ = ctl.admit(vehicle_id, index, lane, pose, 0.0, 0.0)
    agent.s = agent.s_start
    agent.start_maneuver(ManeuverPlan(*ctl.maneuvers.placed(agent.spot, agent.lane, agent.pose_choice)), 0.0)
    return agent


def test_5b_queuing_vehicle_yields_to_earlier_maneuver_only(world):
    _, lot, _, _ = world
    spot = near_spot(lot, 4.5)   # m starts at rear axle x = -1.5 and first reverses 6 m (body back to -8.5)
    other = near_spot(lot, 31.5)
    shapes = {ParkPose.FORWARD: into_spot, ParkPose.REVERSE: back_then_in}
    ctl, _ = make_controller(world, {"m": spot, "q": other}, shapes=shapes)
    m = _maneuvering(ctl, "m", 0, spot, pose=ParkPose.REVERSE)
    # D(q) ends near x = -3.1: in m's reversing area, short of m's body (from x = -2.5)
    q, _ = ctl.admit("q", 1, LaneId.LEFT, ParkPose.FORWARD, 20.2, 0.0)
    out = ctl.step(0.0)
    assert [e.rule for e in yields(out, "q")] == ["5b"]
    assert yields(out, "q")[0].other_vehicle_id == "m"
    assert not yields(out, "m") and m.plan.k == 1 and q.s == 20.2

    # the same scene with the queuing vehicle arrived first: it ignores the later maneuver's reservation
    ctl2, _ = make_controller(world, {"m": spot, "q": other}, shapes=shapes)
    q2, _ = ctl2.admit("q", 0, LaneId.LEFT, ParkPose.FORWARD, 20.2, 0.0)
    _maneuvering(ctl2, "m", 1, spot, pose=ParkPose.REVERSE)
    out2 = ctl2.step(0.0)
    assert not yields(out2, "q")
    assert q2.s == pytest.approx(20.6)


def test_6a_maneuver_yields_to_a_body_in_its_remaining_maneuver_and_goes_without(world):
    _, lot, _, _ = world
    spot = near_spot(lot, 4.5)
    other = near_spot(lot, 31.5)
    ctl, _ = make_controller(world, {"m": spot, "q": other})
    m = _maneuvering(ctl, "m", 0, spot)
    q, _ = ctl.admit("q", 1, LaneId.LEFT, ParkPose.FORWARD, 37.0, 0.0)  # body x 3..7.7 on the lane: in m's way
    q.s_start = q.s
    out = ctl.step(0.0)
    assert [e.rule for e in yields(out, "m")] == ["6a"]
    assert yields(out, "m")[0].other_vehicle_id == "q"
    assert m.plan.k == 0

    ctl2, _ = make_controller(world, {"m": spot, "q": other})
    m2 = _maneuvering(ctl2, "m", 0, spot)
    ctl2.admit("q", 1, LaneId.LEFT, ParkPose.FORWARD, 50.0, 0.0)  # well past the spot
    out2 = ctl2.step(0.0)
    assert not yields(out2, "m")
    assert m2.plan.k == 1


def long_drive(start, spot):
    """Drives 12 m along the lane before backing up to the spot and turning in."""
    x, y, h = start
    return [start, (x + 12.0, y, h), (spot.x_center, y, h), (spot.x_center, spot.y_center - 1.5, np.pi / 2)]


def test_6b_later_maneuver_yields_to_earlier_reserved_maneuver(world):
    """a (inner lane) and b (outer lane, crossing to the inner row) have overlapping remaining maneuvers,
    but neither body is in the other's way: only the arrival order decides, by eq. (6b)."""
    _, lot, _, _ = world
    spot_a = near_spot(lot, 4.5)
    spot_b = near_spot(lot, 10.5)
    shapes = {ParkPose.FORWARD: long_drive, ParkPose.REVERSE: into_spot}
    for first, second in (("a", "b"), ("b", "a")):
        ctl, _ = make_controller(world, {"a": spot_a, "b": spot_b}, shapes=shapes)
        order = {first: 0, second: 1}
        a = _maneuvering(ctl, "a", order["a"], spot_a, pose=ParkPose.FORWARD)
        b = _maneuvering(ctl, "b", order["b"], spot_b, lane=LaneId.RIGHT, pose=ParkPose.REVERSE)
        assert a.plan.footprints.remaining[0] & b.plan.footprints.remaining[0]
        assert not a.plan.footprints.remaining[0] & b.body_bits()
        assert not b.plan.footprints.remaining[0] & a.body_bits()
        out = ctl.step(0.0)
        assert [e.rule for e in yields(out, second)] == ["6b"]
        assert yields(out, second)[0].other_vehicle_id == first
        assert not yields(out, first)
        moved = {v.vehicle_id: v.plan.k for v in (a, b)}
        assert moved == {first: 1, second: 0}


def _deadlock_scene(world, shapes, replan_result=None):
    _, lot, _, _ = world
    spot = near_spot(lot, 4.5)
    other = near_spot(lot, 31.5)
    ctl, source = make_controller(world, {"m": spot, "q": other}, shapes=shapes, replan_result=replan_result)
    m = _maneuvering(ctl, "m", 0, spot, pose=ParkPose.REVERSE)   # reverses 6 m first: over q
    q, _ = ctl.admit("q", 1, LaneId.LEFT, ParkPose.FORWARD, 0.0, 0.0)
    q.s = m.s_start - 6.5                                         # right behind m, D(q) meets m's body
    return ctl, source, m, q


def test_deadlock_resolved_by_the_alternative_maneuver(world):
    ctl, _, m, q = _deadlock_scene(world, {ParkPose.FORWARD: into_spot, ParkPose.REVERSE: back_then_in})
    out = ctl.step(0.0)
    assert out.deadlock and not out.stalled
    assert [e.detail for e in out.events if e.kind is EventKind.RESOLVED] == [
        "alternative maneuver (forward), now first in priority"]
    assert m.pose_choice is ParkPose.FORWARD
    out = ctl.step(0.1)
    assert not out.deadlock and m.plan.k == 1
    assert ctl.deadlocks == 1 and ctl.deadlocks_unresolved == 0
    assert ctl.deadlocks_resolved_by == {"proceed": 0, "alternative": 1, "replan": 0, "central": 0}


def test_deadlock_resolved_by_replan_when_the_alternative_also_blocks(world):
    ctl, source, m, q = _deadlock_scene(world, {ParkPose.FORWARD: back_then_in, ParkPose.REVERSE: back_then_in},
                                        replan_result=into_spot)
    assert ctl.step(0.0).deadlock          # alternative tried: it sweeps over q as well
    out = ctl.step(0.1)
    assert out.deadlock
    assert [e.detail for e in out.events if e.kind is EventKind.RESOLVED] == [
        "re-planned maneuver (21 samples), now first in priority"]
    assert source.replans == 1
    out = ctl.step(0.2)
    assert not out.deadlock and m.plan.k == 1
    # One standstill, which the alternative did not clear and the re-plan did.
    assert ctl.deadlocks == 1 and ctl.deadlocks_resolved_by == {"proceed": 0, "alternative": 0, "replan": 1, "central": 0}


PAPER_RESOLUTIONS = ("proceed", "alternative", "replan")  # without the last resort "central"


def test_unresolvable_deadlock_ends_the_run_stalled_with_the_papers_resolutions(world):
    cfg = world[0].with_overrides(deadlock={"resolve": list(PAPER_RESOLUTIONS)})
    ctl, source, m, q = _deadlock_scene((cfg, *world[1:]), {ParkPose.FORWARD: back_then_in,
                                                            ParkPose.REVERSE: back_then_in}, replan_result=None)
    stalled_at = None
    for k in range(cfg.deadlock.stall_steps + 5):
        out = ctl.step(k * 0.1)
        if out.stalled:
            stalled_at = k
            break
    assert stalled_at is not None and stalled_at <= cfg.deadlock.stall_steps
    assert source.replans == 1
    assert ctl.deadlocks == 1 and ctl.deadlocks_unresolved == 1
    assert sum(ctl.deadlocks_resolved_by.values()) == 0
    assert sorted(ctl.stuck_vehicles()) == ["m", "q"]
    assert any(e.kind is EventKind.UNRESOLVED for e in out.events)


@pytest.mark.parametrize("reserve,q_yields", [("clear", False), ("all", True)])
def test_reservation_of_a_yielding_maneuver_follows_rules_reserve_maneuvers(world, reserve, q_yields):
    """Algorithm 2 ("clear"): a yielding maneuvering vehicle reserves nothing; eqs. 5b/6b read
    literally ("all"): its remaining maneuver still holds later vehicles back."""
    cfg, lot, grid, paths = world
    world_r = (cfg.with_overrides(rules={"reserve_maneuvers": reserve}), lot, grid, paths)
    spot = near_spot(lot, 4.5)
    shapes = {ParkPose.FORWARD: into_spot, ParkPose.REVERSE: back_then_in}
    ctl, _ = make_controller(world_r, {"m": spot, "q": near_spot(lot, 31.5), "b": near_spot(lot, 28.5)},
                             shapes=shapes)
    m = _maneuvering(ctl, "m", 0, spot, pose=ParkPose.REVERSE)
    q, _ = ctl.admit("q", 1, LaneId.LEFT, ParkPose.FORWARD, 20.2, 0.0)  # D(q) in m's reversing area only
    b, _ = ctl.admit("b", 2, LaneId.LEFT, ParkPose.FORWARD, 37.0, 0.0)  # body in m's way ahead
    b.s_start = b.s
    out = ctl.step(0.0)
    assert [e.rule for e in yields(out, "m")] == ["6a"] and m.plan.k == 0
    assert bool(yields(out, "q")) is q_yields
    assert q.s == pytest.approx(20.2 if q_yields else 20.6)
    if q_yields:
        assert yields(out, "q")[0].rule == "5b"


@pytest.mark.parametrize("boost", [True, False])
def test_a_resolved_later_vehicle_goes_first_when_deadlock_priority_to_resolved(world, boost):
    """The earlier vehicle queues behind a later one whose maneuver reverses over it: a deadlock that
    only the later (maneuvering) vehicle can resolve. With the priority boost its new maneuver is
    then reserved against the earlier vehicle too (eq. 5b), so the earlier one waits for it."""
    cfg, lot, grid, paths = world
    world_b = (cfg.with_overrides(deadlock={"priority_to_resolved": boost}), lot, grid, paths)
    spot = near_spot(lot, 4.5)
    ctl, _ = make_controller(world_b, {"m": spot, "q": near_spot(lot, 31.5)},
                             shapes={ParkPose.FORWARD: long_drive, ParkPose.REVERSE: back_then_in})
    q, _ = ctl.admit("q", 0, LaneId.LEFT, ParkPose.FORWARD, 0.0, 0.0)
    m = _maneuvering(ctl, "m", 1, spot, pose=ParkPose.REVERSE)
    q.s = m.s_start - 6.5
    out = ctl.step(0.0)
    assert out.deadlock and m.pose_choice is ParkPose.FORWARD
    assert [a.vehicle_id for a in ctl.agents] == (["m", "q"] if boost else ["q", "m"])
    # m drives 12 m ahead along the lane: its body soon leaves q's reach, its reserved maneuver does not.
    rules = []
    for k in range(1, 40):
        out = ctl.step(k * 0.1)
        rules += [e.rule for e in yields(out, "q")]
    assert ("5b" in rules) is boost


@pytest.mark.parametrize("resolve,expect_stall", [(("alternative", "replan", "proceed"), False),
                                                  (("alternative", "replan"), True)])
def test_side_by_side_in_the_u_turn_share_grid_cells_and_proceed_resolves_it(resolve, expect_stall):
    """On the 1 m grid two vehicles side by side in the U-turn cover common cells though their bodies
    are 0.48 m apart: each yields to the other by eq. (5a). "proceed" lets the earlier one move on
    its exact geometry; without it the run stalls."""
    cfg = load_config(DEFAULT_CONFIG).with_overrides(deadlock={"resolve": list(resolve)})
    lot = build_lot(cfg.lot)
    grid = Grid.for_lot(lot, cfg.grid.cell_m)
    paths = {lane: PathFootprints(grid, lot.lane(lane), queue_shape(cfg), -20.0, lot.lane(lane).length, 0.1)
             for lane in LaneId}
    far_spot = lambda X, Y: next(s for s in lot.spots if s.section == "far" and s.X == X and s.Y == Y)
    ctl, _ = make_controller((cfg, lot, grid, paths), {"i": far_spot(3, 0), "o": far_spot(3, 1)})
    phi = 0.3  # both at the same angle on the first quarter circle
    ctl.admit("i", 0, LaneId.LEFT, ParkPose.FORWARD, 66.0 + 4.0 * phi, 0.0)
    ctl.admit("o", 1, LaneId.RIGHT, ParkPose.FORWARD, 66.0 + 7.0 * phi, 0.0)
    first = ctl.step(0.0)
    assert first.deadlock
    stalled = False
    for k in range(1, 200):
        out = ctl.step(k * 0.1)
        if out.stalled:
            stalled = True
            break
        if all(a.mode is Mode.MANEUVERING for a in ctl.agents):
            break
    assert stalled is expect_stall
    if not expect_stall:
        assert ctl.deadlocks_unresolved == 0
        assert ctl.deadlocks_resolved_by["proceed"] == ctl.deadlocks >= 1


# --------------------------------------------------------------------------- commands and legs

def test_every_step_commands_each_vehicle_once_by_its_mode(world):
    _, lot, _, _ = world
    spots = {"a": near_spot(lot, -22.5), "b": near_spot(lot, -16.5)}
    ctl, _ = make_controller(world, spots)
    ctl.admit("a", 0, LaneId.LEFT, ParkPose.FORWARD, -5.0, 0.0)
    ctl.admit("b", 1, LaneId.LEFT, ParkPose.FORWARD, -12.0, 0.0)
    kinds_seen = set()
    parked = []
    for k in range(400):
        before = [a.vehicle_id for a in ctl.agents]
        out = ctl.step(k * 0.1)
        ids = [c.vehicle_id for c in out.commands]
        # the active vehicles in priority order, then the ones that parked in this step
        assert ids == [a.vehicle_id for a in ctl.agents] + [a.vehicle_id for a in out.parked]
        assert sorted(ids) == sorted(before)
        for c in out.commands:
            agent = next(a for a in (*ctl.agents, *out.parked) if a.vehicle_id == c.vehicle_id)
            kind = {Mode.QUEUING: CommandKind.ON_LANE, Mode.MANEUVERING: CommandKind.AT_POSE,
                    Mode.PARKED: CommandKind.PARKED}[agent.mode]
            assert c.kind is kind
            assert c.pose() == agent.pose()  # the pose the command gives is the controller's
            kinds_seen.add(c.kind)
        parked += [a.vehicle_id for a in out.parked]
        if len(parked) == 2:
            break
    assert kinds_seen == set(CommandKind) and sorted(parked) == ["a", "b"]


def test_an_agents_life_is_its_legs_in_order(world):
    """A vehicle given an extra lane leg before its maneuver drives both, then maneuvers and parks."""
    _, lot, _, _ = world
    spot = near_spot(lot, -22.5)
    ctl, _ = make_controller(world, {"a": spot})
    agent, _ = ctl.admit("a", 0, LaneId.LEFT, ParkPose.FORWARD, -5.0, 0.0)
    lane_leg, maneuver, stand = agent.legs
    assert (type(lane_leg), type(maneuver), type(stand)) == (LaneLeg, ManeuverLeg, StandLeg)
    assert (lane_leg.s_from, lane_leg.s_to) == (-5.0, agent.s_start) and stand.spot == spot
    # the same lane in two legs: to a halfway point, then on to the maneuver start
    half = (-5.0 + agent.s_start) / 2
    agent.legs = (LaneLeg(lane_leg.path, lane_leg.footprints, -5.0, half),
                  LaneLeg(lane_leg.path, lane_leg.footprints, half, lane_leg.s_to), maneuver, stand)
    agent.s_start = half
    legs_seen = []
    for k in range(300):
        out = ctl.step(k * 0.1)
        if not legs_seen or legs_seen[-1] != agent.leg_index:
            legs_seen.append(agent.leg_index)
        if out.parked:
            break
    assert legs_seen == [0, 1, 2, 3] and agent.mode is Mode.PARKED


def _exact_overlap(a, b, shape) -> bool:
    pa, pb = a.pose(), b.pose()
    return polygons_overlap(body_corners(pa.x, pa.y, pa.heading, shape), body_corners(pb.x, pb.y, pb.heading, shape))


def test_central_order_resolves_the_deadlock_the_papers_resolutions_leave(world):
    """The same scene: the alternative and the re-plan fail; q backs out along its lane until m's
    whole maneuver is clear, then m drives alone to its spot and q, never moved meanwhile, follows."""
    cfg = world[0]
    assert cfg.deadlock.resolve == ("proceed", "alternative", "replan", "central")  # the default
    ctl, source, m, q = _deadlock_scene(world, {ParkPose.FORWARD: back_then_in, ParkPose.REVERSE: back_then_in},
                                        replan_result=None)
    q_before = q.s
    details, parked, min_q_s = [], [], q.s
    for k in range(400):
        out = ctl.step(k * 0.1)
        assert not out.stalled
        details += [(e.vehicle_id, e.detail) for e in out.events if e.kind is EventKind.RESOLVED]
        parked += [a.vehicle_id for a in out.parked]
        if ctl.agents and len(ctl.agents) == 2:
            assert not _exact_overlap(m, q, cfg.vehicle.shape)
        if "q" not in parked:
            min_q_s = min(min_q_s, q.s)
        if len(parked) == 2:
            break
    assert parked == ["m", "q"]
    central = [d for d in details if d[1].startswith("central order")]
    assert len(central) == 1 and central[0][0] == "m"
    assert "q backs out" in central[0][1]
    assert min_q_s < q_before                      # q did go back
    assert ctl.deadlocks_unresolved == 0 and ctl.deadlocks_resolved_by["central"] == 1


def test_central_order_is_not_tried_while_an_earlier_resolution_works(world):
    ctl, _, m, q = _deadlock_scene(world, {ParkPose.FORWARD: into_spot, ParkPose.REVERSE: back_then_in})
    for k in range(3):
        ctl.step(k * 0.1)
    assert ctl.deadlocks_resolved_by == {"proceed": 0, "alternative": 1, "replan": 0, "central": 0}


def test_central_order_moves_nobody_when_no_single_back_out_frees_a_path(world):
    """The deadlock scene with a third vehicle r 0.1 m behind q: q cannot back out, m backing out
    along its lane meets q before it frees anything, r's path meets two bodies. The resolution says so,
    moves no one, and the run ends stalled."""
    cfg = world[0]
    ctl, source, m, q = _deadlock_scene(world, {ParkPose.FORWARD: back_then_in, ParkPose.REVERSE: back_then_in},
                                        replan_result=None)
    ctl.policy.spots["r"] = near_spot(world[1], 28.5)
    r, _ = ctl.admit("r", 2, LaneId.LEFT, ParkPose.FORWARD, 0.0, 0.0)
    r.s = q.s - cfg.vehicle.length_m - 0.1
    before = [(a.vehicle_id, a.s, a.plan.k if a.plan else None) for a in ctl.agents]
    failed, stalled = [], False
    for k in range(cfg.deadlock.stall_steps + 5):
        out = ctl.step(k * 0.1)
        failed += [e.detail for e in out.events if e.kind is EventKind.RESOLUTION_FAILED]
        if out.stalled:
            stalled = True
            break
    assert stalled
    assert any(d.startswith("central order") for d in failed)
    assert [(a.vehicle_id, a.s, a.plan.k if a.plan else None) for a in ctl.agents] == before


def test_a_copied_command_keeps_its_step_while_the_vehicles_own_one_moves_on(world):
    _, lot, _, _ = world
    ctl, _ = make_controller(world, {"a": near_spot(lot, 19.5)})
    ctl.admit("a", 0, LaneId.LEFT, ParkPose.FORWARD, -5.0, 0.0)
    first = ctl.step(0.0).commands[0]
    kept = first.copy()
    second = ctl.step(0.1).commands[0]
    assert second is first  # the vehicle's one command, set anew
    assert second.s == pytest.approx(kept.s + 0.4) and kept.kind is CommandKind.ON_LANE
    assert kept.pose() != second.pose()


def test_an_on_lane_commands_pose_follows_its_lane_and_position(world):
    """The pose of an on-lane command is made once per position (a waiting vehicle keeps it), and
    anew when its lane path or position changes."""
    _, lot, _, _ = world
    left, right = lot.lane(LaneId.LEFT), lot.lane(LaneId.RIGHT)
    c = VehicleCommand("a", CommandKind.ON_LANE, left, 40.0, -1.5)
    first = c.pose()
    assert first == Pose2D(*left.pose_ahead_scalar(40.0, -1.5)) and c.pose() is first
    c.path = right  # the same arc length on the other lane
    assert c.pose() == Pose2D(*right.pose_ahead_scalar(40.0, -1.5)) != first
    c.s = 40.4
    assert c.pose() == Pose2D(*right.pose_ahead_scalar(40.4, -1.5))
