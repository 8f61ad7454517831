"""Benchmark of the maneuver library: full build time and online re-plan time.

    python benchmarks/bench_maneuvers.py [--config FILE] [--cases 20] [--seed 0]

Build: all 8 cases from scratch with cfg.maneuvers.build_processes processes (nothing written).
Re-plan: `--cases` deadlock-like situations drawn with `--seed`: a vehicle stopped at a random sample
of its stored maneuver into a random free-able spot, another vehicle standing on the other lane
6-12 m ahead of the spot, re-planned to the same or the alternative final pose under
cfg.maneuvers.replan_max_iter. Prints one summary line.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from fleetpark_cosim.config import load_config
from fleetpark_cosim.geometry import Pose2D, body_corners
from fleetpark_cosim.layout import LaneId, ParkPose, build_lot
from fleetpark_cosim.maneuvers import ManeuverCase, ManeuverLibrary, place_maneuver, replan
from fleetpark_cosim.paths import DEFAULT_CONFIG


def replan_cases(cfg, lot, lib, n: int, seed: int):
    """Yield (start, spot, pose, obstacles) for n seeded re-plan situations."""
    rng = np.random.default_rng(seed)
    targets = [s for s in lot.spots if s.spot_id not in lot.always_occupied]
    for _ in range(n):
        spot = targets[rng.integers(len(targets))]
        lane = LaneId.LEFT if rng.random() < 0.5 else LaneId.RIGHT
        pose = ParkPose.FORWARD if rng.random() < 0.5 else ParkPose.REVERSE
        m = lib.get(ManeuverCase(lane, spot.row_side(lane), pose))
        P = place_maneuver(m, lot, spot)
        k = int(rng.integers(1, m.n_samples // 2))
        goal = pose if rng.random() < 0.5 else (ParkPose.REVERSE if pose is ParkPose.FORWARD else ParkPose.FORWARD)
        aisle = lot.aisle(spot.section)
        other = LaneId.RIGHT if lane is LaneId.LEFT else LaneId.LEFT
        x, y, h = aisle.to_world(lot.spot_local_x(spot) + rng.uniform(6.0, 12.0), aisle.lane_offset(other), 0.0)
        yield Pose2D(*P[k]), spot, goal, [body_corners(float(x), float(y), float(h), cfg.vehicle.shape)]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default=str(DEFAULT_CONFIG))
    ap.add_argument("--cases", type=int, default=20)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--skip-build", action="store_true")
    args = ap.parse_args()
    cfg = load_config(args.config)
    build_s = float("nan")
    samples = "-"
    if not args.skip_build:
        t0 = time.perf_counter()
        built = ManeuverLibrary.build(cfg)
        build_s = time.perf_counter() - t0
        n = [m.n_samples for m in built]
        samples = f"{min(n)}-{max(n)}"
        if built.failed_cases():
            print("build checks failed:", [c.name for c in built.failed_cases()])
    lot = build_lot(cfg.lot)
    lib = ManeuverLibrary.load(cfg)
    limit = cfg.maneuvers.replan_max_iter
    times, oks = [], []
    for start, spot, goal, obstacles in replan_cases(cfg, lot, lib, args.cases, args.seed):
        t0 = time.perf_counter()
        res = replan(cfg, lot, start, spot, goal, obstacles, limit)
        times.append(time.perf_counter() - t0)
        oks.append(res.ok)
    t = np.array(times)
    print(f"bench_maneuvers: build {build_s:.1f} s ({cfg.maneuvers.build_processes} processes, samples {samples}); "
          f"replan median {np.median(t):.2f} s, p90 {np.percentile(t, 90):.2f} s, max {t.max():.2f} s, "
          f"first {t[0]:.2f} s, ok {sum(oks)}/{len(oks)} (max_iter {limit}, seed {args.seed})")


if __name__ == "__main__":
    main()
