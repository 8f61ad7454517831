"""Vehicles of the user's demand bound for a lot: SUMO loads them with the fleet's vehicle class.

A vehicle, trip or flow of the user's route files with a stop at one of the lots' parkingAreas, or
of a type in scenario.fleet_vtypes, joins the fleet when it departs (cosim.py). SUMO checks when it
loads such a vehicle that its class may use its stops' lanes and its route, and the lot's roads
allow the fleet's class alone (merge.py). So each route file with such vehicles is copied into the
merged network's folder with their type replaced by a twin of the fleet's class: the same vType
attributes (from the user's files where it is defined there) with the fleet's vClass, written to
`fleet_twins.add.xml`. The run and sumo-gui load the copies; the user's files are never written.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

from ..sumo.network import _write
from .netfile import UserScenario, open_xml

TWIN_SUFFIX = "@fleet"
DEFAULT_TYPE = "DEFAULT_VEHTYPE"
DEMAND_TAGS = ("vehicle", "trip", "flow")


def twin_type(vtype: str) -> str:
    """The fleet-class twin of a user's vehicle type."""
    return vtype + TWIN_SUFFIX


def _bound(el: ET.Element, lot_areas: set[str], fleet_vtypes: set[str]) -> bool:
    if el.attrib.get("type", DEFAULT_TYPE) in fleet_vtypes:
        return True
    return any(stop.attrib.get("parkingArea") in lot_areas for stop in el.iter("stop"))


def adapted_demand(user: UserScenario, directory: Path, lot_areas: set[str], fleet_vtypes: set[str],
                   vclass: str, write: bool = False) -> tuple[dict[Path, Path], Path | None]:
    """(user route file -> its copy in `directory` for every file with vehicles bound for a lot,
    the twins' additional file or None); with `write`, the files are written."""
    copies: dict[Path, Path] = {}
    twins: set[str] = set()
    roots = {}
    for i, path in enumerate(user.routes):
        root = open_xml(path, "scenario.routes")
        bound = [el for el in root if el.tag in DEMAND_TAGS and _bound(el, lot_areas, fleet_vtypes)]
        if not bound:
            continue
        copies[path] = directory / f"demand{i}_{path.name.removesuffix('.gz')}"
        for el in bound:
            vtype = el.attrib.get("type", DEFAULT_TYPE)
            twins.add(vtype)
            el.attrib["type"] = twin_type(vtype)
        roots[path] = root
    if not copies:
        return {}, None
    twin_file = directory / "fleet_twins.add.xml"
    if write:
        for path, root in roots.items():
            _write(copies[path], ET.tostring(root, encoding="unicode") + "\n")
        _write(twin_file, _twins_xml(user, sorted(twins), vclass))
    return copies, twin_file


def _twins_xml(user: UserScenario, types: list[str], vclass: str) -> str:
    """The twin vTypes: each user type's own attributes (where its files define it), the fleet's class."""
    defined: dict[str, ET.Element] = {}
    for path in (*user.additional, *user.routes):
        for el in open_xml(path, "scenario.routes").iter("vType"):
            defined.setdefault(el.attrib["id"], el)
    root = ET.Element("additional")
    for vtype in types:
        source = defined.get(vtype)
        twin = ET.SubElement(root, "vType", dict(source.attrib) if source is not None else {})
        for child in (source if source is not None else ()):
            twin.append(child)
        twin.attrib.update(id=twin_type(vtype), vClass=vclass)
    ET.indent(root, "    ")
    return ET.tostring(root, encoding="unicode") + "\n"
