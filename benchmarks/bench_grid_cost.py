"""The cost of a finished sweep, and of its runs against SUMO alone on the same arrivals.

    fleetpark sweep --out DIR --runs 10 --rs-runs 10        # the paper's grid at 10 runs per setting
    python benchmarks/bench_grid_cost.py DIR [--alone-runs 2] [--workers 2]

From DIR's results table: per-run worker wall time p50 / p99 / max and the runs above 10 s; the
projection of the paper's full sweep (52,800 runs: 2200 per RS setting, 100 per IS / FS setting)
as each setting's mean worker time times its run count, in core-hours and in hours on --workers
workers.

Then the ratio to SUMO alone (the same arrivals through the same network, nobody taking over; what
`fleetpark bench` compares against), for --alone-runs runs of every setting. Each of those runs is
timed twice in --workers worker processes, as a sweep's worker times it (from its spec to its
summary, setup included): once co-simulated and once with SUMO alone, the two jobs of a run
queued next to each other. Both sides then see the same machine: the same number of busy
processes (on this 2-core machine a second busy process slows a run by 10-14 %), the same caches
warm, and the same moment's load. The ratio is the co-simulated runs' mean time over SUMO
alone's. The paper sweep is projected once more from these interleaved times, co-simulated and
SUMO alone: the second is what SUMO by itself costs for that sweep on this machine, the floor under
any co-simulation of it. --csv keeps every timed run. Run it on an idle machine.
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import time

import numpy as np

from fleetpark_cosim.arrivals import make_arrivals, run_streams
from fleetpark_cosim.context import context_for
from fleetpark_cosim.paths import CONFIG_DIR
from fleetpark_cosim.sumo.alone import run_sumo_alone
from fleetpark_cosim.sumo.network import ensure_network
from fleetpark_cosim.sweep import load_sweep_config, read_results
from fleetpark_cosim.sweep.runner import execute
from fleetpark_cosim.sweep.spec import RunSpec

PAPER_RUNS = {"rs": 2200, "is": 100, "fs": 100}


def timed_job(job: tuple[str, RunSpec]) -> tuple[str, str, float, int]:
    """(mode, run key, wall time from spec to summary, deadlocks): a co-simulated run, or SUMO alone."""
    mode, spec = job
    start = time.perf_counter()
    deadlocks = 0
    if mode == "cosim":
        deadlocks = int(execute(spec)["results"]["deadlocks"])
    else:
        cfg = spec.config()
        ctx = context_for(cfg)
        net = ensure_network(cfg, ctx.lot)
        run_sumo_alone(cfg, ctx.lot, net, make_arrivals(cfg, run_streams(cfg.run.seed)), cfg.run.seed)
    return mode, spec.key, time.perf_counter() - start, deadlocks


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweep_dir")
    parser.add_argument("--alone-runs", type=int, default=2,
                        help="runs per setting timed against SUMO alone (0: the sweep's own figures only)")
    parser.add_argument("--workers", type=int, default=2, help="worker processes (and of the projected wall time)")
    parser.add_argument("--csv", help="write each timed run's times (s) and deadlocks to this CSV file")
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

    if args.alone_runs < 1:
        return
    sweep = load_sweep_config(args.config)
    wanted = set(df.sort_values("run_index").groupby("setting_key").head(args.alone_runs)["run_key"])
    specs = [s for s in sweep.grid.run_specs(sweep.load_base()) if s.key in wanted]
    jobs = [(mode, s) for s in specs for mode in ("cosim", "alone")]
    times: dict[str, dict[str, float]] = {"cosim": {}, "alone": {}}
    deadlocks: dict[str, int] = {}
    with mp.get_context("spawn").Pool(args.workers) as pool:
        for mode, key, wall, n in pool.imap_unordered(timed_job, jobs):
            times[mode][key] = wall
            if mode == "cosim":
                deadlocks[key] = n
    keys = sorted(times["cosim"])
    cosim = np.array([times["cosim"][k] for k in keys])
    alone = np.array([times["alone"][k] for k in keys])
    calm = np.array([deadlocks[k] == 0 for k in keys])
    recorded = df.set_index("run_key").loc[keys, "worker_wall_s"].to_numpy(float)
    timed = df.set_index("run_key").loc[keys, ["setting_key", "policy"]].assign(cosim=cosim, alone=alone)
    if args.csv:
        timed.assign(deadlocks=[deadlocks[k] for k in keys]).to_csv(args.csv)
    # The same projection from these interleaved times, and from SUMO alone's: what SUMO by itself
    # costs for the paper's sweep on this machine, the floor of any co-simulation of it.
    means = timed.groupby(["setting_key", "policy"])[["cosim", "alone"]].mean().reset_index()
    weights = means["policy"].map(PAPER_RUNS).to_numpy(float)
    for mode in ("cosim", "alone"):
        core_h = float((weights * means[mode]).sum()) / 3600
        print(f"paper sweep projected from these {'co-simulated' if mode == 'cosim' else 'SUMO-alone'} times: "
              f"{core_h:.2f} core-hours, {core_h / args.workers:.2f} h with {args.workers} workers")
    print(f"{len(keys)} runs ({args.alone_runs} per setting) on {args.workers} workers: mean time co-simulated "
          f"{cosim.mean():.3f} s (the sweep recorded {recorded.mean():.3f} s), SUMO alone {alone.mean():.3f} s: "
          f"ratio {cosim.mean() / alone.mean():.2f}; median of the per-run ratios {np.median(cosim / alone):.2f}; "
          f"the {int(calm.sum())} runs without a deadlock {cosim[calm].mean() / alone[calm].mean():.2f}, the "
          f"{int((~calm).sum())} with one {cosim[~calm].mean() / alone[~calm].mean():.2f}")


if __name__ == "__main__":
    main()
