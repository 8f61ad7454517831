"""The parking lot: aisles (sections), spots, lane centre lines, walls and gates.

Geometry only: frozen values and pure functions, built once per lot from a `LotConfig`.
A lot is a list of aisles, each a straight two-lane driving corridor with a row of spots on
either side (or one, or none), joined by U-turns into one driving path per lane
(docs/layouts.md). The paper's lot (SPEC "World frame and the paper's lot") is two aisles
joined by one U-turn.

Lanes are named by their side in the driving direction: the left and the right lane. Lanes
never cross in a turn, so a lane path is the left (or right) lane of every aisle it passes.

Each aisle has a local frame: x along its driving direction, y to the left of it, origin on
the aisle's centre line (midway between its two lanes) at world x = 0. The left lane is at
local y = +lane_width/2, the right lane at -lane_width/2; the spot row on the left (Y = 0) is
next to the left lane, the row on the right (Y = 1) next to the right lane.
"""

from __future__ import annotations

import bisect
import hashlib
import json
import math
from dataclasses import asdict, dataclass
from enum import Enum
from functools import cached_property

import numpy as np

from .config import ROW_SIDES, LotConfig, SpotRef, TurnConfig, aisle_direction
from .geometry import Rect


class LaneId(str, Enum):
    """A lane by its side in the driving direction (the same along the whole lane path)."""

    LEFT = "left"
    RIGHT = "right"


ROW_Y = {LaneId.LEFT: 0, LaneId.RIGHT: 1}  # the row Y next to each lane: the row on the lane's side


class RowSide(str, Enum):
    """Where a spot row lies seen from a vehicle's lane: next to it, or across the other lane."""

    OWN = "own"
    ACROSS = "across"


class ParkPose(str, Enum):
    FORWARD = "forward"
    REVERSE = "reverse"


@dataclass(frozen=True)
class Aisle:
    """One section: a straight corridor with its local frame (see module docstring).

    world x = direction * local x,  world y = center_y + direction * local y.
    It spans world x from x_start (where vehicles enter it) to x_end, columns spots per row.
    """

    section: str
    center_y: float
    direction: int
    lane_width: float
    x_start: float = 0.0
    x_end: float = 0.0
    columns: int = 0
    rows: tuple[int, ...] = (0, 1)   # the row indices Y present (0 = left, 1 = right)

    def lane_offset(self, lane: LaneId) -> float:
        """Local y of a lane's centre line."""
        return self.lane_width / 2.0 if lane is LaneId.LEFT else -self.lane_width / 2.0

    def to_world(self, lx: np.ndarray | float, ly: np.ndarray | float,
                 heading: np.ndarray | float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        d = self.direction
        rot = 0.0 if d > 0 else math.pi
        return (d * np.asarray(lx, dtype=float), self.center_y + d * np.asarray(ly, dtype=float),
                np.asarray(heading, dtype=float) + rot)

    def to_local(self, wx: np.ndarray | float, wy: np.ndarray | float,
                 heading: np.ndarray | float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        d = self.direction
        rot = 0.0 if d > 0 else math.pi
        return (d * np.asarray(wx, dtype=float), d * (np.asarray(wy, dtype=float) - self.center_y),
                np.asarray(heading, dtype=float) - rot)

    @property
    def x_low(self) -> float:
        return min(self.x_start, self.x_end)

    @property
    def x_high(self) -> float:
        return max(self.x_start, self.x_end)

    def extent(self, spot_depth: float) -> tuple[float, float]:
        """World y of the aisle's lower and upper edge: a row's back line, or the road edge."""
        w = self.lane_width
        left, right = (w + spot_depth if 0 in self.rows else w), (w + spot_depth if 1 in self.rows else w)
        up, down = (left, right) if self.direction > 0 else (right, left)
        return self.center_y - down, self.center_y + up


@dataclass(frozen=True)
class Spot:
    """A parking spot. X = 0 is the column farthest along the driving path, Y = 0 the row on the left."""

    spot_id: int
    section: str
    X: int
    Y: int
    x_center: float
    y_center: float
    width: float
    depth: float

    @property
    def rect(self) -> Rect:
        return Rect(self.x_center - self.width / 2, self.x_center + self.width / 2,
                    self.y_center - self.depth / 2, self.y_center + self.depth / 2)

    def row_side(self, lane: LaneId) -> RowSide:
        """Whether this spot is next to `lane` or across the other lane."""
        next_to_lane = self.Y == ROW_Y[lane]
        return RowSide.OWN if next_to_lane else RowSide.ACROSS


@dataclass(frozen=True)
class Line:
    """A straight piece of a centre line from (x0, y0) with heading, of given length."""

    x0: float
    y0: float
    heading: float
    length: float

    def at(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return (self.x0 + u * math.cos(self.heading), self.y0 + u * math.sin(self.heading),
                np.full_like(u, self.heading))


@dataclass(frozen=True)
class Arc:
    """A circular piece: centre, radius, start angle (polar, radians) and signed sweep (CCW > 0)."""

    cx: float
    cy: float
    radius: float
    start_angle: float
    sweep: float

    @property
    def length(self) -> float:
        return abs(self.sweep) * self.radius

    def at(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        sign = 1.0 if self.sweep > 0 else -1.0
        ang = self.start_angle + sign * u / self.radius
        return (self.cx + self.radius * np.cos(ang), self.cy + self.radius * np.sin(ang),
                ang + sign * math.pi / 2)


Piece = Line | Arc


def point_ahead(x: np.ndarray, y: np.ndarray, h: np.ndarray,
                ahead_m: float | np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The pose of the body point ahead_m ahead of (x, y) along the heading h (vectorised)."""
    return x + ahead_m * np.cos(h), y + ahead_m * np.sin(h), h


@dataclass(frozen=True)
class LanePath:
    """A lane's centre line as arc length s (metres) -> pose. s = 0 at the entrance gate.

    Beyond its ends the path continues straight along the end headings, so the approach
    before the gate (s < 0) and the exit after the outlet are on the same path.
    """

    lane: LaneId
    pieces: tuple[Piece, ...]
    aisle_pieces: tuple[tuple[str, int], ...] = ()  # (section, index of its straight piece) per aisle

    @cached_property
    def _starts(self) -> np.ndarray:
        return np.concatenate([[0.0], np.cumsum([p.length for p in self.pieces])])

    @property
    def length(self) -> float:
        return float(self._starts[-1])

    def pose_at(self, s: np.ndarray | float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Centre-line position (x, y) and heading at arc length s (vectorised)."""
        s = np.atleast_1d(np.asarray(s, dtype=float))
        x = np.empty_like(s)
        y = np.empty_like(s)
        h = np.empty_like(s)
        idx = np.clip(np.searchsorted(self._starts, s, side="right") - 1, 0, len(self.pieces) - 1)
        for i in range(int(idx.min()), int(idx.max()) + 1):  # the pieces s reaches (a few of many)
            m = idx == i
            if m.any():
                x[m], y[m], h[m] = self.pieces[i].at(s[m] - self._starts[i])
        before = s < 0
        if before.any():
            x0, y0, h0 = self.pieces[0].at(np.zeros(1))
            x[before] = x0 + s[before] * np.cos(h0)
            y[before] = y0 + s[before] * np.sin(h0)
            h[before] = h0
        after = s > self.length
        if after.any():
            x1, y1, h1 = self.pieces[-1].at(np.array([self.pieces[-1].length]))
            ds = s[after] - self.length
            x[after] = x1 + ds * np.cos(h1)
            y[after] = y1 + ds * np.sin(h1)
            h[after] = h1
        return x, y, h

    def pose_at_scalar(self, s: float) -> tuple[float, float, float]:
        """pose_at for one s without numpy overhead (the per-step hot path)."""
        starts = self._starts_list
        if s < 0.0:
            piece, u = self.pieces[0], s
        elif s >= starts[-1]:
            piece, u = self.pieces[-1], s - starts[-2]
        else:
            i = bisect.bisect_right(starts, s) - 1
            piece, u = self.pieces[i], s - starts[i]
        if isinstance(piece, Line):
            return (piece.x0 + u * math.cos(piece.heading), piece.y0 + u * math.sin(piece.heading),
                    piece.heading)
        sign = 1.0 if piece.sweep > 0 else -1.0
        ang = piece.start_angle + sign * u / piece.radius
        return (piece.cx + piece.radius * math.cos(ang), piece.cy + piece.radius * math.sin(ang),
                ang + sign * math.pi / 2)

    def pose_ahead(self, s: np.ndarray | float, ahead_m: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The pose of the body point `ahead_m` ahead (along the heading) of the vehicle point that
        follows the centre line at arc length s (vectorised).

        The one conversion from a lane position to a body pose: a queuing vehicle's reference point
        is on the centre line, so its rear axle is at ahead_m = -reference offset, its body centre
        at ahead_m = centre offset - reference offset.
        """
        return point_ahead(*self.pose_at(s), ahead_m)

    def pose_ahead_scalar(self, s: float, ahead_m: float) -> tuple[float, float, float]:
        """`pose_ahead` for one s without numpy overhead (the per-step hot path)."""
        x, y, h = self.pose_at_scalar(s)
        return x + ahead_m * math.cos(h), y + ahead_m * math.sin(h), h

    @cached_property
    def _starts_list(self) -> list[float]:
        return [float(v) for v in self._starts]

    def s_of_x_in_aisle(self, aisle: Aisle, world_x: float) -> float:
        """Arc length at which the lane, inside `aisle`, passes world x (aisles are straight)."""
        i = self._piece_of[aisle.section]
        line = self.pieces[i]
        assert isinstance(line, Line)
        start = float(self._starts[i])
        u = (world_x - line.x0) / math.cos(line.heading)
        return start + u

    def aisle_span(self, section: str) -> tuple[float, float]:
        """The arc lengths (s0, s1) of the lane's straight piece in the aisle `section`."""
        i = self._piece_of[section]
        return float(self._starts[i]), float(self._starts[i + 1])

    @cached_property
    def _piece_of(self) -> dict[str, int]:
        return dict(self.aisle_pieces)


@dataclass(frozen=True)
class Lot:
    """A whole parking lot: everything the controller, SUMO network and recorder draw from."""

    config: LotConfig
    aisles: tuple[Aisle, ...]
    spots: tuple[Spot, ...]
    lanes: tuple[LanePath, ...]
    walls: tuple[tuple[tuple[float, float], tuple[float, float]], ...]
    entrance: tuple[tuple[float, float], tuple[float, float]]
    outlet: tuple[tuple[float, float], tuple[float, float]]
    bounds: Rect
    always_occupied: frozenset[int]

    def aisle(self, section: str) -> Aisle:
        return self._by_section[section]

    @cached_property
    def _by_section(self) -> dict[str, Aisle]:
        return {a.section: a for a in self.aisles}

    def lane(self, lane: LaneId) -> LanePath:
        return next(p for p in self.lanes if p.lane is lane)

    def spot_at(self, section: str, X: int, Y: int) -> Spot:
        return self._by_address[(section, X, Y)]

    def has_spot(self, section: str, X: int, Y: int) -> bool:
        return (section, X, Y) in self._by_address

    @cached_property
    def _by_address(self) -> dict[tuple[str, int, int], Spot]:
        return {(s.section, s.X, s.Y): s for s in self.spots}

    @property
    def columns(self) -> int:
        """The most columns of any section: the range of the search interval dp."""
        return self.config.max_columns

    def section_columns(self, section: str) -> int:
        """N_X of a section."""
        return self.aisle(section).columns

    @property
    def search_order(self) -> tuple[str, ...]:
        """Sections in the order the coordinator fills them (the paper's lot: the far section first)."""
        return tuple(self.config.search_order)

    def lane_name(self, lane: LaneId) -> str:
        """A lane's name in the outputs and in policy.one_lane (lot.lane_names)."""
        return self.config.lane_names[0 if lane is LaneId.LEFT else 1]

    def spot_local_x(self, spot: Spot) -> float:
        """The spot centre's x in its aisle's local frame."""
        lx, _, _ = self.aisle(spot.section).to_local(spot.x_center, spot.y_center, 0.0)
        return float(lx)

    def geometry_id(self) -> str:
        """A short hash of the lot's geometry, recorded in outputs to name the layout."""
        return geometry_hash(asdict(self.config))


def geometry_hash(payload: dict) -> str:
    """A stable 16-hex-digit hash of a JSON-able dict."""
    text = json.dumps(payload, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


class LayoutError(ValueError):
    """A lot description that does not make a lot; the message names the bad value."""


def build_aisles(cfg: LotConfig) -> tuple[Aisle, ...]:
    """The aisles in driving order: the first drives +x from the gate, each next one back from
    where the previous one ends."""
    aisles = []
    x = cfg.x_start_m
    for i, a in enumerate(cfg.aisles):
        d = aisle_direction(i)
        x_end = x + d * a.columns * cfg.spot_width_m
        rows = tuple(sorted(ROW_SIDES.index(side) for side in a.rows))
        aisles.append(Aisle(a.name, a.center_y_m, d, cfg.lane_width_m, x, x_end, a.columns, rows))
        x = x_end
    return tuple(aisles)


def build_lot(cfg: LotConfig) -> Lot:
    """Build the lot: its aisles, their spots, the two lane paths, walls, gates and grid bounds."""
    aisles = build_aisles(cfg)
    spots: list[Spot] = []
    for aisle in aisles:
        for Y in aisle.rows:
            side = 1.0 if Y == 0 else -1.0  # local y sign: Y = 0 is left of the driving direction
            ly = side * (cfg.lane_width_m + cfg.spot_depth_m / 2.0)
            _, wy, _ = aisle.to_world(0.0, ly, 0.0)
            for c in range(aisle.columns):
                xc = aisle.x_low + (c + 0.5) * cfg.spot_width_m
                # X = 0 is the column farthest along the driving path.
                X = aisle.columns - 1 - c if aisle.direction > 0 else c
                spots.append(Spot(len(spots), aisle.section, X, Y, xc, float(wy),
                                  cfg.spot_width_m, cfg.spot_depth_m))
    lanes = tuple(_lane_path(cfg, aisles, lane) for lane in LaneId)
    walls = _walls(cfg, aisles)
    w = cfg.lane_width_m
    first, last = aisles[0], aisles[-1]
    entrance = ((first.x_start, first.center_y - w), (first.x_start, first.center_y + w))
    outlet = ((last.x_end, last.center_y - w), (last.x_end, last.center_y + w))
    # the grid also covers the road before the entrance and after the outlet
    margin = cfg.grid_margin_before_gate_m
    xs = [p[0] for wall in walls for p in wall] + [first.x_start - margin, last.x_end + last.direction * margin]
    ys = [p[1] for wall in walls for p in wall]
    for aisle in aisles:
        xs += [aisle.x_low, aisle.x_high]
        ys += list(aisle.extent(cfg.spot_depth_m))
    bounds = Rect(math.floor(min(xs)), math.ceil(max(xs)), math.floor(min(ys)), math.ceil(max(ys)))
    occupied = frozenset(_resolve_refs(spots, cfg.always_occupied))
    return Lot(cfg, aisles, tuple(spots), lanes, walls, entrance, outlet, bounds, occupied)


def _walls(cfg: LotConfig, aisles: tuple[Aisle, ...]) -> tuple[tuple[tuple[float, float], tuple[float, float]], ...]:
    """The lot's outline for drawing: the outer edges of the lowest and highest aisles (with the
    turning areas at their ends), each turn's end wall and edges, and the wall between two
    aisles at the end where they are not joined."""
    depth = cfg.spot_depth_m
    ext = [a.extent(depth) for a in aisles]
    lowest, highest = min(e[0] for e in ext), max(e[1] for e in ext)
    turn_x: dict[int, list[float]] = {}  # aisle index -> the x of the turning areas' walls at its ends
    walls: list[tuple[tuple[float, float], tuple[float, float]]] = []
    turn_walls: list[tuple[tuple[float, float], tuple[float, float]]] = []
    for i, turn in enumerate(cfg.turns):
        a = aisles[i]
        x_wall = a.x_end + a.direction * turn.area_width_m
        lo, hi = min(ext[i][0], ext[i + 1][0]), max(ext[i][1], ext[i + 1][1])
        turn_x.setdefault(i, []).append(x_wall)
        turn_x.setdefault(i + 1, []).append(x_wall)
        turn_walls.append(((x_wall, lo), (x_wall, hi)))
        if lo > lowest + 1e-9:
            turn_walls.append(((a.x_end, lo), (x_wall, lo)))
        if hi < highest - 1e-9:
            turn_walls.append(((x_wall, hi), (a.x_end, hi)))
    low_i = min(range(len(aisles)), key=lambda i: ext[i][0])
    high_i = max(range(len(aisles)), key=lambda i: ext[i][1])

    def span(i: int) -> tuple[float, float]:
        xs = [aisles[i].x_start, aisles[i].x_end, *turn_x.get(i, [])]
        return min(xs), max(xs)

    x0, x1 = span(low_i)
    walls.append(((x0, ext[low_i][0]), (x1, ext[low_i][0])))
    walls += turn_walls
    x0, x1 = span(high_i)
    walls.append(((x1, ext[high_i][1]), (x0, ext[high_i][1])))
    for i in range(len(aisles) - 1):  # at the end where two aisles are not joined
        lower, upper = (i, i + 1) if aisles[i].center_y < aisles[i + 1].center_y else (i + 1, i)
        walls.append(((aisles[i].x_start, ext[lower][1]), (aisles[i].x_start, ext[upper][0])))
    return tuple(walls)


def _lane_path(cfg: LotConfig, aisles: tuple[Aisle, ...], lane: LaneId) -> LanePath:
    """The lane's centre line: each aisle's straight piece, joined by the turns (quarter circle,
    straight piece, quarter circle; docs/layouts.md)."""
    pieces: list[Piece] = []
    aisle_pieces: list[tuple[str, int]] = []
    for i, aisle in enumerate(aisles):
        _, y_lane, _ = aisle.to_world(0.0, aisle.lane_offset(lane), 0.0)
        aisle_pieces.append((aisle.section, len(pieces)))
        pieces.append(Line(aisle.x_start, float(y_lane), 0.0 if aisle.direction > 0 else math.pi,
                           abs(aisle.x_end - aisle.x_start)))
        if i == len(cfg.turns):
            break
        nxt = aisles[i + 1]
        _, y_next, _ = nxt.to_world(0.0, nxt.lane_offset(lane), 0.0)
        pieces += _u_turn(cfg.turns[i], aisle, float(y_lane), float(y_next), lane)
    return LanePath(lane, tuple(pieces), tuple(aisle_pieces))


def _u_turn(turn: TurnConfig, aisle: Aisle, y_from: float, y_to: float, lane: LaneId) -> list[Piece]:
    """A lane's U-turn from `aisle`'s end at y_from to the next aisle at y_to: a quarter circle,
    a straight piece across (if the radius leaves one), a quarter circle."""
    d = aisle.direction
    up = 1.0 if y_to > y_from else -1.0
    turn_sign = d * up  # +1: a left (counter-clockwise) turn
    inner = LaneId.LEFT if turn_sign > 0 else LaneId.RIGHT
    radius = turn.inner_radius_m if lane is inner else turn.outer_radius_m
    x_turn = aisle.x_end
    if up > 0:
        c_low, c_high = y_from + radius, y_to - radius
    else:
        c_low, c_high = y_to + radius, y_from - radius
    if c_high < c_low - 1e-9:
        raise LayoutError(f"lot.turns: turn radius {radius} m too large for the gap between the aisles")
    c_first, c_second = (c_low, c_high) if up > 0 else (c_high, c_low)
    quarter = turn_sign * math.pi / 2
    pieces: list[Piece] = [Arc(x_turn, c_first, radius, -up * math.pi / 2, quarter)]
    if c_high - c_low > 1e-9:
        pieces.append(Line(x_turn + d * radius, c_first, up * math.pi / 2, c_high - c_low))
    pieces.append(Arc(x_turn, c_second, radius, 0.0 if d > 0 else math.pi, quarter))
    return pieces


def _resolve_refs(spots: list[Spot], refs: tuple[SpotRef, ...]) -> list[int]:
    by_addr = {(s.section, s.X, s.Y): s.spot_id for s in spots}
    ids = []
    for ref in refs:
        key = (ref.section, ref.X, ref.Y)
        if key not in by_addr:
            raise ValueError(f"lot.always_occupied: no spot {ref.section} X={ref.X} Y={ref.Y}")
        ids.append(by_addr[key])
    return ids
