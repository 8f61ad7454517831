"""The cost of a finished sweep, and of its runs against SUMO alone on the same arrivals.

    fleetpark sweep --out DIR --runs 10 --rs-runs 10        # the paper's grid at 10 runs per setting
    python benchmarks/bench_grid_cost.py DIR [--alone-runs 2] [--workers 2]

From DIR's results table: per-run worker wall time p50 / p99 / max and the runs above 10 s; the
projection of the paper's full sweep (52,800 runs: 2200 per RS setting, 100 per IS / FS setting)
as each setting's mean worker time times its run count, in core-hours and in hours on --workers
workers. Then, for --alone-runs runs of every setting, SUMO alone (the same arrivals through the
same network, nobody taking over; what `fleetpark bench` compares against) in this process: the
ratio of those runs' mean worker time to SUMO alone's mean wall time. Run it on an idle machine.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from fleetpark_cosim.arrivals import make_arrivals, run_streams
from fleetpark_cosim.context import context_for
from fleetpark_cosim.sumo.alone import run_sumo_alone
from fleetpark_cosim.sumo.network import ensure_network
from fleetpark_cosim.sweep import load_sweep_config, read_results
from fleetpark_cosim.paths import CONFIG_DIR

PAPER_RUNS = {"rs": 2200, "is": 100, "fs": 100}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweep_dir")
    parser.add_argument("--alone-runs", type=int, default=2, help="runs per setting timed with SUMO alone")
    parser.add_argument("--workers", type=int, default=2, help="workers of the projected wall time")
    parser.add_argument("--config", default=str(CONFIG_DIR / "paper_sweep.toml"), help="the sweep's file")
    args = parser.parse_args()
    df = read_results(args.sweep_dir)
    w = df["worker_wall_s"].to_numpy(float)
    print(f"{len(df)} runs: status {df['run_status'].value_counts().to_dict()}; worker wall per run "
          f"p50 {np.percentile(w, 50):.2f} s, p99 {np.percentile(w, 99):.2f} s, max {w.max():.2f} s, "
          f"{int((w > 10.0).sum())} above 10 s; total {w.sum():.0f} worker-s")
    per_setting = df.groupby(["setting_key", "policy"])["worker_wall_s"].mean().reset_index()
    core_s = sum(PAPER_RUNS[p] * m for p, m in zip(per_setting["policy"], per_setting["worker_wall_s"]))
    print(f"paper sweep ({sum(PAPER_RUNS[p] for p in per_setting['policy'])} runs) projected: "
          f"{core_s / 3600:.2f} core-hours, {core_s / 3600 / args.workers:.2f} h with {args.workers} workers")
    base = load_sweep_config(args.config).load_base()
    sample = df.sort_values("run_index").groupby("setting_key").head(args.alone_runs)
    alone, cosim, calm = [], [], []
    for row in sample.itertuples():
        cfg = base.with_overrides(policy={"name": row.policy, "dp": int(row.dp) if row.dp == row.dp else 0,
                                          "lanes": int(row.lanes)},
                                  arrivals={"mean_headway_s": float(row.mean_headway_s)}, run={"seed": int(row.seed)})
        ctx = context_for(cfg)
        net = ensure_network(cfg, ctx.lot)
        t0 = time.perf_counter()
        run_sumo_alone(cfg, ctx.lot, net, make_arrivals(cfg, run_streams(cfg.run.seed)), cfg.run.seed)
        alone.append(time.perf_counter() - t0)
        cosim.append(row.worker_wall_s)
        calm.append(row.deadlocks == 0)
    cosim, alone, calm = np.array(cosim), np.array(alone), np.array(calm)
    print(f"{len(sample)} runs ({args.alone_runs} per setting): mean worker time {cosim.mean():.3f} s, SUMO alone "
          f"{alone.mean():.3f} s on the same arrivals: ratio {cosim.mean() / alone.mean():.2f}; median of the "
          f"per-run ratios {np.median(cosim / alone):.2f}; the {int(calm.sum())} runs without a deadlock "
          f"{cosim[calm].mean() / alone[calm].mean():.2f}, the {int((~calm).sum())} with one "
          f"{cosim[~calm].mean() / alone[~calm].mean():.2f}")


if __name__ == "__main__":
    main()
