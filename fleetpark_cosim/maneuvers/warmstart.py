"""Warm start: a small Hybrid A* that finds a collision-free path and its gear pattern by itself.

The search expands arcs of fixed length at a few steering angles, forward and reverse, on a
(x, y, heading) lattice; a 2-D Dijkstra distance to the goal for the rear axle (which stays at
least min(half width, rear overhang) from any obstacle) is its heuristic. When a node is close to
the goal in position and heading, a straight connection to the exact goal pose ends the search.
The path is then timed with a trapezoidal speed profile per gear segment and sampled on a uniform
time grid for the optimizer.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..geometry import Pose2D, VehicleShape, body_corners
from .collision import axis_separation, half_plane_margin
from .scene import Scene


@dataclass(frozen=True)
class SearchSettings:
    """Hybrid A* settings (algorithm resolution, not part of the vehicle model)."""

    xy_resolution_m: float = 0.3
    heading_bins: int = 72
    step_m: float = 0.8                  # arc length of one motion primitive
    check_spacing_m: float = 0.27        # collision checks along a primitive
    steer_levels: int = 5                # steering angles in [-max, max]
    reverse_factor: float = 1.5          # cost multiplier of reverse motion
    gear_change_cost_m: float = 2.0
    steer_cost_m: float = 0.2            # per primitive, times |steer| / max
    steer_change_cost_m: float = 0.3     # per primitive, times |change| / max
    heuristic_weight: float = 2.5
    goal_xy_tol_m: float = 0.35          # lateral offset from the goal's axis for the straight connection
    goal_heading_tol_rad: float = 0.12
    goal_reach_m: float = 6.0            # longest straight connection to the goal along its heading
    extra_margin_m: float = 0.02         # on top of each obstacle's own margin
    max_expansions: int = 40000


@dataclass(frozen=True)
class WarmPath:
    """A dense collision-free path: poses (M, 3), per-point gear (+1/-1) and steer (rad) of the arc to it."""

    poses: np.ndarray
    gear: np.ndarray
    steer: np.ndarray
    expansions: int

    @property
    def arc_length(self) -> np.ndarray:
        d = np.linalg.norm(np.diff(self.poses[:, :2], axis=0), axis=1)
        return np.concatenate([[0.0], np.cumsum(d)])

    @property
    def gear_changes(self) -> int:
        g = self.gear[1:]
        return int(np.count_nonzero(g[1:] != g[:-1]))


@dataclass(frozen=True)
class WarmStart:
    """The warm start on a uniform time grid: states (N+1, 4), controls (N, 2), sample time h (s)."""

    states: np.ndarray
    controls: np.ndarray
    h: float
    path: WarmPath


class SearchFailed(Exception):
    """Hybrid A* found no path (message says why)."""


class CollisionChecker:
    """Fast body-versus-scene test for many rear-axle poses (closed-form rectangle projections).

    The search calls it once per expansion on a few dozen poses, where the number of numpy operations
    is the cost, so everything the body's heading is projected on is one array of 2-D rows: the
    half-planes' normals and the polygons' edge normals, the same turned by -90 degrees, the polygons'
    vertices, and those turned by -90 degrees. One product with (cos, sin) of every pose gives the
    body's extents along every axis and every vertex on the body's two axes. (A row turned by -90
    degrees, (y, -x), gives y*c - x*s exactly: the products' sign flips are exact.) Polygons are
    stacked, padded by repeating a vertex and a normal, which changes nothing; arrays are laid out
    (row, pose) so that every reduction runs over the leading axis, numpy's fast case.
    """

    def __init__(self, scene: Scene, shape: VehicleShape, extra_margin: float) -> None:
        self.shape = shape
        hp_a = np.array([hp.a for hp in scene.half_planes], dtype=float).reshape(-1, 2)
        self.hp_b = np.array([hp.b - hp.margin - extra_margin for hp in scene.half_planes])[:, None]
        self.n_hp = len(hp_a)
        self.margin = scene.polygon_margin + extra_margin
        polys = [np.asarray(p, dtype=float) for p in scene.polygons]
        self.n_poly = len(polys)
        k = max((len(p) for p in polys), default=1)
        self.k = k
        verts = np.zeros((k, self.n_poly, 2))      # vertex-major: (vertex or edge, polygon, xy)
        normals = np.zeros((k, self.n_poly, 2))
        for i, poly in enumerate(polys):
            e = np.roll(poly, -1, axis=0) - poly
            n = np.stack([e[:, 1], -e[:, 0]], axis=1) / np.linalg.norm(e, axis=1)[:, None]
            pad = k - len(poly)
            verts[:, i] = np.concatenate([poly, np.repeat(poly[-1:], pad, axis=0)])
            normals[:, i] = np.concatenate([n, np.repeat(n[-1:], pad, axis=0)])
        pr = np.einsum("vmd,amd->avm", verts, normals)                  # (axes, vertices, M)
        self.pmin = pr.min(axis=1).reshape(-1, 1)                       # (K * M, 1) per polygon axis
        self.pmax = pr.max(axis=1).reshape(-1, 1)
        axes = np.concatenate([hp_a, normals.reshape(-1, 2)])           # half-planes, then polygon axes
        self.ax, self.ay = axes[:, :1], axes[:, 1:]
        self.n_axes = len(axes)

        def turned(a: np.ndarray) -> np.ndarray:
            return np.stack([a[..., 1], -a[..., 0]], axis=-1)

        # per vertex k: the M vertices, then the M turned vertices (their body-u and body-n projections)
        both = np.concatenate([verts, turned(verts)], axis=1).reshape(-1, 2)
        rows = np.concatenate([axes, turned(axes), both])
        self.rx, self.ry = rows[:, :1], rows[:, 1:]

    def free(self, poses: np.ndarray) -> np.ndarray:
        """Boolean (P,): the body at each pose keeps every margin."""
        s = self.shape
        c, sn = np.cos(poses[:, 2]), np.sin(poses[:, 2])
        half_l, hw, off = s.length_m / 2.0, s.half_width_m, s.center_offset_m
        cx, cy = poses[:, 0] + off * c, poses[:, 1] + off * sn     # body centre
        q = self.n_axes
        if not q:
            return np.ones(len(poses), dtype=bool)
        proj = self.rx * c + self.ry * sn                            # (rows, P): every row on the body's u
        # the body's half extent along each axis, and its centre's projection on it: (axes, P)
        along = np.abs(proj[:q]) * half_l
        across = np.abs(proj[q:2 * q]) * hw
        centre = self.ax * cx + self.ay * cy
        j = self.n_hp
        if j:
            ok = (centre[:j] + along[:j] + across[:j] <= self.hp_b).all(axis=0)
        else:
            ok = np.ones(len(poses), dtype=bool)
        if self.n_poly:
            m, n_p = self.n_poly, len(poses)
            bc, ext = centre[j:], along[j:] + across[j:]
            gap = np.maximum(bc - ext - self.pmax, self.pmin - bc - ext).reshape(self.k, m, n_p).max(axis=0)
            verts = proj[2 * q:].reshape(self.k, 2 * m, n_p)           # vertices on the body's u, then n
            vmax, vmin = verts.max(axis=0), verts.min(axis=0)           # (2M, P)
            bu = cx * c + cy * sn
            bn = cy * c - cx * sn
            gu = np.maximum(bu - half_l - vmax[:m], vmin[:m] - bu - half_l)
            gn = np.maximum(bn - hw - vmax[m:], vmin[m:] - bn - hw)
            ok &= (np.maximum(gap, np.maximum(gu, gn)) >= self.margin).all(axis=0)
        return ok


def collision_free(poses: np.ndarray, scene: Scene, shape: VehicleShape, extra_margin: float) -> np.ndarray:
    """Boolean (P,) for rear-axle poses (P, 3): body keeps every obstacle's margin (reference version)."""
    bodies = body_corners(poses[:, 0], poses[:, 1], poses[:, 2], shape)
    ok = np.ones(len(poses), dtype=bool)
    for hp in scene.half_planes:
        ok &= half_plane_margin(bodies, hp) >= hp.margin + extra_margin
    for poly in scene.polygons:
        ok &= axis_separation(bodies, poly) >= scene.polygon_margin + extra_margin
    return ok


def _points_clear(points: np.ndarray, scene: Scene, clearance: float) -> np.ndarray:
    """Boolean (P,): each point (P, 2) is at least `clearance` (m) from every obstacle (a point inside
    one is at a negative distance from it).

    A polygon is measured only from the points in its bounding box grown by the clearance (a point
    outside it is farther than that from the polygon); those points get the same arithmetic as if
    every point were measured, so the answer is the same, at a fraction of the cost.
    """
    ok = np.ones(len(points), dtype=bool)
    for hp in scene.half_planes:
        ok &= hp.b - points @ np.asarray(hp.a) >= clearance
    reach = max(clearance, 0.0) + 1e-9
    for poly in scene.polygons:
        (x0, y0), (x1, y1) = poly.min(axis=0) - reach, poly.max(axis=0) + reach
        near = np.flatnonzero((points[:, 0] >= x0) & (points[:, 0] <= x1) & (points[:, 1] >= y0) & (points[:, 1] <= y1))
        if not len(near):
            continue
        pts = points[near]
        e = np.roll(poly, -1, axis=0) - poly
        n = np.stack([e[:, 1], -e[:, 0]], axis=1) / np.linalg.norm(e, axis=1)[:, None]
        inside = ((pts[:, None, :] - poly[None]) * n[None]).sum(-1).max(axis=1)
        ab = e[None]
        t = np.clip(((pts[:, None, :] - poly[None]) * ab).sum(-1) / (e * e).sum(-1)[None], 0, 1)
        dist = np.linalg.norm(pts[:, None, :] - (poly[None] + t[..., None] * ab), axis=-1).min(axis=1)
        ok[near] &= np.where(inside < 0, inside, dist) >= clearance
    return ok


def _cell(x: float, y: float, x0: float, y0: float, res: float) -> tuple[int, int]:
    """The heuristic grid's cell (i, j) nearest to point (x, y)."""
    return int(round((x - x0) / res)), int(round((y - y0) / res))


def _free_grid(scene: Scene, goal: Pose2D, shape: VehicleShape, res: float,
               bounds: tuple) -> tuple[np.ndarray, int, int]:
    """The heuristic's grid over bounds: (nx, ny) cells whose point keeps the rear axle's clearance
    (the goal's cell free in any case), and the goal's cell (gi, gj)."""
    x0, x1, y0, y1 = bounds
    nx, ny = int(math.ceil((x1 - x0) / res)) + 1, int(math.ceil((y1 - y0) / res)) + 1
    gx, gy = np.meshgrid(x0 + res * np.arange(nx), y0 + res * np.arange(ny), indexing="ij")
    pts = np.stack([gx.ravel(), gy.ravel()], axis=1)
    r = min(shape.half_width_m, shape.rear_m)
    free = _points_clear(pts, scene, r - res).reshape(nx, ny)
    gi, gj = _cell(goal.x, goal.y, x0, y0, res)
    gi, gj = min(max(gi, 0), nx - 1), min(max(gj, 0), ny - 1)
    free[gi, gj] = True
    return free, gi, gj


def _grid_steps(res: float) -> list[tuple[int, int, float]]:
    """The Dijkstra's moves: to the 8 neighbouring cells, (di, dj, length m)."""
    return [(di, dj, res * math.hypot(di, dj)) for di in (-1, 0, 1) for dj in (-1, 0, 1) if di or dj]


class _Heuristic:
    """Dijkstra distance (m) to the goal for the rear axle over a grid of the free space."""

    def __init__(self, scene: Scene, goal: Pose2D, shape: VehicleShape, res: float, bounds: tuple) -> None:
        from . import search_kernel  # numba: only when a search runs

        self.res, self.x0, self.y0 = res, bounds[0], bounds[2]
        free, gi, gj = _free_grid(scene, goal, shape, res, bounds)
        di, dj, cost = (np.array(v) for v in zip(*_grid_steps(res)))
        self.dist = search_kernel.dijkstra(free, gi, gj, di.astype(np.int64), dj.astype(np.int64), cost)

    def __call__(self, x: float, y: float) -> float:
        i, j = _cell(x, y, self.x0, self.y0, self.res)
        if 0 <= i < self.dist.shape[0] and 0 <= j < self.dist.shape[1]:
            return float(self.dist[i, j])
        return math.inf


def _arcs(x: float, y: float, th: float, steers: np.ndarray, gears: np.ndarray, length: float,
          n_sub: int, wheelbase: float) -> np.ndarray:
    """Poses (n_prim, n_sub, 3) along arcs of `length` for each (steer, gear) pair."""
    u = np.linspace(length / n_sub, length, n_sub)[None, :] * gears[:, None]   # signed arc length
    k = np.tan(steers)[:, None] / wheelbase
    th1 = th + k * u
    straight = np.abs(k) < 1e-9
    ks = np.where(straight, 1.0, k)
    xs = np.where(straight, x + u * math.cos(th), x + (np.sin(th1) - math.sin(th)) / ks)
    ys = np.where(straight, y + u * math.sin(th), y - (np.cos(th1) - math.cos(th)) / ks)
    return np.stack([xs, ys, th1], axis=-1)


def _rows(check: CollisionChecker) -> tuple:
    """The checker's arrays and sizes in the order `search_kernel` reads them."""
    s = check.shape
    return (check.rx[:, 0].copy(), check.ry[:, 0].copy(), check.ax[:, 0].copy(), check.ay[:, 0].copy(),
            check.hp_b[:, 0].copy(), check.pmin[:, 0].copy(), check.pmax[:, 0].copy(), check.n_hp, check.n_poly,
            check.k, float(check.margin), s.length_m / 2.0, s.half_width_m, s.center_offset_m)


def _primitives(st: SearchSettings, max_steer: float, wheelbase: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The motion primitives: each one's steer and gear (+1 / -1), and the poses of its collision
    checks along the arc from the origin (n_prim, n_sub, 3)."""
    n_sub = max(1, int(math.ceil(st.step_m / st.check_spacing_m)))
    steer_set = np.linspace(-max_steer, max_steer, st.steer_levels)
    prim_steer = np.concatenate([steer_set, steer_set])
    prim_gear = np.concatenate([np.ones_like(steer_set), -np.ones_like(steer_set)])
    return prim_steer, prim_gear, _arcs(0.0, 0.0, 0.0, prim_steer, prim_gear, st.step_m, n_sub, wheelbase)


def _checkers(start: Pose2D, scene: Scene, shape: VehicleShape,
              st: SearchSettings) -> tuple[np.ndarray, CollisionChecker, CollisionChecker]:
    """The start as a (1, 3) pose array, and the checkers of the search (with its extra margin) and of
    the final connection (none); raises SearchFailed if the start itself is not free."""
    start_arr = np.array([[start.x, start.y, start.heading]])
    search_check = CollisionChecker(scene, shape, st.extra_margin_m)
    final_check = CollisionChecker(scene, shape, 0.0)
    if not final_check.free(start_arr)[0]:
        raise SearchFailed("the start pose is within the safety distance of an obstacle or outside the free space")
    return start_arr, search_check, final_check


def hybrid_astar(start: Pose2D, goal: Pose2D, scene: Scene, shape: VehicleShape, wheelbase: float,
                 max_steer: float, bounds: tuple[float, float, float, float],
                 settings: SearchSettings = SearchSettings()) -> WarmPath:
    """A collision-free path from start to exactly goal; raises SearchFailed.

    bounds: (x_min, x_max, y_min, y_max) of the heuristic grid (m). The expansion loop is
    `search_kernel.search`.
    """
    from . import search_kernel  # numba: only when a search runs

    st = settings
    prim_steer, prim_gear, templ = _primitives(st, max_steer, wheelbase)  # templ: (n_prim, n_sub, 3)
    start_arr, search_check, final_check = _checkers(start, scene, shape, st)
    heur = _Heuristic(scene, goal, shape, st.xy_resolution_m, bounds)
    if not math.isfinite(heur(start.x, start.y)):
        raise SearchFailed("the goal is not reachable from the start in the free space")

    # length (reverse costs more) plus steering; the steering change and a gear change are added per use
    base_cost = np.array([st.step_m * (st.reverse_factor if pg < 0 else 1.0) + st.steer_cost_m * abs(ps) / max_steer
                          for pg, ps in zip(prim_gear.tolist(), prim_steer.tolist())])
    params = np.array([1.0 / st.xy_resolution_m, st.heading_bins / (2 * math.pi), st.heading_bins,
                       st.heuristic_weight, st.goal_xy_tol_m, st.goal_reach_m, st.goal_heading_tol_rad,
                       st.steer_change_cost_m, st.gear_change_cost_m, max_steer, wheelbase / math.tan(max_steer)])
    outcome, idx, expansions, final, xs, ys, ths, gears, steers, parents, arcs = search_kernel.search(
        start_arr[0], np.array([goal.x, goal.y, goal.heading]), templ, prim_gear.astype(np.int64), prim_steer,
        base_cost, heur.dist, np.array([heur.x0, heur.y0]), heur.res, _rows(search_check), _rows(final_check),
        params, st.max_expansions)
    if outcome == search_kernel.OVER_BUDGET:
        raise SearchFailed(f"no path within {st.max_expansions} expansions")
    if outcome == search_kernel.EXHAUSTED:
        raise SearchFailed("the search space was exhausted without reaching the goal")
    chain = []
    i = int(idx)
    while i > 0:
        chain.append(i)
        i = int(parents[i])
    chain.reverse()
    return _assemble(start_arr, [(arcs[i], int(gears[i]), float(steers[i])) for i in chain], final,
                     float(xs[idx]), float(ys[idx]), float(ths[idx]), goal, int(expansions))


def _assemble(start_arr: np.ndarray, legs: list[tuple[np.ndarray, int, float]], final: np.ndarray, x: float,
              y: float, th: float, goal: Pose2D, expansions: int) -> WarmPath:
    """The path from the start through each leg (the arc into a node, its gear and steer) and the final
    straight connection from the last node (x, y, th) to the goal."""
    poses = [start_arr]
    gear = [np.zeros(1)]
    steer = [np.zeros(1)]
    for arc, g, sv in legs:
        poses.append(arc)
        gear.append(np.full(len(arc), g, dtype=float))
        steer.append(np.full(len(arc), sv))
    along = (goal.x - x) * math.cos(th) + (goal.y - y) * math.sin(th)
    last_gear = legs[-1][1] if legs else 1
    fgear = (1.0 if along >= 0 else -1.0) if abs(along) > 1e-6 else float(last_gear)
    poses.append(final)
    gear.append(np.full(len(final), fgear))
    steer.append(np.zeros(len(final)))
    P = np.concatenate(poses)
    G = np.concatenate(gear)
    G[0] = G[1] if len(G) > 1 else 1.0
    return WarmPath(P, G, np.concatenate(steer), expansions)


def time_path(path: WarmPath, v_forward: float, v_reverse: float, accel: float, n_min: int, n_max: int,
              sample_s: float) -> WarmStart:
    """Trapezoidal speed profile per gear segment (stop at each gear change), sampled uniformly in time.

    The number of stored samples (intervals + 1) is ceil(duration / sample_s) + 1 clamped to [n_min, n_max].
    """
    s = path.arc_length
    gear = path.gear
    # segments of constant gear: index ranges into the dense path
    bounds = [0]
    for i in range(1, len(gear) - 1):
        if gear[i + 1] != gear[i]:
            bounds.append(i)
    bounds.append(len(gear) - 1)
    segs = []
    t_acc = 0.0
    for a, b in zip(bounds[:-1], bounds[1:]):
        length = s[b] - s[a]
        vmax = v_forward if gear[b] > 0 else v_reverse
        if length >= vmax * vmax / accel:
            T, vpk = length / vmax + vmax / accel, vmax
        else:
            vpk = math.sqrt(length * accel)
            T = 2.0 * vpk / accel if length > 0 else 0.0
        segs.append((t_acc, T, s[a], length, vpk, float(gear[b])))
        t_acc += T
    total = max(t_acc, 1e-3)
    n = int(min(max(math.ceil(total / sample_s) + 1, n_min), n_max)) - 1
    h = total / n
    t = h * np.arange(n + 1)
    arc = np.zeros(n + 1)
    vel = np.zeros(n + 1)
    for t0, T, s0, length, vpk, g in segs:
        m = (t >= t0) & (t <= t0 + T)
        tau = t[m] - t0
        ta = vpk / accel
        up, flat_end = tau <= ta, T - ta
        sp = np.where(up, accel * tau, np.where(tau >= flat_end, accel * np.maximum(T - tau, 0.0), vpk))
        dist = np.where(up, 0.5 * accel * tau ** 2,
                        np.where(tau >= flat_end, length - 0.5 * accel * np.maximum(T - tau, 0.0) ** 2,
                                 0.5 * accel * ta ** 2 + vpk * (tau - ta)))
        arc[m] = s0 + np.clip(dist, 0.0, length)
        vel[m] = g * sp
    arc[-1], vel[-1], vel[0] = s[-1], 0.0, 0.0
    heading = np.unwrap(path.poses[:, 2])
    xs = np.interp(arc, s, path.poses[:, 0])
    ys = np.interp(arc, s, path.poses[:, 1])
    hs = np.interp(arc, s, heading)
    idx = np.clip(np.searchsorted(s, arc[:-1], side="right"), 0, len(s) - 1)
    steer = path.steer[idx]
    acc = np.diff(vel) / h
    states = np.stack([xs, ys, hs, vel], axis=1)
    controls = np.stack([steer, np.clip(acc, -accel, accel)], axis=1)
    return WarmStart(states, controls, h, path)
