"""Where the lot lies in the network: the default placement next to the junction, and the checks
that it lies in free space (no street lane over it, its access and egress roads not crossing)."""

from __future__ import annotations

import math

from ..config import ScenarioConfig
from ..layout import Lot
from .errors import ScenarioError
from .frame import LotFrame
from .netfile import NetInfo

Point = tuple[float, float]


def lot_footprint(cfg: ScenarioConfig, lot: Lot) -> tuple[float, float, float, float]:
    """(x_min, x_max, y_min, y_max) of the lot in its own frame: its walls, the straight approach
    before the gate and the exit road after the outlet."""
    first, last = lot.aisles[0], lot.aisles[-1]
    xs = [p[0] for wall in lot.walls for p in wall]
    ys = [p[1] for wall in lot.walls for p in wall]
    xs += [first.x_start - first.direction * cfg.lot.approach_length_m,
           last.x_end + last.direction * cfg.lot.exit_length_m]
    half = cfg.lot.lane_width_m
    ys += [first.center_y - half, first.center_y + half, last.center_y - half, last.center_y + half]
    return min(xs), max(xs), min(ys), max(ys)


def approach_start(cfg: ScenarioConfig, lot: Lot) -> Point:
    first = lot.aisles[0]
    return first.x_start - first.direction * cfg.lot.approach_length_m, first.center_y


def exit_end(cfg: ScenarioConfig, lot: Lot) -> Point:
    last = lot.aisles[-1]
    return last.x_end + last.direction * cfg.lot.exit_length_m, last.center_y


def lot_frame(cfg: ScenarioConfig, lot: Lot, net: NetInfo, junction: str,
              placement: tuple[float, ...]) -> LotFrame:
    """The placement, or the default: unturned, its lower left corner `clearance_m` right of and
    above the junction (the block up and right of it)."""
    sc = cfg.scenario
    assert sc is not None
    if placement:
        x, y, rot = placement
        return LotFrame(float(x), float(y), float(rot))
    jx, jy = net.junctions[junction]
    x_min, _, y_min, _ = lot_footprint(cfg, lot)
    return LotFrame(jx - (x_min - sc.clearance_m), jy - (y_min - sc.clearance_m), 0.0)


def check_placement(cfg: ScenarioConfig, lot: Lot, net: NetInfo, frame: LotFrame, junction: str,
                    key: str = "scenario") -> None:
    """The lot clear of every street lane, and its access and egress roads not crossing its own
    (key: how the lot is named in the message)."""
    sc = cfg.scenario
    assert sc is not None
    x0, x1, y0, y1 = lot_footprint(cfg, lot)
    margin = sc.clearance_m / 2
    rect = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
    for edge in net.edges.values():
        reach = edge.lane_width_m / 2 + margin
        for shape in edge.lane_shapes:
            pts = [frame.point_to_lot(x, y) for x, y in shape]
            for a, b in zip(pts, pts[1:]):
                if _segment_rect_distance(a, b, rect) < reach:
                    raise ScenarioError(f"{key}.placement: the lot at {_where(frame)} lies over the street "
                                        f"edge {edge.edge_id!r} (within {margin:g} m); place it elsewhere")
    j = frame.point_to_lot(*net.junctions[junction])
    s, e = approach_start(cfg, lot), exit_end(cfg, lot)
    first, last = lot.aisles[0], lot.aisles[-1]
    if _segments_cross(j, s, (last.x_end, last.center_y), e) \
            or _segments_cross(e, j, (first.x_start, first.center_y), s):
        raise ScenarioError(f"lot.exit_length_m: the roads from junction {junction!r} to the lot's approach "
                            f"and from its exit cross (approach {cfg.lot.approach_length_m:g} m, exit "
                            f"{cfg.lot.exit_length_m:g} m); make the exit road longer than the approach or turn "
                            f"the lot")


def _where(frame: LotFrame) -> str:
    return f"[{frame.x_m:g}, {frame.y_m:g}, {frame.rotation_deg:g}]"


def _segments_cross(a: Point, b: Point, c: Point, d: Point) -> bool:
    def orient(p: Point, q: Point, r: Point) -> float:
        return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])

    return (orient(a, b, c) * orient(a, b, d) < 0) and (orient(c, d, a) * orient(c, d, b) < 0)


def _point_segment_distance(p: Point, a: Point, b: Point) -> float:
    dx, dy = b[0] - a[0], b[1] - a[1]
    n = dx * dx + dy * dy
    t = 0.0 if n == 0 else max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / n))
    return math.hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dy)


def _segment_rect_distance(a: Point, b: Point, rect: list[Point]) -> float:
    """Distance of a segment to an axis-aligned rectangle (0 if it touches or enters it)."""
    (x0, y0), (x1, _), (_, y1) = rect[0], rect[1], rect[2]
    if any(x0 <= p[0] <= x1 and y0 <= p[1] <= y1 for p in (a, b)):
        return 0.0
    sides = list(zip(rect, rect[1:] + rect[:1]))
    if any(_segments_cross(a, b, c, d) for c, d in sides):
        return 0.0
    return min(min(_point_segment_distance(p, a, b) for p in rect),
               min(_point_segment_distance(p, c, d) for c, d in sides for p in (a, b)))


def check_apart(cfg_a: ScenarioConfig, lot_a: Lot, frame_a: LotFrame, cfg_b: ScenarioConfig, lot_b: Lot,
                frame_b: LotFrame, key_b: str) -> None:
    """Lot b clear of lot a: no edge of either footprint within the other (with the street margin)."""
    margin = cfg_a.scenario.clearance_m / 2
    for (c1, l1, f1), (c2, l2, f2) in (((cfg_a, lot_a, frame_a), (cfg_b, lot_b, frame_b)),
                                       ((cfg_b, lot_b, frame_b), (cfg_a, lot_a, frame_a))):
        x0, x1, y0, y1 = lot_footprint(c1, l1)
        rect = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]
        u0, u1, v0, v1 = lot_footprint(c2, l2)
        pts = [f1.point_to_lot(*f2.point_to_net(x, y)) for x, y in ((u0, v0), (u1, v0), (u1, v1), (u0, v1))]
        if any(_segment_rect_distance(p, q, rect) < margin for p, q in zip(pts, pts[1:] + pts[:1])):
            raise ScenarioError(f"{key_b}.placement: the lot at {_where(frame_b)} overlaps another lot of the "
                                f"scenario (within {margin:g} m); place it elsewhere")
