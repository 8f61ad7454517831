"""Benchmark of the committed lots: maneuver library build, SUMO network build, and a run's speed.

    python benchmarks/bench_layouts.py [--repeats 3] [configs/serpentine.toml ...]

Per config (default: every committed layout): the time `maneuvers.library = "auto"` takes to
build the library from scratch (into a temporary cache, with maneuvers.build_processes
processes), the time to build the SUMO network (into a temporary folder), and the config's own
run without a run folder: simulated time over wall time (the realtime factor), the median of
--repeats. One line per config.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from fleetpark_cosim.config import load_config
from fleetpark_cosim.run import run_scenario
from fleetpark_cosim.layout import build_lot
from fleetpark_cosim.maneuvers import ManeuverLibrary
from fleetpark_cosim.paths import DEFAULT_CONFIG
from fleetpark_cosim.sumo.network import build_network

LAYOUTS = ("paper.toml", "serpentine.toml", "single_aisle.toml", "paper_30.toml")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("configs", nargs="*", default=[str(DEFAULT_CONFIG.parent / n) for n in LAYOUTS])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    for path in args.configs:
        cfg = load_config(path)
        with tempfile.TemporaryDirectory() as tmp:
            auto = cfg.with_overrides(maneuvers={"library": "auto", "cache_dir": str(Path(tmp) / "lib")})
            t0 = time.perf_counter()
            ManeuverLibrary.load(auto)
            build_s = time.perf_counter() - t0
            t0 = time.perf_counter()
            build_network(cfg, build_lot(cfg.lot), Path(tmp) / "net")
            net_s = time.perf_counter() - t0
        run_scenario(cfg)  # warm: the lot's shared context and SUMO's start
        walls, sim = [], 0.0
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            summary = run_scenario(cfg)
            walls.append(time.perf_counter() - t0)
            sim = summary["results"]["sim_time_s"]
        wall = statistics.median(walls)
        r = summary["results"]
        print(f"{Path(path).name}: library_build_s={build_s:.1f} network_build_s={net_s:.2f} "
              f"vehicles={r['n_vehicles']} parked={r['n_parked']} sim_time_s={sim:.1f} run_wall_s={wall:.3f} "
              f"realtime_factor={sim / wall:.0f}", flush=True)


if __name__ == "__main__":
    main()
