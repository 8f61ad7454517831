"""How the lot's roads join the user's junction, as netconvert connection input.

- Every street into the junction leads to the access road (driveway.py: one lane), from the
  outermost and the innermost of its lanes that a passenger car may use (never from a sidewalk, a
  bicycle or a bus lane); the egress road leads to the outermost such lane of every street out.
- At a signalised junction these links are uncontrolled: the driveway has no signal of its own and
  yields by the junction's right of way, and the traffic light keeps its links and programs
  (signals.py).
- Where a junction without signals has crossings, pedestrians cross the lot's two roads on one more
  crossing (two where a street lies between them), so the junction's walking areas stay connected.
  (At a signalised junction a crossing would need a signal the junction's programs do not have.)
"""

from __future__ import annotations

import math

from .netfile import NetInfo

STREET_VCLASS = "passenger"   # the lanes the fleet may use in the streets are those a passenger car may


def leg_angle(points: list[tuple[float, float]], leaving: bool) -> float:
    """The direction (radians) in which a road leaves the junction, from its polyline's end at the junction."""
    (x0, y0), (x1, y1) = (points[0], points[1]) if leaving else (points[-1], points[-2])
    return math.atan2(y1 - y0, x1 - x0)


def signalised(net: NetInfo, junction: str) -> bool:
    return net.junction_types.get(junction, "").startswith("traffic_light")


def street_links_xml(net: NetInfo, junction: str, access: str, egress: str) -> list[str]:
    """Connection-file lines of every link between the streets and the lot's roads."""
    pairs = []
    for e in sorted(net.edges.values(), key=lambda e: e.edge_id):
        lanes = e.lanes_allowing(STREET_VCLASS)
        if not lanes:
            continue
        if e.to_node == junction:
            pairs += [(e.edge_id, access, lanes[0], 0), (e.edge_id, access, lanes[-1], 0)]
        if e.from_node == junction:
            pairs.append((egress, e.edge_id, 0, lanes[0]))
    extra = ' uncontrolled="true"' if signalised(net, junction) else ""
    return [f'    <connection from="{a}" to="{b}" fromLane="{i}" toLane="{j}"{extra}/>'
            for a, b, i, j in dict.fromkeys(pairs)]


def crossings_xml(net: NetInfo, junction: str, access: str, egress: str, access_road: list[tuple[float, float]],
                  egress_road: list[tuple[float, float]]) -> list[str]:
    """The crossing over the lot's roads at a junction without signals that has crossings (module docstring)."""
    if not net.crossings.get(junction) or signalised(net, junction):
        return []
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
        return [f'    <crossing node="{junction}" edges="{access} {egress}"/>']
    return [f'    <crossing node="{junction}" edges="{edge}"/>' for edge in (access, egress)]
