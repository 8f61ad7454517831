"""The merged network: the user's network with the lot joined at a junction, built with netconvert.

The lot's edges (network.py: approach, lot_<section>, lot_turn_<i>, exit) are written in the
network's coordinates (the lot's frame, frame.py) and joined to the user's junction by its
driveway (driveway.py: an access road into the approach and an egress road out of the exit road,
each two one-lane edges, along placement.lot_roads). netconvert reads the user's .net.xml and these
plain files and writes merged.net.xml as it builds it (nothing is edited afterwards); the user's
files are never written. The lot's roads allow the fleet's vehicle class alone
(`scenario.fleet_vclass`), so no background vehicle can route through the lot, and every street
lane a passenger car may use admits that class too. How the roads meet the junction is
junction.py; its signal programs stay the user's (signals.py). Beside the network: the lot's
parkingAreas and the fleet's vehicle types in the network's coordinates, the user's route files
with vehicles bound for the lot (joiners.py), a .sumocfg of the merged scenario that opens in
sumo-gui, and a stamp with the hash of every input (the lot, the placement, the user's files'
bytes): a folder whose stamp matches is used as it is. A new build is loaded in SUMO for a few
steps (loadcheck.py) before its stamp is written, so a network SUMO cannot run is refused then.
"""
from __future__ import annotations

import json
import os
import subprocess
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from ..config import ScenarioConfig, to_dict
from ..layout import Lot, geometry_hash
from ..sumo.binaries import sumo_binary
from ..sumo.xmlattr import quoteattr
from ..sumo.network import (APPROACH_EDGE, EDGE_SPEED_MPS, EXIT_EDGE, PLACED_DECEL_MPS2, PLACED_MAX_SPEED_MPS,
                            PRECISION, VehicleTypeId, _fmt, _locked, _lock_path, _stamp_hash, _write, connections_xml,
                            input_hash, lot_edges, node_positions, parking_area_id, parking_xml,
                            placed_action_step_s)
from .errors import ScenarioError
from ..sumo.frame import LotFrame
from .driveway import access_edges, driveway_edges, driveway_xml, egress_edges, lot_route
from .junction import STREET_VCLASS, crossings_xml, leg_angle, street_links_xml
from .loadcheck import check_loads
from .netfile import NetInfo, UserScenario, read_net
from .placement import JunctionSite, check_apart, check_placement, lot_roads, placement_problem
from .placement_search import search_placement
from .joiners import adapted_demand
from .signals import programs_xml

STREET_TYPE = "fleet_street"   # a fleet vehicle's type in the streets: it teleports as the scenario's do
DRIVEWAY_TYPE = "fleet_driveway"  # the same on the lot's roads up to the approach: it never teleports
MERGE_VERSION = 5              # bump when the files written here change for the same inputs


@dataclass(frozen=True)
class Site:
    """A lot joined to the network: its config and lot, the junction, and the prefix of its SUMO ids
    ("" for the config's own lot; another lot's edges, nodes, parkingAreas and vTypes get its name)."""

    cfg: ScenarioConfig
    lot: Lot
    junction: str
    placement: tuple[float, ...] | str
    prefix: str = ""
    key: str = "scenario"     # how bad input about it is named


@dataclass(frozen=True)
class MergedFiles:
    directory: Path
    net: Path
    parking: Path
    fleet: Path
    sumocfg: Path
    stamp: Path
    frame: LotFrame
    input_hash: str
    more: tuple[tuple[str, LotFrame, Path], ...] = ()   # every further lot: (prefix, frame, parkingAreas)
    additional: tuple[Path, ...] = ()   # the user's additional files as the run loads them (signals.py) ...
    routes: tuple[Path, ...] = ()       # ... and route files (joiners.py), then the fleet's own files
    auto_placed: bool = False           # the config's own lot was placed by the search

    def site(self, index: int) -> tuple[str, LotFrame, Path]:
        """(prefix, frame, parkingAreas file) of lot `index`: 0 the config's own, then more_lots."""
        return ("", self.frame, self.parking) if index == 0 else self.more[index - 1]


def merged_files(directory: Path, frame: LotFrame, key: str, more: tuple[tuple[str, LotFrame], ...] = (),
                 additional: tuple[Path, ...] = (), routes: tuple[Path, ...] = (),
                 auto_placed: bool = False) -> MergedFiles:
    return MergedFiles(directory, directory / "merged.net.xml", directory / "lot.parking.add.xml",
                       directory / "fleet.add.xml", directory / "merged.sumocfg", directory / "merged.stamp.json",
                       frame, key, tuple((p, f, directory / f"{p}lot.parking.add.xml") for p, f in more),
                       additional, routes, auto_placed)


def merge_hash(cfg: ScenarioConfig, user: UserScenario, frame: LotFrame,
               more: list[tuple["Site", LotFrame]] = ()) -> str:
    sc = to_dict(cfg.scenario)
    payload = {"merge": MERGE_VERSION, "lot": input_hash(cfg), "user": user.content_hash(),
               "frame": [frame.x_m, frame.y_m, frame.rotation_deg], "junction": sc["junction"],
               "access_speed": sc["access_speed_mps"], "street_speed": sc["street_max_speed_mps"],
               "roads": [sc["road_lead_m"], sc["road_turn_radius_m"]], "vclass": sc["fleet_vclass"],
               "fleet_vtypes": sc["fleet_vtypes"]}
    if more:  # absent for one lot: its folder stays where it was
        payload["more"] = [[site.prefix, input_hash(site.cfg), site.junction,
                            [f.x_m, f.y_m, f.rotation_deg]] for site, f in more]
    return geometry_hash(payload)


def _placement_key(site: Site, user: UserScenario, before: list[tuple[Site, LotFrame]]) -> str:
    sc = to_dict(site.cfg.scenario)
    return geometry_hash({"merge": MERGE_VERSION, "lot": input_hash(site.cfg), "user": user.content_hash(),
                          "junction": site.junction, "search": [sc[k] for k in (
                              "clearance_m", "placement_search_m", "placement_rotation_step_deg", "road_lead_m",
                              "road_turn_radius_m")],
                          "before": [[input_hash(o.cfg), o.junction, [f.x_m, f.y_m, f.rotation_deg]]
                                     for o, f in before]})


def _site_frame(site: Site, user: UserScenario, net: NetInfo, before: list[tuple[Site, LotFrame]],
                cache_dir: Path) -> LotFrame:
    """Where the site's lot lies: its placement, checked; or ("auto") the search's, cached by its inputs."""
    def roads_of(s: Site, frame: LotFrame):
        return lot_roads(s.cfg, s.lot, frame, JunctionSite.of(net, s.junction, s.cfg.lot.lane_width_m))

    roads_before = [(o, f, roads_of(o, f)) for o, f in before]

    def clash(frame: LotFrame) -> str | None:
        for other, other_frame, roads in roads_before:
            try:
                check_apart(other.cfg, other.lot, other_frame, site.cfg, site.lot, frame, site.key, roads,
                            roads_of(site, frame))
            except ScenarioError as exc:
                return str(exc)
        return None

    if site.placement != "auto":
        x, y, rot = site.placement
        frame = LotFrame(float(x), float(y), float(rot))
        check_placement(site.cfg, site.lot, net, frame, site.junction, site.key)
        problem = clash(frame)
        if problem:
            raise ScenarioError(problem)
        return frame
    path = cache_dir / "placements" / f"{_placement_key(site, user, before)}.json"
    try:
        x, y, rot = json.loads(path.read_text())["placement"]
        return LotFrame(x, y, rot)
    except (OSError, ValueError, KeyError, TypeError):
        pass
    try:
        frame = search_placement(site.cfg, site.lot, net, site.junction, clash)
    except ScenarioError as exc:
        raise ScenarioError(str(exc).replace("scenario.placement", f"{site.key}.placement", 1)) from None
    path.parent.mkdir(parents=True, exist_ok=True)
    _write(path, json.dumps({"placement": [frame.x_m, frame.y_m, frame.rotation_deg]}) + "\n")
    return frame


def ensure_merged(cfg: ScenarioConfig, lot: Lot, user: UserScenario, net: NetInfo,
                  more: list[Site] = ()) -> MergedFiles:
    """The merged network's folder for these inputs, built unless its stamp matches; placements
    found ("auto") or checked."""
    sc = cfg.scenario
    assert sc is not None
    sites = [Site(cfg, lot, sc.junction, sc.placement), *more]
    build_dir = cfg.resolve_path(sc.build_dir)
    placed: list[tuple[Site, LotFrame]] = []
    for site in sites:
        if site.junction not in net.junctions:
            raise ScenarioError(f"{site.key}.junction: {site.junction!r} is not a junction of {user.net.name}")
        check_ids_free(site, net, user.net)
        if not any(e.lanes_allowing(STREET_VCLASS) for e in net.edges.values()
                   if site.junction in (e.from_node, e.to_node)):
            raise ScenarioError(f"{site.key}.junction: no street a car may use meets junction {site.junction!r}")
        placed.append((site, _site_frame(site, user, net, placed, build_dir)))
    frames = [f for _, f in placed]
    key = merge_hash(cfg, user, frames[0], placed[1:])
    directory = build_dir / key
    demand, twins = adapted_demand(user, directory, lot_areas(sites), set(sc.fleet_vtypes), sc.fleet_vclass)
    files = merged_files(directory, frames[0], key, tuple((s.prefix, f) for s, f in placed[1:]),
                         (*user.additional, *((twins,) if twins else ())),
                         tuple(demand.get(p, p) for p in user.routes), sc.placement == "auto")
    if _stamp_hash(files.stamp) == key:
        return files
    directory.mkdir(parents=True, exist_ok=True)
    with _locked(_lock_path(directory)):
        if _stamp_hash(files.stamp) != key:
            _build(sites, frames, user, net, files)
    return files


def _build(sites: list[Site], frames: list[LotFrame], user: UserScenario, user_net: NetInfo,
           files: MergedFiles) -> None:
    cfg, lot = sites[0].cfg, sites[0].lot
    sc = cfg.scenario
    assert sc is not None
    d = files.directory
    plain: dict[str, list[str]] = {"nod": [], "edg": ["streets.edg.xml"], "con": []}
    _write(d / "streets.edg.xml", street_permissions_xml(user_net, sc.fleet_vclass))
    for site, frame in zip(sites, frames):
        p = site.prefix
        roads = lot_roads(site.cfg, site.lot, frame, JunctionSite.of(user_net, site.junction,
                                                                     site.cfg.lot.lane_width_m))
        driveway = driveway_xml(site.cfg, site.lot, site.junction, p, sc.fleet_vclass, sc.access_speed_mps,
                                roads.access, roads.egress, user_net.lefthand, _fmt)
        _write(d / f"{p}lot.nod.xml", _nodes_xml(site.lot, frame, p))
        _write(d / f"{p}lot.edg.xml", _edges_xml(site.cfg, site.lot, frame, p, sc.fleet_vclass, driveway[0]))
        _write(d / f"{p}lot.con.xml", _connections_xml(site.lot, user_net, site.junction, p, roads, driveway[1]))
        for kind in plain:
            plain[kind].append(f"{p}lot.{kind}.xml")
    programs = programs_xml(user.net, user_net, {s.junction for s in sites})
    if programs is not None:  # the junctions' signal programs as they were (signals.py)
        _write(d / "signals.tll.xml", programs)
    out = d / "merged.net.xml.new"
    cmd = [str(sumo_binary("netconvert")), "--sumo-net-file", str(user.net),
           "--node-files", ",".join(plain["nod"]), "--edge-files", ",".join(plain["edg"]),
           "--connection-files", ",".join(plain["con"]),
           *(["--tllogic-files", "signals.tll.xml"] if programs is not None else []),
           "--output-file", out.name, "--offset.disable-normalization", "true",
           "--geometry.remove", "false", "--output.street-names", "false", "--no-warnings", "true",
           "--precision", str(PRECISION)]  # 0.1 mm, as the lot alone: its lanes where the controller has them
    result = subprocess.run(cmd, capture_output=True, text=True, cwd=d)
    if result.returncode != 0:
        raise ScenarioError(f"scenario.junction: netconvert could not join the lot at {sc.junction!r}: "
                            f"{' '.join(result.stderr.split())[:300]}")
    os.replace(out, files.net)
    merged_net = read_net(files.net, "scenario (merged network)")
    lefthand = merged_net.lefthand
    _write(files.parking, _parking_xml(lot, cfg.vehicle.length_m, frames[0], lefthand=lefthand))
    for site, (prefix, frame, parking) in zip(sites[1:], files.more):
        _write(parking, _parking_xml(site.lot, site.cfg.vehicle.length_m, frame, prefix, lefthand))
    _write(files.fleet, "".join([fleet_types_xml(cfg).rsplit("</additional>", 1)[0],
                                 *(fleet_types_xml(s.cfg, s.prefix, sc.street_max_speed_mps).split("\n", 1)[1]
                                   .rsplit("</additional>", 1)[0] for s in sites[1:]), "</additional>\n"]))
    adapted_demand(user, d, lot_areas(sites), set(sc.fleet_vtypes), sc.fleet_vclass, write=True)
    _write(files.sumocfg, _sumocfg_xml(cfg, user, files))
    check_loads(files.sumocfg, user, cfg.timing.dt_s)
    _write(files.stamp, json.dumps({"input_hash": files.input_hash}, indent=2) + "\n")


def check_ids_free(site: Site, net: NetInfo, net_path: Path) -> None:
    """The ids the lot's edges and nodes take are not the network's own already."""
    nodes = {site.prefix + n for n in node_positions(site.lot)}
    for kind, taken, ours in (("an edge", net.edges, driveway_edges(site.lot, site.prefix)),
                              ("a junction", net.junctions, nodes)):
        clash = sorted(ours & set(taken))
        if clash:
            raise ScenarioError(f"scenario.net: {net_path.name} has {kind} named {clash[0]!r}, an id the lot's "
                                f"network takes ({', '.join(sorted(ours))}); rename it in your network"
                                + ("" if site.prefix else ", or give the lot another name as a further lot "
                                   "(scenario.more_lots)"))


def lot_areas(sites: list[Site]) -> set[str]:
    """The parkingArea ids of every lot."""
    return {s.prefix + parking_area_id(a.section, row) for s in sites for a in s.lot.aisles for row in a.rows}


def street_permissions_xml(net: NetInfo, vclass: str) -> str:
    """An edge patch that lets the fleet's class onto every street lane a passenger car may use
    (the user's network keeps every other permission as it is)."""
    lines = ["<edges>"]
    for e in sorted(net.edges.values(), key=lambda e: e.edge_id):
        patch = []
        for i, ln in enumerate(e.lanes):
            if not ln.allows(STREET_VCLASS) or ln.allows(vclass):
                continue
            if ln.allow is not None:
                patch.append(f'<lane index="{i}" allow="{" ".join(sorted(ln.allow | {vclass}))}"/>')
            else:
                rest = " ".join(sorted(ln.disallow - {vclass}))
                patch.append(f'<lane index="{i}" disallow="{rest}"/>' if rest else
                             f'<lane index="{i}" allow="all"/>')
        if patch:
            lines.append(f'    <edge id={quoteattr(e.edge_id)}>{"".join(patch)}</edge>')
    lines.append("</edges>")
    return "\n".join(lines) + "\n"


def _shape(frame: LotFrame, points) -> str:
    return " ".join(f"{_fmt(x)},{_fmt(y)}" for x, y in (frame.point_to_net(px, py) for px, py in points))


def _nodes_xml(lot: Lot, frame: LotFrame, prefix: str) -> str:
    half = lot.config.lane_width_m
    lines = ["<nodes>"]
    for node, (x, y) in node_positions(lot).items():
        nx, ny = frame.point_to_net(x, y)
        # a straight line across the road: netconvert keeps the lot's lanes as drawn (network.py)
        lines.append(f'    <node id="{prefix}{node}" x="{_fmt(nx)}" y="{_fmt(ny)}" type="priority" radius="0" '
                     f'shape="{_shape(frame, [(x, y + half), (x, y - half)])}"/>')
    lines.append("</nodes>")
    return "\n".join(lines) + "\n"


def _edges_xml(cfg: ScenarioConfig, lot: Lot, frame: LotFrame, prefix: str, vclass: str, driveway: list[str]) -> str:
    """The lot's edges and its driveway's, each allowing the fleet's class alone."""
    p = prefix
    width = _fmt(lot.config.lane_width_m)
    lines = ["<edges>"]
    for e in lot_edges(lot):
        # the approach's limit is the queue's speed: fleet vehicles slow down to it before they enter
        speed = cfg.timing.v_ref_mps if e.edge_id == APPROACH_EDGE else EDGE_SPEED_MPS
        lines.append(f'    <edge id="{p}{e.edge_id}" from="{p}{e.from_node}" to="{p}{e.to_node}" numLanes="2" '
                     f'width="{width}" speed="{_fmt(speed)}" spreadType="center" allow="{vclass}" '
                     f'shape="{_shape(frame, e.shape)}"/>')
    lines += [*driveway, "</edges>"]
    return "\n".join(lines) + "\n"


def _connections_xml(lot: Lot, net: NetInfo, junction: str, prefix: str, roads, driveway: list[str]) -> str:
    """The lot's own connections, its driveway's and the junction's (junction.py)."""
    p = prefix
    inner = [line.replace('from="', f'from="{p}').replace('to="', f'to="{p}')
             for line in connections_xml(lot).splitlines()[1:-1]]
    extra = street_links_xml(net, junction, access_edges(p), egress_edges(p))
    legs = [(e, leg_angle(roads.access, True)) for e in access_edges(p)] + \
        [(e, leg_angle(roads.egress, False)) for e in egress_edges(p)]
    crossings = crossings_xml(net, junction, legs)
    return "\n".join(["<connections>", *inner, *driveway, *extra, *crossings, "</connections>"]) + "\n"


def _parking_xml(lot: Lot, vehicle_length_m: float, frame: LotFrame, prefix: str = "",
                 lefthand: bool = False) -> str:
    """The lot's parkingAreas (network.py) with every space moved into the network's coordinates."""
    root = ET.fromstring(parking_xml(lot, vehicle_length_m, lefthand=lefthand))
    for area in root.iter("parkingArea"):
        area.attrib.update(id=prefix + area.attrib["id"], lane=prefix + area.attrib["lane"])
    for space in root.iter("space"):
        x, y, angle = frame.sumo_to_net(float(space.attrib["x"]), float(space.attrib["y"]),
                                        float(space.attrib["angle"]))
        space.attrib.update(x=_fmt(x), y=_fmt(y), angle=_fmt(angle))
    ET.indent(root, "    ")
    return ET.tostring(root, encoding="unicode") + "\n"


def fleet_types_xml(cfg: ScenarioConfig, prefix: str = "", street_max_speed_mps: float | None = None) -> str:
    """The fleet's vehicle types, all of the fleet's class: in the streets, on the lot's roads (the same
    driver), on the approach (the lot's), and placed. In the streets a fleet vehicle teleports where
    the scenario's --time-to-teleport has its own traffic teleport (a jam of the user's network); on
    the lot's roads it never does (a per-type setting: it may wait at the takeover line for a free
    spot as long as it takes). A further lot's types carry its prefix and take the street speed of
    the config's [scenario]."""
    veh, sumo, sc = cfg.vehicle, cfg.sumo, cfg.scenario
    street = street_max_speed_mps if street_max_speed_mps is not None else sc.street_max_speed_mps
    vclass = sc.fleet_vclass
    body = f'length="{_fmt(veh.length_m)}" width="{_fmt(veh.width_m)}" minGap="{_fmt(sumo.min_gap_m)}"'
    driver = (f'accel="{_fmt(sumo.accel_mps2)}" decel="{_fmt(sumo.decel_mps2)}" sigma="{_fmt(sumo.sigma)}" '
              f'speedFactor="1" speedDev="0"')
    never = 'timeToTeleport="-1"'  # the vType attribute (SUMO reads no generic param of that name)
    types = [
        f'    <vType id="{prefix}{STREET_TYPE}" vClass="{vclass}" {body} maxSpeed="{_fmt(street)}" '
        f'{driver} color="0.2,0.5,1"/>',
        f'    <vType id="{prefix}{DRIVEWAY_TYPE}" vClass="{vclass}" {body} maxSpeed="{_fmt(street)}" '
        f'{driver} color="0.2,0.5,1" {never}/>',
        f'    <vType id="{prefix}{VehicleTypeId.DRIVEN.value}" vClass="{vclass}" {body} '
        f'maxSpeed="{_fmt(cfg.timing.v_ref_mps)}" {driver} color="0.2,0.5,1" {never}/>',
        f'    <vType id="{prefix}{VehicleTypeId.PLACED.value}" vClass="{vclass}" {body} '
        f'maxSpeed="{_fmt(PLACED_MAX_SPEED_MPS)}" accel="{_fmt(PLACED_DECEL_MPS2)}" '
        f'decel="{_fmt(PLACED_DECEL_MPS2)}" emergencyDecel="{_fmt(PLACED_DECEL_MPS2)}" '
        f'apparentDecel="{_fmt(PLACED_DECEL_MPS2)}" sigma="0" speedFactor="1" speedDev="0" '
        f'actionStepLength="{_fmt(placed_action_step_s(cfg.timing.dt_s))}" '
        f'collisionMinGapFactor="0" color="1,0.6,0" {never}/>',
    ]
    return "\n".join(["<additional>", *types, "</additional>"]) + "\n"


def _sumocfg_xml(cfg: ScenarioConfig, user: UserScenario, files: MergedFiles) -> str:
    """The merged scenario for sumo-gui: the user's demand and additionals, the lot's files, the
    lot's step, the scenario's begin and end."""
    additional = ",".join([*(str(p) for p in files.additional), files.parking.name,
                           *(parking.name for _, _, parking in files.more), files.fleet.name])
    routes = ",".join(str(p) for p in files.routes)
    lines = ["<configuration>", "    <input>", f"        <net-file value={quoteattr(files.net.name)}/>"]
    if routes:
        lines.append(f"        <route-files value={quoteattr(routes)}/>")
    lines += [f"        <additional-files value={quoteattr(additional)}/>", "    </input>", "    <time>",
              f'        <step-length value="{_fmt(cfg.timing.dt_s)}"/>']
    lines += [f"        <{k} value={quoteattr(user.options[k])}/>" for k in ("begin", "end") if k in user.options]
    lines += ["    </time>", "</configuration>"]
    return "\n".join(lines) + "\n"


def check_origins(cfg: ScenarioConfig, merged: NetInfo, user_net: NetInfo,
                  prefix: str = "") -> list[tuple[str, float]]:
    """(origin edge, weight) of the fleet, each with a route for the fleet's class to the lot (of
    `prefix`); else a ScenarioError naming it."""
    sc = cfg.scenario
    assert sc is not None
    vclass = sc.fleet_vclass
    accesses = access_edges(prefix)
    fed = set().union(*merged._successors_of(vclass).values()) if merged.connections else set()
    if not all(a in merged.edges and a in fed for a in accesses):
        raise ScenarioError(f"scenario.junction: no street into junction {sc.junction!r} connects to the lot")
    if not sc.origins:
        # no origins given: every fringe edge from which the fleet reaches the lot (a fringe edge of a
        # one-way street leading out of the network, or of a part cut off from the lot, is none)
        fringe = user_net.fringe_edges(STREET_VCLASS)
        origins = [(e, 1.0) for e in fringe if merged.edges[e].lanes_allowing(vclass)
                   and all(merged.reaches(e, a, vclass) for a in accesses)]
        if not origins:
            raise ScenarioError(f"scenario.origins: none of the network's {len(fringe)} fringe edges a car may use "
                                f"has a route to the lot at junction {sc.junction!r}; list the origins")
        return origins
    origins = [(o.edge, o.weight) for o in sc.origins]
    for i, (edge, _) in enumerate(origins):
        key = f"scenario.origins[{i}].edge"
        if edge not in user_net.edges:
            raise ScenarioError(f"{key}: {edge!r} is not an edge of the network")
        if not merged.edges[edge].lanes_allowing(vclass):
            raise ScenarioError(f"{key}: no lane of {edge!r} lets a car on")
        if not all(merged.reaches(edge, a, vclass) for a in accesses):
            raise ScenarioError(f"{key}: no route from {edge!r} to the lot at junction {sc.junction!r}")
    return origins


def street_lanes(net: NetInfo, frame: LotFrame, own: set[str]) -> list:
    """Every lane of a merged network but the edges in `own`, as (M, 2) arrays in the lot's frame."""
    import numpy as np

    return [np.array([frame.point_to_lot(x, y) for x, y in shape]) for e in net.edges.values()
            if e.edge_id not in own for shape in e.lane_shapes]


def run_street_lanes(cfg: ScenarioConfig, lot: Lot, settings: dict) -> list:
    """The street lanes of a finished run (summary.json settings), from the merged network it ran on,
    if its build folder is still there; else none."""
    sc, info = cfg.scenario, settings.get("scenario")
    if sc is None or not info or "merged_network" not in info:
        return []
    net_path = cfg.resolve_path(sc.build_dir) / info["merged_network"] / "merged.net.xml"
    if not net_path.is_file():
        return []
    name = info.get("lot", "lot")
    prefix = "" if name == "lot" else f"{name}_"
    x, y, rot = info["placement"]
    return street_lanes(read_net(net_path), LotFrame(x, y, rot), {prefix + e.edge_id for e in lot_edges(lot)})


def read_merged(files: MergedFiles) -> NetInfo:
    return read_net(files.net, "scenario (merged network)")


__all__ = ["DRIVEWAY_TYPE", "STREET_TYPE", "MergedFiles", "check_origins", "ensure_merged",
           "fleet_types_xml", "lot_route", "placement_problem", "read_merged", "EXIT_EDGE"]
