"""The run without the fleet: the scenario's own traffic alone on the merged network, the reference
every run compares its background against (results.scenario.lot_cost).

It runs in a process of its own: libsumo keeps state between the runs of one process, so the
reference is the same whether a fresh process or a sweep worker asks for it; and it is cached
beside the merged network per SUMO seed and step.

    python -m fleetpark_cosim.scenario.reference CONFIG_JSON OUT_JSON
"""

from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from dataclasses import replace
from pathlib import Path

import pandas as pd

from ..config import ScenarioConfig, from_dict, to_dict
from ..context import LotContext
from ..cosim import run_end_s
from ..sumo.adapter import SumoAdapter
from ..sumo.lot_mapping import build_lot_mapping, road_settings
from ..sumo.seed import sumo_seed
from ..sumo.streets import Streets
from .errors import ScenarioError
from .measures import LoadedVehicles, background_summary, read_statistics, read_tripinfo
from .merge import STREET_TYPE
from .prepare import PreparedScenario, scenario_command, statistics_path

NO_FLEET_VERSION = 3   # bump when what the reference holds changes


def run_background_only(cfg: ScenarioConfig, ctx: LotContext,
                        prepared: PreparedScenario) -> tuple[dict, pd.DataFrame, float]:
    """The scenario's own demand on the merged network, with no fleet: (summary, trips, end time)."""
    mapping = build_lot_mapping(cfg, ctx.lot, prepared.lefthand)
    road = replace(road_settings(cfg, mapping), driven_type=STREET_TYPE, frame=prepared.merged.frame)
    user = prepared.user
    until = run_end_s(user.begin_s, user.end_s, cfg.timing.max_sim_time_s)
    loaded = LoadedVehicles()
    with tempfile.TemporaryDirectory(prefix="fleetpark-nofleet-") as tmp:
        tripinfo = Path(tmp) / "tripinfo.xml"
        try:
            adapter = SumoAdapter(scenario_command(cfg, prepared, cfg.run.seed, tripinfo), road)
        except Exception as exc:
            raise ScenarioError(f"scenario: SUMO could not load the scenario: {' '.join(str(exc).split())[:300]}") \
                from None
        streets = Streets(adapter.api)
        loaded.note(streets.loaded(), streets.vehicle_class)   # those SUMO loaded as it started
        try:
            while adapter.expected_vehicles() > 0 and adapter.time_s < until - 1e-9:
                adapter.step()
                loaded.note(streets.loaded(), streets.vehicle_class)
            end = adapter.time_s
            counters = adapter.counters()
        finally:
            adapter.close()
        trips = read_tripinfo(tripinfo, set())
        persons = read_statistics(statistics_path(tripinfo))
    summary = background_summary(trips, loaded.classes, persons)
    summary["teleports"] = counters.teleports
    return summary, trips, end


def no_fleet_reference(cfg: ScenarioConfig, prepared: PreparedScenario) -> dict:
    """The background alone on the merged network (in a process of its own), cached beside it per
    SUMO seed and step."""
    path = prepared.merged.directory / f"no_fleet_seed{sumo_seed(cfg.run.seed)}_dt{cfg.timing.dt_s:g}.json"
    key = {"version": NO_FLEET_VERSION, "max_sim_time_s": cfg.timing.max_sim_time_s}
    try:
        cached = json.loads(path.read_text())
        if cached.get("key") == key:
            return cached["background"]
    except (OSError, ValueError):
        pass
    summary = background_reference(cfg)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps({"key": key, "background": summary}, indent=2) + "\n")
    tmp.replace(path)
    return summary


def background_reference(cfg: ScenarioConfig) -> dict:
    """The background's summary (measures.background_summary, and teleports) of the run without the
    fleet, run in a process of its own."""
    with tempfile.TemporaryDirectory(prefix="fleetpark-reference-") as tmp:
        cfg_path, out_path = Path(tmp) / "config.json", Path(tmp) / "background.json"
        cfg_path.write_text(json.dumps({"base_dir": cfg.base_dir, "config": to_dict(cfg)}))
        result = subprocess.run([sys.executable, "-m", __name__, str(cfg_path), str(out_path)],
                                capture_output=True, text=True)
        if result.returncode != 0:
            raise ScenarioError(f"scenario: the run without the fleet failed: {result.stderr.strip()[-300:]}")
        return json.loads(out_path.read_text())


def main(argv: list[str]) -> int:
    from ..context import context_for
    from .prepare import prepare_scenario

    data = json.loads(Path(argv[0]).read_text())
    config = data["config"]
    config.pop("base_dir", None)
    cfg = from_dict(config, base_dir=data["base_dir"])
    ctx = context_for(cfg)
    summary, _, _ = run_background_only(cfg, ctx, prepare_scenario(cfg, ctx.lot))
    Path(argv[1]).write_text(json.dumps(summary))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
