"""scenario.placement = "auto" (the default): the nearest free place around the junction where the
lot, its roads and the clearance fit, over every turn of the lot in `placement_rotation_step_deg`.

For each turn the street lanes near the junction are drawn into a 1 m raster in the lot's axes
(junction at the centre); a summed-area table of that raster gives, for every offset of the lot's
origin at once, whether the lot's footprint grown by the clearance and the lanes' half widths
meets a lane. Of the offsets that are free, the one with the shortest roads (the straight distances
from the junction to the approach's start and from the exit road's end back) is checked exactly
(placement.placement_problem: footprint, roads, other lots), then the next, until one fits.
"""

from __future__ import annotations

import math
from typing import Callable

import numpy as np

from ..config import ScenarioConfig
from ..layout import Lot
from .errors import ScenarioError
from ..sumo.frame import LotFrame
from .netfile import NetInfo
from .placement import JunctionSite, StreetGeometry, approach_start, exit_end, lot_footprint, lot_roads, placement_problem

CELL_M = 1.0
MAX_EXACT_CHECKS = 300     # candidates checked exactly before the search gives up
CLUSTER_M = 8.0            # of the free offsets in one such square (per turn), only the best is checked


class Raster:
    """Street lanes (with their half widths) in 1 m cells, in the lot's axes turned by `rotation_deg`,
    the junction at the centre; `sat` is its summed-area table."""

    def __init__(self, streets: StreetGeometry, jxy: tuple[float, float], rotation_deg: float,
                 window_m: float) -> None:
        self.jxy, self.window_m = jxy, window_m
        self.n = n = int(math.ceil(2 * window_m / CELL_M))
        self.c, self.s = math.cos(math.radians(rotation_deg)), math.sin(math.radians(rotation_deg))
        occupied = np.zeros((n, n), dtype=np.int32)
        if len(streets.p0):
            # sample every lane segment finely enough that each cell it passes through gets a point
            length = np.hypot(*(streets.p1 - streets.p0).T)
            steps = np.maximum(1, np.ceil(length / (CELL_M / 2))).astype(int)
            seg = np.repeat(np.arange(len(length)), steps + 1)
            t = np.concatenate([np.linspace(0.0, 1.0, k + 1) for k in steps])
            pts = streets.p0[seg] + (streets.p1[seg] - streets.p0[seg]) * t[:, None]
            i, j = self.cells(pts)
            pad = np.ceil(streets.width_m[seg] / 2 / CELL_M).astype(int)   # a lane's half width in cells
            for k in np.unique(pad):
                sel = pad == k
                for di in range(-k, k + 1):
                    for dj in range(-k, k + 1):
                        ii, jj = i[sel] + di, j[sel] + dj
                        ok = (ii >= 0) & (ii < n) & (jj >= 0) & (jj < n)
                        occupied[ii[ok], jj[ok]] = 1
        self.sat = np.zeros((n + 1, n + 1), dtype=np.int64)
        self.sat[1:, 1:] = occupied.cumsum(0).cumsum(1)

    def cells(self, pts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The cells of network points."""
        d = pts - np.array(self.jxy)
        lx, ly = self.c * d[:, 0] + self.s * d[:, 1], -self.s * d[:, 0] + self.c * d[:, 1]
        return (np.floor((lx + self.window_m) / CELL_M).astype(int),
                np.floor((ly + self.window_m) / CELL_M).astype(int))

    def count(self, i0: np.ndarray, i1: np.ndarray, j0: np.ndarray, j1: np.ndarray) -> np.ndarray:
        """Occupied cells in the boxes [i0, i1) x [j0, j1) (clipped to the raster)."""
        n = self.n
        i0, i1, j0, j1 = (np.clip(v, 0, n) for v in (i0, i1, j0, j1))
        sat = self.sat
        return sat[i1, j1] - sat[i0, j1] - sat[i1, j0] + sat[i0, j0]

    def clear_of(self, pts: np.ndarray, reach_m: float) -> bool:
        """Whether no lane cell lies within `reach_m` (a square) of any of the points."""
        i, j = self.cells(pts)
        k = int(math.ceil(reach_m / CELL_M))
        return not self.count(i - k, i + k + 1, j - k, j + k + 1).any()


def _free_offsets(raster: Raster, rect: tuple[float, float, float, float],
                  grow_m: float) -> tuple[np.ndarray, np.ndarray]:
    """(ox, oy) arrays of the lot origin's offsets from the junction, in the lot's axes, at which
    the footprint grown by `grow_m` (and the lanes' half widths) meets no street lane."""
    n, window_m, sat = raster.n, raster.window_m, raster.sat
    x0, x1, y0, y1 = rect
    # cells the grown footprint covers, relative to the origin's cell
    a0, a1 = math.floor((x0 - grow_m) / CELL_M) - 1, math.ceil((x1 + grow_m) / CELL_M) + 1
    b0, b1 = math.floor((y0 - grow_m) / CELL_M) - 1, math.ceil((y1 + grow_m) / CELL_M) + 1
    oi = np.arange(max(0, -a0), min(n, n - a1))
    oj = np.arange(max(0, -b0), min(n, n - b1))
    if not len(oi) or not len(oj):
        return np.zeros(0), np.zeros(0)
    I, J = np.meshgrid(oi, oj, indexing="ij")
    count = sat[I + a1, J + b1] - sat[I + a0, J + b1] - sat[I + a1, J + b0] + sat[I + a0, J + b0]
    free = count == 0
    return (I[free] + 0.5) * CELL_M - window_m, (J[free] + 0.5) * CELL_M - window_m


def _sample(polyline: list[tuple[float, float]]) -> np.ndarray:
    """Points along a polyline at most a cell apart."""
    p = np.array(polyline)
    a, b = p[:-1], p[1:]
    k = np.maximum(1, np.ceil(np.hypot(*(b - a).T) / CELL_M)).astype(int)
    seg = np.repeat(np.arange(len(k)), k)
    t = (np.arange(k.sum()) - np.repeat(np.cumsum(k) - k, k)) / np.repeat(k, k)
    return np.vstack([a[seg] + (b[seg] - a[seg]) * t[:, None], p[-1:]])


def _roads_clear(cfg: ScenarioConfig, lot: Lot, frame: LotFrame, site: JunctionSite, raster: Raster) -> bool:
    """A quick look at the raster: the roads' points away from the junction clear of every lane
    by the roads' half width (the exact check follows for the frames that pass)."""
    roads = lot_roads(cfg, lot, frame, site)
    if roads.access is None or roads.egress is None:
        return False
    pts = np.concatenate([_sample(r) for r in (roads.access, roads.egress)])
    # the parallel piece out of the junction is clear by construction (JunctionSite.clear_radius)
    pts = pts[np.hypot(*(pts - np.array(site.xy)).T) > roads.clear_m + cfg.scenario.road_lead_m / 2]
    return not len(pts) or raster.clear_of(pts, cfg.lot.lane_width_m)


def search_placement(cfg: ScenarioConfig, lot: Lot, net: NetInfo, junction: str,
                     clear_of: Callable[[LotFrame], str | None] = lambda f: None) -> LotFrame:
    """The nearest free place for the lot (module docstring); `clear_of(frame)` says why a frame
    clashes with lots placed before (None: it does not). A ScenarioError if none fits."""
    sc = cfg.scenario
    assert sc is not None
    jxy = net.junctions[junction]
    rect = lot_footprint(cfg, lot)
    diagonal = math.hypot(rect[1] - rect[0], rect[3] - rect[2])
    window = sc.placement_search_m + diagonal
    lo, hi = np.array(jxy) - window, np.array(jxy) + window
    all_streets = StreetGeometry.of(net)
    nearby = all_streets.near(lo, hi)
    streets = all_streets.subset(nearby)
    s, e = np.array(approach_start(cfg, lot)), np.array(exit_end(cfg, lot))
    site = JunctionSite.of(net, junction, cfg.lot.lane_width_m)
    candidates, rasters = [], []
    rotations = np.arange(0.0, 360.0, sc.placement_rotation_step_deg)
    for k, rot in enumerate(rotations):
        raster = Raster(streets, jxy, float(rot), window)
        rasters.append(raster)
        ox, oy = _free_offsets(raster, rect, sc.clearance_m / 2)
        if not len(ox):
            continue
        score = np.hypot(ox + s[0], oy + s[1]) + np.hypot(ox + e[0], oy + e[1])
        keep = score <= 2 * sc.placement_search_m
        ox, oy, score = ox[keep], oy[keep], score[keep]
        # the best offset of each cluster square, so that neighbours of a failed one are not all tried
        cluster = np.floor(ox / CLUSTER_M) * 1e6 + np.floor(oy / CLUSTER_M)
        order = np.lexsort((oy, ox, score))
        _, first = np.unique(cluster[order], return_index=True)
        best = order[first]
        candidates += [(float(score[i]), k, float(ox[i]), float(oy[i])) for i in best]
    candidates.sort()
    exact = 0
    for score, k, ox, oy in candidates:
        rot = float(rotations[k])
        c, sn = math.cos(math.radians(rot)), math.sin(math.radians(rot))
        frame = LotFrame(round(jxy[0] + c * ox - sn * oy, 3), round(jxy[1] + sn * ox + c * oy, 3), rot)
        if not _roads_clear(cfg, lot, frame, site, rasters[k]):
            continue
        exact += 1
        if placement_problem(cfg, lot, net, frame, junction, streets, site) is None and clear_of(frame) is None:
            return frame
        if exact >= MAX_EXACT_CHECKS:
            break
    raise ScenarioError(f"scenario.placement: no free place within {sc.placement_search_m:g} m of junction "
                        f"{junction!r} fits the lot ({rect[1] - rect[0]:g} x {rect[3] - rect[2]:g} m with its "
                        f"approach and exit roads, {sc.clearance_m / 2:g} m from every street, turned in steps of "
                        f"{sc.placement_rotation_step_deg:g} degrees); give scenario.placement = [x, y, "
                        f"rotation_deg] or another junction")
