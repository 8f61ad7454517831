"""The SUMO network of a lot: plain XML written from the lot geometry, built with netconvert.

Pieces (ids are stable; a wider network can connect to `approach` and `exit`):

    edge              from node        to node         what
    approach          approach_start   entrance        the road before the entrance gate (outside queue)
    lot_<section>     ...              ...             each aisle, in driving order
    lot_turn_<i>      <section>_end    <next>_start    the U-turn after the i-th aisle
    exit              outlet           exit_end        the road after the outlet gate

The first aisle starts at node `entrance`, the last one ends at node `outlet`. Every edge has
two lanes, spread around the edge's shape (the aisle centre line): SUMO lane 0 is the right
lane (LaneId.RIGHT), lane 1 the left one. With a U-turn centre line of radius (R_inner +
R_outer) / 2 the two lane centre lines are exactly the lot's LanePath centre lines. Each
junction has a custom shape: a straight line across the road at the node, so netconvert
neither cuts the lanes back nor bends them; the network has no internal lanes (vehicles pass
from one edge's lane to the next directly).

Further files: the spots as parkingArea spaces (one parkingArea per row of a section), the
vehicle types and the route (see `VehicleTypeId`), and a .sumocfg that opens in sumo-gui.
`ensure_network` uses a folder whose stamp file has the hash of the inputs, and builds one where none has.
"""

from __future__ import annotations

import contextlib
import dataclasses
import fcntl
import json
import math
import os
import subprocess
import tempfile
from dataclasses import dataclass
from enum import Enum
from pathlib import Path
from typing import Iterator
from .xmlattr import quoteattr

from ..config import ScenarioConfig
from ..layout import LaneId, Lot, Spot, geometry_hash
from .binaries import sumo_binary
from .convert import heading_to_sumo_angle

# Bump when the files this module writes change for the same inputs (forces a rebuild).
BUILDER_VERSION = 8
# Angular step of the polylines approximating the U-turn arcs: 1 degree keeps the chord
# error below 0.3 mm on a 7 m radius.
ARC_STEP_RAD = math.radians(1.0)
# A parked vehicle's reported angle is the space's angle plus this (measured with SUMO 1.28).
SPACE_ANGLE_OFFSET_DEG = 180.0
# Coordinates in the written files: 0.1 mm.
PRECISION = 4


class NetworkError(ValueError):
    """A lot that the SUMO network cannot represent, or a netconvert failure."""


APPROACH_EDGE = "approach"   # where the outside queue forms; ends at the entrance gate
EXIT_EDGE = "exit"           # begins at the outlet gate


def aisle_edge(section: str) -> str:
    return f"lot_{section}"


def turn_edge(index: int) -> str:
    return f"lot_turn_{index}"


@dataclass(frozen=True)
class EdgeSpec:
    """One edge of the lot's network: its id, its end nodes and its shape (centre line points)."""

    edge_id: str
    from_node: str
    to_node: str
    shape: tuple[tuple[float, float], ...]


class VehicleTypeId(str, Enum):
    DRIVEN = "fleet"          # driven by SUMO's car following (the approach, SUMO alone, the baseline)
    PLACED = "fleet_placed"   # placed by the controller with moveToXY (see adapter.py)


_LANE_INDEX = {LaneId.RIGHT: 0, LaneId.LEFT: 1}  # SUMO counts lanes from the outer side: the right


def sumo_lane_index(lane: LaneId, lefthand: bool = False) -> int:
    """SUMO's lane index of one of our lanes on a lot or approach edge (in a left-hand network SUMO
    counts from the left)."""
    return 1 - _LANE_INDEX[lane] if lefthand else _LANE_INDEX[lane]


def lane_from_sumo_index(index: int, lefthand: bool = False) -> LaneId:
    for lane in _LANE_INDEX:
        if sumo_lane_index(lane, lefthand) == index:
            return lane
    raise ValueError(f"SUMO lane index {index} is not a lot lane (0 or 1)")


ROUTE_ID = "fleet_through"
# Limits of the placed type: SUMO must neither warn about nor limit what moveToXY does.
PLACED_MAX_SPEED_MPS = 1000.0
# Edge speed limit: above every vehicle's maxSpeed, so that the vehicle types alone set the speeds
# (SUMO-driven vehicles drive at v_ref) and SUMO does not judge placed vehicles by the lane's limit.
EDGE_SPEED_MPS = 1000.0
PLACED_DECEL_MPS2 = 10000.0
SUMO_DEFAULT_TAU_S = 1.0       # neither vehicle type sets tau: SUMO's default reaction time (s)
RELEASE_MARGIN_M = 5.0         # beyond the distance at which a controlled vehicle could hold one SUMO drives


def placed_action_step_s(dt_s: float) -> float:
    """The placed type's action step: the longest multiple of the step length up to SUMO's
    default tau (SUMO warns about a longer one)."""
    return max(1, math.floor(SUMO_DEFAULT_TAU_S / dt_s + 1e-9)) * dt_s


def unreachable_past_gate_m(cfg: ScenarioConfig) -> float:
    """Arc length past the gate (m) beyond which the rear of a controlled vehicle on its lane can
    hold no vehicle SUMO drives (`sumo.mirror_lot = false` takes it out of SUMO there).

    A vehicle SUMO drives is taken over when its front reaches the takeover line, so its front is
    never more than one step of v_ref beyond it. Krauss holds a follower at full speed v behind a
    leader that can stop at once (the placed type's apparentDecel) only when the gap after minGap
    is below v * tau + v^2 / (2 decel); a rear further ahead than that, plus a margin, is out of reach.
    """
    v, dt = cfg.timing.v_ref_mps, cfg.timing.dt_s
    front = -cfg.lot.takeover_before_gate_m + v * dt
    hold = cfg.sumo.min_gap_m + v * SUMO_DEFAULT_TAU_S + v * v / (2.0 * cfg.sumo.decel_mps2)
    return front + hold + RELEASE_MARGIN_M


# The lot settings the files depend on (not e.g. the takeover line or the initial occupancy).
NETWORK_LOT_FIELDS = ("x_start_m", "aisles", "turns", "spot_width_m", "spot_depth_m", "lane_width_m",
                      "approach_length_m", "exit_length_m")


@dataclass(frozen=True)
class NetworkFiles:
    """The built files of one lot (absolute paths) and the hash of their inputs."""

    directory: Path
    net: Path           # lot.net.xml
    parking: Path       # lot.parking.add.xml: one parkingArea per row and section, a space per spot
    fleet: Path         # fleet.add.xml: vehicle types and the route
    sumocfg: Path       # lot.sumocfg (opens in sumo-gui)
    stamp: Path         # lot.stamp.json
    input_hash: str


def network_files(directory: Path, input_hash: str = "") -> NetworkFiles:
    d = Path(directory)
    return NetworkFiles(d, d / "lot.net.xml", d / "lot.parking.add.xml", d / "fleet.add.xml",
                        d / "lot.sumocfg", d / "lot.stamp.json", input_hash)


def input_hash(cfg: ScenarioConfig) -> str:
    """Hash of everything the files depend on: lot and body geometry, vehicle-type values, step."""
    payload = {
        "builder": BUILDER_VERSION,
        "lot": {k: _plain(getattr(cfg.lot, k)) for k in NETWORK_LOT_FIELDS},
        "body": [cfg.vehicle.length_m, cfg.vehicle.width_m],
        "v_ref_mps": cfg.timing.v_ref_mps,
        "dt_s": cfg.timing.dt_s,
        "sumo": [cfg.sumo.min_gap_m, cfg.sumo.accel_mps2, cfg.sumo.decel_mps2, cfg.sumo.sigma],
    }
    return geometry_hash(payload)


def _plain(value: object) -> object:
    """Config values as JSON-able data (aisles and turns are dataclasses)."""
    if isinstance(value, tuple):
        return [_plain(v) for v in value]
    if dataclasses.is_dataclass(value):
        return dataclasses.asdict(value)
    return value


def ensure_network(cfg: ScenarioConfig, lot: Lot) -> NetworkFiles:
    """The lot's network files: those of cfg.sumo.net_dir if their stamp's hash is the inputs', else
    those of cfg.sumo.net_cache_dir/<hash>, built there on first use. A folder with files made for
    other inputs (the committed networks among them) is never rewritten; an empty or new
    net_dir is built in place.

    Safe for concurrent callers (sweep workers): the check and build hold a lock file, and the
    stamp is written last, so a half-written folder is never taken as current.
    """
    wanted = input_hash(cfg)
    directory = cfg.resolve_path(cfg.sumo.net_dir)
    files = network_files(directory, wanted)
    if _stamp_hash(files.stamp) == wanted:
        return files
    if directory.exists() and any(directory.iterdir()):
        directory = cfg.resolve_path(cfg.sumo.net_cache_dir) / wanted
        files = network_files(directory, wanted)
        if _stamp_hash(files.stamp) == wanted:
            return files
    directory.mkdir(parents=True, exist_ok=True)
    with _locked(_lock_path(directory)):
        if _stamp_hash(files.stamp) != wanted:
            build_network(cfg, lot, directory)
    return files


def build_network(cfg: ScenarioConfig, lot: Lot, directory: Path) -> NetworkFiles:
    """Write the plain XML, run netconvert, write the additional files, sumocfg and stamp."""
    check_representable(lot)
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    files = network_files(directory, input_hash(cfg))
    plain = {"nod": directory / "lot.nod.xml", "edg": directory / "lot.edg.xml", "con": directory / "lot.con.xml"}
    _write(plain["nod"], nodes_xml(lot, cfg))
    _write(plain["edg"], edges_xml(lot, cfg))
    _write(plain["con"], connections_xml(lot))
    # A fixed name for netconvert's output keeps the net's header stable (ensure_network holds the lock).
    out = directory / "lot.net.xml.new"
    # Relative file names (run in the network folder): the net's header records them.
    cmd = [str(sumo_binary("netconvert")),
           "--node-files", plain["nod"].name, "--edge-files", plain["edg"].name,
           "--connection-files", plain["con"].name, "--output-file", out.name,
           "--offset.disable-normalization", "true",  # keep the lot's own coordinates
           "--no-turnarounds", "true",
           # The lot's junctions join collinear lanes: no internal lanes needed, and SUMO steps ~20% faster.
           "--no-internal-links", "true",
           "--geometry.remove", "false",
           "--precision", str(PRECISION),
           "--output.street-names", "false",
           "--no-warnings", "true"]
    result = subprocess.run(cmd, capture_output=True, text=True, cwd=directory)
    if result.returncode != 0:
        raise NetworkError(f"netconvert failed ({result.returncode}): {result.stderr.strip()[:500]}")
    os.replace(out, files.net)
    _write(files.parking, parking_xml(lot, cfg.vehicle.length_m))
    _write(files.fleet, fleet_xml(cfg, lot))
    _write(files.sumocfg, sumocfg_xml(cfg, files))
    _write(files.stamp, json.dumps({"input_hash": files.input_hash}, indent=2) + "\n")
    return files


def check_representable(lot: Lot) -> None:
    """A two-lane edge needs both lanes' U-turn arcs to share their centres (R_outer - R_inner = lane width)."""
    c = lot.config
    for i, turn in enumerate(c.turns):
        if not math.isclose(turn.outer_radius_m - turn.inner_radius_m, c.lane_width_m, abs_tol=1e-9):
            raise NetworkError(f"lot.turns[{i}].outer_radius_m: {turn.outer_radius_m} m; the SUMO network needs "
                               f"outer - inner turn radius = lane width ({turn.inner_radius_m} + "
                               f"{c.lane_width_m} m)")


# --------------------------------------------------------------------------- geometry

def uturn_centre_line(lot: Lot, index: int = 0) -> list[tuple[float, float]]:
    """The centre line of the U-turn after aisle `index` as a polyline: quarter circle, straight
    piece, quarter circle (the mean of its two lanes' paths)."""
    a, b = lot.aisles[index], lot.aisles[index + 1]
    turn = lot.config.turns[index]
    radius = (turn.inner_radius_m + turn.outer_radius_m) / 2.0
    d = a.direction
    up = 1.0 if b.center_y > a.center_y else -1.0
    sign = d * up  # +1: counter-clockwise
    x_turn = a.x_end
    c_first, c_second = a.center_y + up * radius, b.center_y - up * radius
    n = max(2, math.ceil((math.pi / 2) / ARC_STEP_RAD))
    start1 = -up * math.pi / 2
    start2 = 0.0 if d > 0 else math.pi
    pts = [(x_turn + radius * math.cos(start1 + sign * (math.pi / 2) * i / n),
            c_first + radius * math.sin(start1 + sign * (math.pi / 2) * i / n)) for i in range(n + 1)]
    pts += [(x_turn + radius * math.cos(start2 + sign * (math.pi / 2) * i / n),
             c_second + radius * math.sin(start2 + sign * (math.pi / 2) * i / n)) for i in range(n + 1)]
    if abs(c_second - c_first) < 1e-9:  # no straight piece: drop the duplicated joint
        pts.pop(n + 1)
    pts[0] = (x_turn, a.center_y)
    pts[-1] = (x_turn, b.center_y)
    return pts


def _fmt(v: float) -> str:
    s = f"{v:.{PRECISION}f}".rstrip("0").rstrip(".")
    return "0" if s in ("-0", "") else s


def _shape(points: list[tuple[float, float]] | tuple[tuple[float, float], ...]) -> str:
    return " ".join(f"{_fmt(x)},{_fmt(y)}" for x, y in points)


def lot_edges(lot: Lot) -> list[EdgeSpec]:
    """The route's edges in driving order: approach, aisles and turns, exit."""
    c = lot.config
    first, last = lot.aisles[0], lot.aisles[-1]
    edges = [EdgeSpec(APPROACH_EDGE, "approach_start", "entrance",
                      ((first.x_start - c.approach_length_m, first.center_y), (first.x_start, first.center_y)))]
    n = len(lot.aisles)
    for i, aisle in enumerate(lot.aisles):
        start = "entrance" if i == 0 else f"{aisle.section}_start"
        end = "outlet" if i == n - 1 else f"{aisle.section}_end"
        edges.append(EdgeSpec(aisle_edge(aisle.section), start, end,
                              ((aisle.x_start, aisle.center_y), (aisle.x_end, aisle.center_y))))
        if i < n - 1:
            edges.append(EdgeSpec(turn_edge(i), end, f"{lot.aisles[i + 1].section}_start",
                                  tuple(uturn_centre_line(lot, i))))
    x_exit = last.x_end + last.direction * c.exit_length_m
    edges.append(EdgeSpec(EXIT_EDGE, "outlet", "exit_end", ((last.x_end, last.center_y), (x_exit, last.center_y))))
    return edges


def route_edges(lot: Lot) -> list[str]:
    return [e.edge_id for e in lot_edges(lot)]


def node_positions(lot: Lot) -> dict[str, tuple[float, float]]:
    nodes: dict[str, tuple[float, float]] = {}
    for e in lot_edges(lot):
        nodes.setdefault(e.from_node, e.shape[0])
        nodes.setdefault(e.to_node, e.shape[-1])
    return nodes


def nodes_xml(lot: Lot, cfg: ScenarioConfig) -> str:
    half = lot.config.lane_width_m
    lines = ['<nodes>']
    for node, (x, y) in node_positions(lot).items():
        # A custom shape across the road: netconvert keeps the lanes as drawn, internal lanes have length 0.
        shape = _shape([(x, y + half), (x, y - half)])
        lines.append(f'    <node id="{node}" x="{_fmt(x)}" y="{_fmt(y)}" type="priority" '
                     f'radius="0" shape="{shape}"/>')
    lines.append('</nodes>')
    return "\n".join(lines) + "\n"


def edges_xml(lot: Lot, cfg: ScenarioConfig) -> str:
    c = lot.config
    lines = ['<edges>']
    for e in lot_edges(lot):
        lines.append(f'    <edge id="{e.edge_id}" from="{e.from_node}" to="{e.to_node}" numLanes="2" '
                     f'width="{_fmt(c.lane_width_m)}" speed="{_fmt(EDGE_SPEED_MPS)}" '
                     f'spreadType="center" shape="{_shape(e.shape)}"/>')
    lines.append('</edges>')
    return "\n".join(lines) + "\n"


def connections_xml(lot: Lot) -> str:
    lines = ['<connections>']
    edges = route_edges(lot)
    for e1, e2 in zip(edges, edges[1:]):
        for lane in (0, 1):
            lines.append(f'    <connection from="{e1}" to="{e2}" fromLane="{lane}" toLane="{lane}"/>')
    lines.append('</connections>')
    return "\n".join(lines) + "\n"


def row_lane(spot: Spot) -> LaneId:
    """The lane a spot's row lies next to: row Y = 0 (left) is next to the left lane."""
    return LaneId.LEFT if spot.Y == 0 else LaneId.RIGHT


def row_edge(spot: Spot) -> str:
    return aisle_edge(spot.section)


def parking_area_id(section: str, Y: int) -> str:
    return f"pa_{section}_{Y}"


def space_xml(spot: Spot, lot: Lot, vehicle_length_m: float, angle_offset_deg: float) -> str:
    """A parking space for a body centred in the spot, long side across the aisle, facing away from the lane.

    SUMO puts a parked vehicle's position (its front bumper) at the space's x, y.
    """
    # Row Y = 0 lies left of the driving direction (aisle-local +y), row Y = 1 right of it.
    _, _, heading = lot.aisle(spot.section).to_world(0.0, 0.0, math.pi / 2 if spot.Y == 0 else -math.pi / 2)
    heading = float(heading)
    x = spot.x_center + vehicle_length_m / 2 * math.cos(heading)
    y = spot.y_center + vehicle_length_m / 2 * math.sin(heading)
    angle = (float(heading_to_sumo_angle(heading)) + angle_offset_deg) % 360.0
    return (f'        <space x="{_fmt(x)}" y="{_fmt(y)}" width="{_fmt(spot.width)}" '
            f'length="{_fmt(spot.depth)}" angle="{_fmt(angle)}"/>')


def parking_xml(lot: Lot, vehicle_length_m: float, spot_ids: set[int] | None = None, lefthand: bool = False) -> str:
    """One parkingArea per row of a section on the lane next to the row; a space per spot.

    spot_ids: only these spots get a space (the baseline leaves out occupied ones); None: all.
    lefthand: the lot inside a left-hand network (its lanes numbered from the left).
    """
    lines = ['<additional>']
    for aisle in lot.aisles:
        aisle_len = aisle.columns * lot.config.spot_width_m
        section = aisle.section
        for Y in aisle.rows:
            spots = [s for s in lot.spots if s.section == section and s.Y == Y
                     and (spot_ids is None or s.spot_id in spot_ids)]
            if not spots:
                continue
            lane = f"{row_edge(spots[0])}_{sumo_lane_index(row_lane(spots[0]), lefthand)}"
            lines.append(f'    <parkingArea id="{parking_area_id(section, Y)}" lane="{lane}" startPos="0" '
                         f'endPos="{_fmt(aisle_len)}" roadsideCapacity="0" friendlyPos="true">')
            lines += [space_xml(s, lot, vehicle_length_m, SPACE_ANGLE_OFFSET_DEG) for s in spots]
            lines.append('    </parkingArea>')
    lines.append('</additional>')
    return "\n".join(lines) + "\n"


def fleet_xml(cfg: ScenarioConfig, lot: Lot) -> str:
    """The two vehicle types (same body) and the route through the lot."""
    veh, sumo = cfg.vehicle, cfg.sumo
    body = f'length="{_fmt(veh.length_m)}" width="{_fmt(veh.width_m)}" minGap="{_fmt(sumo.min_gap_m)}"'
    driven = (f'    <vType id="{VehicleTypeId.DRIVEN.value}" vClass="passenger" {body} '
              f'maxSpeed="{_fmt(cfg.timing.v_ref_mps)}" accel="{_fmt(sumo.accel_mps2)}" '
              f'decel="{_fmt(sumo.decel_mps2)}" sigma="{_fmt(sumo.sigma)}" speedFactor="1" speedDev="0" '
              f'color="0.2,0.5,1"/>')
    # Placed vehicles: moveToXY decides where they are, so SUMO's speed and deceleration limits
    # must not warn about their steps (eq. 1 stops from v_ref within one step), and a collision
    # is a real overlap of bodies (collisionMinGapFactor 0). A SUMO-driven follower reads the
    # leader's large apparentDecel and so keeps a gap it could stop in if the leader stops at once.
    # SUMO's driver never decides for them either: a long action step spares SUMO its car-following
    # and lane-change work for them on most steps (placements are applied on every step).
    placed = (f'    <vType id="{VehicleTypeId.PLACED.value}" vClass="passenger" {body} '
              f'maxSpeed="{_fmt(PLACED_MAX_SPEED_MPS)}" accel="{_fmt(PLACED_DECEL_MPS2)}" '
              f'decel="{_fmt(PLACED_DECEL_MPS2)}" emergencyDecel="{_fmt(PLACED_DECEL_MPS2)}" '
              f'apparentDecel="{_fmt(PLACED_DECEL_MPS2)}" sigma="0" speedFactor="1" speedDev="0" '
              f'actionStepLength="{_fmt(placed_action_step_s(cfg.timing.dt_s))}" '
              f'collisionMinGapFactor="0" color="1,0.6,0"/>')
    route = f'    <route id="{ROUTE_ID}" edges="{" ".join(route_edges(lot))}"/>'
    return "\n".join(['<additional>', driven, placed, route, '</additional>']) + "\n"


def sumocfg_xml(cfg: ScenarioConfig, files: NetworkFiles) -> str:
    """A configuration that opens the lot in sumo-gui (no demand: the runs add their vehicles)."""
    additional = f"{files.parking.name},{files.fleet.name}"
    return "\n".join([
        '<configuration>',
        '    <input>',
        f'        <net-file value={quoteattr(files.net.name)}/>',
        f'        <additional-files value={quoteattr(additional)}/>',
        '    </input>',
        '    <time>',
        f'        <step-length value="{_fmt(cfg.timing.dt_s)}"/>',
        '    </time>',
        '    <processing>',
        # the runs' integration: without it SUMO switches to ballistic for the placed type's action step
        '        <step-method.ballistic value="false"/>',
        '        <collision.action value="warn"/>',
        '        <time-to-teleport value="-1"/>',
        '    </processing>',
        '</configuration>',
    ]) + "\n"


# --------------------------------------------------------------------------- files

def _stamp_hash(stamp: Path) -> str | None:
    try:
        return json.loads(stamp.read_text()).get("input_hash")
    except (OSError, ValueError):
        return None


def _write(path: Path, text: str) -> None:
    """Write atomically (a concurrent reader sees the old or the new file, never half of one)."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def _lock_path(directory: Path) -> Path:
    """A lock file outside the (committed) network folder, one per folder."""
    key = geometry_hash({"dir": str(directory.resolve())})
    return Path(tempfile.gettempdir()) / f"fleetpark-sumo-net-{key}.lock"


@contextlib.contextmanager
def _locked(lock_path: Path) -> Iterator[None]:
    with open(lock_path, "w") as fh:
        fcntl.flock(fh, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(fh, fcntl.LOCK_UN)
