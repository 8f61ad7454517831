"""The lot's driveway in a wider network: the roads between the junction and the lot's own edges.

    edge                  from            to              lanes  what
    lot_access            <junction>      access_fork     1      from the junction towards the approach
    lot_access_<lane>     access_fork     approach_start  1      a branch into each lane of the approach
    lot_egress_<lane>     exit_end        egress_merge    1      a branch out of each lane of the exit road
    lot_egress            egress_merge    <junction>      1      back to the junction

A fleet vehicle's lane in the lot is a choice of route, not a lane change: it takes the branch of
its lane (a vehicle leaving, the branch of the lane it leaves the exit road in). SUMO changes lanes
in one step (its lane-change model has no duration unless the whole simulation gets one), so a lane
change on the lot's roads would move a vehicle sideways by a lane width between two steps; along a
branch it moves over `road_lead_m` on a smooth S-curve (smoothstep: no kink at either end). The
fork and the merge are junctions shaped as a line across the road, like the lot's own (network.py),
so that the branches start and end exactly on the lanes' centre lines.
"""

from __future__ import annotations

from ..config import ScenarioConfig
from ..layout import LaneId, Lot
from ..sumo.network import APPROACH_EDGE, EXIT_EDGE, lot_edges, sumo_lane_index
from .frame import LotFrame

ACCESS_EDGE = "lot_access"
EGRESS_EDGE = "lot_egress"
FORK_NODE = "access_fork"
MERGE_NODE = "egress_merge"
BRANCH_POINTS = 12   # points of a branch's S-curve

Point = tuple[float, float]


def access_branch(lane: LaneId) -> str:
    return f"{ACCESS_EDGE}_{lane.value}"


def egress_branch(lane: LaneId) -> str:
    return f"{EGRESS_EDGE}_{lane.value}"


def lot_route(lot: Lot, prefix: str = "", lane: LaneId = LaneId.RIGHT) -> list[str]:
    """The lot's edges a fleet vehicle of `lane` drives after the streets: the access road, its
    branch, the approach, the lot, the exit."""
    return [prefix + ACCESS_EDGE, prefix + access_branch(lane), *(prefix + e.edge_id for e in lot_edges(lot))]


def exit_route_head(prefix: str, lane: LaneId) -> list[str]:
    """The start of a leaving vehicle's route in `lane`: the exit road, its branch, the egress road."""
    return [prefix + EXIT_EDGE, prefix + egress_branch(lane), prefix + EGRESS_EDGE]


def driveway_edges(lot: Lot, prefix: str = "") -> set[str]:
    """Every edge of the lot and its driveway (the lot's roads in the merged network)."""
    out = {prefix + e.edge_id for e in lot_edges(lot)}
    out |= {prefix + ACCESS_EDGE, prefix + EGRESS_EDGE}
    out |= {prefix + f(lane) for lane in LaneId for f in (access_branch, egress_branch)}
    return out


def _lateral(lot: Lot, index: int, lane: LaneId) -> float:
    """The lot-frame y offset of a lane from its aisle's centre line."""
    aisle = lot.aisles[index]
    return float(aisle.to_world(0.0, aisle.lane_offset(lane), 0.0)[1]) - aisle.center_y


def s_curve(start: Point, end: Point, lateral_start: float, lateral_end: float) -> list[Point]:
    """From start to end along x (the lot frame), with y moving from start's + lateral_start to
    end's + lateral_end on a smoothstep (heading along x at both ends)."""
    (x0, y0), (x1, y1) = start, end
    out = []
    for i in range(BRANCH_POINTS + 1):
        t = i / BRANCH_POINTS
        w = t * t * (3.0 - 2.0 * t)
        out.append((x0 + (x1 - x0) * t, y0 + lateral_start + (y1 + lateral_end - y0 - lateral_start) * w))
    return out


def branch_shapes(cfg: ScenarioConfig, lot: Lot, approach_start: Point, exit_end: Point,
                  fork: Point, merge: Point) -> dict[str, list[Point]]:
    """Each branch's centre line in the lot's frame (edge id without prefix -> points)."""
    shapes = {}
    last = len(lot.aisles) - 1
    for lane in LaneId:
        shapes[access_branch(lane)] = s_curve(fork, approach_start, 0.0, _lateral(lot, 0, lane))
        shapes[egress_branch(lane)] = s_curve(exit_end, merge, _lateral(lot, last, lane), 0.0)
    return shapes


def driveway_xml(cfg: ScenarioConfig, lot: Lot, frame: LotFrame, junction: str, prefix: str, vclass: str,
                 speed_mps: float, access: list[Point], egress: list[Point], lefthand: bool,
                 fmt) -> tuple[list[str], list[str], list[str]]:
    """(node, edge, connection) lines of the driveway; `access` ends at the fork and `egress` starts
    at the merge (network coordinates, placement.lot_roads); `fmt` formats a coordinate."""
    p = prefix
    half = lot.config.lane_width_m / 2
    width = fmt(lot.config.lane_width_m)
    first, last = lot.aisles[0], lot.aisles[-1]
    s = (first.x_start - first.direction * cfg.lot.approach_length_m, first.center_y)
    e = (last.x_end + last.direction * cfg.lot.exit_length_m, last.center_y)
    fork = frame.point_to_lot(*access[-1])
    merge = frame.point_to_lot(*egress[0])

    def net_shape(points: list[Point], in_lot_frame: bool) -> str:
        pts = [frame.point_to_net(x, y) for x, y in points] if in_lot_frame else points
        return " ".join(f"{fmt(x)},{fmt(y)}" for x, y in pts)

    nodes = [f'    <node id="{p}{node}" x="{fmt(nx)}" y="{fmt(ny)}" type="priority" radius="0" '
             f'shape="{net_shape([(x, y + half), (x, y - half)], True)}"/>'
             for node, (x, y) in ((FORK_NODE, fork), (MERGE_NODE, merge))
             for nx, ny in [frame.point_to_net(x, y)]]

    def edge(edge_id: str, a: str, b: str, shape: str) -> str:
        return (f'    <edge id="{p}{edge_id}" from="{a}" to="{b}" numLanes="1" width="{width}" '
                f'speed="{fmt(speed_mps)}" spreadType="center" allow="{vclass}" shape="{shape}"/>')

    edges = [edge(ACCESS_EDGE, junction, p + FORK_NODE, net_shape(access, False)),
             edge(EGRESS_EDGE, p + MERGE_NODE, junction, net_shape(egress, False))]
    connections = []
    for edge_id, shape in branch_shapes(cfg, lot, s, e, fork, merge).items():
        into_lot = edge_id.startswith(ACCESS_EDGE)
        a, b = (p + FORK_NODE, p + "approach_start") if into_lot else (p + "exit_end", p + MERGE_NODE)
        edges.append(edge(edge_id, a, b, net_shape(shape, True)))
    for lane in LaneId:
        index = sumo_lane_index(lane, lefthand)
        connections += [
            f'    <connection from="{p}{ACCESS_EDGE}" to="{p}{access_branch(lane)}" fromLane="0" toLane="0"/>',
            f'    <connection from="{p}{access_branch(lane)}" to="{p}{APPROACH_EDGE}" fromLane="0" toLane="{index}"/>',
            f'    <connection from="{p}{EXIT_EDGE}" to="{p}{egress_branch(lane)}" fromLane="{index}" toLane="0"/>',
            f'    <connection from="{p}{egress_branch(lane)}" to="{p}{EGRESS_EDGE}" fromLane="0" toLane="0"/>',
        ]
    return nodes, edges, connections
