"""An exact overlap check of a run folder's bodies, independent of the controller and its grid.

Bodies are rebuilt from trajectories.parquet (body-centre poses) and spots.csv with their own
rectangle and separating-axis code, so a bug shared with fleetpark_cosim.geometry cannot hide.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

LENGTH_M, WIDTH_M = 4.7, 2.0   # SPEC "Vehicle": the body, centred on the trajectories' (x, y)
TOL_M = 1e-6                   # bodies that only touch (a parked car on its spot's edge) do not overlap


def rectangles(x: np.ndarray, y: np.ndarray, heading: np.ndarray) -> np.ndarray:
    """(n, 4, 2) corners of bodies centred at (x, y)."""
    c, s = np.cos(heading)[:, None], np.sin(heading)[:, None]
    lx = np.array([1, 1, -1, -1]) * LENGTH_M / 2
    ly = np.array([1, -1, -1, 1]) * WIDTH_M / 2
    return np.stack([x[:, None] + c * lx - s * ly, y[:, None] + s * lx + c * ly], axis=-1)


def _axes(polys: np.ndarray) -> np.ndarray:
    """(n, 2, 2) unit directions of a rectangle's two edges."""
    d = polys[:, 1:3] - polys[:, 0:2]
    return d / np.linalg.norm(d, axis=-1, keepdims=True)


def _separated_on_axes_of(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(P,) bool for pairs of rectangles a[p], b[p]: an edge direction of a[p] separates the two."""
    ax = _axes(a)                                      # (P, 2, 2)
    own = np.einsum("pkd,ped->pek", a, ax)             # (P, 2, 4)
    other = np.einsum("pkd,ped->pek", b, ax)           # (P, 2, 4)
    return ((own.max(-1) <= other.min(-1) + TOL_M) | (other.max(-1) <= own.min(-1) + TOL_M)).any(-1)


def overlapping(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(P,) bool: rectangles a[p] and b[p] overlap (no separating axis, by more than TOL_M)."""
    if len(a) == 0:
        return np.zeros(0, dtype=bool)
    return ~(_separated_on_axes_of(a, b) | _separated_on_axes_of(b, a))


def overlaps_in_run(out: Path) -> tuple[list[str], int]:
    """Every overlap of two bodies at any step (moving with moving, moving with a parked car), and how
    many close pairs were checked. Where vehicles leave (vehicles.csv has request_s), a parked car
    stands from its parking (or the start) until its request, after which it has moving rows."""
    traj = pd.read_parquet(out / "trajectories.parquet")
    spots = pd.read_csv(out / "spots.csv")
    vehicles = pd.read_csv(out / "vehicles.csv").set_index("vehicle_id")
    fixed = spots[spots["initially_occupied"].astype(bool)]
    static = rectangles(fixed["x_center"].to_numpy(float), fixed["y_center"].to_numpy(float),
                        np.full(len(fixed), np.pi / 2))
    # where vehicles leave, a parked car stands until it asks to leave (then it is a moving row)
    never = np.inf
    leaves = "request_s" in vehicles.columns
    static_until = np.full(len(fixed), never)
    if leaves:
        start = vehicles[vehicles["parked_at_start"].astype(bool)]
        request_by_spot = dict(zip(start["spot_id"].astype(int), start["request_s"].astype(float)))
        static_until = np.array([request_by_spot.get(int(i), never) for i in fixed["spot_id"]], dtype=float)
        static_until[np.isnan(static_until)] = never
    final = traj[traj["mode"] == "parked"].drop_duplicates("vehicle_id", keep="last").set_index("vehicle_id")
    final_rects = rectangles(final["x"].to_numpy(float), final["y"].to_numpy(float), final["heading"].to_numpy(float))
    parked_at = vehicles.loc[final.index, "parked_s"].to_numpy(float)
    parked_until = np.full(len(final), never)
    if leaves:
        parked_until = vehicles.loc[final.index, "request_s"].to_numpy(float).copy()
        parked_until[np.isnan(parked_until)] = never
    # the moving rows, grouped by time step: sorted once (stable, so rows keep their file order
    # within a step) and sliced, rather than one DataFrame per step
    rows = traj[traj["mode"] != "parked"]
    t_rows = rows["t_s"].to_numpy(float)
    order = np.argsort(t_rows, kind="stable")
    t_rows, ids_all = t_rows[order], rows["vehicle_id"].to_numpy()[order]
    rects_all = rectangles(rows["x"].to_numpy(float)[order], rows["y"].to_numpy(float)[order],
                           rows["heading"].to_numpy(float)[order])
    if len(t_rows) == 0:  # nothing moved (no vehicle reached the lot): no pair to check
        return [], 0
    cuts = np.flatnonzero(np.diff(t_rows)) + 1
    # the close pairs of every step (centres within 5.2 m, the bodies' diagonal), then one exact
    # test of all of them: (first rectangle, second rectangle, message), in step order
    firsts: list[np.ndarray] = []
    seconds: list[np.ndarray] = []
    messages: list[str] = []
    for lo, hi in zip(np.concatenate([[0], cuts]), np.concatenate([cuts, [len(t_rows)]])):
        t = float(t_rows[lo])
        ids, r = ids_all[lo:hi], rects_all[lo:hi]
        others = np.concatenate([static[t < static_until - 1e-9],
                                 final_rects[(parked_at < t - 1e-9) & (t < parked_until - 1e-9)]])
        centres, ocentres = r.mean(axis=1), others.mean(axis=1)
        near = np.linalg.norm(centres[:, None] - centres[None], axis=-1) < 5.2
        near &= np.triu(np.ones_like(near), 1).astype(bool)
        near_o = np.linalg.norm(centres[:, None] - ocentres[None], axis=-1) < 5.2
        i, j = np.nonzero(near)
        firsts.append(r[i])
        seconds.append(r[j])
        messages += [f"{ids[a]} and {ids[b]} overlap at t={t}" for a, b in zip(i, j)]
        i, k = np.nonzero(near_o)
        firsts.append(r[i])
        seconds.append(others[k])
        messages += [f"{ids[a]} overlaps a parked car at t={t}" for a in i]
    if not messages:
        return [], 0
    hit = overlapping(np.concatenate(firsts), np.concatenate(seconds))
    return [m for m, h in zip(messages, hit) if h], len(messages)
