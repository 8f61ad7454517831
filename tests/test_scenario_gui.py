"""`fleetpark run --gui`: the run in sumo-gui (traci) is the headless run. Needs a display or xvfb-run."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from fleetpark_cosim.config import load_config
from fleetpark_cosim.run import run_scenario
from fleetpark_cosim.paths import CONFIG_DIR, PROJECT_ROOT

pytestmark = [pytest.mark.sumo,
              pytest.mark.skipif(not os.environ.get("DISPLAY") and shutil.which("xvfb-run") is None,
                                 reason="sumo-gui needs a display (or xvfb-run)")]


def test_a_run_watched_in_sumo_gui_is_the_headless_run(tmp_path: Path) -> None:
    """The run in sumo-gui gives the headless run's results, of both lots of the town with two lots
    (sumo-gui shows the one SUMO, every lot in it)."""
    config = "town_two_lots.toml"
    cfg_path = tmp_path / config
    text = (CONFIG_DIR / config).read_text().replace('"../', f'"{PROJECT_ROOT}/')
    text = text.replace("vehicles = 48", "vehicles = 12").replace('config = "town.toml"',
                                                                  f'config = "{CONFIG_DIR / "town.toml"}"')
    text = text.replace("[scenario]\n", f'[scenario]\nbuild_dir = "{PROJECT_ROOT / "build" / "scenarios"}"\n')
    cfg_path.write_text(text + f'[sumo]\nnet_dir = "{PROJECT_ROOT / "sumo_net"}"\n[maneuvers]\n'
                               f'library = "{PROJECT_ROOT / "maneuver_library" / "paper.json"}"\n')
    cmd = [sys.executable, "-m", "fleetpark_cosim.cli", "run", "--config", str(cfg_path), "--gui",
           "--out", str(tmp_path / "gui")]
    if not os.environ.get("DISPLAY"):
        cmd = ["xvfb-run", "-a", *cmd]
    env = {**os.environ, "PYTHONPATH": str(PROJECT_ROOT)}
    subprocess.run(cmd, check=True, capture_output=True, env=env, timeout=600)
    headless = run_scenario(load_config(cfg_path), tmp_path / "headless")
    gui = json.loads((tmp_path / "gui" / "summary.json").read_text())
    for key in ("mtt_s", "mql", "n_parked", "sim_time_s", "deadlocks"):
        assert gui["results"][key] == headless["results"][key], key
    assert gui["results"]["scenario"]["background"] == headless["results"]["scenario"]["background"]
    folders = [Path()] + [Path("lots") / name for name in headless["results"]["scenario"].get("lots", {})
                          if name != "lot"]
    assert len(folders) == 2
    for folder in folders:
        assert (tmp_path / "gui" / folder / "vehicles.csv").read_text().count("\n") > 6, folder
        for name in ("vehicles.csv", "trips.csv", "spillback.csv"):
            assert (tmp_path / "gui" / folder / name).read_bytes() == \
                (tmp_path / "headless" / folder / name).read_bytes(), folder / name


def test_sumo_gui_opens_the_merged_scenario_and_runs_its_demand(tmp_path: Path) -> None:
    """The merged .sumocfg (fleetpark scenario build) in sumo-gui: the town's demand on the merged
    network, the same trips as SUMO headless on the same file."""
    from fleetpark_cosim.context import context_for
    from fleetpark_cosim.scenario.prepare import prepare_scenario
    from fleetpark_cosim.sumo.binaries import sumo_binary

    cfg = load_config(CONFIG_DIR / "town.toml")
    sumocfg = prepare_scenario(cfg, context_for(cfg).lot).merged.sumocfg
    trips = {}
    for name in ("sumo", "sumo-gui"):
        out = tmp_path / f"{name}.xml"
        cmd = [str(sumo_binary(name)), "-c", str(sumocfg), "--end", "300", "--tripinfo-output", str(out),
               "--no-step-log", "true"]
        if name == "sumo-gui":
            cmd += ["--start", "true", "--quit-on-end", "true"]
            if not os.environ.get("DISPLAY"):
                cmd = ["xvfb-run", "-a", *cmd]
        subprocess.run(cmd, check=True, capture_output=True, timeout=300)
        trips[name] = out.read_text().count("<tripinfo ")
    assert trips["sumo-gui"] == trips["sumo"] > 20
