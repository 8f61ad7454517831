"""Sweep throughput: wall time per run, the speed-up from 1 to 2 local workers, and the
projected wall time and core-hours of the paper's full sweep (52,800 runs) on this machine.

    python benchmarks/bench_sweep.py                  # the real co-simulation
    python benchmarks/bench_sweep.py --synthetic 0.5  # 0.5 s of CPU per run (pool overhead only)

The sample grid is the paper's grid cut down: both lane openings, all four mean headways
(1/lambda = 1, 2, 4, 7 s), RS, and IS / FS at dp 0, 7, 14, 21, with --runs runs each (the same runs
for both worker counts). The loss of parallel efficiency is split into the slowdown of each run
when two run at once (shared caches and memory) and the workers' idle time at the end.
"""

from __future__ import annotations

import argparse
import importlib
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import pandas as pd

from fleetpark_cosim.paths import CONFIG_DIR
from fleetpark_cosim.sweep import Policy, RunSpec, SweepGrid, load_sweep_config, read_results, run_sweep
from fleetpark_cosim.sweep.runner import execute


def synthetic_execute(spec: RunSpec, cpu_s: float) -> dict:
    """Burn `cpu_s` seconds of CPU and return a summary-shaped dict."""
    end = time.process_time() + cpu_s
    x = 0
    while time.process_time() < end:
        x += 1
    return {"settings": {}, "results": {"mtt_s": 1.0, "mql": 0, "status": "completed"}}


class _Synthetic:
    """A picklable run function with a fixed CPU time."""

    def __init__(self, cpu_s: float) -> None:
        self.cpu_s = cpu_s
        self.__qualname__ = f"synthetic_execute[{cpu_s:g}s]"
        self.__module__ = __name__

    def __call__(self, spec: RunSpec) -> dict:
        return synthetic_execute(spec, self.cpu_s)


def paper_counts() -> dict[str, int]:
    """Runs per policy in the paper's sweep (configs/paper_sweep.toml)."""
    cfg = load_sweep_config(CONFIG_DIR / "paper_sweep.toml")
    specs = cfg.grid.run_specs(cfg.load_base())
    return pd.Series([s.setting.policy.value for s in specs]).value_counts().to_dict()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", type=int, default=2, help="runs per setting of the sample grid")
    ap.add_argument("--synthetic", type=float, help="CPU seconds per run instead of the real simulation")
    ap.add_argument("--execute", help="module:function run function instead of the real one")
    ap.add_argument("--mirror-lot", action="store_true",
                    help="keep every vehicle in SUMO until it parks (sumo.mirror_lot = true; the sweep file has false)")
    args = ap.parse_args()
    if args.synthetic is not None:
        fn = _Synthetic(args.synthetic)
    elif args.execute:
        module, _, attr = args.execute.partition(":")
        fn = getattr(importlib.import_module(module), attr)
    else:
        fn = execute
    base = load_sweep_config(CONFIG_DIR / "paper_sweep.toml")
    if args.mirror_lot:
        base = replace(base, scenario={**base.scenario, "sumo": {**base.scenario.get("sumo", {}), "mirror_lot": True}})
    grid = SweepGrid(policies=(Policy.RS, Policy.IS, Policy.FS), headways_s=(1.0, 2.0, 4.0, 7.0), lanes=(1, 2),
                     dp=(0, 7, 14, 21), runs=args.runs, rs_runs=args.runs, seed=base.grid.seed)
    cfg = base.with_grid(**{k: getattr(grid, k) for k in ("policies", "headways_s", "lanes", "dp", "runs",
                                                         "rs_runs", "seed")})
    walls: dict[int, float] = {}
    tables: dict[int, pd.DataFrame] = {}
    for workers in (1, 2):
        with tempfile.TemporaryDirectory() as tmp:
            start = time.perf_counter()
            outcome = run_sweep(cfg, Path(tmp), workers=workers, execute_fn=fn, progress=False)
            walls[workers] = time.perf_counter() - start
            tables[workers] = read_results(tmp)
        print(f"{workers} worker(s): {outcome.ran} runs in {walls[workers]:.1f} s "
              f"({walls[workers] / outcome.ran:.3f} s per run), {outcome.failed} failed, {outcome.stalled} stalled")
    table = tables[1]  # per-run times without contention: the core time of a run
    slowest = table.nlargest(3, "worker_wall_s")
    print("slowest runs, 1 worker (s):", ", ".join(f"{k} {w:.1f}" for k, w in
                                                 zip(slowest["run_key"], slowest["worker_wall_s"])))
    if (table["status"] == "failed").any():
        print("WARNING: failed runs; first error:", table.loc[table.status == "failed", "error"].iloc[0])
    per_run = table.groupby("policy")["worker_wall_s"].mean()
    print("mean worker wall time per run, 1 worker (s):", ", ".join(f"{p} {v:.3f}" for p, v in per_run.items()))
    speedup = walls[1] / walls[2]
    print(f"speed-up 1 -> 2 workers: {speedup:.2f} (efficiency {100 * speedup / 2:.0f}%)")
    slowdown = tables[2]["worker_wall_s"].sum() / table["worker_wall_s"].sum()
    busy = tables[2]["worker_wall_s"].sum() / (2 * walls[2])
    print(f"  a run takes {slowdown:.2f}x as long when two run at once; the workers are busy "
          f"{100 * busy:.0f}% of the 2-worker wall time")
    counts = paper_counts()
    core_s = sum(n * per_run.get(p, per_run.mean()) for p, n in counts.items())
    n_total = sum(counts.values())
    print(f"paper sweep ({n_total} runs): {core_s / 3600:.2f} core-hours; projected wall time here with 2 workers "
          f"at the measured efficiency: {core_s / 3600 / speedup:.2f} h")


if __name__ == "__main__":
    main()
