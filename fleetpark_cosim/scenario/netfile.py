"""What the lot needs to know of the user's scenario: its files (from a .sumocfg or listed) and, of
its network, the junctions, the edges with their lanes' shapes, and the connections between edges."""

from __future__ import annotations

import hashlib
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

from ..config import ScenarioConfig
from ..input_files import existing_file
from .errors import ScenarioError

# sumocfg options that change how SUMO drives, read so that the lot's run keeps or checks them
DRIVING_OPTIONS = ("step-length", "step-method.ballistic", "time-to-teleport", "collision.action", "seed")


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
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as exc:
        raise ScenarioError(f"scenario.sumocfg: {path} is not valid XML ({exc})") from None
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
    return UserScenario(_existing((path.parent / values["net-file"]).resolve(), "scenario.sumocfg net-file"),
                        listed("route-files"), listed("additional-files"), options)


@dataclass(frozen=True)
class NetEdge:
    edge_id: str
    from_node: str
    to_node: str
    lane_shapes: tuple[tuple[tuple[float, float], ...], ...]
    lane_width_m: float


@dataclass(frozen=True)
class NetInfo:
    """Junctions (id -> x, y), edges (no internal ones) and edge successors of a SUMO network."""

    junctions: dict[str, tuple[float, float]]
    edges: dict[str, NetEdge]
    successors: dict[str, set[str]]

    def fringe_edges(self) -> list[str]:
        """Edges that leave a junction on the network's bounding box (where traffic enters a town)."""
        xs = [p[0] for p in self.junctions.values()]
        ys = [p[1] for p in self.junctions.values()]
        lo_x, hi_x, lo_y, hi_y = min(xs), max(xs), min(ys), max(ys)

        def on_box(node: str) -> bool:
            x, y = self.junctions[node]
            return min(abs(x - lo_x), abs(x - hi_x), abs(y - lo_y), abs(y - hi_y)) < 1.0

        return sorted(e.edge_id for e in self.edges.values()
                      if e.from_node in self.junctions and on_box(e.from_node)
                      and not (e.to_node in self.junctions and on_box(e.to_node)))

    def route_length(self, start: str, goal: str) -> float:
        """Length (m) of the shortest route from the start of `start` to the start of `goal` over
        the edges' first lanes (junction-internal lanes left out); inf if there is none."""
        import heapq
        import math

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
            for n in sorted(self.successors.get(e, ())):
                nd = d + length(e)
                if nd < best.get(n, math.inf):
                    best[n] = nd
                    heapq.heappush(todo, (nd, n))
        return math.inf

    def reaches(self, start: str, goal: str) -> bool:
        """Whether some sequence of connected edges leads from `start` to `goal`."""
        seen, todo = {start}, [start]
        while todo:
            e = todo.pop()
            if e == goal:
                return True
            for n in self.successors.get(e, ()):
                if n not in seen:
                    seen.add(n)
                    todo.append(n)
        return False


def _points(shape: str) -> tuple[tuple[float, float], ...]:
    return tuple((float(a), float(b)) for a, b, *_ in (p.split(",") for p in shape.split()))


def read_net(path: Path, key: str = "scenario.net") -> NetInfo:
    """Parse a .net.xml; an unreadable one is a ScenarioError."""
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError) as exc:
        raise ScenarioError(f"{key}: {path} is not a SUMO network ({exc})") from None
    if root.tag != "net":
        raise ScenarioError(f"{key}: {path} is not a SUMO network (root element <{root.tag}>)")
    junctions = {j.attrib["id"]: (float(j.attrib["x"]), float(j.attrib["y"]))
                 for j in root.iter("junction") if j.attrib.get("type") != "internal"}
    edges = {}
    for e in root.iter("edge"):
        if e.attrib.get("function") == "internal":
            continue
        lanes = e.findall("lane")
        edges[e.attrib["id"]] = NetEdge(e.attrib["id"], e.attrib.get("from", ""), e.attrib.get("to", ""),
                                        tuple(_points(ln.attrib["shape"]) for ln in lanes),
                                        max((float(ln.attrib.get("width", 3.2)) for ln in lanes), default=3.2))
    successors: dict[str, set[str]] = {}
    for c in root.iter("connection"):
        a, b = c.attrib["from"], c.attrib["to"]
        if a in edges and b in edges:
            successors.setdefault(a, set()).add(b)
    return NetInfo(junctions, edges, successors)
