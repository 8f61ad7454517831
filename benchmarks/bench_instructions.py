"""Instructions per paper run (callgrind), co-simulated and SUMO alone: `fleetpark bench`'s two
runs counted in instructions, which the machine's load does not change.

Each count is the difference of two processes under valgrind's callgrind, one doing one run more
than the other after the same set-up and warm-up run (imports, the context, SUMO started once),
so start-up cancels out. SUMO runs in the process (libsumo), so its instructions are counted too.

Run:  python benchmarks/bench_instructions.py [--config configs/paper.toml] [--runs 1]
Takes a few minutes (callgrind runs a process about 50 times slower). Prints one line per
counted process and a key=value summary line.
"""

from __future__ import annotations

import argparse
import re
import shutil
import subprocess
import sys
from pathlib import Path

from fleetpark_cosim.paths import DEFAULT_CONFIG

# One process: set-up, the warm-up run, then `n` counted runs of `kind` (cosim or alone).
CHILD = """
import sys
from fleetpark_cosim.arrivals import make_arrivals, run_streams
from fleetpark_cosim.bench import PAPER_RUN
from fleetpark_cosim.config import load_config
from fleetpark_cosim.context import context_for
from fleetpark_cosim.run import run_scenario
from fleetpark_cosim.sumo.alone import run_sumo_alone
from fleetpark_cosim.sumo.network import ensure_network

kind, n, config = sys.argv[1], int(sys.argv[2]), sys.argv[3]
cfg = load_config(config).with_overrides(**PAPER_RUN)
ctx = context_for(cfg)
net = ensure_network(cfg, ctx.lot)
arrivals = make_arrivals(cfg, run_streams(cfg.run.seed))
run_scenario(cfg)
run_sumo_alone(cfg, ctx.lot, net, arrivals, cfg.run.seed)
for _ in range(n):
    if kind == "cosim":
        run_scenario(cfg)
    else:
        run_sumo_alone(cfg, ctx.lot, net, arrivals, cfg.run.seed)
"""
_COLLECTED = re.compile(r"Collected\s*:\s*(\d+)")


def count_instructions(kind: str, n: int, config: Path) -> int:
    """Instructions of one process doing the set-up, the warm-up and n runs of `kind`."""
    cmd = ["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", sys.executable, "-c", CHILD,
           kind, str(n), str(config)]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        raise SystemExit(f"bench_instructions: {kind} x{n} failed: {done.stderr.strip().splitlines()[-1:]}")
    found = _COLLECTED.findall(done.stderr)
    if not found:
        raise SystemExit("bench_instructions: callgrind printed no instruction count")
    return int(found[-1])


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", type=Path, default=DEFAULT_CONFIG)
    parser.add_argument("--runs", type=int, default=1, help="counted runs more in the second process")
    args = parser.parse_args()
    if shutil.which("valgrind") is None:
        print("bench_instructions: valgrind is not installed (apt-get install valgrind)", file=sys.stderr)
        return 2
    per_run = {}
    for kind in ("cosim", "alone"):
        low = count_instructions(kind, 0, args.config)
        high = count_instructions(kind, args.runs, args.config)
        per_run[kind] = (high - low) / args.runs
        print(f"{kind}: {low:,} instructions with the warm-up alone, {high:,} with {args.runs} run(s) more: "
              f"{per_run[kind] / 1e6:.0f} M per run", flush=True)
    print(f"cosim_instructions_M={per_run['cosim'] / 1e6:.0f} sumo_alone_instructions_M={per_run['alone'] / 1e6:.0f} "
          f"ratio={per_run['cosim'] / per_run['alone']:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
