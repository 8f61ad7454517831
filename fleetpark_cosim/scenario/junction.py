"""How the lot's roads join the user's junction, as netconvert connection input.

- Every street into the junction leads to the access road (driveway.py: one lane), from the
  outermost and the innermost of its lanes that a passenger car may use (never from a sidewalk, a
  bicycle or a bus lane); the egress road leads to the outermost such lane of every street out.
- At a signalised junction the user's crossings are declared again without their link indices,
  so that netconvert numbers them afresh in the junction's new signal program (loaded crossings
  keep their old indices otherwise, past the end of the new program, and SUMO refuses the network).
- Where the junction has crossings, pedestrians cross the lot's two roads on one more crossing
  (two where a street lies between them), so the junction's walking areas stay connected.
"""

from __future__ import annotations

import math

from .netfile import NetInfo

STREET_VCLASS = "passenger"   # the lanes the fleet may use in the streets are those a passenger car may


def leg_angle(points: list[tuple[float, float]], leaving: bool) -> float:
    """The direction (radians) in which a road leaves the junction, from its polyline's end at the junction."""
    (x0, y0), (x1, y1) = (points[0], points[1]) if leaving else (points[-1], points[-2])
    return math.atan2(y1 - y0, x1 - x0)


def street_links(net: NetInfo, junction: str, access: str, egress: str) -> list[tuple[str, str, int, int]]:
    """(from edge, to edge, from lane, to lane) of every link between the streets and the lot's roads."""
    pairs = []
    for e in sorted(net.edges.values(), key=lambda e: e.edge_id):
        lanes = e.lanes_allowing(STREET_VCLASS)
        if not lanes:
            continue
        if e.to_node == junction:
            pairs += [(e.edge_id, access, lanes[0], 0), (e.edge_id, access, lanes[-1], 0)]
        if e.from_node == junction:
            pairs.append((egress, e.edge_id, 0, lanes[0]))
    return list(dict.fromkeys(pairs))


def crossings_xml(net: NetInfo, junction: str, access: str, egress: str, access_road: list[tuple[float, float]],
                  egress_road: list[tuple[float, float]]) -> list[str]:
    """The junction's crossings as connection-file lines (module docstring)."""
    crossings = net.crossings.get(junction, {}).values()
    if not crossings:
        return []
    lines = []
    if net.junction_types.get(junction, "").startswith("traffic_light"):
        lines += [f'    <crossing node="{junction}" edges="{" ".join(edges)}" linkIndex="-1" linkIndex2="-1"/>'
                  for edges in crossings]
    legs = []
    for e in net.edges.values():
        shape = e.lane_shapes[len(e.lanes) // 2] if e.lanes else ()
        if len(shape) >= 2 and e.from_node == junction:
            legs.append((leg_angle(list(shape), True), e.edge_id))
        if len(shape) >= 2 and e.to_node == junction:
            legs.append((leg_angle(list(shape), False), e.edge_id))
    legs += [(leg_angle(access_road, True), access), (leg_angle(egress_road, False), egress)]
    order = [edge for _, edge in sorted(legs)]
    i, j = order.index(access), order.index(egress)
    if abs(i - j) in (1, len(order) - 1):   # side by side around the junction: one crossing over both
        lines.append(f'    <crossing node="{junction}" edges="{access} {egress}"/>')
    else:
        lines += [f'    <crossing node="{junction}" edges="{edge}"/>' for edge in (access, egress)]
    return lines
