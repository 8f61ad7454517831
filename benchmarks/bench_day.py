"""Benchmark of a day in the lot: the four-hour day's realtime factor, and the library build time.

    python benchmarks/bench_day.py [--config configs/day.toml] [--repeats 3] [--seed 0]

Day: `--repeats` runs of the config's day (seed `--seed`), each with its run folder written (to a
temporary folder) and without; the realtime factor is simulated time / wall time (median). Build: the
parking library and the exit library of the config's lot from scratch, with cfg.maneuvers.build_processes
processes (nothing written). Prints one line per measurement.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from fleetpark_cosim.config import load_config
from fleetpark_cosim.run import run_scenario
from fleetpark_cosim.maneuvers import ManeuverLibrary
from fleetpark_cosim.maneuvers.exits import build_exits
from fleetpark_cosim.paths import CONFIG_DIR


def time_day(cfg, repeats: int, folder: bool) -> tuple[float, float, dict]:
    """(median wall s, simulated s, last results) of `repeats` runs; the first run warms the caches."""
    walls = []
    results: dict = {}
    run_scenario(cfg, None)  # context, network and SUMO loaded once, as in a sweep worker
    for _ in range(repeats):
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            summary = run_scenario(cfg, Path(tmp) / "run" if folder else None)
            walls.append(time.perf_counter() - t0)
        results = summary["results"]
    return statistics.median(walls), results["sim_time_s"], results


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", type=Path, default=CONFIG_DIR / "day.toml")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    cfg = load_config(args.config).with_overrides(run={"seed": args.seed})
    for folder in (False, True):
        wall, sim, r = time_day(cfg, args.repeats, folder)
        print(f"day ({'with' if folder else 'without'} run folder): {sim:.0f} s simulated in {wall:.2f} s wall "
              f"(median of {args.repeats}): realtime factor {sim / wall:.0f}x; {r['n_vehicles']} arrivals, "
              f"{r['n_left']} left, status {r['status']}", flush=True)
    t0 = time.perf_counter()
    parking = ManeuverLibrary.build(cfg)
    t1 = time.perf_counter()
    exits = build_exits(cfg)
    t2 = time.perf_counter()
    failed = parking.failed_cases() + exits.failed_cases()
    print(f"library build ({cfg.maneuvers.build_processes} processes): parking {t1 - t0:.1f} s, exits {t2 - t1:.1f} s, "
          f"together {t2 - t0:.1f} s; {'all checks passed' if not failed else f'FAILED: {failed}'}")


if __name__ == "__main__":
    main()
