"""What a maneuver must avoid, in the maneuver frame.

Free space is the aisle (both lanes) plus the target spot. It is described exactly by
- keep-in half-planes `a . p <= b` that every body point must satisfy (the far row's edge, the
  target row's back line, the corridor's ends): exact as constraints on the body's 4 corners;
- convex obstacle polygons (the target row left and right of the target spot, and in a re-plan other
  vehicles' bodies): separation from them is the OBCA dual formulation.

`truth_obstacles` is the geometry the checks use instead: every other spot of both rows and the
parked cars at their real positions.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .cases import FrameGeometry


@dataclass(frozen=True)
class HalfPlane:
    """Keep-in constraint a . p <= b for every body point p; margin (m) is the clearance required.

    interior_margin (m), if set, applies to the optimizer's samples before the last one instead:
    reverse parking ends with the body on the back line (margin 0), and if the body bulges over the
    line between samples on the way, the refinement keeps the samples before the goal that much away.
    """

    a: tuple[float, float]
    b: float
    margin: float
    name: str
    interior_margin: float | None = None

    @property
    def sample_margin(self) -> float:
        """The margin at the optimizer's samples 1..N-1."""
        return self.margin if self.interior_margin is None else self.interior_margin


@dataclass(frozen=True)
class Scene:
    """Obstacles of one maneuver problem (maneuver frame). polygons: convex, (k, 2), counter-clockwise."""

    half_planes: tuple[HalfPlane, ...]
    polygons: tuple[np.ndarray, ...] = field(default_factory=tuple)
    polygon_names: tuple[str, ...] = field(default_factory=tuple)
    polygon_margin: float = 0.0          # clearance (m) required from every polygon

    def with_polygons(self, polygons: list[np.ndarray], prefix: str = "extra") -> "Scene":
        extra = tuple(np.asarray(p, dtype=float) for p in polygons)
        names = tuple(f"{prefix}{i}" for i in range(len(extra)))
        return Scene(self.half_planes, self.polygons + extra, self.polygon_names + names,
                     self.polygon_margin)


    def tightened(self, extra_m: float, boundary_extra_m: float = 0.0) -> "Scene":
        """The scene with every positive margin raised by extra_m (m), and the samples before the
        goal kept boundary_extra_m (m) from the zero-margin half-planes (the back line)."""
        hps = tuple(HalfPlane(hp.a, hp.b, hp.margin + extra_m, hp.name) if hp.margin > 0 else
                    HalfPlane(hp.a, hp.b, 0.0, hp.name, hp.sample_margin + boundary_extra_m)
                    for hp in self.half_planes)
        return Scene(hps, self.polygons, self.polygon_names, self.polygon_margin + extra_m)


def _rect(x0: float, x1: float, y0: float, y1: float) -> np.ndarray:
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=float)


def row_span(geo: FrameGeometry, row_sign: int) -> tuple[float, float]:
    """y range [lo, hi] of the row on side row_sign."""
    near, far = geo.lane_width, geo.lane_width + geo.spot_depth
    return (near, far) if row_sign > 0 else (-far, -near)


def optimization_scene(geo: FrameGeometry, row_sign: int) -> Scene:
    """The exact free space of a maneuver into the spot at x in [-w/2, w/2] of the row on side row_sign."""
    d = geo.safety_distance
    w2 = geo.spot_width / 2.0
    L = geo.corridor_half_length
    lo, hi = row_span(geo, row_sign)
    s = float(row_sign)
    half_planes = (
        # the other row's edge: body stays on the target row's side of it
        HalfPlane((0.0, -s), geo.lane_width, d, "other_row"),
        # back line of the target row: reverse parking ends on it (no margin at the goal)
        HalfPlane((0.0, s), geo.lane_width + geo.spot_depth, 0.0, "back_line"),
        HalfPlane((-1.0, 0.0), L, d, "corridor_start"),
        HalfPlane((1.0, 0.0), L, d, "corridor_end"),
    )
    # the target row left and right of the target spot, a little longer and deeper than the corridor
    pad = 1.0
    polys = (_rect(-L - pad, -w2, lo - (pad if s < 0 else 0.0), hi + (pad if s > 0 else 0.0)),
             _rect(w2, L + pad, lo - (pad if s < 0 else 0.0), hi + (pad if s > 0 else 0.0)))
    return Scene(half_planes, polys, ("row_behind", "row_ahead"), d)


def truth_obstacles(geo: FrameGeometry, row_sign: int) -> tuple[list[np.ndarray], list[str]]:
    """Every other spot within the corridor (both rows) and the parked cars beside the target."""
    polys: list[np.ndarray] = []
    names: list[str] = []
    w = geo.spot_width
    n = int(np.ceil(geo.corridor_half_length / w)) + 1
    for side in (1, -1):
        lo, hi = row_span(geo, side)
        for c in range(-n, n + 1):
            if side == row_sign and c == 0:
                continue
            polys.append(_rect(c * w - w / 2, c * w + w / 2, lo, hi))
            names.append(f"spot[{'target_row' if side == row_sign else 'other_row'},{c:+d}]")
    lo, hi = row_span(geo, row_sign)
    yc = (lo + hi) / 2.0
    hl, hw = geo.shape.length_m / 2.0, geo.shape.half_width_m
    for c in (-1, 1):
        polys.append(_rect(c * w - hw, c * w + hw, yc - hl, yc + hl))
        names.append(f"parked_car[{c:+d}]")
    return polys, names


def truth_half_planes(geo: FrameGeometry) -> tuple[HalfPlane, ...]:
    """The band of the aisle: walls or the back-to-back rows beyond both back lines (no margin)."""
    back = geo.lane_width + geo.spot_depth
    return (HalfPlane((0.0, 1.0), back, 0.0, "left_back_line"),
            HalfPlane((0.0, -1.0), back, 0.0, "right_back_line"))
