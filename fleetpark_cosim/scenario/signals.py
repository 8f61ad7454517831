"""The user's own signal programs for the junction the lot joins, adapted to its new links.

netconvert gives the junction's traffic light a new signal program with the lot's links (and numbers
its links afresh). A program of the user's for that traffic light in an additional file (a
`tlLogic`) still has one state per old link, which SUMO refuses ("Mismatching phase size"). Such a
file is copied into the merged network's folder with every such program adapted, and the run loads
the copy: each old link keeps its state in every phase at its new index; a link from a street into
the lot's access road takes the state of the link of the same lane whose direction is nearest; a
link out of the lot's egress road, and a crossing over the lot's roads, is a minor green ('g': it
yields to every other stream). A program that controls a link the joined junction no longer has is
refused with one line.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

from ..sumo.network import _write
from .errors import ScenarioError
from .junction import leg_angle
from .netfile import Connection, NetInfo, UserScenario, open_xml

LOT_LINK_STATE = "g"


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


def _programs_for(path: Path, lights: set[str]) -> list[ET.Element]:
    return [t for t in open_xml(path, "scenario.additional").iter("tlLogic") if t.attrib.get("id") in lights]


def adapted_signal_files(user: UserScenario, user_net: NetInfo, directory: Path, junctions: set[str],
                         merged: NetInfo | None = None, write: bool = False) -> dict[Path, Path]:
    """User additional file -> its adapted copy in `directory`, for every file with a program for a
    traffic light at the junctions; with `write`, the copies are written (adapted to `merged`)."""
    lights = junction_lights(user_net, junctions)
    out = {}
    for i, path in enumerate(user.additional):
        if not lights or not _programs_for(path, lights):
            continue
        copy = directory / f"signals{i}_{path.name.removesuffix('.gz')}"
        out[path] = copy
        if write:
            assert merged is not None
            root = open_xml(path, "scenario.additional")
            for program in root.iter("tlLogic"):
                if program.attrib.get("id") in lights:
                    _adapt(program, user_net, merged, path)
            _write(copy, ET.tostring(root, encoding="unicode") + "\n")
    return out


def _link_keys(net: NetInfo, tl: str) -> dict[tuple, int]:
    """A traffic light's links by a key that names them the same in both networks: the lanes they
    join; for a crossing, the edges it crosses and which of its links it is (0, 1)."""
    keys: dict[tuple, int] = {}
    into_crossing: dict[str, list[int]] = {}
    for index, c in sorted(net.links_of(tl).items()):
        if c.to_edge.startswith(":"):   # a walking area into a crossing
            into_crossing.setdefault(c.to_edge, []).append(index)
        else:
            keys[(c.from_edge, c.from_lane, c.to_edge, c.to_lane)] = index
    crossing_edges = {cid: edges for per in net.crossings.values() for cid, edges in per.items()}
    for crossing, indices in into_crossing.items():
        for k, index in enumerate(indices):
            keys[("crossing", crossing_edges.get(crossing, (crossing,)), k)] = index
    return keys


def _direction(net: NetInfo, edge: str) -> float | None:
    e = net.edges.get(edge)
    if e is None or not e.lanes or len(e.lanes[0].shape) < 2:
        return None
    return leg_angle(list(e.lanes[0].shape), True)


def _adapt(program: ET.Element, old: NetInfo, new: NetInfo, path: Path) -> None:
    tl = program.attrib["id"]
    old_keys, new_keys = _link_keys(old, tl), _link_keys(new, tl)
    where = f"scenario.additional: the signal program {program.attrib.get('programID', '')!r} of traffic light " \
            f"{tl!r} in {path}"
    missing = [k for k in old_keys if k not in new_keys]
    if missing:
        raise ScenarioError(f"{where} controls a link the joined junction no longer has ({missing[0]}); "
                            f"write the program for the junction with the lot (fleetpark scenario build prints "
                            f"the merged network)")
    new_links = new.links_of(tl)
    size = max(new_links) + 1 if new_links else 0
    source: dict[int, int | None] = {}
    for key, index in new_keys.items():
        if key in old_keys:
            source[index] = old_keys[key]
        else:
            source[index] = _nearest_old_link(new_links[index], old, new, old_keys)
    for phase in program.iter("phase"):
        state = phase.attrib["state"]
        if len(state) != (max(old_keys.values()) + 1 if old_keys else 0):
            raise ScenarioError(f"{where} has {len(state)} states per phase for the junction's "
                                f"{len(old_keys)} links")
        phase.attrib["state"] = "".join(LOT_LINK_STATE if source.get(i) is None else state[source[i]]
                                        for i in range(size))


def _nearest_old_link(link: Connection, old: NetInfo, new: NetInfo, old_keys: dict[tuple, int]) -> int | None:
    """The old link whose state a new link takes: one from the same lane (else the same edge)
    towards the nearest direction (a street's link into the lot's access road); None for the lot's
    other links (out of its egress road, crossings over its roads)."""
    if link.from_edge not in old.edges:
        return None
    target = _direction(new, link.to_edge)
    same_lane = [(key, i) for key, i in old_keys.items() if key[0] == link.from_edge and key[1] == link.from_lane]
    candidates = same_lane or [(key, i) for key, i in old_keys.items() if key[0] == link.from_edge]
    if not candidates or target is None:
        return candidates[0][1] if candidates else None

    def turn(key: tuple) -> float:
        d = _direction(old, key[2])
        return math.inf if d is None else abs(math.remainder(d - target, 2 * math.pi))

    return min(candidates, key=lambda c: (turn(c[0]), c[1]))[1]
