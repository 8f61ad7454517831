"""Where the paper's lot fits next to a junction of a SUMO network: free space for its walls, its
approach and exit roads, and the two straight roads from the junction to them.

The corpus (make_corpus.py) and the OpenStreetMap example (sumo_net/osm/make_osm.py) choose their
junctions and placements with it; run it on your own network to list candidates:

    python sumo_net/corpus/freespace.py NET.net.xml[.gz] [--rotations 0,90,180,270] [--limit 10] [--origins 4]

For each junction it prints the placement to give (or that the default placement fits) and up to
--origins fringe edges from which cars reach the junction (candidates for `scenario.origins`).

It reads the network with its own parser and checks with its own geometry (not the package's), a
little more strictly than the lot's placement check (`scenario.clearance_m / 2` from every street
lane, plus a metre), so a site it finds is one the lot's check should accept.
"""

from __future__ import annotations

import argparse
import gzip
import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np

# The paper's lot in its own frame (docs/sumo.md "The network"): walls x <= 42, y in [-8, 24], the
# gate at x = -33 on the near aisle (y = 0), the outlet at x = -33 on the far aisle (y = 16).
GATE_X, NEAR_Y, FAR_Y, WALL_X, WALL_Y0, WALL_Y1 = -33.0, 0.0, 16.0, 42.0, -8.0, 24.0
CLEARANCE_M = 15.0          # scenario.clearance_m's default
EXTRA_M = 1.0               # on top of the lot's own margin: a site found here passes the lot's check
ROAD_GAP_M = 4.0            # the access and egress roads (two 3 m lanes) keep this far from other lanes
NEAR_JUNCTION_M = 25.0      # streets of the junction itself meet the access roads within this reach


def open_xml(path: Path) -> ET.ElementTree:
    """A SUMO XML file, gzipped or not."""
    with (gzip.open(path) if path.name.endswith(".gz") else open(path, "rb")) as f:
        return ET.parse(f)


def _points(shape: str) -> np.ndarray:
    return np.array([[float(v) for v in p.split(",")[:2]] for p in shape.split()])


def allows(lane: ET.Element, vclass: str) -> bool:
    """Whether a lane of a .net.xml lets `vclass` drive on it."""
    allow, disallow = lane.attrib.get("allow"), lane.attrib.get("disallow")
    if allow is not None:
        return allow == "all" or vclass in allow.split()
    return disallow is None or vclass not in disallow.split()


@dataclass(frozen=True)
class Street:
    edge_id: str
    from_node: str
    to_node: str
    lanes: tuple[np.ndarray, ...]      # lane centre lines (M, 2)
    widths: tuple[float, ...]
    passenger: bool                    # some lane lets cars drive


@dataclass(frozen=True)
class Network:
    junctions: dict[str, tuple[float, float]]
    streets: tuple[Street, ...]

    @property
    def bbox(self) -> tuple[float, float, float, float]:
        xs = [p[0] for p in self.junctions.values()]
        ys = [p[1] for p in self.junctions.values()]
        return min(xs), max(xs), min(ys), max(ys)

    def on_bbox(self, node: str) -> bool:
        x0, x1, y0, y1 = self.bbox
        x, y = self.junctions[node]
        return min(abs(x - x0), abs(x - x1), abs(y - y0), abs(y - y1)) < 1.0

    def drivable_junctions(self) -> list[str]:
        """Junctions with a street for cars in and one out (where a lot can join)."""
        into = {s.to_node for s in self.streets if s.passenger}
        out = {s.from_node for s in self.streets if s.passenger}
        return sorted(j for j in self.junctions if j in into and j in out)

    def fringe_edges(self, passenger: bool = True) -> list[str]:
        """Edges for cars that leave a junction on the bounding box towards the inside."""
        return sorted(s.edge_id for s in self.streets if (s.passenger or not passenger)
                      and s.from_node in self.junctions and self.on_bbox(s.from_node)
                      and not (s.to_node in self.junctions and self.on_bbox(s.to_node)))


def read_network(path: Path) -> Network:
    root = open_xml(path).getroot()
    junctions = {j.attrib["id"]: (float(j.attrib["x"]), float(j.attrib["y"]))
                 for j in root.iter("junction") if j.attrib.get("type") != "internal"}
    streets = []
    for e in root.iter("edge"):
        if e.attrib.get("function") in ("internal", "crossing", "walkingarea"):
            continue
        lanes = e.findall("lane")
        streets.append(Street(e.attrib["id"], e.attrib.get("from", ""), e.attrib.get("to", ""),
                              tuple(_points(ln.attrib["shape"]) for ln in lanes),
                              tuple(float(ln.attrib.get("width", 3.2)) for ln in lanes),
                              any(allows(ln, "passenger") for ln in lanes)))
    return Network(junctions, tuple(streets))


@dataclass(frozen=True)
class LotShape:
    """The lot's outline and the ends of its approach and exit roads, in its own frame."""

    approach_m: float = 40.0
    exit_m: float = 50.0
    clearance_m: float = CLEARANCE_M

    @property
    def box(self) -> tuple[float, float, float, float]:
        x0 = min(GATE_X - self.approach_m, GATE_X - self.exit_m)
        return x0, WALL_X, WALL_Y0, WALL_Y1

    @property
    def approach_start(self) -> tuple[float, float]:
        return GATE_X - self.approach_m, NEAR_Y

    @property
    def exit_end(self) -> tuple[float, float]:
        return GATE_X - self.exit_m, FAR_Y

    @property
    def junction(self) -> tuple[float, float]:
        """Where the default placement has the junction: clearance_m left of and below the corner."""
        x0, _, y0, _ = self.box
        return x0 - self.clearance_m, y0 - self.clearance_m


def placement_at(junction_xy: tuple[float, float], rotation_deg: float, shape: LotShape) -> tuple[float, float, float]:
    """(x, y, rotation_deg) of the lot's origin with the junction where the default placement has it,
    the whole arrangement turned by rotation_deg (0: exactly the default placement)."""
    c, s = math.cos(math.radians(rotation_deg)), math.sin(math.radians(rotation_deg))
    jx, jy = shape.junction
    return (junction_xy[0] - (c * jx - s * jy), junction_xy[1] - (s * jx + c * jy), rotation_deg)


QUADRANTS = ((1, 1), (-1, 1), (-1, -1), (1, -1))   # up right, up left, down left, down right


def placement_boxed(junction_xy: tuple[float, float], rotation_deg: float, shape: LotShape,
                    quadrant: tuple[int, int] = (1, 1)) -> tuple[float, float, float]:
    """(x, y, rotation_deg) of the lot turned by rotation_deg with the corner of its turned bounding
    box nearest the junction clearance_m from it on both axes, in the quadrant (sx, sy) of the
    junction (for turns that are not quarter turns, where the turned arrangement of placement_at
    reaches back over the junction's streets)."""
    c, s = math.cos(math.radians(rotation_deg)), math.sin(math.radians(rotation_deg))
    x0, x1, y0, y1 = shape.box
    corners = [(c * x - s * y, s * x + c * y) for x in (x0, x1) for y in (y0, y1)]
    sx, sy = quadrant
    near_x = min(p[0] for p in corners) if sx > 0 else max(p[0] for p in corners)
    near_y = min(p[1] for p in corners) if sy > 0 else max(p[1] for p in corners)
    return (junction_xy[0] + sx * shape.clearance_m - near_x, junction_xy[1] + sy * shape.clearance_m - near_y,
            rotation_deg)


def _to_lot(points: np.ndarray, placement: tuple[float, float, float]) -> np.ndarray:
    x, y, rot = placement
    c, s = math.cos(math.radians(rot)), math.sin(math.radians(rot))
    d = points - np.array([x, y])
    return np.column_stack([c * d[:, 0] + s * d[:, 1], -s * d[:, 0] + c * d[:, 1]])


def _dense(points: np.ndarray, step_m: float = 0.5) -> np.ndarray:
    out = [points[:1]]
    for a, b in zip(points, points[1:]):
        n = max(1, math.ceil(math.dist(a, b) / step_m))
        out.append(a + (b - a) * (np.arange(1, n + 1) / n)[:, None])
    return np.concatenate(out)


def _segment_distance(p: np.ndarray, a: tuple[float, float], b: tuple[float, float]) -> np.ndarray:
    a_, d = np.array(a), np.array(b) - np.array(a)
    t = np.clip(((p - a_) @ d) / float(d @ d), 0.0, 1.0)
    return np.linalg.norm(p - (a_ + t[:, None] * d), axis=1)


def _cross(a, b, c, d) -> bool:
    def orient(p, q, r) -> float:
        return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])

    return orient(a, b, c) * orient(a, b, d) < 0 and orient(c, d, a) * orient(c, d, b) < 0


def _roads_clear_of_the_lot(j: tuple[float, float], shape: LotShape) -> bool:
    """The access road (junction -> approach start) and the egress road (exit end -> junction) cross
    neither each other's lot road (the exit road, the approach) nor the lot's walls."""
    s, e = shape.approach_start, shape.exit_end
    gate, outlet = (GATE_X, NEAR_Y), (GATE_X, FAR_Y)
    if _cross(j, s, outlet, e) or _cross(e, j, gate, s):
        return False
    walls = [(GATE_X, WALL_Y0), (WALL_X, WALL_Y0), (WALL_X, WALL_Y1), (GATE_X, WALL_Y1)]
    sides = list(zip(walls, walls[1:] + walls[:1]))
    return not any(_cross(p, q, a, b) for p, q in ((j, s), (e, j)) for a, b in sides)


def fits(net: Network, junction: str, placement: tuple[float, float, float], shape: LotShape) -> bool:
    """The lot at `placement` clear of every street lane, its roads to `junction` clear of the lot and
    of every lane farther than NEAR_JUNCTION_M from the junction."""
    x0, x1, y0, y1 = shape.box
    j = _to_lot(np.array([net.junctions[junction]]), placement)[0]
    if not _roads_clear_of_the_lot((float(j[0]), float(j[1])), shape):
        return False
    for street in net.streets:
        for lane, width in zip(street.lanes, street.widths):
            p = _to_lot(_dense(lane), placement)
            m = shape.clearance_m / 2 + width / 2 + EXTRA_M
            if np.any((p[:, 0] > x0 - m) & (p[:, 0] < x1 + m) & (p[:, 1] > y0 - m) & (p[:, 1] < y1 + m)):
                return False
            far = p[np.linalg.norm(p - j, axis=1) > NEAR_JUNCTION_M]
            if len(far) and (np.any(_segment_distance(far, tuple(j), shape.approach_start) < ROAD_GAP_M + width / 2)
                             or np.any(_segment_distance(far, shape.exit_end, tuple(j)) < ROAD_GAP_M + width / 2)):
                return False
    return True


def sites(net: Network, where: str = "inside", rotations: tuple[float, ...] = (0.0,),
          shape: LotShape = LotShape(), limit: int = 1, exclude: tuple[str, ...] = (),
          accept=None) -> list[tuple[str, tuple]]:
    """Up to `limit` (junction, placement) where the lot fits, in a fixed order: "inside" junctions
    nearest the network's centre first, "fringe" ones (on the bounding box) by id; for each junction
    the rotations in the order given (turned about the junction, then, for turns that are not
    quarter turns, boxed beside it). `accept(junction)` may rule junctions out."""
    x0, x1, y0, y1 = net.bbox
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    candidates = [j for j in net.drivable_junctions() if j not in exclude]
    if where == "fringe":
        candidates = [j for j in candidates if net.on_bbox(j)]
    elif where == "inside":
        candidates = sorted((j for j in candidates if not net.on_bbox(j)),
                            key=lambda j: (round(math.dist(net.junctions[j], (cx, cy)), 3), j))
    else:
        raise ValueError(f"where: {where!r} is not 'inside' or 'fringe'")
    found = []
    for j in candidates:
        if accept is not None and not accept(j):
            continue
        tries = [placement_at(net.junctions[j], rot, shape) for rot in rotations]
        tries += [placement_boxed(net.junctions[j], rot, shape, q) for rot in rotations if rot % 90
                  for q in QUADRANTS]
        for placement in tries:
            placement = tuple(round(v, 2) for v in placement)
            if fits(net, j, placement, shape):
                found.append((j, placement))
                break
        if len(found) == limit:
            break
    return found


def car_successors(net_path: Path) -> dict[str, set[str]]:
    """Edge successors of a network over its connections between lanes that cars may use."""
    root = open_xml(net_path).getroot()
    car_lanes = {ln.attrib["id"] for ln in root.iter("lane") if allows(ln, "passenger")}
    succ: dict[str, set[str]] = {}
    for c in root.iter("connection"):
        a, b = c.attrib["from"], c.attrib["to"]
        if not a.startswith(":") and f"{a}_{c.attrib['fromLane']}" in car_lanes \
                and f"{b}_{c.attrib['toLane']}" in car_lanes:
            succ.setdefault(a, set()).add(b)
    return succ


def origins_for(net: Network, net_path: Path, junction: str, n: int = 3,
                successors: dict[str, set[str]] | None = None) -> list[str]:
    """Up to n fringe edges from which a car can drive into the junction, spread over their sorted
    list (first, middle, last): where fleet vehicles can enter."""
    succ = successors if successors is not None else _cached_successors(net_path)
    into = {s.edge_id for s in net.streets if s.to_node == junction and s.passenger}

    def reaches(start: str) -> bool:
        seen, todo = {start}, [start]
        while todo:
            e = todo.pop()
            if e in into:
                return True
            for nxt in succ.get(e, ()):
                if nxt not in seen:
                    seen.add(nxt)
                    todo.append(nxt)
        return False

    fringe = [e for e in net.fringe_edges() if e not in into and reaches(e)]
    if len(fringe) <= n:
        return fringe
    return [fringe[round(i * (len(fringe) - 1) / (n - 1))] for i in range(n)]


_SUCCESSORS: dict[tuple[Path, int, int], dict[str, set[str]]] = {}


def _cached_successors(net_path: Path) -> dict[str, set[str]]:
    st = net_path.stat()
    key = (net_path.resolve(), st.st_size, st.st_mtime_ns)
    if key not in _SUCCESSORS:
        _SUCCESSORS[key] = car_successors(net_path)
    return _SUCCESSORS[key]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("net", type=Path)
    parser.add_argument("--where", choices=("inside", "fringe"), default="inside")
    parser.add_argument("--rotations", default="0,90,180,270", help="degrees, tried in this order per junction")
    parser.add_argument("--approach", type=float, default=40.0, help="lot.approach_length_m")
    parser.add_argument("--exit", type=float, default=50.0, help="lot.exit_length_m")
    parser.add_argument("--limit", type=int, default=10)
    parser.add_argument("--origins", type=int, default=4, help="fringe edges to list per junction (0: none)")
    args = parser.parse_args()
    shape = LotShape(args.approach, args.exit)
    rotations = tuple(float(r) for r in args.rotations.split(","))
    net = read_network(args.net)
    for junction, placement in sites(net, args.where, rotations, shape, args.limit):
        x, y, rot = placement
        default = rot == 0 and placement == tuple(round(v, 2) for v in placement_at(net.junctions[junction], 0.0, shape))
        line = f'junction = "{junction}"   ' + ("(the default placement)" if default else
                                                 f"placement = [{x:g}, {y:g}, {rot:g}]")
        if args.origins:
            edges = origins_for(net, args.net, junction, args.origins)
            line += "\n    origins = [" + ", ".join(f'{{ edge = "{e}" }}' for e in edges) + "]"
        print(line)


if __name__ == "__main__":
    main()
