"""Where the lot lies in the network: its roads to and from the junction, and the checks that it and
its roads lie in free space (the search for the nearest free place is placement_search.py).

The access and egress roads leave the junction side by side between two of its streets (the gap
that holds the lot's direction), the access road on the side where the lot's approach lies (so the
two never cross). From where both
are clear of every street lane they run parallel for `road_lead_m`, then each turns towards the lot:
the access road to a point `road_lead_m` before the start of the lot's approach and straight into
it, the egress road out of the end of the exit road for `road_lead_m` first. Every bend is a
circular arc of `road_turn_radius_m` (less where a road is too short for it), so a vehicle reaches
the approach heading along it: its lanes run into the approach's lanes side by side, and no
vehicle swings across the other lane. Within its clear radius a road lies in the junction's area,
which netconvert shapes around all its legs.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..config import ScenarioConfig
from ..layout import Lot
from .errors import ScenarioError
from ..sumo.frame import LotFrame
from .netfile import NetInfo

Point = tuple[float, float]
Rect = tuple[float, float, float, float]   # x_min, x_max, y_min, y_max
ARC_STEP_RAD = math.radians(5.0)   # the roads' bends as polylines: chord error below 4 cm at 10 m radius
MIN_TURN_RADIUS_M = 6.0            # a bend's least centre-line radius: a passenger car's turning circle
MIN_GAP_RAD = math.radians(40.0)   # the lot's roads leave the junction through a gap this wide between streets
ROAD_GAP_M = 1.0                   # between the access and the egress road's lanes where they leave side by side
CLEAR_STEP_M = 0.5                 # the clear radius is found in steps of this
MAX_CLEAR_M = 150.0                # roads that are not clear of the streets within this are no roads


# --------------------------------------------------------------------------- the lot's own outline

def approach_start(cfg: ScenarioConfig, lot: Lot) -> Point:
    first = lot.aisles[0]
    return first.x_start - first.direction * cfg.lot.approach_length_m, first.center_y


def exit_end(cfg: ScenarioConfig, lot: Lot) -> Point:
    last = lot.aisles[-1]
    return last.x_end + last.direction * cfg.lot.exit_length_m, last.center_y


def lot_parts(cfg: ScenarioConfig, lot: Lot) -> dict[str, Rect]:
    """The lot's parts as rectangles in its own frame: "lot" (its walls), "approach" and "exit"
    (the straight roads before its gate and after its outlet, a lane width to either side)."""
    first, last = lot.aisles[0], lot.aisles[-1]
    xs = [p[0] for wall in lot.walls for p in wall]
    ys = [p[1] for wall in lot.walls for p in wall]
    half = cfg.lot.lane_width_m
    (sx, sy), (ex, ey) = approach_start(cfg, lot), exit_end(cfg, lot)
    return {"lot": (min(xs), max(xs), min(ys), max(ys)),
            "approach": (min(sx, first.x_start), max(sx, first.x_start), sy - half, sy + half),
            "exit": (min(ex, last.x_end), max(ex, last.x_end), ey - half, ey + half)}


def lot_footprint(cfg: ScenarioConfig, lot: Lot) -> Rect:
    """The rectangle around all of the lot's parts (its walls, approach and exit roads)."""
    rects = lot_parts(cfg, lot).values()
    return (min(r[0] for r in rects), max(r[1] for r in rects), min(r[2] for r in rects), max(r[3] for r in rects))


# --------------------------------------------------------------------------- segment geometry

def segment_distances(p0: np.ndarray, p1: np.ndarray, q0: np.ndarray, q1: np.ndarray) -> np.ndarray:
    """Distance between each segment p (M) and each segment q (N): an (M, N) array (0 where they cross)."""
    P0, P1 = p0[:, None, :], p1[:, None, :]
    Q0, Q1 = q0[None, :, :], q1[None, :, :]

    def point_seg(x, a, b):
        ab = b - a
        n = (ab * ab).sum(-1)
        t = np.clip(((x - a) * ab).sum(-1) / np.where(n > 0, n, 1.0), 0.0, 1.0)
        return np.hypot(*np.moveaxis(x - a - t[..., None] * ab, -1, 0))

    d = np.minimum.reduce([point_seg(P0, Q0, Q1), point_seg(P1, Q0, Q1), point_seg(Q0, P0, P1),
                           point_seg(Q1, P0, P1)])

    def orient(a, b, c):
        return (b[..., 0] - a[..., 0]) * (c[..., 1] - a[..., 1]) - (b[..., 1] - a[..., 1]) * (c[..., 0] - a[..., 0])

    crosses = (orient(P0, P1, Q0) * orient(P0, P1, Q1) < 0) & (orient(Q0, Q1, P0) * orient(Q0, Q1, P1) < 0)
    return np.where(crosses, 0.0, d)


def _rect_polyline(frame: LotFrame, rect: Rect) -> np.ndarray:
    x0, x1, y0, y1 = rect
    return np.array([frame.point_to_net(x, y) for x, y in ((x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0))])


def _inside_rect(frame: LotFrame, rect: Rect, pts: np.ndarray) -> np.ndarray:
    x0, x1, y0, y1 = rect
    lot = np.array([frame.point_to_lot(x, y) for x, y in pts]).reshape(-1, 2)
    return (lot[:, 0] > x0) & (lot[:, 0] < x1) & (lot[:, 1] > y0) & (lot[:, 1] < y1)


def _clear_of_rects(pts: np.ndarray, rects: list[Rect], gap: float) -> bool:
    """Whether the polyline `pts` (lot frame) stays `gap` away from (and out of) every rectangle."""
    if len(pts) < 2:
        return True
    for x0, x1, y0, y1 in rects:
        corners = np.array([(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)])
        inside = (pts[:, 0] > x0) & (pts[:, 0] < x1) & (pts[:, 1] > y0) & (pts[:, 1] < y1)
        if inside.any() or (segment_distances(pts[:-1], pts[1:], corners[:-1], corners[1:]) < gap).any():
            return False
    return True


def beyond(pts: np.ndarray, centre: np.ndarray, radius: float) -> np.ndarray:
    """The polyline from where it last leaves the circle (centre, radius) on; its first point then
    lies on the circle."""
    d = np.hypot(*(pts - centre).T)
    inside = np.flatnonzero(d <= radius)
    if not len(inside):
        return pts
    k = int(inside[-1])
    if k == len(pts) - 1:
        return pts[:0]
    a, b = pts[k], pts[k + 1]
    ab, ac = b - a, a - centre
    qa, qb, qc = ab @ ab, 2 * ab @ ac, ac @ ac - radius * radius
    t = (-qb + math.sqrt(max(qb * qb - 4 * qa * qc, 0.0))) / (2 * qa)
    return np.vstack([a + t * ab, pts[k + 1:]])


@dataclass(frozen=True)
class StreetGeometry:
    """Every street lane of a network as segments: starts, ends (N, 2), lane widths and edge ids."""

    p0: np.ndarray
    p1: np.ndarray
    width_m: np.ndarray
    edge_of: tuple[str, ...]

    @classmethod
    def of(cls, net: NetInfo) -> "StreetGeometry":
        p0, p1, width, edge = [], [], [], []
        for e in net.edges.values():
            for ln in e.lanes:
                pts = np.array(ln.shape, dtype=float).reshape(-1, 2)
                if len(pts) < 2:
                    continue
                p0.append(pts[:-1])
                p1.append(pts[1:])
                width.append(np.full(len(pts) - 1, ln.width_m))
                edge += [e.edge_id] * (len(pts) - 1)
        if not p0:
            return cls(np.zeros((0, 2)), np.zeros((0, 2)), np.zeros(0), ())
        return cls(np.concatenate(p0), np.concatenate(p1), np.concatenate(width), tuple(edge))

    def near(self, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
        """Indices of the segments whose bounding box meets the box [lo, hi]."""
        s_lo, s_hi = np.minimum(self.p0, self.p1), np.maximum(self.p0, self.p1)
        return np.flatnonzero(((s_hi >= lo) & (s_lo <= hi)).all(axis=1))

    def subset(self, idx: np.ndarray) -> "StreetGeometry":
        return StreetGeometry(self.p0[idx], self.p1[idx], self.width_m[idx], tuple(self.edge_of[i] for i in idx))

    def around(self, centre: Point, radius: float) -> "StreetGeometry":
        c = np.array(centre)
        return self.subset(self.near(c - radius, c + radius))

    def gaps(self, p0: np.ndarray, p1: np.ndarray, half_m: float) -> np.ndarray:
        """For segments p of a road `half_m` wide on either side: the room (M, N) between its edge
        and each lane's edge (negative where they overlap)."""
        return segment_distances(p0, p1, self.p0, self.p1) - self.width_m[None, :] / 2 - half_m


# --------------------------------------------------------------------------- the roads

def _unit(dx: float, dy: float) -> Point:
    n = math.hypot(dx, dy)
    return (dx / n, dy / n) if n > 0 else (1.0, 0.0)


def rounded(points: list[Point], radius: float, min_radius: float) -> list[Point] | None:
    """The polyline with every inner corner replaced by a circular arc of radius at most `radius`
    (less where the legs are too short: a leg between two corners lends half of itself to each);
    None where a corner would need less than `min_radius`."""
    pts = [points[0]]
    n = len(points)
    for i in range(1, n - 1):
        a, corner, b = points[i - 1], points[i], points[i + 1]
        u1 = _unit(corner[0] - a[0], corner[1] - a[1])
        u2 = _unit(b[0] - corner[0], b[1] - corner[1])
        turn = math.atan2(u1[0] * u2[1] - u1[1] * u2[0], u1[0] * u2[0] + u1[1] * u2[1])  # signed, at the corner
        if abs(turn) < math.radians(0.5):
            continue
        if abs(turn) > math.radians(179.0):
            return None
        half_tan = math.tan(abs(turn) / 2)
        room = min(math.dist(a, corner) * (0.5 if i > 1 else 1.0), math.dist(corner, b) * (0.5 if i < n - 2 else 1.0))
        r = min(radius, room / half_tan)
        if r < min_radius:
            return None
        t = r * half_tan
        start = (corner[0] - t * u1[0], corner[1] - t * u1[1])
        side = 1.0 if turn > 0 else -1.0   # the centre lies left of the road for a left turn
        centre = (start[0] - side * r * u1[1], start[1] + side * r * u1[0])
        a0 = math.atan2(start[1] - centre[1], start[0] - centre[0])
        k = max(1, math.ceil(abs(turn) / ARC_STEP_RAD))
        pts += [(centre[0] + r * math.cos(a0 + side * abs(turn) * j / k),
                 centre[1] + r * math.sin(a0 + side * abs(turn) * j / k)) for j in range(k + 1)]
    pts.append(points[-1])
    return [p for i, p in enumerate(pts) if i == 0 or math.dist(p, pts[i - 1]) > 1e-6]


def junction_legs(net: NetInfo, junction: str) -> list[float]:
    """The directions (radians) in which the junction's streets leave it."""
    out = []
    for e in net.edges.values():
        if not e.lanes or junction not in (e.from_node, e.to_node):
            continue
        shape = e.lanes[len(e.lanes) // 2].shape
        if len(shape) < 2:
            continue
        (x0, y0), (x1, y1) = (shape[0], shape[1]) if e.from_node == junction else (shape[-1], shape[-2])
        out.append(math.atan2(y1 - y0, x1 - x0))
    return out


def leaving_direction(legs: list[float], towards: float) -> float:
    """The direction in which the lot's roads leave the junction: the bisector of the gap between
    its streets that holds `towards` (the lot's direction) if it is wide enough, else of the wide
    enough gap whose bisector is nearest to it; `towards` itself if there is none."""
    angles: list[float] = []
    for a in sorted(a % (2 * math.pi) for a in legs):   # a street's two directions leave as one leg
        if not angles or a - angles[-1] > math.radians(1.0):
            angles.append(a)
    if len(angles) > 1 and angles[0] + 2 * math.pi - angles[-1] <= math.radians(1.0):
        angles.pop()
    if not angles:
        return towards
    gaps = [(a, (angles[(i + 1) % len(angles)] - a) % (2 * math.pi) or 2 * math.pi) for i, a in enumerate(angles)]
    wide = [(a, w) for a, w in gaps if w >= MIN_GAP_RAD]
    if not wide:
        return towards
    t = towards % (2 * math.pi)
    for a, w in wide:
        if (t - a) % (2 * math.pi) < w:
            return round(a + w / 2, 12)
    return round(min((a + w / 2 for a, w in wide), key=lambda b: abs(math.remainder(b - t, 2 * math.pi))), 12)


@dataclass(frozen=True)
class JunctionSite:
    """What the lot's roads need to know of the junction they start and end at: where it is, its
    streets (directions and, near it, their lanes), and how far out a road is clear of them."""

    name: str
    xy: Point
    legs: tuple[float, ...]
    streets: StreetGeometry          # the street lanes within MAX_CLEAR_M of it
    road_half_m: float               # a lot road's half width (its two lanes)
    _clear: dict[tuple[float, float], float | None] = field(default_factory=dict, compare=False, repr=False)

    @classmethod
    def of(cls, net: NetInfo, junction: str, lane_width_m: float) -> "JunctionSite":
        xy = net.junctions[junction]
        return cls(junction, xy, tuple(junction_legs(net, junction)),
                   StreetGeometry.of(net).around(xy, MAX_CLEAR_M + 10.0), lane_width_m)

    def out(self, u: float, r: float, offset: float) -> Point:
        """The point `r` out from the junction along direction u and `offset` to its right."""
        ux, uy = math.cos(u), math.sin(u)
        return self.xy[0] + r * ux + offset * uy, self.xy[1] + r * uy - offset * ux

    def clear_radius(self, u: float, lead_m: float) -> float | None:
        """The least distance out along u from which both roads, side by side, clear every street
        lane for `lead_m`; None if there is none within MAX_CLEAR_M."""
        key = (u, lead_m)
        if key not in self._clear:
            side = self.road_half_m + ROAD_GAP_M / 2
            r = np.arange(0.0, MAX_CLEAR_M + lead_m, CLEAR_STEP_M)
            pts = np.array([self.out(u, x, o) for o in (side, -side) for x in r])
            if len(self.streets.p0):
                room = self.streets.gaps(pts, pts, self.road_half_m).min(axis=1).reshape(2, -1).min(axis=0)
            else:
                room = np.full(len(r), np.inf)
            # a window of lead_m with no blocked point: the first start of one
            span = int(math.ceil(lead_m / CLEAR_STEP_M)) + 1
            blocked = np.concatenate([[0], np.cumsum(room < 0.0)])
            free = np.flatnonzero(blocked[span:] - blocked[:-span] == 0)
            free = free[r[free] <= MAX_CLEAR_M]
            self._clear[key] = float(r[free[0]]) if len(free) else None
        return self._clear[key]


@dataclass(frozen=True)
class LotRoads:
    """The access road (junction -> the approach's start) and the egress road (the exit road's end
    -> junction) as centre-line polylines in the network's coordinates (None: it cannot be built;
    driveway.py makes a road's two lanes of it), and the distance from the junction within which
    they lie in its area."""

    access: list[Point] | None
    egress: list[Point] | None
    clear_m: float


def lot_roads(cfg: ScenarioConfig, lot: Lot, frame: LotFrame, site: JunctionSite) -> LotRoads:
    """The lot's two roads (module docstring)."""
    sc = cfg.scenario
    assert sc is not None
    first, last = lot.aisles[0], lot.aisles[-1]
    lead = sc.road_lead_m
    min_r = MIN_TURN_RADIUS_M
    s, e = approach_start(cfg, lot), exit_end(cfg, lot)
    s_net, e_net = frame.point_to_net(*s), frame.point_to_net(*e)
    # straight for `lead` into the approach, and out of the exit road
    before = frame.point_to_net(s[0] - first.direction * lead, s[1])
    after = frame.point_to_net(e[0] + last.direction * lead, e[1])
    mid = ((before[0] + after[0]) / 2, (before[1] + after[1]) / 2)
    u = leaving_direction(list(site.legs), math.atan2(mid[1] - site.xy[1], mid[0] - site.xy[0]))
    clear = site.clear_radius(u, lead)
    if clear is None:
        return LotRoads(None, None, MAX_CLEAR_M)
    # the access road on the side of the two where the approach lies, so that the roads never cross
    ux, uy = math.cos(u), math.sin(u)
    right = ((before[0] - after[0]) * uy - (before[1] - after[1]) * ux) >= 0.0
    side = (1.0 if right else -1.0) * (site.road_half_m + ROAD_GAP_M / 2)
    access = rounded([site.xy, site.out(u, clear, side), site.out(u, clear + lead, side), before, s_net],
                     sc.road_turn_radius_m, min_r)
    egress = rounded([e_net, after, site.out(u, clear + lead, -side), site.out(u, clear, -side), site.xy],
                     sc.road_turn_radius_m, min_r)
    # within this distance of the junction a road bends into its parallel piece (at most lead / 2 long),
    # which clear_radius found clear of the streets
    return LotRoads(access, egress, math.hypot(clear + lead / 2, side))


# --------------------------------------------------------------------------- the checks

def _where(frame: LotFrame) -> str:
    return f"[{frame.x_m:g}, {frame.y_m:g}, {frame.rotation_deg:g}]"


def placement_problem(cfg: ScenarioConfig, lot: Lot, net: NetInfo, frame: LotFrame, junction: str,
                      streets: StreetGeometry | None = None, site: JunctionSite | None = None) -> str | None:
    """Why the lot and its roads do not fit at `frame` (a message naming what is in the way), or None.

    The lot's footprint (walls, approach and exit roads) keeps `clearance_m / 2` from every street
    lane; beyond the junction's area the access and egress roads keep clear of every street lane
    (their lanes' edge from the street lane's edge) and of each other, and neither runs through the
    lot or the other's straight piece."""
    sc = cfg.scenario
    assert sc is not None
    streets = streets if streets is not None else StreetGeometry.of(net)
    site = site if site is not None else JunctionSite.of(net, junction, cfg.lot.lane_width_m)
    margin = sc.clearance_m / 2
    half = cfg.lot.lane_width_m
    rect = lot_footprint(cfg, lot)
    outline = _rect_polyline(frame, rect)
    reach = margin + float(streets.width_m.max(initial=0.0)) + half
    near = streets.subset(streets.near(outline.min(axis=0) - reach, outline.max(axis=0) + reach))
    if len(near.p0):
        room = near.gaps(outline[:-1], outline[1:], 0.0)
        inside = _inside_rect(frame, rect, near.p0)
        if (room < margin).any() or inside.any():
            k = int(np.argmin(room.min(axis=0) - 1e9 * inside))
            return f"the lot at {_where(frame)} lies over the street edge {near.edge_of[k]!r} (within {margin:g} m)"
    roads = lot_roads(cfg, lot, frame, site)
    if roads.access is None or roads.egress is None:
        name = "access" if roads.access is None else "egress"
        return (f"the lot's {name} road from junction {junction!r} cannot turn into the lot at {_where(frame)} "
                f"(no room for its bends, or no way out of the junction clear of its streets)")
    everything = np.concatenate([np.array(roads.access), np.array(roads.egress)])
    near = streets.subset(streets.near(everything.min(axis=0) - reach, everything.max(axis=0) + reach))
    parts = lot_parts(cfg, lot)
    far = {}
    for name, road in (("access", roads.access), ("egress", roads.egress)):
        pts = np.array(road)
        # the road from where it leaves the junction's area (the access road starts there, the egress ends there)
        outside = beyond(pts if name == "access" else pts[::-1], np.array(site.xy), roads.clear_m)
        far[name] = (outside[:-1], outside[1:])
        if len(near.p0) and len(outside) >= 2:
            room = near.gaps(outside[:-1], outside[1:], half)
            if (room < 0.0).any():
                k = int(np.argmin(room.min(axis=0)))
                return (f"the lot's {name} road from junction {junction!r} to the lot at {_where(frame)} crosses "
                        f"or touches the street edge {near.edge_of[k]!r}")
        # the road keeps out of the lot and of the other road's straight piece, but for its own lead
        body = pts[:-1] if name == "access" else pts[1:]
        others = [parts["lot"], parts["exit" if name == "access" else "approach"]]
        if not _clear_of_rects(np.array([frame.point_to_lot(x, y) for x, y in body]), others, half):
            return (f"the lot's {name} road from junction {junction!r} runs through the lot at {_where(frame)}; "
                    f"turn or move the lot")
    if len(far["access"][0]) and len(far["egress"][0]) and \
            (segment_distances(*far["access"], *far["egress"]) < 2 * half).any():
        return (f"the lot's access and egress roads from junction {junction!r} cross (approach "
                f"{cfg.lot.approach_length_m:g} m, exit {cfg.lot.exit_length_m:g} m); turn the lot or change the "
                f"exit road's length")
    return None


def check_placement(cfg: ScenarioConfig, lot: Lot, net: NetInfo, frame: LotFrame, junction: str,
                    key: str = "scenario") -> None:
    """placement_problem as a ScenarioError (key: how the lot is named in the message)."""
    problem = placement_problem(cfg, lot, net, frame, junction)
    if problem is not None:
        raise ScenarioError(f"{key}.placement: {problem}; place it elsewhere")


def check_apart(cfg_a: ScenarioConfig, lot_a: Lot, frame_a: LotFrame, cfg_b: ScenarioConfig, lot_b: Lot,
                frame_b: LotFrame, key_b: str, roads_a: LotRoads | None = None,
                roads_b: LotRoads | None = None) -> None:
    """Lot b clear of lot a: neither footprint within `clearance_m / 2` of the other, nor either
    lot's roads within it of the other's footprint."""
    margin = cfg_a.scenario.clearance_m / 2
    rect_a, rect_b = lot_footprint(cfg_a, lot_a), lot_footprint(cfg_b, lot_b)
    fa, fb = _rect_polyline(frame_a, rect_a), _rect_polyline(frame_b, rect_b)
    pairs = [(fa, fb)]
    for roads, other in ((roads_a, fb), (roads_b, fa)):
        if roads is not None:
            pairs += [(np.array(r), other) for r in (roads.access, roads.egress) if r is not None]
    inside = _inside_rect(frame_a, rect_a, fb).any() or _inside_rect(frame_b, rect_b, fa).any()
    if inside or any((segment_distances(p[:-1], p[1:], q[:-1], q[1:]) < margin).any() for p, q in pairs):
        raise ScenarioError(f"{key_b}.placement: the lot at {_where(frame_b)} overlaps another lot of the "
                            f"scenario or its roads (within {margin:g} m); place it elsewhere")
