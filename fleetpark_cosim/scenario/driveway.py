"""The lot's driveway in a wider network: the roads between the junction and the lot's own edges.

    edge                  from            to              lanes  what
    lot_access_<lane>     <junction>      approach_start  1      into each lane of the approach
    lot_egress_<lane>     exit_end        <junction>      1      out of each lane of the exit road

Each road (placement.lot_roads: a centre line) is two one-lane edges side by side, a lane width
apart, rather than one edge with two lanes: a fleet vehicle's lane in the lot is then a choice of
route (the edge of its lane), not a lane change. SUMO changes lanes in one step (its lane-change
model has no duration unless the whole simulation gets one), so a lane change on the lot's roads
would move a vehicle sideways by a lane width between two steps; along its own edge it never leaves
its lane's centre line, and two vehicles side by side are a lane width apart all the way.
"""

from __future__ import annotations


import numpy as np

from ..config import ScenarioConfig
from ..layout import LaneId, Lot
from ..sumo.network import APPROACH_EDGE, EXIT_EDGE, lot_edges, sumo_lane_index

ACCESS_EDGE = "lot_access"
EGRESS_EDGE = "lot_egress"

Point = tuple[float, float]


def access_edge(lane: LaneId) -> str:
    return f"{ACCESS_EDGE}_{lane.value}"


def egress_edge(lane: LaneId) -> str:
    return f"{EGRESS_EDGE}_{lane.value}"


def lot_route(lot: Lot, prefix: str = "", lane: LaneId = LaneId.RIGHT) -> list[str]:
    """The lot's edges a fleet vehicle of `lane` drives after the streets: its lane of the access
    road, the approach, the lot, the exit."""
    return [prefix + access_edge(lane), *(prefix + e.edge_id for e in lot_edges(lot))]


def exit_route_head(prefix: str, lane: LaneId) -> list[str]:
    """The start of a leaving vehicle's route in `lane`: the exit road and its lane of the egress road."""
    return [prefix + EXIT_EDGE, prefix + egress_edge(lane)]


def access_edges(prefix: str = "") -> list[str]:
    return [prefix + access_edge(lane) for lane in LaneId]


def egress_edges(prefix: str = "") -> list[str]:
    return [prefix + egress_edge(lane) for lane in LaneId]


def driveway_edges(lot: Lot, prefix: str = "") -> set[str]:
    """Every edge of the lot and its driveway (the lot's roads in the merged network)."""
    return {prefix + e.edge_id for e in lot_edges(lot)} | set(access_edges(prefix)) | set(egress_edges(prefix))


def offset_polyline(points: list[Point], offset: float) -> list[Point]:
    """The polyline moved `offset` to its left (negative: right), each vertex along the mean of its
    two segments' normals (so straight pieces stay straight and a bend keeps its shape)."""
    p = np.array(points, dtype=float)
    d = np.diff(p, axis=0)
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    normals = np.stack([-d[:, 1], d[:, 0]], axis=1)
    out = []
    for i in range(len(p)):
        if i == 0:
            n = normals[0]
        elif i == len(p) - 1:
            n = normals[-1]
        else:
            n = normals[i - 1] + normals[i]
            n = n / max(np.linalg.norm(n), 1e-12)
            n = n / max(float(n @ normals[i]), 1e-6)   # the miter: offset lines keep their distance
        out.append((float(p[i, 0] + offset * n[0]), float(p[i, 1] + offset * n[1])))
    return out


def driveway_xml(cfg: ScenarioConfig, lot: Lot, junction: str, prefix: str, vclass: str, speed_mps: float,
                 access: list[Point], egress: list[Point], lefthand: bool, fmt) -> tuple[list[str], list[str]]:
    """(edge, connection) lines of the driveway from the roads' centre lines (network coordinates);
    `fmt` formats a coordinate."""
    p = prefix
    width = lot.config.lane_width_m
    first, last = lot.aisles[0], lot.aisles[-1]

    def side(aisle, lane: LaneId) -> float:
        # a lane's offset to the left of its road (the lot's lanes keep their sides along the driveway)
        return aisle.lane_offset(lane)

    def shape(points: list[Point]) -> str:
        return " ".join(f"{fmt(x)},{fmt(y)}" for x, y in points)

    def edge(edge_id: str, a: str, b: str, points: list[Point]) -> str:
        return (f'    <edge id="{p}{edge_id}" from="{a}" to="{b}" numLanes="1" width="{fmt(width)}" '
                f'speed="{fmt(speed_mps)}" spreadType="center" allow="{vclass}" shape="{shape(points)}"/>')

    edges, connections = [], []
    for lane in LaneId:
        index = sumo_lane_index(lane, lefthand)
        edges.append(edge(access_edge(lane), junction, p + "approach_start",
                          offset_polyline(access, side(first, lane))))
        edges.append(edge(egress_edge(lane), p + "exit_end", junction, offset_polyline(egress, side(last, lane))))
        connections += [
            f'    <connection from="{p}{access_edge(lane)}" to="{p}{APPROACH_EDGE}" fromLane="0" toLane="{index}"/>',
            f'    <connection from="{p}{EXIT_EDGE}" to="{p}{egress_edge(lane)}" fromLane="{index}" toLane="0"/>',
        ]
    return edges, connections


__all__ = ["ACCESS_EDGE", "EGRESS_EDGE", "access_edge", "access_edges", "driveway_edges", "driveway_xml",
           "egress_edge", "egress_edges", "exit_route_head", "lot_route", "offset_polyline"]
