"""What a `fleetpark run` process costs, and where: the whole process against the loop inside it.

Each process below is started `--repeats` times, the kinds in turn (so a drift of the machine's
speed reaches all alike), and timed from outside, start to exit:

- `python -c pass`: the interpreter;
- `import numpy`, `import libsumo` (which imports numpy, traci and sumolib, and loads SUMO);
- the modules `fleetpark run` imports (libsumo and pyarrow included);
- `fleetpark run --out DIR`: the README's main job, run folder and all (with the paper run's
  flags, which the committed config already has).

One more process times the loop as `fleetpark bench` does (the paper run, SUMO started once,
then loaded, no run folder) and the same run writing its folder, as medians of `--repeats` runs.
The summary gives the whole run in loops, and the floor that no code of this project can go
under: the interpreter, `import libsumo` and the loop itself.

Run:  python benchmarks/bench_startup.py [--repeats 9] [--config configs/paper.toml]
Takes about half a minute. Prints one line per measurement and a key=value summary line.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from fleetpark_cosim.bench import PAPER_RUN
from fleetpark_cosim.paths import DEFAULT_CONFIG

IMPORTS_OF_A_RUN = ("import fleetpark_cosim.cli, fleetpark_cosim.run, fleetpark_cosim.cosim, "
                    "fleetpark_cosim.outputs, libsumo, pyarrow.parquet")

# `fleetpark run`'s flags for bench.PAPER_RUN: the process runs the run whose loop is timed
_POLICY, _ARRIVALS = PAPER_RUN["policy"], PAPER_RUN["arrivals"]
PAPER_RUN_FLAGS = ("--policy", _POLICY["name"], "--dp", str(_POLICY["dp"]), "--lanes", str(_POLICY["lanes"]),
                   "--headway", str(_ARRIVALS["mean_headway_s"]), "--vehicles", str(_ARRIVALS["vehicles"]))

# One process: the loop timed as `fleetpark bench` times it, then the same run with its run folder.
LOOP = """
import shutil, statistics, sys, time
from fleetpark_cosim.bench import PAPER_RUN
from fleetpark_cosim.config import load_config
from fleetpark_cosim.run import run_scenario

config, repeats, folder = sys.argv[1], int(sys.argv[2]), sys.argv[3]
cfg = load_config(config).with_overrides(**PAPER_RUN)
bare, written = [], []
run_scenario(cfg)
run_scenario(cfg, folder)
for _ in range(repeats):
    t0 = time.perf_counter()
    run_scenario(cfg)
    bare.append(time.perf_counter() - t0)
    shutil.rmtree(folder)
    t0 = time.perf_counter()
    run_scenario(cfg, folder)
    written.append(time.perf_counter() - t0)
print(statistics.median(bare), statistics.median(written))
"""


def _wall(cmd: list[str]) -> float:
    t0 = time.perf_counter()
    done = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    if done.returncode != 0:
        lines = done.stderr.strip().splitlines()
        raise SystemExit(f"bench_startup: {' '.join(cmd[:3])} ... failed: {lines[-1] if lines else done.returncode}")
    return wall


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=9, help="processes of each kind (medians reported)")
    ap.add_argument("--config", type=Path, default=DEFAULT_CONFIG, help="scenario TOML of `fleetpark run`")
    args = ap.parse_args(argv)
    if args.repeats < 1:
        raise SystemExit(f"bench_startup: --repeats must be >= 1, got {args.repeats}")
    py = sys.executable
    with tempfile.TemporaryDirectory() as tmp:
        run_dir = Path(tmp) / "run"
        kinds = {
            "interpreter": [py, "-c", "pass"],
            "import numpy": [py, "-c", "import numpy"],
            "import libsumo": [py, "-c", "import libsumo"],
            "imports of a run": [py, "-c", IMPORTS_OF_A_RUN],
            "fleetpark run": [py, "-m", "fleetpark_cosim.cli", "run", "--config", str(args.config),
                              *PAPER_RUN_FLAGS, "--out", str(run_dir)],
        }
        times: dict[str, list[float]] = {name: [] for name in kinds}
        for cmd in kinds.values():  # warm-up: byte code, the network and footprint caches
            _wall(cmd)
        for _ in range(args.repeats):
            for name, cmd in kinds.items():
                times[name].append(_wall(cmd))
        loop = subprocess.run([py, "-c", LOOP, str(args.config), str(args.repeats), str(Path(tmp) / "loop")],
                              capture_output=True, text=True)
        if loop.returncode != 0:
            raise SystemExit(f"bench_startup: the loop's process failed: {loop.stderr.strip().splitlines()[-1:]}")
    bare, written = (float(v) for v in loop.stdout.split())
    med = {name: statistics.median(v) for name, v in times.items()}
    for name, value in med.items():
        print(f"{name}: {value:.3f} s (process, median of {args.repeats})")
    print(f"loop (fleetpark bench's paper run): {bare:.3f} s; the run with its run folder: {written:.3f} s")
    floor = med["interpreter"] + med["import libsumo"] + bare
    print(f"run_process_s={med['fleetpark run']:.3f} loop_s={bare:.3f} run_over_loop={med['fleetpark run'] / bare:.2f} "
          f"floor_over_loop={floor / bare:.2f} folder_s={written - bare:.3f} "
          f"imports_s={med['imports of a run'] - med['interpreter']:.3f} "
          f"libsumo_s={med['import libsumo'] - med['interpreter']:.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
