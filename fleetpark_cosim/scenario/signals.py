"""The signals of the junction the lot joins stay the user's.

At a signalised junction the lot's driveway has no signal of its own: its links (from the streets
into the access road, and from the egress road into the streets) are uncontrolled (junction.py), so
they yield by the junction's right of way, like a driveway at a signalised crossroads. The traffic
light then controls exactly the links it controlled before, in the same order, so every signal
program for it stays valid: the network's own programs, which netconvert is given back as they were
(`programs_xml`, a tllogic input; it would compute a new one for a junction it changes), and the
user's own programs in additional files, which SUMO loads as they are.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

from .netfile import NetInfo, open_xml


def junction_lights(net: NetInfo, junctions: set[str]) -> set[str]:
    """The traffic lights that control links at these junctions."""
    out = set()
    for c in net.connections:
        if not c.tl:
            continue
        edge = net.edges.get(c.from_edge)
        node = edge.to_node if edge is not None else c.from_edge[1:].rsplit("_", 1)[0]
        if node in junctions:
            out.add(c.tl)
    return out


def programs_xml(net_path: Path, net: NetInfo, junctions: set[str]) -> str | None:
    """A netconvert tllogic file with the network's own programs of the traffic lights at these
    junctions and their links; None if none is signalised."""
    lights = junction_lights(net, junctions)
    if not lights:
        return None
    root = ET.Element("tlLogics")
    for el in open_xml(net_path, "scenario.net").iter("tlLogic"):
        if el.attrib.get("id") in lights:
            root.append(el)
    for c in net.connections:
        if c.tl in lights and c.from_edge in net.edges and c.to_edge in net.edges:
            ET.SubElement(root, "connection", {"from": c.from_edge, "to": c.to_edge, "fromLane": str(c.from_lane),
                                               "toLane": str(c.to_lane), "tl": c.tl, "linkIndex": str(c.link_index)})
    ET.indent(root, "    ")
    return ET.tostring(root, encoding="unicode") + "\n"
