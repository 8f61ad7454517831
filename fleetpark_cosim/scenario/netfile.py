"""What the lot needs to know of the user's scenario: its files (from a .sumocfg or listed) and, of
its network, the junctions (position, shape, crossings), the edges with their lanes (shape, width,
which vehicle classes may use them), the connections between lanes, and whether traffic keeps left.

Every file is read as SUMO reads it: plain or gzipped XML (SUMO decides by the file's first bytes,
not its name, and so does `open_xml`)."""

from __future__ import annotations

import gzip
import hashlib
import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

from ..config import ScenarioConfig
from ..config.files import existing_file
from .errors import ScenarioError

# sumocfg options that change how SUMO drives, read so that the lot's run keeps or checks them
DRIVING_OPTIONS = ("step-length", "step-method.ballistic", "time-to-teleport", "collision.action", "seed",
                   "begin", "end")
GZIP_MAGIC = b"\x1f\x8b"
DEFAULT_VCLASS = "passenger"   # SUMO's class of a vehicle whose type names none

Point = tuple[float, float]


def open_xml(path: Path, key: str) -> ET.Element:
    """The root element of an XML file, plain or gzipped; a file that does not parse is a
    ScenarioError naming `key` and the file."""
    try:
        with open(path, "rb") as fh:
            gzipped = fh.read(2) == GZIP_MAGIC
        with (gzip.open(path, "rb") if gzipped else open(path, "rb")) as fh:
            return ET.parse(fh).getroot()
    except (ET.ParseError, EOFError, gzip.BadGzipFile) as exc:
        raise ScenarioError(f"{key}: {path} is not valid XML ({exc})") from None
    except OSError as exc:
        raise ScenarioError(f"{key}: cannot read {path} ({exc.strerror or exc})") from None


def sumo_time_s(value: str, key: str) -> float:
    """A SUMO time value: seconds, or [[days:]hours:]minutes:seconds."""
    try:
        parts = [float(p) for p in value.strip().split(":")]
    except ValueError:
        raise ScenarioError(f"{key}: {value!r} is not a time") from None
    if not 1 <= len(parts) <= 4 or not all(math.isfinite(p) for p in parts):
        raise ScenarioError(f"{key}: {value!r} is not a time")
    seconds = 0.0
    for p, unit in zip(reversed(parts), (1.0, 60.0, 3600.0, 86400.0)):
        seconds += p * unit
    return seconds


@dataclass(frozen=True)
class UserScenario:
    """The user's files (absolute paths) and the driving options their .sumocfg sets."""

    net: Path
    routes: tuple[Path, ...]
    additional: tuple[Path, ...]
    options: dict[str, str] = field(default_factory=dict)

    def files(self) -> tuple[Path, ...]:
        return (self.net, *self.routes, *self.additional)

    def content_hash(self) -> str:
        """A hash of every file's bytes and the options: the merged build's cache key part."""
        h = hashlib.sha256()
        for p in self.files():
            h.update(str(p.name).encode())
            h.update(p.read_bytes())
        h.update(repr(sorted(self.options.items())).encode())
        return h.hexdigest()[:16]

    @property
    def begin_s(self) -> float:
        """The scenario's begin (SUMO's --begin; 0 if the .sumocfg sets none)."""
        value = self.options.get("begin")
        return 0.0 if value is None else sumo_time_s(value, "scenario.sumocfg begin")

    @property
    def end_s(self) -> float | None:
        """The scenario's end (SUMO's --end), or None where it sets none (SUMO's -1: no end)."""
        value = self.options.get("end")
        if value is None:
            return None
        end = sumo_time_s(value, "scenario.sumocfg end")
        return None if end < 0 else end


def _existing(path: Path, key: str) -> Path:
    return existing_file(path, key)


def read_user_scenario(cfg: ScenarioConfig) -> UserScenario:
    """The user's scenario of cfg.scenario; a missing file is a ScenarioError naming it."""
    sc = cfg.scenario
    assert sc is not None
    if not sc.sumocfg:
        return UserScenario(_existing(cfg.resolve_path(sc.net), "scenario.net"),
                            tuple(_existing(cfg.resolve_path(r), "scenario.routes") for r in sc.routes),
                            tuple(_existing(cfg.resolve_path(a), "scenario.additional") for a in sc.additional))
    path = _existing(cfg.resolve_path(sc.sumocfg), "scenario.sumocfg")
    root = open_xml(path, "scenario.sumocfg")
    values: dict[str, str] = {}
    for el in root.iter():
        if "value" in el.attrib:
            values[el.tag] = el.attrib["value"]
    if "net-file" not in values:
        raise ScenarioError(f"scenario.sumocfg: {path} names no net-file")

    def listed(tag: str) -> tuple[Path, ...]:
        names = [n.strip() for n in values.get(tag, "").split(",") if n.strip()]
        return tuple(_existing((path.parent / n).resolve(), f"scenario.sumocfg {tag}") for n in names)

    options = {k: values[k] for k in DRIVING_OPTIONS if k in values}
    user = UserScenario(_existing((path.parent / values["net-file"]).resolve(), "scenario.sumocfg net-file"),
                        listed("route-files"), listed("additional-files"), options)
    end = user.end_s
    if end is not None and end <= user.begin_s:
        raise ScenarioError(f"scenario.sumocfg: end {options['end']} is not after begin "
                            f"{options.get('begin', '0')} ({path})")
    return user


@dataclass(frozen=True)
class NetLane:
    """A lane: its shape, its width, and the vehicle classes SUMO lets onto it."""

    lane_id: str
    shape: tuple[Point, ...]
    width_m: float
    allow: frozenset[str] | None = None      # None: every class but those in `disallow`
    disallow: frozenset[str] = frozenset()

    def allows(self, vclass: str) -> bool:
        if self.allow is not None:
            return vclass in self.allow or "all" in self.allow
        return vclass not in self.disallow and "all" not in self.disallow


@dataclass(frozen=True)
class NetEdge:
    edge_id: str
    from_node: str
    to_node: str
    lanes: tuple[NetLane, ...]

    @property
    def lane_shapes(self) -> tuple[tuple[Point, ...], ...]:
        return tuple(ln.shape for ln in self.lanes)

    @property
    def lane_width_m(self) -> float:
        return max((ln.width_m for ln in self.lanes), default=3.2)

    def lanes_allowing(self, vclass: str) -> list[int]:
        """Indices (SUMO's: 0 the outermost lane) of the lanes `vclass` may use."""
        return [i for i, ln in enumerate(self.lanes) if ln.allows(vclass)]


@dataclass(frozen=True)
class Connection:
    """A link from one lane to another across a junction (crossings: from a walking area), with
    its traffic light's link index (-1: not signalised)."""

    from_edge: str
    from_lane: int
    to_edge: str
    to_lane: int
    tl: str = ""
    link_index: int = -1


@dataclass(frozen=True)
class NetInfo:
    """Junctions (id -> x, y), edges (no internal ones), connections and edge successors of a SUMO network."""

    junctions: dict[str, Point]
    edges: dict[str, NetEdge]
    successors: dict[str, set[str]]
    junction_shapes: dict[str, tuple[Point, ...]] = field(default_factory=dict)
    crossings: dict[str, dict[str, tuple[str, ...]]] = field(default_factory=dict)  # junction -> crossing -> crossed edges
    connections: tuple[Connection, ...] = ()
    junction_types: dict[str, str] = field(default_factory=dict)
    lefthand: bool = False
    _by_class: dict[str, dict[str, set[str]]] = field(default_factory=dict, compare=False, repr=False)

    def fringe_edges(self, vclass: str | None = None) -> list[str]:
        """Edges that leave a junction on the network's bounding box (where traffic enters a town);
        with `vclass`, only edges with a lane it may use."""
        xs = [p[0] for p in self.junctions.values()]
        ys = [p[1] for p in self.junctions.values()]
        lo_x, hi_x, lo_y, hi_y = min(xs), max(xs), min(ys), max(ys)

        def on_box(node: str) -> bool:
            x, y = self.junctions[node]
            return min(abs(x - lo_x), abs(x - hi_x), abs(y - lo_y), abs(y - hi_y)) < 1.0

        return sorted(e.edge_id for e in self.edges.values()
                      if e.from_node in self.junctions and on_box(e.from_node)
                      and not (e.to_node in self.junctions and on_box(e.to_node))
                      and (vclass is None or e.lanes_allowing(vclass)))

    def _successors_of(self, vclass: str | None) -> dict[str, set[str]]:
        """Edge successors over the connections (with `vclass`: only links between lanes it may use)."""
        if vclass is None:
            return self.successors
        hit = self._by_class.get(vclass)
        if hit is None:
            hit = self._by_class[vclass] = {}
            for c in self.connections:
                a, b = self.edges.get(c.from_edge), self.edges.get(c.to_edge)
                if a is None or b is None or c.from_lane >= len(a.lanes) or c.to_lane >= len(b.lanes):
                    continue
                if a.lanes[c.from_lane].allows(vclass) and b.lanes[c.to_lane].allows(vclass):
                    hit.setdefault(c.from_edge, set()).add(c.to_edge)
        return hit

    def route_length(self, start: str, goal: str, vclass: str | None = None) -> float:
        """Length (m) of the shortest route from the start of `start` to the start of `goal` over
        the edges' first lanes (junction-internal lanes left out); inf if there is none."""
        import heapq

        successors = self._successors_of(vclass)

        def length(edge: str) -> float:
            pts = self.edges[edge].lane_shapes[0] if self.edges[edge].lane_shapes else ()
            return sum(math.dist(a, b) for a, b in zip(pts, pts[1:]))

        best = {start: 0.0}
        todo = [(0.0, start)]
        while todo:
            d, e = heapq.heappop(todo)
            if e == goal:
                return d
            if d > best.get(e, math.inf):
                continue
            for n in sorted(successors.get(e, ())):
                nd = d + length(e)
                if nd < best.get(n, math.inf):
                    best[n] = nd
                    heapq.heappush(todo, (nd, n))
        return math.inf

    def reaches(self, start: str, goal: str, vclass: str | None = None) -> bool:
        """Whether some sequence of connected edges (with `vclass`: lanes it may use) leads from `start` to `goal`."""
        successors = self._successors_of(vclass)
        seen, todo = {start}, [start]
        while todo:
            e = todo.pop()
            if e == goal:
                return True
            for n in successors.get(e, ()):
                if n not in seen:
                    seen.add(n)
                    todo.append(n)
        return False


def _points(shape: str) -> tuple[Point, ...]:
    return tuple((float(a), float(b)) for a, b, *_ in (p.split(",") for p in shape.split()))


def _classes(value: str | None) -> frozenset[str] | None:
    return None if value is None else frozenset(value.split())


def read_net(path: Path, key: str = "scenario.net") -> NetInfo:
    """Parse a .net.xml (plain or gzipped); an unreadable one is a ScenarioError."""
    root = open_xml(path, key)
    if root.tag != "net":
        raise ScenarioError(f"{key}: {path} is not a SUMO network (root element <{root.tag}>)")
    junctions, shapes, types = {}, {}, {}
    for j in root.iter("junction"):
        if j.attrib.get("type") == "internal":
            continue
        junctions[j.attrib["id"]] = (float(j.attrib["x"]), float(j.attrib["y"]))
        types[j.attrib["id"]] = j.attrib.get("type", "")
        if j.attrib.get("shape"):
            shapes[j.attrib["id"]] = _points(j.attrib["shape"])
    edges: dict[str, NetEdge] = {}
    crossings: dict[str, dict[str, tuple[str, ...]]] = {}
    for e in root.iter("edge"):
        function = e.attrib.get("function")
        if function == "crossing":
            node = e.attrib["id"][1:].rsplit("_", 1)[0]   # ":<junction>_c<i>"
            crossings.setdefault(node, {})[e.attrib["id"]] = tuple(e.attrib.get("crossingEdges", "").split())
        if function in ("internal", "crossing", "walkingarea"):
            continue
        lanes = tuple(NetLane(ln.attrib["id"], _points(ln.attrib["shape"]), float(ln.attrib.get("width", 3.2)),
                              _classes(ln.attrib.get("allow")), _classes(ln.attrib.get("disallow")) or frozenset())
                      for ln in e.findall("lane"))
        edges[e.attrib["id"]] = NetEdge(e.attrib["id"], e.attrib.get("from", ""), e.attrib.get("to", ""), lanes)
    successors: dict[str, set[str]] = {}
    connections = []
    for c in root.iter("connection"):
        a, b = c.attrib["from"], c.attrib["to"]
        connections.append(Connection(a, int(c.attrib.get("fromLane", 0)), b, int(c.attrib.get("toLane", 0)),
                                      c.attrib.get("tl", ""), int(c.attrib.get("linkIndex", -1))))
        if a in edges and b in edges:
            successors.setdefault(a, set()).add(b)
    return NetInfo(junctions, edges, successors, shapes, crossings,
                   tuple(connections), types, root.attrib.get("lefthand", "false").lower() in ("true", "1"))


def vehicle_classes(paths: tuple[Path, ...], key: str) -> dict[str, str]:
    """vType id -> vClass of every vehicle type the files define (SUMO's default class where none is given)."""
    out = {}
    for path in paths:
        for el in open_xml(path, key).iter("vType"):
            out[el.attrib["id"]] = el.attrib.get("vClass", DEFAULT_VCLASS)
    return out
