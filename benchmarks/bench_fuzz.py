"""The fuzz test at scale: many random co-simulated runs, each checked like tests/test_fuzz_runs.py.

    python benchmarks/bench_fuzz.py                 # 100 cases, hypothesis seed 0
    python benchmarks/bench_fuzz.py --examples 400 --seed 3

Every case must complete with a full run folder, every vehicle parked and no two bodies overlapping
(tests/bodies.py). Prints each failing case, then the CPU time per run (p50, p99, max) and the slowest
case. Hypothesis shrinks a failing case before it reports it.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

import numpy as np  # noqa: E402
from hypothesis import HealthCheck, given, seed, settings  # noqa: E402

from fuzz_runs import cases, check_run, run_case  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--examples", type=int, default=100)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    times: list[tuple[float, dict]] = []

    @seed(args.seed)
    @settings(max_examples=args.examples, deadline=None, database=None,
              suppress_health_check=list(HealthCheck))
    @given(case=cases)
    def one(case: dict) -> None:
        with tempfile.TemporaryDirectory() as tmp:
            out = Path(tmp)
            t0 = time.process_time()
            summary = run_case(case, out)
            times.append((time.process_time() - t0, case))
            check_run(summary, out)

    one()
    cpu = np.array([t for t, _ in times])
    slowest = max(times, key=lambda tc: tc[0])
    print(f"bench_fuzz: {len(times)} runs, all checks passed; CPU s per run p50 {np.percentile(cpu, 50):.2f}, "
          f"p99 {np.percentile(cpu, 99):.2f}, max {cpu.max():.2f} ({slowest[1]})")


if __name__ == "__main__":
    main()
