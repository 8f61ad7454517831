"""Benchmark of an hour in the town's lot with vehicles that leave (configs/town_day.toml).

    python benchmarks/bench_town_day.py [--config configs/town_day.toml] [--repeats 3]

Each repetition is `fleetpark run` in a process of its own (libsumo runs one simulation per
process), with its run folder written to a temporary folder; the merged network and the run
without the fleet are built (and cached) by a first, untimed run. Prints one line per repetition
and a key=value line of medians: the run's wall time (summary.json wall_time_s: SUMO start to the
last file), the realtime factor, and the run's mean time to leave (request to outlet) and mean trip
out (outlet to destination, from SUMO).
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from fleetpark_cosim.paths import CONFIG_DIR


def one_run(config: Path, out: Path) -> dict:
    subprocess.run([sys.executable, "-m", "fleetpark_cosim.cli", "run", "--config", str(config), "--out", str(out)],
                   check=True, capture_output=True)
    return json.loads((out / "summary.json").read_text())["results"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", type=Path, default=CONFIG_DIR / "town_day.toml")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    walls = []
    with tempfile.TemporaryDirectory() as tmp:
        one_run(args.config, Path(tmp) / "warm")  # builds the merged network and the run without the fleet
        for i in range(args.repeats):
            r = one_run(args.config, Path(tmp) / f"rep{i}")
            walls.append(r["wall_time_s"])
            sc = r["scenario"]
            print(f"rep {i}: wall {r['wall_time_s']:.2f} s for {r['sim_time_s']:.0f} s simulated, "
                  f"{r['n_parked']} parked, {r['n_left']}/{r['n_departure_requests']} left, "
                  f"{sc['n_reached_destination']} at destination, time to leave {r['mean_time_to_leave_s']:.2f} s, "
                  f"trip out {sc['mean_trip_out_s']:.2f} s", flush=True)
    wall = statistics.median(walls)
    print(f"config={args.config.name} repeats={args.repeats} wall_s={wall:.2f} sim_s={r['sim_time_s']:.0f} "
          f"realtime_factor={r['sim_time_s'] / wall:.0f} mean_time_to_leave_s={r['mean_time_to_leave_s']:.2f} "
          f"p95_time_to_leave_s={r['p95_time_to_leave_s']:.2f} mean_trip_out_s={sc['mean_trip_out_s']:.2f} "
          f"mean_trip_out_time_loss_s={sc['mean_trip_out_time_loss_s']:.2f}")


if __name__ == "__main__":
    main()
