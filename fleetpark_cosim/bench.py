"""`fleetpark bench`: the paper run co-simulated against SUMO alone on the same arrivals.

The paper run: 1L, IS with dp = 4, mean headway 2 s, 48 vehicles. SUMO alone steps the same
arrivals through the same network with nobody taking over (approach -> lot -> exit). Each is
timed over several repetitions in this one process (SUMO started once, then `load`ed, as a
sweep worker does); the medians are reported. The last line is machine-readable.
"""

from __future__ import annotations

import statistics
import tempfile
import time
from pathlib import Path
from typing import Iterator

from .arrivals import make_arrivals, run_streams
from .config import ScenarioConfig
from .context import context_for
from .run import run_scenario
from .sumo.alone import run_sumo_alone
from .sumo.network import ensure_network

PAPER_RUN = dict(policy={"name": "is", "dp": 4, "lanes": 1}, arrivals={"mean_headway_s": 2.0, "vehicles": 48})


def run_benchmark(base: ScenarioConfig, repeats: int, with_recording: bool = False) -> Iterator[str]:
    cfg = base.with_overrides(**PAPER_RUN)
    ctx = context_for(cfg)
    net = ensure_network(cfg, ctx.lot)
    run_scenario(cfg)  # warm-up: builds the context and footprint caches, starts SUMO once
    cosim, sim_times = [], []
    for r in range(repeats):
        t0 = time.perf_counter()
        summary = run_scenario(cfg)
        cosim.append(time.perf_counter() - t0)
        sim_times.append(summary["results"]["sim_time_s"])
        res = summary["results"]
        yield (f"cosim repeat {r}: wall {cosim[-1]:.3f} s, sim {res['sim_time_s']:.1f} s, "
               f"MTT {res['mtt_s']} s, MQL {res['mql']}, parked {res['n_parked']}/{res['n_vehicles']}")
    alone = []
    arrivals = make_arrivals(cfg, run_streams(cfg.run.seed))
    for r in range(repeats):
        t0 = time.perf_counter()
        result = run_sumo_alone(cfg, ctx.lot, net, arrivals, cfg.run.seed)
        alone.append(time.perf_counter() - t0)
        yield f"sumo alone repeat {r}: wall {alone[-1]:.3f} s, sim {result.sim_time_s:.1f} s"
    if with_recording:
        # What `fleetpark run` does (the run folder) and `fleetpark run --record` adds to it; the
        # bare run above is what a sweep does.
        from .recording import RecordingTarget

        folder, recorded = [], []
        with tempfile.TemporaryDirectory() as tmp:
            for r in range(repeats):
                t0 = time.perf_counter()
                run_scenario(cfg, Path(tmp) / f"run{r}")
                folder.append(time.perf_counter() - t0)
                t0 = time.perf_counter()
                run_scenario(cfg, Path(tmp) / f"rec{r}", record=RecordingTarget(path=Path(tmp) / f"rec{r}.rrd"))
                recorded.append(time.perf_counter() - t0)
                yield f"run folder repeat {r}: wall {folder[-1]:.3f} s; run folder + recording: {recorded[-1]:.3f} s"
        f, rec = statistics.median(folder), statistics.median(recorded)
        yield (f"recording_overhead={(rec / f - 1.0) * 100:.1f}% (run folder {f:.3f} s -> with recording "
               f"{rec:.3f} s; against the bare run: {(rec / statistics.median(cosim) - 1.0) * 100:.1f}%)")
    c, s = statistics.median(cosim), statistics.median(alone)
    yield (f"cosim_wall_s={c:.4f} sumo_alone_wall_s={s:.4f} ratio={c / s:.2f} "
           f"realtime_factor={statistics.median(sim_times) / c:.0f}")
