"""The warm-start search in Python and numpy: the specification `search_kernel.search` is tested against.

The primitives of CHECK_BATCH nodes are checked in one numpy call; tests/test_maneuvers_warmstart.py
asserts that batching leaves the search unchanged and that the compiled search gives the same
outcomes, paths and expansion counts.
"""

from __future__ import annotations

import heapq
import math
from itertools import compress

import numpy as np

from fleetpark_cosim.geometry import Pose2D, VehicleShape
from fleetpark_cosim.maneuvers.scene import Scene
from fleetpark_cosim.maneuvers.warmstart import (SearchFailed, SearchSettings, WarmPath, _checkers, _free_grid,
                                                 _cell, _grid_steps, _primitives)
from fleetpark_cosim.maneuvers.warmstart import _assemble as _assemble_legs  # the path from its legs

CHECK_BATCH = 16  # nodes whose primitives one collision check call covers (see hybrid_astar)


def _wrap(a: float) -> float:
    """Scalar angle wrapped to [-pi, pi) (math, not numpy: called per node)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


class _Heuristic:
    """Dijkstra distance (m) to the goal for the rear axle over a grid of the free space."""

    def __init__(self, scene: Scene, goal: Pose2D, shape: VehicleShape, res: float, bounds: tuple) -> None:
        self.res, self.x0, self.y0 = res, bounds[0], bounds[2]
        free, gi, gj = _free_grid(scene, goal, shape, res, bounds)
        nx, ny = free.shape
        # nested lists, not arrays: the loop reads one cell at a time, where numpy's indexing is slow
        is_free = free.tolist()
        dist = [[math.inf] * ny for _ in range(nx)]
        dist[gi][gj] = 0.0
        heap = [(0.0, gi, gj)]
        steps = _grid_steps(res)
        while heap:
            d, i, j = heapq.heappop(heap)
            if d > dist[i][j]:
                continue
            for di, dj, c in steps:
                a, b = i + di, j + dj
                if 0 <= a < nx and 0 <= b < ny and is_free[a][b] and d + c < dist[a][b]:
                    dist[a][b] = d + c
                    heapq.heappush(heap, (d + c, a, b))
        self.rows = dist                 # rows[i][j]: distance (m) of grid cell (i, j)

    def __call__(self, x: float, y: float) -> float:
        i, j = _cell(x, y, self.x0, self.y0, self.res)
        if 0 <= i < len(self.rows) and 0 <= j < len(self.rows[0]):
            return self.rows[i][j]
        return math.inf


def hybrid_astar(start: Pose2D, goal: Pose2D, scene: Scene, shape: VehicleShape, wheelbase: float,
                 max_steer: float, bounds: tuple[float, float, float, float],
                 settings: SearchSettings = SearchSettings()) -> WarmPath:
    """A collision-free path from start to exactly goal; raises SearchFailed.

    bounds: (x_min, x_max, y_min, y_max) of the heuristic grid (m).
    """
    st = settings
    prim_steer, prim_gear, templ = _primitives(st, max_steer, wheelbase)
    prim_indices = range(len(templ))
    start_arr, search_check, final_check = _checkers(start, scene, shape, st)
    heur = _Heuristic(scene, goal, shape, st.xy_resolution_m, bounds)
    h0 = heur(start.x, start.y)
    if not math.isfinite(h0):
        raise SearchFailed("the goal is not reachable from the start in the free space")

    r_min = wheelbase / math.tan(max_steer)
    gc, gs = math.cos(goal.heading), math.sin(goal.heading)
    inv_xy, inv_th, bins = 1.0 / st.xy_resolution_m, st.heading_bins / (2 * math.pi), st.heading_bins
    # The loop below runs some 30,000 times per failed search: the lattice key, the heuristic and the
    # primitive costs are written out inline on Python floats (the same arithmetic, in the same order,
    # as the readable forms in `_wrap`, `_Heuristic.__call__` and the cost comments).
    pi, tau = math.pi, 2.0 * math.pi
    h_rows, h_x0, h_y0, h_res = heur.rows, heur.x0, heur.y0, heur.res
    h_ni, h_nj = len(h_rows), len(h_rows[0])
    goal_h = goal.heading
    gear_of = [int(g) for g in prim_gear]
    steer_of = [float(s) for s in prim_steer]
    # length (reverse costs more) plus steering; the steering change and a gear change are added per use
    base_cost = [st.step_m * (st.reverse_factor if pg < 0 else 1.0) + st.steer_cost_m * abs(ps) / max_steer
                 for pg, ps in zip(gear_of, steer_of)]

    def key(x: float, y: float, th: float) -> tuple[int, int, int]:
        b = math.floor(_wrap(th) * inv_th + 0.5) % bins
        return math.floor(x * inv_xy + 0.5), math.floor(y * inv_xy + 0.5), b

    # node: (x, y, th, gear, steer, parent, poses of the arc into it, lattice key)
    k0 = key(start.x, start.y, start.heading)
    nodes: list[tuple[float, float, float, int, float, int, np.ndarray, tuple[int, int, int]]] = [
        (start.x, start.y, start.heading, 0, 0.0, -1, start_arr, k0)]
    best_g = {k0: 0.0}
    g_of = [0.0]
    heap = [(st.heuristic_weight * h0, 0)]
    expansions = 0

    # The primitives of a node are checked for collisions when it is expanded. A check's cost is
    # mostly numpy's per-call overhead, so the node about to be expanded is checked together with
    # up to CHECK_BATCH - 1 other live nodes near the top of the heap, which are likely to be
    # expanded soon (a failing search expands nearly every node it pushes). A node's answer does
    # not depend on the others in its batch, so the search is the same as checking one at a time.
    checked: dict[int, tuple[np.ndarray, list[int], list]] = {}

    def check_batch(first: int) -> None:
        batch = [first]
        for _, i in heap[:CHECK_BATCH * 2]:
            if len(batch) == CHECK_BATCH:
                break
            # live: not checked yet, and still the best way known to its lattice cell
            if i != first and i not in checked and best_g.get(nodes[i][7], math.inf) >= g_of[i] - 1e-9:
                batch.append(i)
        n = len(batch)
        xs = np.array([nodes[i][0] for i in batch])[:, None, None]
        ys = np.array([nodes[i][1] for i in batch])[:, None, None]
        ths = [nodes[i][2] for i in batch]
        cs = np.array([math.cos(t) for t in ths])[:, None, None]
        ss = np.array([math.sin(t) for t in ths])[:, None, None]
        arcs = np.empty((n,) + templ.shape)
        arcs[..., 0] = xs + cs * templ[..., 0] - ss * templ[..., 1]
        arcs[..., 1] = ys + ss * templ[..., 0] + cs * templ[..., 1]
        arcs[..., 2] = np.array(ths)[:, None, None] + templ[..., 2]
        ok = search_check.free(arcs.reshape(-1, 3)).reshape(arcs.shape[:3]).all(2)
        ends = arcs[:, :, -1].tolist()
        for j, (i, row) in enumerate(zip(batch, ok.tolist())):
            checked[i] = (arcs[j], list(compress(prim_indices, row)), ends[j])

    # what the loop reads per primitive, bound to locals (faster to read than attributes or globals)
    inf, floor, isfinite, get_best = math.inf, math.floor, math.isfinite, best_g.get
    steer_change_cost, gear_change_cost = st.steer_change_cost_m, st.gear_change_cost_m
    while heap:
        _, idx = heapq.heappop(heap)
        x, y, th, gear, steer, _, _, k = nodes[idx]
        g = g_of[idx]
        if get_best(k, inf) < g - 1e-9:
            continue
        expansions += 1
        if expansions > st.max_expansions:
            raise SearchFailed(f"no path within {st.max_expansions} expansions")
        # a straight connection to the goal: heading nearly the goal's, on the goal's axis line
        dx, dy = goal.x - x, goal.y - y
        lateral = abs(-dx * gs + dy * gc)
        if lateral <= st.goal_xy_tol_m and abs(dx * gc + dy * gs) <= st.goal_reach_m and \
                abs(_wrap(th - goal.heading)) <= st.goal_heading_tol_rad:
            final = _final_connection(x, y, th, goal)
            if final_check.free(final).all():
                return _assemble(nodes, idx, final, x, y, th, goal, expansions)
        if idx not in checked:
            check_batch(idx)
        arcs, free_prims, ends = checked.pop(idx)
        for p in free_prims:
            nx_, ny_, nth = ends[p]
            pg = gear_of[p]
            cost = base_cost[p] + steer_change_cost * abs(steer_of[p] - steer) / max_steer
            if gear != 0 and pg != gear:
                cost += gear_change_cost
            ng = g + cost
            k = (floor(nx_ * inv_xy + 0.5), floor(ny_ * inv_xy + 0.5),
                 floor(((nth + pi) % tau - pi) * inv_th + 0.5) % bins)
            if ng >= get_best(k, inf) - 1e-9:
                continue
            # both terms are lower bounds of the remaining path length: the point-robot distance, and
            # the arc length needed to turn the remaining heading at the minimum radius
            i, j = round((nx_ - h_x0) / h_res), round((ny_ - h_y0) / h_res)
            if not (0 <= i < h_ni and 0 <= j < h_nj):
                continue
            hh = max(h_rows[i][j], r_min * abs((nth - goal_h + pi) % tau - pi))
            if not isfinite(hh):
                continue
            best_g[k] = ng
            nodes.append((nx_, ny_, nth, pg, steer_of[p], idx, arcs[p], k))
            g_of.append(ng)
            heapq.heappush(heap, (ng + st.heuristic_weight * hh, len(nodes) - 1))
    raise SearchFailed("the search space was exhausted without reaching the goal")


def _final_connection(x: float, y: float, th: float, goal: Pose2D) -> np.ndarray:
    """Poses interpolated from a node to the exact goal (the heading unwrapped towards the node's)."""
    gth = th + _wrap(goal.heading - th)
    n = max(2, int(math.ceil(math.hypot(goal.x - x, goal.y - y) / 0.1)) + 1)
    s = np.linspace(0.0, 1.0, n)[1:]
    return np.stack([x + s * (goal.x - x), y + s * (goal.y - y), th + s * (gth - th)], axis=1)


def _assemble(nodes: list, idx: int, final: np.ndarray, x: float, y: float, th: float, goal: Pose2D,
              expansions: int) -> WarmPath:
    """The path to node idx: its chain of nodes from the start, then the final connection."""
    chain = []
    i = idx
    while i >= 0:
        chain.append(nodes[i])
        i = nodes[i][5]
    chain.reverse()
    return _assemble_legs(chain[0][6], [(n[6], n[3], n[4]) for n in chain[1:]], final, x, y, th, goal, expansions)
