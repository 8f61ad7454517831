"""The occupancy grid (paper Sec. IV-C) and the footprint tables the yield rules index.

A footprint is a set of grid cells stored as a Python int used as a bitset: bit i is the
flat cell index i = iy * nx + ix, with row iy = 0 at the lowest y. `a & b` is an
intersection test and `a | b` a union, so one yield rule (eqs. 5a, 5b, 6a, 6b) for one
pair of vehicles is a single AND of two table entries.

Cell convention: a cell is the *open* square (x0, x0 + d) x (y0, y0 + d). A body covers a
cell when the two overlap with positive area; touching along an edge or at a corner does
not count. Cell edges of the paper lot's 1 m grid lie on the spot lines, so a parked car
covers exactly the cells of its own spot, never its neighbours' (see docs/grid.md).
Overlaps thinner than `TOUCH_TOL_M` count as touching, so the rounding of cos/sin on
poses exactly on cell lines does not add a row of cells.

Everything here is precomputed once (per lot, per placed maneuver); the per-step work
is `PathFootprints.index`, `PathFootprints.reach` and bitwise operators.
"""

from __future__ import annotations

import math
from bisect import bisect_right
from dataclasses import dataclass
from typing import Iterable, Sequence

import numpy as np

from .geometry import VehicleShape, body_corners
from .layout import Arc, LaneId, LanePath, Lot

TOUCH_TOL_M = 1e-9          # overlaps thinner than this (m) count as touching
_MAX_LEVEL = 7              # sparse-table levels 0..7: any span of up to 2**8 = 256 entries in 2 ORs
_CHUNK = 512                # polygons rasterised per vectorised batch (bounds temporary memory)


class GridError(ValueError):
    """Bad input to the grid or a footprint table; the message names the bad value."""


# --------------------------------------------------------------------------- bitset helpers

def bits_from_cells(cells: Iterable[int]) -> int:
    """The bitset with bit c set for every flat cell index c in `cells` (duplicates allowed)."""
    arr = np.fromiter(cells, dtype=np.int64) if not isinstance(cells, np.ndarray) \
        else np.asarray(cells, dtype=np.int64).ravel()
    if arr.size == 0:
        return 0
    if arr.min() < 0:
        raise GridError(f"cell index {int(arr.min())} is negative")
    flags = np.zeros(int(arr.max()) + 1, dtype=bool)
    flags[arr] = True
    return int.from_bytes(np.packbits(flags, bitorder="little").tobytes(), "little")


def union_suffix(bits: Sequence[int]) -> list[int]:
    """out[k] = bits[k] | bits[k + 1] | ... | bits[-1]; [] for no bits."""
    out = [0] * len(bits)
    acc = 0
    for k in range(len(bits) - 1, -1, -1):
        acc |= bits[k]
        out[k] = acc
    return out


def union_prefix(bits: Sequence[int]) -> list[int]:
    """out[k] = bits[0] | ... | bits[k] (e.g. the B_M of every earlier arrival, eqs. 5b, 6b)."""
    out = [0] * len(bits)
    acc = 0
    for k, b in enumerate(bits):
        acc |= b
        out[k] = acc
    return out


def union_except(bits: Sequence[int]) -> list[int]:
    """out[k] = the union of every bits[j] but bits[k] (e.g. the bodies of all other vehicles,
    eqs. 5a, 6a), in one pass: a cell is in out[k] if it is in some bits[j] and not in bits[k], or
    in bits[k] and in another bits[j] too (`shared`, empty while the bodies do not overlap)."""
    union = shared = 0
    for b in bits:
        shared |= union & b
        union |= b
    if shared:
        return [(union ^ b) | (shared & b) for b in bits]
    return [union ^ b for b in bits]


def cells_of_bits(bits: int) -> np.ndarray:
    """Flat cell indices (ascending) of the set bits of a bitset."""
    if bits < 0:
        raise GridError(f"bitset {bits} is negative")
    if bits == 0:
        return np.zeros(0, dtype=np.int64)
    raw = np.frombuffer(bits.to_bytes((bits.bit_length() + 7) // 8, "little"), dtype=np.uint8)
    return np.flatnonzero(np.unpackbits(raw, bitorder="little")).astype(np.int64)


def preview_distance_m(preview_steps: int, v_ref_mps: float, dt_s: float) -> float:
    """How far (m) a queuing vehicle moves in the preview horizon Delta K of eq. (5)."""
    return preview_steps * v_ref_mps * dt_s


# --------------------------------------------------------------------------- the grid

@dataclass(frozen=True)
class Grid:
    """A uniform grid: cell (ix, iy) is the open square with lower-left corner
    (origin_x + ix * cell_m, origin_y + iy * cell_m), metres; flat index iy * nx + ix."""

    origin_x: float
    origin_y: float
    cell_m: float
    nx: int
    ny: int

    def __post_init__(self) -> None:
        if not (math.isfinite(self.cell_m) and self.cell_m > 0):
            raise GridError(f"grid cell size {self.cell_m} m must be a positive number")
        if not (math.isfinite(self.origin_x) and math.isfinite(self.origin_y)):
            raise GridError(f"grid origin ({self.origin_x}, {self.origin_y}) must be finite")
        if self.nx < 1 or self.ny < 1:
            raise GridError(f"grid of {self.nx} x {self.ny} cells must have at least one cell")

    @classmethod
    def for_lot(cls, lot: Lot, cell_m: float) -> "Grid":
        """The grid covering `lot.bounds`, its origin on a multiple of `cell_m` (so a 1 m grid
        has its cell edges on the integer spot lines)."""
        if not (isinstance(cell_m, (int, float)) and math.isfinite(cell_m) and cell_m > 0):
            raise GridError(f"grid cell size {cell_m!r} m must be a positive number")
        b = lot.bounds
        kx = math.floor(b.x_min / cell_m + 1e-9)
        ky = math.floor(b.y_min / cell_m + 1e-9)
        ox, oy = kx * cell_m, ky * cell_m
        nx = max(1, math.ceil((b.x_max - ox) / cell_m - 1e-9))
        ny = max(1, math.ceil((b.y_max - oy) / cell_m - 1e-9))
        return cls(float(ox), float(oy), float(cell_m), nx, ny)

    @property
    def n_cells(self) -> int:
        return self.nx * self.ny

    @property
    def all_bits(self) -> int:
        """The bitset of every cell."""
        return (1 << self.n_cells) - 1

    def cell_square(self, flat: int) -> np.ndarray:
        """Corners (4, 2) of a cell's square, counter-clockwise from the lower left."""
        if not 0 <= flat < self.n_cells:
            raise GridError(f"cell index {flat} is outside the grid's {self.n_cells} cells")
        iy, ix = divmod(flat, self.nx)
        x0 = self.origin_x + ix * self.cell_m
        y0 = self.origin_y + iy * self.cell_m
        d = self.cell_m
        return np.array([[x0, y0], [x0 + d, y0], [x0 + d, y0 + d], [x0, y0 + d]])

    # ---------------------------------------------------------------- masks

    def to_mask(self, bits: int) -> np.ndarray:
        """The bitset as a (ny, nx) bool array, row 0 at the lowest y."""
        if bits < 0:
            raise GridError(f"bitset {bits} is negative")
        if bits >> self.n_cells:
            raise GridError(f"bitset with highest bit {bits.bit_length() - 1} does not fit "
                            f"the grid's {self.n_cells} cells")
        nbytes = (self.n_cells + 7) // 8
        raw = np.frombuffer(bits.to_bytes(nbytes, "little"), dtype=np.uint8)
        flags = np.unpackbits(raw, bitorder="little", count=self.n_cells).astype(bool)
        return flags.reshape(self.ny, self.nx)

    def from_mask(self, mask: np.ndarray) -> int:
        """The bitset of a (ny, nx) bool array, row 0 at the lowest y."""
        mask = np.asarray(mask)
        if mask.shape != (self.ny, self.nx):
            raise GridError(f"mask of shape {mask.shape} is not the grid's ({self.ny}, {self.nx})")
        if mask.dtype != bool:
            raise GridError(f"mask of dtype {mask.dtype} must be bool")
        return int.from_bytes(np.packbits(mask.ravel(), bitorder="little").tobytes(), "little")

    # ---------------------------------------------------------------- rasterising

    def cells_of_polygon(self, poly: np.ndarray) -> np.ndarray:
        """Flat indices (ascending) of the cells whose open square overlaps the convex polygon
        `poly` (k, 2), metres, with positive area: an exact separating-axis test. Touching
        along an edge or at a corner does not count; parts outside the grid are dropped.
        (A non-convex input is treated as its convex hull.)"""
        pts = _check_points(poly, "polygon")
        axes = _edge_normals(pts[None])
        _, flat = self._overlaps(pts[None], axes, np.zeros(1))
        return np.unique(flat)

    def bits_of_polygon(self, poly: np.ndarray) -> int:
        """`cells_of_polygon` as a bitset."""
        return bits_from_cells(self.cells_of_polygon(poly))

    def bits_of_bodies(self, poses: np.ndarray, shape: VehicleShape) -> list[int]:
        """Per rear-axle pose (N, 3) = (x m, y m, heading rad) the body's bitset (vectorised)."""
        poses = _check_poses(poses)
        corners = body_corners(poses[:, 0], poses[:, 1], poses[:, 2], shape)
        return self._bits_of_convex(corners, _rect_axes(poses[:, 2]), np.zeros(len(poses)))

    def _bits_of_convex(self, points: np.ndarray, axes: np.ndarray, margin: np.ndarray) -> list[int]:
        """Bitset per convex hull of points[n] (N, m, 2), grown by margin[n] metres, tested on
        the axes[n] (N, A, 2) unit normals besides x and y. Exact when the axes include every
        edge normal of the hull; with fewer axes the result can only grow (conservative)."""
        out: list[int] = []
        for lo in range(0, len(points), _CHUNK):
            hi = min(lo + _CHUNK, len(points))
            owner, flat = self._overlaps(points[lo:hi], axes[lo:hi], margin[lo:hi])
            flags = np.zeros((hi - lo, self.n_cells), dtype=bool)
            flags[owner, flat] = True
            packed = np.packbits(flags, axis=1, bitorder="little")
            out.extend(int.from_bytes(row.tobytes(), "little") for row in packed)
        return out

    def _overlaps(self, points: np.ndarray, axes: np.ndarray,
                  margin: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(owner, flat) pairs: cell `flat` overlaps the hull of points[owner] with positive area.

        Separating-axis test of each candidate cell of the hull's bounding box against the
        hull on x, y and the given axes: the cell is kept if, on every axis, the open
        projections overlap by more than TOUCH_TOL_M.
        """
        d, tol = self.cell_m, TOUCH_TOL_M
        px, py = points[..., 0], points[..., 1]
        x_lo, x_hi = px.min(axis=1) - margin, px.max(axis=1) + margin
        y_lo, y_hi = py.min(axis=1) - margin, py.max(axis=1) + margin
        # Cell ix overlaps (x_lo, x_hi) iff origin + ix d < x_hi - tol and origin + (ix + 1) d > x_lo + tol.
        ix0 = np.floor((x_lo + tol - self.origin_x) / d).astype(np.int64)
        ix1 = np.ceil((x_hi - tol - self.origin_x) / d).astype(np.int64) - 1
        iy0 = np.floor((y_lo + tol - self.origin_y) / d).astype(np.int64)
        iy1 = np.ceil((y_hi - tol - self.origin_y) / d).astype(np.int64) - 1
        ix0, iy0 = np.maximum(ix0, 0), np.maximum(iy0, 0)
        ix1, iy1 = np.minimum(ix1, self.nx - 1), np.minimum(iy1, self.ny - 1)
        w = int(max(0, (ix1 - ix0 + 1).max(initial=0)))
        h = int(max(0, (iy1 - iy0 + 1).max(initial=0)))
        if w == 0 or h == 0:
            return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
        cx = ix0[:, None, None] + np.arange(w)[None, None, :]            # (N, 1, w)
        cy = iy0[:, None, None] + np.arange(h)[None, :, None]            # (N, h, 1)
        ok = (cx <= ix1[:, None, None]) & (cy <= iy1[:, None, None])     # (N, h, w)
        # Projections on the extra axes: cell centre +- half its extent along the axis.
        ctr_x = self.origin_x + (cx + 0.5) * d
        ctr_y = self.origin_y + (cy + 0.5) * d
        proj = np.einsum("nmk,nak->nma", points, axes)                    # (N, m, A)
        p_lo = proj.min(axis=1) - margin[:, None] + tol                   # (N, A)
        p_hi = proj.max(axis=1) + margin[:, None] - tol
        half = 0.5 * d * (np.abs(axes[..., 0]) + np.abs(axes[..., 1]))  # (N, A)
        for a in range(axes.shape[1]):
            ax, ay = axes[:, a, 0][:, None, None], axes[:, a, 1][:, None, None]
            c = ctr_x * ax + ctr_y * ay
            hw = half[:, a][:, None, None]
            ok &= (c - hw < p_hi[:, a][:, None, None]) & (c + hw > p_lo[:, a][:, None, None])
        owner, jy, jx = np.nonzero(ok)
        flat = (iy0[owner] + jy) * self.nx + (ix0[owner] + jx)
        return owner, flat


def _check_points(poly: np.ndarray, what: str) -> np.ndarray:
    pts = np.asarray(poly, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 2 or pts.shape[0] < 3:
        raise GridError(f"{what} of shape {pts.shape} is not (k >= 3, 2)")
    if not np.isfinite(pts).all():
        raise GridError(f"{what} has non-finite vertices: {pts.tolist()}")
    return pts


def _check_poses(poses: np.ndarray) -> np.ndarray:
    p = np.asarray(poses, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3:
        raise GridError(f"poses of shape {p.shape} are not (N, 3)")
    if not np.isfinite(p).all():
        bad = p[~np.isfinite(p).all(axis=1)][0]
        raise GridError(f"pose {bad.tolist()} is not finite")
    return p


def _edge_normals(points: np.ndarray) -> np.ndarray:
    """Unit normals (N, k, 2) of the edges of polygons (N, k, 2); degenerate edges give +x."""
    e = np.roll(points, -1, axis=1) - points
    n = np.stack([-e[..., 1], e[..., 0]], axis=-1)
    norm = np.linalg.norm(n, axis=-1, keepdims=True)
    safe = norm > 1e-12
    unit = np.where(safe, n / np.where(safe, norm, 1.0), 0.0)
    unit[..., 0] = np.where(safe[..., 0], unit[..., 0], 1.0)
    return unit


def _rect_axes(heading: np.ndarray) -> np.ndarray:
    """The two edge normals (N, 2, 2) of a body rectangle with the given headings (rad)."""
    c, s = np.cos(heading), np.sin(heading)
    return np.stack([np.stack([c, s], -1), np.stack([-s, c], -1)], axis=1)


# --------------------------------------------------------------------------- lane tables

class PathFootprints:
    """Footprints of a body moving along a LanePath, tabulated at spacing ds over [s_min, s_max].

    Entry i stands for the body anywhere on [s_i - ds/2, s_i + ds/2], s_i = s_min + i ds (m);
    the last entry is at or beyond s_max. `body(i)` is conservative: it contains the exact
    body at every s of the interval and the union of the bodies at both ends (docs/grid.md).
    """

    def __init__(self, grid: Grid, path: LanePath, shape: VehicleShape, s_min: float, s_max: float,
                 ds: float, bodies: list[int] | None = None) -> None:
        """bodies: the table's bodies computed before for these arguments (footprint_cache.py)."""
        for name, v in (("s_min", s_min), ("s_max", s_max), ("ds", ds)):
            if not (isinstance(v, (int, float)) and math.isfinite(v)):
                raise GridError(f"footprint table {name} = {v!r} must be a finite number")
        if ds <= 0:
            raise GridError(f"footprint table spacing ds = {ds} m must be positive")
        if s_max < s_min:
            raise GridError(f"footprint table s_max = {s_max} m is below s_min = {s_min} m")
        self.grid = grid
        self.path = path
        self.shape = shape
        self.s_min = float(s_min)
        self.ds = float(ds)
        self.n = int(math.ceil((s_max - s_min) / ds - 1e-9)) + 1
        self.s = self.s_min + self.ds * np.arange(self.n)   # table positions (m)
        self._inv_ds = 1.0 / self.ds
        if bodies is None:
            bodies = _swept_bodies(grid, path, shape, self.s - self.ds / 2, self.s + self.ds / 2)
        elif len(bodies) != self.n:
            raise GridError(f"footprint table: {len(bodies)} bodies given for {self.n} entries")
        self._bodies = bodies
        self._levels = _sparse_table(self._bodies)
        self._direct_span = 1 << len(self._levels)  # spans below this are two lookups
        # per span below _direct_span: the level whose two entries cover it, and the second's offset
        self._span_rows: list[tuple[list[int], int]] = [(self._levels[0], 0)] + [
            (self._levels[span.bit_length() - 1], (1 << (span.bit_length() - 1)) - 1)
            for span in range(1, self._direct_span)]

    def __len__(self) -> int:
        return self.n

    def index(self, s: float) -> int:
        """The nearest table index to arc length s (m), clipped to the table."""
        k = (s - self.s_min) * self._inv_ds + 0.5
        if k != k:
            raise GridError(f"arc length {s} is not a number")
        if k < 1.0:
            return 0
        if k >= self.n:
            return self.n - 1
        return int(k)

    def body(self, i: int) -> int:
        """B: the cells of the body anywhere on [s_i - ds/2, s_i + ds/2]."""
        return self._bodies[i]

    def reach(self, i: int, j: int) -> int:
        """Union of body(i), ..., body(j), j >= i: two table lookups for j - i < 256."""
        span = j - i + 1
        if span < 1 or i < 0 or j >= self.n:
            raise GridError(f"reach({i}, {j}) is not a range within the table's {self.n} entries")
        k = span.bit_length() - 1
        levels = self._levels
        if k < len(levels):
            row = levels[k]
            return row[i] | row[j - (1 << k) + 1]
        # Longer than the table's levels: chain whole blocks of the top level.
        top = len(levels) - 1
        row, step = levels[top], 1 << top
        acc = row[j - step + 1]
        for a in range(i, j - step + 1, step):
            acc |= row[a]
        return acc

    def body_and_reach(self, s: float, end: float) -> tuple[int, int]:
        """(body(index(s)), reach(index(s), index(end))) for end >= s in one call: the per-step
        lookup of a queuing vehicle, without the method calls of the three."""
        s0, inv = self.s_min, self._inv_ds
        ks = (s - s0) * inv + 0.5
        ke = (end - s0) * inv + 0.5
        if 1.0 <= ks and ke < self.n:  # both inside the table, no clipping (NaN fails the test)
            i, j = int(ks), int(ke)
            span = j - i + 1
            if 0 < span < self._direct_span:
                row, back = self._span_rows[span]
                return self._bodies[i], row[i] | row[j - back]
        i = self.index(s)
        return self._bodies[i], self.reach(i, self.index(end))

    def queue_reach(self, s: float, horizon_m: float, s_end: float) -> int:
        """D of eq. (5): the cells the body covers moving from s to min(s + horizon_m, s_end) (m)."""
        end = s + horizon_m
        if end > s_end:
            end = s_end if s_end > s else s
        return self.reach(self.index(s), self.index(end))

    def memory_bytes(self) -> int:
        """Bytes held by the bitsets of the body table and its sparse table levels."""
        seen: set[int] = set()
        total = 0
        for row in self._levels:
            total += row.__sizeof__()
            for b in row:
                if id(b) not in seen:
                    seen.add(id(b))
                    total += b.__sizeof__()
        return total


def _sparse_table(bodies: list[int]) -> list[list[int]]:
    """levels[k][i] = bodies[i] | ... | bodies[i + 2**k - 1], for k up to _MAX_LEVEL."""
    levels = [bodies]
    k = 1
    while k <= _MAX_LEVEL and (1 << k) <= len(bodies):
        prev, half = levels[-1], 1 << (k - 1)
        levels.append([a | b for a, b in zip(prev, prev[half:])])
        k += 1
    return levels


def _swept_bodies(grid: Grid, path: LanePath, shape: VehicleShape, a: np.ndarray,
                  b: np.ndarray) -> list[int]:
    """Per interval [a_i, b_i] of arc length (m), the cells of the body anywhere on it.

    Each interval is split at the path's piece boundaries, so each part is a pure translation
    (line) or a pure rotation about an arc's centre. Every body point then moves along a
    segment or an arc whose chord lies in the convex hull of the two end bodies; an arc of
    radius rho and angle theta leaves its chord by at most rho (1 - cos(theta / 2)). The part's
    footprint is the hull of the end bodies grown by that margin (0 on lines).
    """
    starts = [0.0]
    for p in path.pieces:
        starts.append(starts[-1] + p.length)
    cuts = starts  # the straight extensions beyond both ends meet the path at 0 and length
    owner: list[int] = []
    lo: list[float] = []
    hi: list[float] = []
    for i, (u, v) in enumerate(zip(a.tolist(), b.tolist())):
        inside = [c for c in cuts if u < c < v]
        edges = [u, *inside, v]
        for u0, v0 in zip(edges[:-1], edges[1:]):
            owner.append(i)
            lo.append(u0)
            hi.append(v0)
    lo_a, hi_a = np.array(lo), np.array(hi)
    x0, y0, h0 = path.pose_at(lo_a)
    x1, y1, h1 = path.pose_at(hi_a)
    c0 = body_corners(x0, y0, h0, shape)
    c1 = body_corners(x1, y1, h1, shape)
    points = np.concatenate([c0, c1], axis=1)                                  # (M, 8, 2)
    chords = c1 - c0
    chord_n = np.stack([-chords[..., 1], chords[..., 0]], axis=-1)
    cn = np.linalg.norm(chord_n, axis=-1, keepdims=True)
    chord_n = np.where(cn > 1e-12, chord_n / np.where(cn > 1e-12, cn, 1.0), 0.0)
    chord_n[..., 0] = np.where(cn[..., 0] > 1e-12, chord_n[..., 0], 1.0)
    axes = np.concatenate([_rect_axes(h0), _rect_axes(h1), chord_n], axis=1)  # (M, 8, 2)
    margin = np.zeros(len(lo_a))
    mid = 0.5 * (lo_a + hi_a)
    for m, (u_mid, u0, v0) in enumerate(zip(mid.tolist(), lo, hi)):
        if u_mid < 0.0 or u_mid > starts[-1]:
            continue
        piece = path.pieces[min(bisect_right(starts, u_mid) - 1, len(path.pieces) - 1)]
        if isinstance(piece, Arc):
            theta = (v0 - u0) / piece.radius
            rho = float(np.hypot(points[m, :, 0] - piece.cx, points[m, :, 1] - piece.cy).max())
            margin[m] = rho * (1.0 - math.cos(theta / 2.0))
    parts = grid._bits_of_convex(points, axes, margin)
    out = [0] * len(a)
    for i, bits in zip(owner, parts):
        out[i] |= bits
    return out


def lane_footprints(grid: Grid, lot: Lot, shape: VehicleShape, s_min: float,
                    ds: float) -> dict[LaneId, PathFootprints]:
    """A PathFootprints per lane of the lot, from s_min (m, negative: on the approach) to the lane end."""
    return {p.lane: PathFootprints(grid, p, shape, s_min, p.length, ds) for p in lot.lanes}


# --------------------------------------------------------------------------- maneuver tables

class ManeuverFootprints:
    """Footprints of a placed maneuver: per sample the body, and the union from that sample to the end.

    body[k] is B at sample k (rear-axle pose k); remaining[k] = body[k] | ... | body[N-1] is the
    B_M / D_M of a vehicle at sample k.
    """

    def __init__(self, grid: Grid, poses: np.ndarray, shape: VehicleShape) -> None:
        poses = _check_poses(poses)
        if len(poses) == 0:
            raise GridError("a maneuver needs at least one pose, got 0")
        self.body: list[int] = grid.bits_of_bodies(poses, shape)
        self.remaining: list[int] = union_suffix(self.body)

    @classmethod
    def from_bodies(cls, body: list[int]) -> "ManeuverFootprints":
        """The footprints of a maneuver whose per-sample bodies were computed before (footprint_cache.py)."""
        if not body:
            raise GridError("a maneuver needs at least one pose, got 0")
        fps = cls.__new__(cls)
        fps.body = body
        fps.remaining = union_suffix(body)
        return fps

    def __len__(self) -> int:
        return len(self.body)
