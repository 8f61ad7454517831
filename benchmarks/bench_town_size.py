"""The controller's cost per step does not grow with the network: the same fleet (configs/town.toml's
arrivals, origins and lot at junction B1) in the 4 x 4 town and in a 12 x 12 town made by
sumo_net/town/make_town.py (same block, same trip period, so more background traffic).

Timed: Controller.step (the yield rules, deadlock handling and moves of the lot's vehicles) per
loop step while the fleet is in the lot, CPU time, median over the repetitions.

Run:  python benchmarks/bench_town_size.py [--repeats N]
"""

from __future__ import annotations

import argparse
import importlib.util
import statistics
import tempfile
import time
from pathlib import Path

from fleetpark_cosim.config import load_config
from fleetpark_cosim.context import context_for
from fleetpark_cosim.paths import CONFIG_DIR, PROJECT_ROOT
from fleetpark_cosim.scenario.cosim import StreetCoSimulation
from fleetpark_cosim.scenario.prepare import prepare_scenario


def _make_town():
    spec = importlib.util.spec_from_file_location("make_town", PROJECT_ROOT / "sumo_net" / "town" / "make_town.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.make_town


def controller_us_per_step(cfg) -> tuple[float, float, int, int]:
    """(mean CPU microseconds of Controller.step over the steps with vehicles in the lot, the same per
    vehicle in the lot, those steps, background vehicles). The fleet reaches the lot through other
    streets in the bigger town, so the lot's load differs a little: per vehicle-step compares alike."""
    ctx = context_for(cfg)
    prepared = prepare_scenario(cfg, ctx.lot)
    sim = StreetCoSimulation(cfg, ctx, prepared, detailed=False)
    step = sim.controller.step
    spent, steps, vehicle_steps = [0.0], [0], [0]

    def timed(t_s):
        n = len(sim.controller.agents)
        t = time.process_time()
        out = step(t_s)
        if n:
            spent[0] += time.process_time() - t
            steps[0] += 1
            vehicle_steps[0] += n
        return out

    sim.controller.step = timed
    sim.run()
    assert sim.n_parked == len(sim.arrivals), "not every vehicle parked"
    return spent[0] / steps[0] * 1e6, spent[0] / vehicle_steps[0] * 1e6, steps[0], len(sim.background)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    base = load_config(CONFIG_DIR / "town.toml")
    with tempfile.TemporaryDirectory(prefix="fleetpark-town12-") as tmp:
        net, routes = _make_town()(Path(tmp), grid=12)
        big = base.with_overrides(scenario={"sumocfg": "", "net": str(net), "routes": [str(routes)],
                                            "compare_no_fleet": False})
        small = base.with_overrides(scenario={"compare_no_fleet": False})
        per_step: dict[str, list[float]] = {"4x4": [], "12x12": []}
        per_vehicle: dict[str, list[float]] = {"4x4": [], "12x12": []}
        for i in range(args.repeats):
            for name, cfg in (("4x4", small), ("12x12", big)):
                us, us_v, steps, background = controller_us_per_step(cfg)
                per_step[name].append(us)
                per_vehicle[name].append(us_v)
                print(f"rep {i} {name}: controller {us:.1f} us/step, {us_v:.2f} us/vehicle-step over {steps} steps, "
                      f"{background} background vehicles", flush=True)
    m = {k: statistics.median(v) for k, v in per_step.items()}
    mv = {k: statistics.median(v) for k, v in per_vehicle.items()}
    sd = {k: statistics.pstdev(v) for k, v in per_vehicle.items()}
    print(f"us_per_step_4x4={m['4x4']:.1f} us_per_step_12x12={m['12x12']:.1f} "
          f"us_per_vehicle_step_4x4={mv['4x4']:.2f} (sd {sd['4x4']:.2f}) "
          f"us_per_vehicle_step_12x12={mv['12x12']:.2f} (sd {sd['12x12']:.2f}) "
          f"ratio_per_vehicle_step={mv['12x12'] / mv['4x4']:.3f} repeats={args.repeats}")


if __name__ == "__main__":
    main()
