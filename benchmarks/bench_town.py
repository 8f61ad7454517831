"""The town (configs/town.toml): the co-simulation against SUMO alone on the same demand.

SUMO alone: the same merged network, the same background, the same fleet vehicles from the same
origins at the same times; a fleet vehicle is removed when it reaches the takeover line instead of
being taken over (no controller). Both run until the background has left the network. Timed: the
run's CPU time (SUMO start to close; libsumo runs in this process), not building the network or
the run without the fleet.

Run:  python benchmarks/bench_town.py [--config configs/town.toml] [--repeats N]
Prints one line per repetition and a key=value summary line (medians).
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from fleetpark_cosim.config import load_config
from fleetpark_cosim.context import context_for
from fleetpark_cosim.frames import Event
from fleetpark_cosim.paths import CONFIG_DIR
from fleetpark_cosim.scenario.cosim import StreetCoSimulation
from fleetpark_cosim.scenario.prepare import prepare_scenario


class RemovedAtTheGate(StreetCoSimulation):
    """The same demand, the lot left out: fleet vehicles leave SUMO at the takeover line."""

    def _take_over(self, t: float, events: list[Event]) -> None:
        for av in self.bridge.due_for_takeover(self.takeover_m + 1e-9):
            self.bridge.remove(av.vehicle_id)
            self.n_parked += 1


def timed(cls, cfg, ctx, prepared) -> tuple[float, StreetCoSimulation]:
    sim = cls(cfg, ctx, prepared, detailed=False)
    t = time.process_time()  # CPU time of this process (libsumo runs in it): other load on the machine aside
    sim.run()
    return time.process_time() - t, sim


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--config", type=Path, default=CONFIG_DIR / "town.toml")
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    cfg = load_config(args.config)
    ctx = context_for(cfg)
    prepared = prepare_scenario(cfg, ctx.lot)
    timed(RemovedAtTheGate, cfg, ctx, prepared)  # warm-up: imports, first libsumo start
    cosim, alone = [], []
    for i in range(args.repeats):
        a, sim_a = timed(RemovedAtTheGate, cfg, ctx, prepared)
        c, sim_c = timed(StreetCoSimulation, cfg, ctx, prepared)
        alone.append(a)
        cosim.append(c)
        print(f"rep {i}: co-simulation {c:.2f} s ({sim_c.n_parked} parked, {sim_c.sim_time_s:.0f} s simulated), "
              f"SUMO alone {a:.2f} s ({sim_a.sim_time_s:.0f} s simulated), ratio {c / a:.2f}", flush=True)
    mc, ma = statistics.median(cosim), statistics.median(alone)
    print(f"config={args.config.name} cosim_s={mc:.3f} sumo_alone_s={ma:.3f} ratio={mc / ma:.3f} "
          f"repeats={args.repeats}")


if __name__ == "__main__":
    main()
