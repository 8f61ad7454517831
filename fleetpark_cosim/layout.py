"""The parking lot: sections (aisles), spots, lane centre lines, walls and gates.

Geometry only: frozen values and pure functions, built once per lot from a `LotConfig`.
The paper's lot (SPEC "World frame and the paper's lot") is one instance of the general
model: a lot is a list of aisles, each a straight two-lane driving corridor with a row of
spots on each side, joined by turns into one driving path per lane.

Each aisle has a local frame: x along its driving direction, y to the left of it, origin on
the aisle's centre line (midway between its two lanes) at world x = 0. The inner lane is at
local y = +lane_width/2, the outer lane at -lane_width/2; the spot row next to the inner lane
(Y = 0) is on the left, the row next to the outer lane (Y = 1) on the right.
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

from .config import LotConfig, SpotRef
from .geometry import Rect


class SectionId(str, Enum):
    """The paper's two blocks: NEAR is passed first (lanes at y = -1.5 / +1.5), FAR after the U-turn."""

    NEAR = "near"
    FAR = "far"


class LaneId(str, Enum):
    INNER = "inner"
    OUTER = "outer"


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
    """

    section: SectionId
    center_y: float
    direction: int
    lane_width: float

    def lane_offset(self, lane: LaneId) -> float:
        """Local y of a lane's centre line."""
        return self.lane_width / 2.0 if lane is LaneId.INNER else -self.lane_width / 2.0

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


@dataclass(frozen=True)
class Spot:
    """A parking spot. X = 0 is the column farthest along the driving path, Y = 0 the row next to the inner lane."""

    spot_id: int
    section: SectionId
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
        next_to_lane = (self.Y == 0) == (lane is LaneId.INNER)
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


@dataclass(frozen=True)
class LanePath:
    """A lane's centre line as arc length s (metres) -> pose. s = 0 at the entrance gate.

    Beyond its ends the path continues straight along the end headings, so the approach
    before the gate (s < 0) and the exit after the outlet are on the same path.
    """

    lane: LaneId
    pieces: tuple[Piece, ...]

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
        for i, piece in enumerate(self.pieces):
            m = idx == i
            if m.any():
                x[m], y[m], h[m] = piece.at(s[m] - self._starts[i])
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

    @cached_property
    def _starts_list(self) -> list[float]:
        return [float(v) for v in self._starts]

    def s_of_x_in_aisle(self, aisle: Aisle, world_x: float) -> float:
        """Arc length at which the lane, inside `aisle`, passes world x (aisles are straight)."""
        first = aisle.section is SectionId.NEAR
        line = self.pieces[0] if first else self.pieces[-1]
        assert isinstance(line, Line)
        start = 0.0 if first else float(self._starts[-2])
        u = (world_x - line.x0) / math.cos(line.heading)
        return start + u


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

    def aisle(self, section: SectionId) -> Aisle:
        return next(a for a in self.aisles if a.section is section)

    def lane(self, lane: LaneId) -> LanePath:
        return next(p for p in self.lanes if p.lane is lane)

    def spot_at(self, section: SectionId, X: int, Y: int) -> Spot:
        return self._by_address[(section, X, Y)]

    @cached_property
    def _by_address(self) -> dict[tuple[SectionId, int, int], Spot]:
        return {(s.section, s.X, s.Y): s for s in self.spots}

    @property
    def columns(self) -> int:
        return self.config.columns

    @property
    def search_order(self) -> tuple[SectionId, ...]:
        """Sections in the order the coordinator fills them (SPEC: the far section first)."""
        return tuple(SectionId(s) for s in self.config.search_order)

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


def build_lot(cfg: LotConfig) -> Lot:
    """Build the paper-style lot: two aisles joined by a U-turn at the right end (SPEC geometry)."""
    w = cfg.lane_width_m
    half_row = w + cfg.spot_depth_m  # from the aisle centre line to the back of a row
    near = Aisle(SectionId.NEAR, cfg.near_center_y_m, +1, w)
    far = Aisle(SectionId.FAR, cfg.far_center_y_m, -1, w)
    x0 = cfg.x_start_m
    x1 = x0 + cfg.columns * cfg.spot_width_m
    spots: list[Spot] = []
    for aisle in (near, far):
        for Y in (0, 1):
            side = 1.0 if Y == 0 else -1.0  # local y sign: Y = 0 is left of the driving direction
            ly = side * (w + cfg.spot_depth_m / 2.0)
            _, wy, _ = aisle.to_world(0.0, ly, 0.0)
            for c in range(cfg.columns):
                xc = x0 + (c + 0.5) * cfg.spot_width_m
                # X = 0 is the column farthest along the driving path.
                X = cfg.columns - 1 - c if aisle.direction > 0 else c
                spots.append(Spot(len(spots), aisle.section, X, Y, xc, float(wy),
                                  cfg.spot_width_m, cfg.spot_depth_m))
    lanes = tuple(_lane_path(cfg, near, far, lane) for lane in (LaneId.INNER, LaneId.OUTER))
    y_bottom = near.center_y - half_row
    y_top = far.center_y + half_row
    x_wall = x1 + cfg.turning_area_width_m
    walls = (
        ((x0, y_bottom), (x_wall, y_bottom)),
        ((x_wall, y_bottom), (x_wall, y_top)),
        ((x_wall, y_top), (x0, y_top)),
        ((x0, near.center_y + half_row), (x0, far.center_y - half_row)),  # back-to-back rows' end
    )
    entrance = ((x0, near.center_y - w), (x0, near.center_y + w))
    outlet = ((x0, far.center_y - w), (x0, far.center_y + w))
    margin = cfg.grid_margin_before_gate_m
    bounds = Rect(math.floor(x0 - margin), math.ceil(x_wall), math.floor(y_bottom), math.ceil(y_top))
    occupied = frozenset(_resolve_refs(spots, cfg.always_occupied))
    return Lot(cfg, (near, far), tuple(spots), lanes, walls, entrance, outlet, bounds, occupied)


def _lane_path(cfg: LotConfig, near: Aisle, far: Aisle, lane: LaneId) -> LanePath:
    x0 = cfg.x_start_m
    x1 = x0 + cfg.columns * cfg.spot_width_m
    radius = cfg.inner_turn_radius_m if lane is LaneId.INNER else cfg.outer_turn_radius_m
    _, y_near, _ = near.to_world(0.0, near.lane_offset(lane), 0.0)
    _, y_far, _ = far.to_world(0.0, far.lane_offset(lane), 0.0)
    c_low = float(y_near) + radius
    c_high = float(y_far) - radius
    if c_high < c_low - 1e-9:
        raise ValueError(f"lot: turn radius {radius} m too large for the gap between the aisles")
    pieces: list[Piece] = [
        Line(x0, float(y_near), 0.0, x1 - x0),
        Arc(x1, c_low, radius, -math.pi / 2, math.pi / 2),
    ]
    if c_high - c_low > 1e-9:
        pieces.append(Line(x1 + radius, c_low, math.pi / 2, c_high - c_low))
    pieces += [
        Arc(x1, c_high, radius, 0.0, math.pi / 2),
        Line(x1, float(y_far), math.pi, x1 - x0),
    ]
    return LanePath(lane, tuple(pieces))


def _resolve_refs(spots: list[Spot], refs: tuple[SpotRef, ...]) -> list[int]:
    by_addr = {(s.section.value, s.X, s.Y): s.spot_id for s in spots}
    ids = []
    for ref in refs:
        key = (ref.section, ref.X, ref.Y)
        if key not in by_addr:
            raise ValueError(f"lot.always_occupied: no spot {ref.section} X={ref.X} Y={ref.Y}")
        ids.append(by_addr[key])
    return ids
