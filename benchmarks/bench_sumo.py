"""Costs of the SUMO side on this machine: start/load, a step, moveToXY, and SUMO alone.

Run:  python benchmarks/bench_sumo.py [--reps N]
Prints one line per measurement and, last, a key=value summary line.
"""

from __future__ import annotations

import argparse
import statistics
import time

from fleetpark_cosim.arrivals import make_arrivals, run_streams
from fleetpark_cosim.config import load_config
from fleetpark_cosim.geometry import Pose2D
from fleetpark_cosim.layout import LaneId, build_lot
from fleetpark_cosim.paths import DEFAULT_CONFIG
from fleetpark_cosim.sumo.alone import run_sumo_alone
from fleetpark_cosim.sumo.bridge import Arrival, open_lot_sumo
from fleetpark_cosim.sumo.network import ROUTE_ID, ensure_network


def _median_ms(samples: list[float]) -> float:
    return statistics.median(samples) * 1e3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--reps", type=int, default=5, help="repetitions of each timed run")
    args = parser.parse_args()
    cfg = load_config(DEFAULT_CONFIG)
    lot = build_lot(cfg.lot)
    net = ensure_network(cfg, lot)
    seed = cfg.run.seed
    arrivals = make_arrivals(cfg, run_streams(seed))

    # start (a fresh SUMO in this process after the previous one was closed) and load (reuse)
    open_lot_sumo(cfg, lot, net, [], seed).close()  # the first start also pays for importing libsumo
    starts, loads = [], []
    for _ in range(args.reps):
        t = time.perf_counter()
        b = open_lot_sumo(cfg, lot, net, arrivals, seed)
        starts.append(time.perf_counter() - t)
        t = time.perf_counter()
        b2 = open_lot_sumo(cfg, lot, net, arrivals, seed)  # SUMO still loaded: libsumo.load
        loads.append(time.perf_counter() - t)
        b2.close()
        del b
    print(f"start (libsumo.start + {len(arrivals)} vehicle.add): {_median_ms(starts):.2f} ms")
    print(f"load  (libsumo.load  + {len(arrivals)} vehicle.add): {_median_ms(loads):.2f} ms")

    # one step with 20 vehicles SUMO drives on the road, and the bridge's approaching()
    twenty = [Arrival(f"s{i}", round(0.1 + 0.1 * i, 1), LaneId.LEFT if i % 2 else LaneId.RIGHT) for i in range(20)]
    b = open_lot_sumo(cfg, lot, net, twenty, seed)
    for _ in range(40):
        b.step()
    n = len(b.approaching())
    k = 500
    t = time.perf_counter()
    for _ in range(k):
        b.step()
    step_us = (time.perf_counter() - t) / k * 1e6
    b.close()
    # approaching() once per step, as the loop calls it, on a held outside queue of 20
    b = open_lot_sumo(cfg, lot, net, [Arrival("h", 0.1, LaneId.LEFT)] + twenty[1:], seed)
    for _ in range(3):
        b.step()
    held = b.approaching()[0]
    b.take_over(held.vehicle_id)
    total = 0.0
    for i in range(k):
        b.place(held.vehicle_id, held.pose, on_lane=True)
        b.step()
        t = time.perf_counter()
        queue = b.approaching()
        total += time.perf_counter() - t
    appr_us = total / k * 1e6
    b.close()
    print(f"step with {n} SUMO-driven vehicles: {step_us:.1f} us; approaching() with a queue of "
          f"{len(queue)}: {appr_us:.1f} us per step")

    # due_for_takeover() once per step, as the loop calls it: 40 arrivals on both lanes behind two
    # held vehicles, alone and with 20 background vehicles of another type among them
    due_us = {}
    for label, background in (("fleet only", 0), ("with background", 20)):
        arr = [Arrival(f"d{i}", round(0.1 + 0.3 * i, 1), LaneId.LEFT if i % 2 else LaneId.RIGHT) for i in range(40)]
        b = open_lot_sumo(cfg, lot, net, arr, seed)
        if background:
            import libsumo

            if "background" not in libsumo.vehicletype.getIDList():
                libsumo.vehicletype.copy("DEFAULT_VEHTYPE", "background")
            for j in range(background):
                libsumo.vehicle.add(f"bg{j}", ROUTE_ID, typeID="background", depart=str(j),
                                    departLane=str(j % 2), departPos="0")
                libsumo.vehicle.setLaneChangeMode(f"bg{j}", 0)
        held = {}
        total, n_steps = 0.0, 0
        line = cfg.lot.takeover_before_gate_m + 1e-9
        for i in range(900):
            b.step()
            t = time.perf_counter()
            due = b.due_for_takeover(line)
            if i >= 300:
                total += time.perf_counter() - t
                n_steps += 1
            for av in due:
                if len(held) < 2:
                    b.take_over(av.vehicle_id)
                    held[av.vehicle_id] = av.pose
            for vid, pose in held.items():
                b.place(vid, pose, on_lane=True)
        b.close()
        due_us[label] = total / n_steps * 1e6
    print(f"due_for_takeover(): {due_us['fleet only']:.2f} us per step with 38 fleet vehicles queued, "
          f"{due_us['with background']:.2f} us with 20 background vehicles among them")

    # place(): moveToXY on the lane and off the road, per call
    b = open_lot_sumo(cfg, lot, net, [Arrival("p", 0.1, LaneId.LEFT)], seed)
    b.step()
    b.step()
    b.take_over("p")
    path = lot.lane(LaneId.LEFT)
    poses = []
    for s in (10.0 + 0.4 * i for i in range(100)):
        x, y, h = path.pose_at(s)
        poses.append(Pose2D(float(x[0]), float(y[0]), float(h[0])))
    off = [Pose2D(p.x, p.y + 4.0, p.heading + 1.0) for p in poses]
    times = {}
    for name, seq, on_lane in (("on lane", poses, True), ("off road", off, False)):
        total = 0.0
        for p in seq:
            t = time.perf_counter()
            b.place("p", p, on_lane)
            total += time.perf_counter() - t
            b.step()
        times[name] = total / len(seq) * 1e6
    b.close()
    print(f"place(): {times['on lane']:.1f} us on the lane, {times['off road']:.1f} us off the road")

    # SUMO alone on the paper run's arrivals (1L, 48 vehicles, mean headway 2 s)
    results = [run_sumo_alone(cfg, lot, net, arrivals, seed) for _ in range(args.reps)]
    wall = statistics.median(r.wall_time_s for r in results)
    r0 = results[0]
    print(f"SUMO alone, paper run (seed {seed}): {r0.steps} steps, {r0.sim_time_s:.1f} s simulated, "
          f"median wall {wall * 1e3:.1f} ms ({r0.sim_time_s / wall:.0f} sim s per wall s, "
          f"{wall / r0.steps * 1e6:.1f} us per step)")
    print(f"start_ms={_median_ms(starts):.2f} load_ms={_median_ms(loads):.2f} step_us={step_us:.1f} "
          f"place_on_lane_us={times['on lane']:.1f} place_off_road_us={times['off road']:.1f} "
          f"approaching_us={appr_us:.1f} due_us={due_us['fleet only']:.2f} "
          f"due_background_us={due_us['with background']:.2f} sumo_alone_wall_s={wall:.4f} sumo_alone_realtime_factor={r0.sim_time_s / wall:.0f}")


if __name__ == "__main__":
    main()
