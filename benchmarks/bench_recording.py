"""Cost of recording: RunRecorder driven with synthetic frames (30 vehicles, 2000 steps).

    python benchmarks/bench_recording.py [--vehicles 30] [--steps 2000]

Prints the recorder's wall time per step (the frames handed over in batches of 1000 steps as the
co-simulation does, plus log_plan and close amortised) and the size of the .rrd. Frame
generation is not timed; turning frames into batches is.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from fleetpark_cosim.capture import StepBatch
from fleetpark_cosim.config import load_config
from fleetpark_cosim.layout import build_lot
from fleetpark_cosim.paths import DEFAULT_CONFIG
from fleetpark_cosim.recording import RecordingTarget, RunRecorder
from fleetpark_cosim.recording.synthetic import synthetic_run

BATCH_STEPS = 1000


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--vehicles", type=int, default=30)
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    cfg = load_config(DEFAULT_CONFIG)
    lot = build_lot(cfg.lot)
    run = synthetic_run(cfg, lot, args.vehicles, args.steps, seed=args.seed, headway_s=1.0)
    active = sum(len(f.vehicles) for f in run.frames) / len(run.frames)
    g = run.grid
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "bench.rrd"
        t0 = time.perf_counter()
        rec = RunRecorder(cfg, lot, g.origin_x, g.origin_y, g.cell_m, g.nx, g.ny, RecordingTarget(path=out),
                          "bench")
        rec.log_static(run.spots)
        t1 = time.perf_counter()
        for p in run.plans:
            rec.log_plan(p.t_s, p.vehicle_id, p.path_xy)
        for k in range(0, len(run.frames), BATCH_STEPS):
            rec.log_batch(StepBatch.from_frames(run.frames[k:k + BATCH_STEPS]))
        t2 = time.perf_counter()
        rec.close()
        t3 = time.perf_counter()
        size = out.stat().st_size
    n = len(run.frames)
    print(f"vehicles {args.vehicles}, steps {n}, mean vehicles per frame {active:.1f}")
    print(f"setup + static lot   {1e3 * (t1 - t0):8.1f} ms")
    print(f"steps (log_batch)    {1e3 * (t2 - t1) / n:8.4f} ms/step")
    print(f"close (final flush)  {1e3 * (t3 - t2):8.1f} ms")
    print(f"total                {1e3 * (t3 - t1) / n:8.4f} ms/step (steps + close)")
    print(f".rrd size            {size / 1e6:8.2f} MB")


if __name__ == "__main__":
    main()
