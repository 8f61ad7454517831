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
import pandas as pd

from fleetpark_cosim.arrivals import make_arrivals, run_streams
from fleetpark_cosim.context import context_for
from fleetpark_cosim.paths import CONFIG_DIR
from fleetpark_cosim.sumo.alone import run_sumo_alone
from fleetpark_cosim.sumo.network import ensure_network
from fleetpark_cosim.sweep import load_sweep_config, read_results
from fleetpark_cosim.sweep.runner import execute
from fleetpark_cosim.sweep.spec import RunSpec

PAPER_RUNS = {"rs": 2200, "is": 100, "fs": 100}


def paper_core_hours(runs: pd.DataFrame, column: str) -> float:
    """The paper sweep's cost: each setting's mean of `column` (s per run) times its run count there."""
    means = runs.groupby(["setting_key", "policy"])[column].mean().reset_index()
    return float((means["policy"].map(PAPER_RUNS) * means[column]).sum()) / 3600


def projected(what: str, core_h: float, workers: int) -> str:
    return f"paper sweep projected{what}: {core_h:.2f} core-hours, {core_h / workers:.2f} h with {workers} workers"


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
    n_paper = sum(PAPER_RUNS[p] for p in df.drop_duplicates("setting_key")["policy"])
    print(projected(f" ({n_paper} runs)", paper_core_hours(df, "worker_wall_s"), args.workers))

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
    timed = df.set_index("run_key").loc[keys, ["setting_key", "policy", "worker_wall_s"]].assign(
        cosim=[times["cosim"][k] for k in keys], alone=[times["alone"][k] for k in keys],
        deadlocks=[deadlocks[k] for k in keys])
    if args.csv:
        timed.drop(columns="worker_wall_s").to_csv(args.csv)
    # The same projection from these interleaved times, and from SUMO alone's: what SUMO by itself
    # costs for the paper's sweep on this machine, the floor of any co-simulation of it.
    print(projected(" from these co-simulated times", paper_core_hours(timed, "cosim"), args.workers))
    print(projected(" from these SUMO-alone times", paper_core_hours(timed, "alone"), args.workers))
    cosim, alone = timed["cosim"].to_numpy(float), timed["alone"].to_numpy(float)
    calm = (timed["deadlocks"] == 0).to_numpy()
    recorded = timed["worker_wall_s"].to_numpy(float)
    print(f"{len(keys)} runs ({args.alone_runs} per setting) on {args.workers} workers: mean time co-simulated "
          f"{cosim.mean():.3f} s (the sweep recorded {recorded.mean():.3f} s), SUMO alone {alone.mean():.3f} s: "
          f"ratio {cosim.mean() / alone.mean():.2f}; median of the per-run ratios {np.median(cosim / alone):.2f}; "
          f"the {int(calm.sum())} runs without a deadlock {cosim[calm].mean() / alone[calm].mean():.2f}, the "
          f"{int((~calm).sum())} with one {cosim[~calm].mean() / alone[~calm].mean():.2f}")


if __name__ == "__main__":
    main()
