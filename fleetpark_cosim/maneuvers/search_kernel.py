"""The warm-start search's inner loops, compiled by numba: the Hybrid A* expansion and the heuristic's Dijkstra.

`warmstart.hybrid_astar` prepares the search (primitives, collision rows, heuristic grid) and reads
the result; these functions do the per-node work, some 30,000 expansions in a search that fails.
They are written on scalars with the same operations in the same order as numpy evaluates the
search's array expressions, without fused multiply-adds (numba's default), and call the C
library's cos, sin and hypot as numpy and `math` do: so a search gives the path, the expansion
count and the outcome of the same search in Python to the last bit (tests/warm_search_reference.py
is that search, tests/test_maneuvers_warmstart.py compares the two).

The first call compiles them (13 s on a 2-core machine) and keeps the machine code on disk next to
this file, or in numba's user cache when that is not writable, so later processes load it; where
numba finds no writable place at all, each process compiles them once.
"""

from __future__ import annotations

import heapq
import math

import numpy as np

from ..jit import compiled

FOUND, OVER_BUDGET, EXHAUSTED = 0, 1, 2   # search outcomes


@compiled
def dijkstra(free: np.ndarray, gi: int, gj: int, steps_i: np.ndarray, steps_j: np.ndarray,
             steps_cost: np.ndarray) -> np.ndarray:
    """Distances (nx, ny) from cell (gi, gj) over the free cells, moving by the given steps.

    A cell's distance is the least over its neighbours of theirs plus the step, whatever order
    equal keys leave the heap in, so this is the Dijkstra of any implementation.
    """
    nx, ny = free.shape
    dist = np.full((nx, ny), np.inf)
    dist[gi, gj] = 0.0
    heap = [(0.0, gi, gj)]
    while heap:
        d, i, j = heapq.heappop(heap)
        if d > dist[i, j]:
            continue
        for s in range(len(steps_cost)):
            a, b = i + steps_i[s], j + steps_j[s]
            if 0 <= a < nx and 0 <= b < ny and free[a, b]:
                nd = d + steps_cost[s]
                if nd < dist[a, b]:
                    dist[a, b] = nd
                    heapq.heappush(heap, (nd, a, b))
    return dist


@compiled
def _free(x: float, y: float, th: float, rows: tuple) -> bool:
    """The body at rear-axle pose (x, y, th) keeps every margin: `CollisionChecker.free` for one pose."""
    rx, ry, ax, ay, hp_b, pmin, pmax, n_hp, n_poly, k, margin, half_l, hw, off = rows
    q = len(ax)
    if q == 0:
        return True
    c, sn = math.cos(th), math.sin(th)
    cx, cy = x + off * c, y + off * sn
    for a in range(n_hp):
        along = abs(rx[a] * c + ry[a] * sn) * half_l
        across = abs(rx[q + a] * c + ry[q + a] * sn) * hw
        centre = ax[a] * cx + ay[a] * cy
        if not centre + along + across <= hp_b[a]:
            return False
    if n_poly == 0:
        return True
    bu = cx * c + cy * sn
    bn = cy * c - cx * sn
    base = 2 * q
    for m in range(n_poly):
        gap = -np.inf
        vmax_u, vmin_u, vmax_n, vmin_n = -np.inf, np.inf, -np.inf, np.inf
        for kk in range(k):
            a = n_hp + kk * n_poly + m              # the polygon's kk-th edge normal
            along = abs(rx[a] * c + ry[a] * sn) * half_l
            across = abs(rx[q + a] * c + ry[q + a] * sn) * hw
            bc = ax[a] * cx + ay[a] * cy
            ext = along + across
            g = max(bc - ext - pmax[a - n_hp], pmin[a - n_hp] - bc - ext)
            gap = max(gap, g)
            r = base + kk * 2 * n_poly + m           # its kk-th vertex on the body's u, then on its n
            vu = rx[r] * c + ry[r] * sn
            vn = rx[r + n_poly] * c + ry[r + n_poly] * sn
            vmax_u, vmin_u = max(vmax_u, vu), min(vmin_u, vu)
            vmax_n, vmin_n = max(vmax_n, vn), min(vmin_n, vn)
        gu = max(bu - half_l - vmax_u, vmin_u - bu - half_l)
        gn = max(bn - hw - vmax_n, vmin_n - bn - hw)
        if not max(gap, max(gu, gn)) >= margin:
            return False
    return True


@compiled
def search(start: np.ndarray, goal: np.ndarray, templ: np.ndarray, gear_of: np.ndarray, steer_of: np.ndarray,
           base_cost: np.ndarray, dist: np.ndarray, h_origin: np.ndarray, h_res: float,
           search_rows: tuple, final_rows: tuple, params: np.ndarray, max_expansions: int):
    """Expand the lattice from `start` (x, y, heading) until a straight connection reaches `goal`.

    params: inv_xy, inv_th, heading bins, heuristic weight, goal lateral / reach / heading
    tolerances, steering-change and gear-change costs, max steer, minimum turning radius.
    Returns (outcome, goal node, expansions, final connection (F, 3), node x, y, heading, gear,
    steer, parent, arcs into each node (n, n_sub, 3)).
    """
    inv_xy, inv_th = params[0], params[1]
    bins = int(params[2])
    weight, xy_tol, reach, th_tol = params[3], params[4], params[5], params[6]
    steer_change_cost, gear_change_cost, max_steer, r_min = params[7], params[8], params[9], params[10]
    pi, tau = math.pi, 2.0 * math.pi
    n_prim, n_sub = templ.shape[0], templ.shape[1]
    h_ni, h_nj = dist.shape
    h_x0, h_y0 = h_origin[0], h_origin[1]
    gx, gy, gth = goal[0], goal[1], goal[2]
    gc, gs = math.cos(gth), math.sin(gth)

    # best cost per lattice cell: a dense table over the cells a stored node can have (its heuristic
    # cell is on the heuristic grid), with room for the rounding between the two grids
    kx0 = math.floor(h_x0 * inv_xy + 0.5) - 3
    ky0 = math.floor(h_y0 * inv_xy + 0.5) - 3
    best = np.full((h_ni + 7, h_nj + 7, bins), np.inf)

    cap = 1024
    nx_ = np.empty(cap)
    ny_ = np.empty(cap)
    nth_ = np.empty(cap)
    ngear = np.empty(cap, dtype=np.int64)
    nsteer = np.empty(cap)
    nparent = np.empty(cap, dtype=np.int64)
    ng_ = np.empty(cap)
    nkey = np.empty((cap, 3), dtype=np.int64)
    narcs = np.empty((cap, n_sub, 3))

    x, y, th = start[0], start[1], start[2]
    k0 = (math.floor(x * inv_xy + 0.5), math.floor(y * inv_xy + 0.5),
          math.floor(((th + pi) % tau - pi) * inv_th + 0.5) % bins)
    nx_[0], ny_[0], nth_[0], ngear[0], nsteer[0], nparent[0], ng_[0] = x, y, th, 0, 0.0, -1, 0.0
    nkey[0, 0], nkey[0, 1], nkey[0, 2] = k0[0], k0[1], k0[2]
    best[k0[0] - kx0, k0[1] - ky0, k0[2]] = 0.0
    n = 1
    i0 = int(np.rint((x - h_x0) / h_res))
    j0 = int(np.rint((y - h_y0) / h_res))
    heap = [(weight * dist[i0, j0], 0)]
    arcs = np.empty((n_prim, n_sub, 3))
    ok = np.empty(n_prim, dtype=np.bool_)
    expansions = 0
    none = np.empty((0, 3))

    while heap:
        _, idx = heapq.heappop(heap)
        x, y, th, gear, steer = nx_[idx], ny_[idx], nth_[idx], ngear[idx], nsteer[idx]
        g = ng_[idx]
        if best[nkey[idx, 0] - kx0, nkey[idx, 1] - ky0, nkey[idx, 2]] < g - 1e-9:
            continue
        expansions += 1
        if expansions > max_expansions:
            return (OVER_BUDGET, -1, expansions, none, nx_[:n], ny_[:n], nth_[:n], ngear[:n], nsteer[:n],
                    nparent[:n], narcs[:n])
        # a straight connection to the goal: heading nearly the goal's, on the goal's axis line
        dx, dy = gx - x, gy - y
        lateral = abs(-dx * gs + dy * gc)
        if lateral <= xy_tol and abs(dx * gc + dy * gs) <= reach and \
                abs((th - gth + pi) % tau - pi) <= th_tol:
            to_gth = th + ((gth - th + pi) % tau - pi)
            m = max(2, int(math.ceil(math.hypot(gx - x, gy - y) / 0.1)) + 1)
            final = np.empty((m - 1, 3))
            step = 1.0 / (m - 1)
            clear = True
            for i in range(1, m):
                s = 1.0 if i == m - 1 else i * step + 0.0   # np.linspace(0, 1, m)[1:]
                final[i - 1, 0] = x + s * (gx - x)
                final[i - 1, 1] = y + s * (gy - y)
                final[i - 1, 2] = th + s * (to_gth - th)
                if clear and not _free(final[i - 1, 0], final[i - 1, 1], final[i - 1, 2], final_rows):
                    clear = False
            if clear:
                return (FOUND, idx, expansions, final, nx_[:n], ny_[:n], nth_[:n], ngear[:n], nsteer[:n],
                        nparent[:n], narcs[:n])
        c, sn = math.cos(th), math.sin(th)
        for p in range(n_prim):
            ok[p] = True
            for u in range(n_sub):
                t0, t1 = templ[p, u, 0], templ[p, u, 1]
                arcs[p, u, 0] = x + c * t0 - sn * t1
                arcs[p, u, 1] = y + sn * t0 + c * t1
                arcs[p, u, 2] = th + templ[p, u, 2]
            for u in range(n_sub):
                if not _free(arcs[p, u, 0], arcs[p, u, 1], arcs[p, u, 2], search_rows):
                    ok[p] = False
                    break
        for p in range(n_prim):
            if not ok[p]:
                continue
            ex, ey, eth = arcs[p, n_sub - 1, 0], arcs[p, n_sub - 1, 1], arcs[p, n_sub - 1, 2]
            pg = gear_of[p]
            cost = base_cost[p] + steer_change_cost * abs(steer_of[p] - steer) / max_steer
            if gear != 0 and pg != gear:
                cost += gear_change_cost
            ng = g + cost
            kx = math.floor(ex * inv_xy + 0.5)
            ky = math.floor(ey * inv_xy + 0.5)
            kb = math.floor(((eth + pi) % tau - pi) * inv_th + 0.5) % bins
            bx, by = kx - kx0, ky - ky0
            inside = 0 <= bx < best.shape[0] and 0 <= by < best.shape[1]
            if inside and ng >= best[bx, by, kb] - 1e-9:
                continue
            # both terms are lower bounds of the remaining path length: the point-robot distance, and
            # the arc length needed to turn the remaining heading at the minimum radius
            i = int(np.rint((ex - h_x0) / h_res))
            j = int(np.rint((ey - h_y0) / h_res))
            if not (0 <= i < h_ni and 0 <= j < h_nj):
                continue
            hh = max(dist[i, j], r_min * abs((eth - gth + pi) % tau - pi))
            if not math.isfinite(hh):
                continue
            if not inside:
                raise AssertionError("a lattice cell outside the table of best costs")
            best[bx, by, kb] = ng
            if n == cap:
                cap *= 2
                nx_, ny_, nth_ = _grown(nx_, cap), _grown(ny_, cap), _grown(nth_, cap)
                ngear, nsteer, nparent = _grown(ngear, cap), _grown(nsteer, cap), _grown(nparent, cap)
                ng_, nkey, narcs = _grown(ng_, cap), _grown(nkey, cap), _grown(narcs, cap)
            nx_[n], ny_[n], nth_[n], ngear[n], nsteer[n], nparent[n], ng_[n] = ex, ey, eth, pg, steer_of[p], idx, ng
            nkey[n, 0], nkey[n, 1], nkey[n, 2] = kx, ky, kb
            narcs[n] = arcs[p]
            heapq.heappush(heap, (ng + weight * hh, n))
            n += 1
    return (EXHAUSTED, -1, expansions, none, nx_[:n], ny_[:n], nth_[:n], ngear[:n], nsteer[:n], nparent[:n],
            narcs[:n])


@compiled
def _grown(a: np.ndarray, cap: int) -> np.ndarray:
    out = np.empty((cap,) + a.shape[1:], dtype=a.dtype)
    out[:len(a)] = a
    return out
