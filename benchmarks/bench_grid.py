"""Build cost and per-step cost of the occupancy grid's footprint tables (docs/grid.md).

Measures, on the paper lot (configs/paper.toml unless --config is given):
  - build time and memory of the lane tables (both lanes, s from --s-min to the lane end)
    for each ds in --ds;
  - build time and memory of one maneuver's tables (--samples rear-axle poses);
  - the per-step operations in ns: AND of two bitsets, PathFootprints.index, reach,
    queue_reach (D of eq. 5), and one whole step of the four yield tests for --vehicles
    vehicles, done pairwise and with union_except / union_prefix.

Run: python benchmarks/bench_grid.py [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
import timeit
from pathlib import Path

import numpy as np

from fleetpark_cosim.config import load_config
from fleetpark_cosim.grid import (Grid, ManeuverFootprints, PathFootprints, lane_footprints,
                                  preview_distance_m, union_except, union_prefix)
from fleetpark_cosim.layout import LaneId, build_lot
from fleetpark_cosim.paths import DEFAULT_CONFIG


def _ns(stmt, number: int, repeat: int = 5, env: dict | None = None) -> float:
    """Best-of-repeat time per execution of a statement (a string run in `env`, or a
    no-argument callable), in ns."""
    return min(timeit.repeat(stmt, number=number, repeat=repeat, globals=env)) / number * 1e9


def _maneuver_poses(spot, shape, n: int) -> np.ndarray:
    """A parking-like sweep (n samples): from the lane 6 m past the spot into it, turning 90 deg."""
    t = np.linspace(0.0, 1.0, n)
    x = spot.x_center + 6.0 * (1.0 - t) ** 2
    y = (spot.y_center - 4.5) * (1.0 - t) + (spot.y_center + shape.center_offset_m) * t
    h = -math.pi / 2 * t
    return np.stack([x, y, h], axis=1)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", type=Path, default=DEFAULT_CONFIG)
    ap.add_argument("--ds", type=float, nargs="+", default=[0.05, 0.1])
    ap.add_argument("--s-min", type=float, default=-15.0)
    ap.add_argument("--samples", type=int, default=66)
    ap.add_argument("--vehicles", type=int, default=48)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", type=Path, default=None, help="also write the numbers here")
    args = ap.parse_args(argv)

    cfg = load_config(args.config)
    lot = build_lot(cfg.lot)
    shape = cfg.vehicle.shape
    rng = np.random.default_rng(args.seed)
    out: dict = {"seed": args.seed, "config": str(args.config)}

    t0 = time.perf_counter()
    grid = Grid.for_lot(lot, cfg.grid.cell_m)
    out["grid"] = {"nx": grid.nx, "ny": grid.ny, "cells": grid.n_cells,
                   "build_ms": (time.perf_counter() - t0) * 1e3}
    print(f"grid {grid.nx} x {grid.ny} = {grid.n_cells} cells of {grid.cell_m} m")

    tables: dict[LaneId, PathFootprints] = {}
    out["lanes"] = []
    for ds in args.ds:
        t0 = time.perf_counter()
        tables = lane_footprints(grid, lot, shape, args.s_min, ds)
        build = time.perf_counter() - t0
        entries = sum(len(t) for t in tables.values())
        mem = sum(t.memory_bytes() for t in tables.values())
        levels = max(len(t._levels) for t in tables.values())
        out["lanes"].append({"ds_m": ds, "entries": entries, "levels": levels,
                             "build_s": build, "memory_mb": mem / 1e6})
        print(f"lane tables ds={ds} m: {entries} entries (2 lanes), {levels} levels, "
              f"build {build * 1e3:.0f} ms, {mem / 1e6:.1f} MB")

    spot = lot.spots[int(rng.integers(0, len(lot.spots) // 4))]  # a near-section row
    poses = _maneuver_poses(spot, shape, args.samples)
    reps = 20
    t0 = time.perf_counter()
    for _ in range(reps):
        man = ManeuverFootprints(grid, poses, shape)
    build_ms = (time.perf_counter() - t0) / reps * 1e3
    man_mem = sum(b.__sizeof__() for b in man.body + man.remaining)
    out["maneuver"] = {"samples": args.samples, "build_ms": build_ms, "memory_kb": man_mem / 1e3}
    print(f"maneuver tables ({args.samples} samples): build {build_ms:.2f} ms, {man_mem / 1e3:.0f} kB")

    # Per-step operations on the last ds's tables. Bitsets from the far section are the
    # longest ints (highest cell indices), so they are the slow case of AND.
    t_in = tables[LaneId.LEFT]
    horizon = preview_distance_m(cfg.grid.preview_steps, cfg.timing.v_ref_mps, cfg.timing.dt_s)
    s_far = t_in.path.length - 20.0
    i_far = t_in.index(s_far)
    span = t_in.index(s_far + horizon) - i_far
    a, b = t_in.reach(i_far, i_far + span), man.remaining[0]
    env = {"a": a, "b": b, "t": t_in, "s": s_far, "i": i_far, "j": i_far + span, "h": horizon}
    ops = {
        "and_two_bitsets": _ns("a & b", 500_000, env=env),
        "and_test_is_zero": _ns("not (a & b)", 500_000, env=env),
        "index": _ns("t.index(s)", 500_000, env=env),
        "body_lookup": _ns("t.body(i)", 500_000, env=env),
        "reach_lookup": _ns("t.reach(i, j)", 500_000, env=env),
        "queue_reach_D": _ns("t.queue_reach(s, h, 1e9)", 200_000, env=env),
        "python_call_overhead": _ns("t.__len__()", 500_000, env=env),
    }
    out["per_step_ns"] = ops
    out["reach_span_entries"] = span
    for k, v in ops.items():
        print(f"{k:>18}: {v:7.0f} ns")

    # One step of the four yield tests for N vehicles: every vehicle has a body B, a forward
    # set D (queuing: from the lane table; maneuvering: a maneuver's remaining set).
    n = args.vehicles
    lanes = list(tables.values())
    ss = rng.uniform(args.s_min, min(t.path.length for t in lanes) - horizon, n)
    which = rng.integers(0, 2, n)
    bodies = [lanes[w].body(lanes[w].index(s)) for w, s in zip(which, ss)]
    fwd = [lanes[w].queue_reach(s, horizon, 1e9) for w, s in zip(which, ss)]
    man_sets = [man.remaining[int(k)] if k < len(man.remaining) else 0
                for k in rng.integers(0, 2 * len(man.remaining), n)]

    def pairwise() -> int:
        blocked = 0
        for i in range(n):
            d = fwd[i]
            for j in range(n):
                if j != i and (d & bodies[j] or (j < i and d & man_sets[j])):
                    blocked += 1
                    break
        return blocked

    def unions() -> int:
        others = union_except(bodies)
        earlier = union_prefix(man_sets)
        blocked = 0
        for i in range(n):
            if fwd[i] & others[i] or (i and fwd[i] & earlier[i - 1]):
                blocked += 1
        return blocked

    assert pairwise() == unions()
    step = {"pairwise_us": _ns(pairwise, 20) / 1e3, "unions_us": _ns(unions, 200) / 1e3,
            "vehicles": n}
    out["step_all_rules"] = step
    print(f"all yield tests, {n} vehicles: pairwise {step['pairwise_us']:.0f} us, "
          f"with union_except/union_prefix {step['unions_us']:.1f} us")

    if args.json:
        args.json.write_text(json.dumps(out, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
