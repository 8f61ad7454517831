"""How the lot's roads join the user's junction, as netconvert connection input.

- Every street into the junction leads to the access road (driveway.py: one lane), from the
  outermost and the innermost of its lanes that a passenger car may use (never from a sidewalk, a
  bicycle or a bus lane); the egress road leads to the outermost such lane of every street out.
- At a signalised junction these links are uncontrolled: the driveway has no signal of its own and
  yields by the junction's right of way, and the traffic light keeps its links and programs
  (signals.py).
- Where a junction without signals has crossings, pedestrians cross the lot's roads on one more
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


def street_links_xml(net: NetInfo, junction: str, accesses: list[str], egresses: list[str]) -> list[str]:
    """Connection-file lines of every link between the streets and the lot's roads (driveway.py:
    each road is two one-lane edges)."""
    pairs = []
    for e in sorted(net.edges.values(), key=lambda e: e.edge_id):
        lanes = e.lanes_allowing(STREET_VCLASS)
        if not lanes:
            continue
        if e.to_node == junction:
            pairs += [(e.edge_id, access, lane, 0) for access in accesses for lane in (lanes[0], lanes[-1])]
        if e.from_node == junction:
            pairs += [(egress, e.edge_id, 0, lanes[0]) for egress in egresses]
    extra = ' uncontrolled="true"' if signalised(net, junction) else ""
    return [f'    <connection from="{a}" to="{b}" fromLane="{i}" toLane="{j}"{extra}/>'
            for a, b, i, j in dict.fromkeys(pairs)]


def crossings_xml(net: NetInfo, junction: str, lot_legs: list[tuple[str, float]]) -> list[str]:
    """The crossings over the lot's roads at a junction without signals that has crossings (module
    docstring). lot_legs: (edge, direction in which it leaves the junction) of the lot's roads."""
    if not net.crossings.get(junction) or signalised(net, junction):
        return []
    legs = []
    for e in net.edges.values():
        shape = e.lane_shapes[len(e.lanes) // 2] if e.lanes else ()
        if len(shape) >= 2 and e.from_node == junction:
            legs.append((leg_angle(list(shape), True), e.edge_id))
        if len(shape) >= 2 and e.to_node == junction:
            legs.append((leg_angle(list(shape), False), e.edge_id))
    ours = {edge for edge, _ in lot_legs}
    legs += [(angle, edge) for edge, angle in lot_legs]
    order = [edge for _, edge in sorted(legs)]
    # the lot's legs lie side by side around the junction: one crossing over each run of them
    start = next((i for i, edge in enumerate(order) if edge not in ours), 0)
    order = order[start:] + order[:start]
    runs, run = [], []
    for edge in order:
        if edge in ours:
            run.append(edge)
        elif run:
            runs.append(run)
            run = []
    if run:
        runs.append(run)
    return [f'    <crossing node="{junction}" edges="{" ".join(r)}"/>' for r in runs]
