"""How the lot joins a user's network, with the real SUMO and netconvert: the fleet alone on the
lot's roads, the junction's signal programs kept, a lane that is a route (no lane change, no jump),
the scenario's begin and end, SUMO's own counts of what it loaded, a place found around the
junction, and configs and committed files that stay where they are."""

from __future__ import annotations

import math
import re
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from fleetpark_cosim.config import load_config
from fleetpark_cosim.context import context_for
from fleetpark_cosim.run import run_scenario
from fleetpark_cosim.paths import CONFIG_DIR, PROJECT_ROOT
from fleetpark_cosim.scenario.driveway import driveway_edges
from fleetpark_cosim.scenario.netfile import read_net
from fleetpark_cosim.scenario.placement import placement_problem
from fleetpark_cosim.scenario.prepare import prepare_scenario
from fleetpark_cosim.sumo.network import ensure_network

pytestmark = pytest.mark.sumo
TOWN = CONFIG_DIR / "town.toml"
TOWN_DIR = PROJECT_ROOT / "sumo_net" / "town"


def _town(tmp_path: Path, **overrides):
    """configs/town.toml with its merged networks built below tmp_path."""
    scenario = {"build_dir": str(tmp_path / "build"), **overrides.pop("scenario", {})}
    return load_config(TOWN).with_overrides(scenario=scenario, **overrides)


def _programs(net: Path, tl: str) -> list[tuple[str, str]]:
    root = ET.parse(net).getroot()
    return [(p.attrib["duration"], p.attrib["state"]) for t in root.iter("tlLogic") if t.attrib["id"] == tl
            for p in t.iter("phase")]


def test_the_lots_roads_allow_the_fleet_alone_and_the_junction_keeps_its_signals(tmp_path) -> None:
    cfg = _town(tmp_path)
    prepared = prepare_scenario(cfg, context_for(cfg).lot)
    merged = prepared.merged.net
    root = ET.parse(merged).getroot()
    ours = driveway_edges(context_for(cfg).lot)
    lanes = [ln for e in root.iter("edge") if e.attrib["id"] in ours for ln in e.iter("lane")]
    assert lanes and {ln.attrib.get("allow") for ln in lanes} == {cfg.scenario.fleet_vclass}
    # the street lanes a car may use let the fleet on; nothing else about them changed
    net = read_net(merged)
    assert all(ln.allows(cfg.scenario.fleet_vclass) for e in net.edges.values() if e.edge_id not in ours
               for ln in e.lanes if ln.allows("passenger"))
    # B1's signal program is the town's own, and the lot's links there are not signalised
    assert _programs(merged, "B1") == _programs(TOWN_DIR / "town.net.xml", "B1")
    lot_links = [c for c in root.iter("connection") if c.attrib["from"] in ours or c.attrib["to"] in ours]
    at_b1 = [c for c in lot_links if c.attrib.get("via", "").startswith(":B1_")]
    assert at_b1 and all("tl" not in c.attrib for c in at_b1)


def test_a_signal_program_of_the_users_for_the_junction_still_loads(tmp_path) -> None:
    # the town's own program of B1, with other durations, in an additional file: SUMO loads it with
    # the lot joined (the merged scenario is loaded in SUMO when it is built)
    source = ET.tostring(next(t for t in ET.parse(TOWN_DIR / "town.net.xml").getroot().iter("tlLogic")
                              if t.attrib["id"] == "B1"), encoding="unicode")
    program = re.sub(r'duration="42"', 'duration="30"', source).replace('programID="0"', 'programID="mine"')
    add = tmp_path / "b1.add.xml"
    add.write_text(f"<additional>{program}</additional>\n")
    cfg = load_config(TOWN).with_overrides(scenario={
        "sumocfg": "", "net": str(TOWN_DIR / "town.net.xml"), "routes": [str(TOWN_DIR / "town.rou.xml")],
        "additional": [str(add)], "build_dir": str(tmp_path / "build")},
        arrivals={"vehicles": 8})
    summary = run_scenario(cfg, tmp_path / "run")
    assert summary["results"]["status"] == "completed" and summary["results"]["n_parked"] == 8


def test_a_vehicles_lane_is_its_route_it_never_jumps_sideways(tmp_path) -> None:
    """Every fleet vehicle keeps the lane its access edge led it into: its first pose on the approach
    lies on its lane's centre line, and no step moves a vehicle faster than the fastest it may go."""
    cfg = _town(tmp_path, arrivals={"vehicles": 16, "mean_headway_s": 3.0})
    out = tmp_path / "run"
    run_scenario(cfg, out)
    traj = pd.read_parquet(out / "trajectories.parquet").sort_values(["vehicle_id", "t_s"])
    vehicles = pd.read_csv(out / "vehicles.csv").set_index("vehicle_id")
    first = traj.groupby("vehicle_id").first()
    lane_y = {"inner": 1.5, "outer": -1.5}   # the approach's lanes in the lot's frame (docs/sumo.md)
    assert all(abs(first.loc[v, "y"] - lane_y[vehicles.loc[v, "lane"]]) < 1e-6 for v in first.index)
    step = np.hypot(traj.groupby("vehicle_id").x.diff(), traj.groupby("vehicle_id").y.diff()).dropna()
    fastest = max(cfg.scenario.access_speed_mps, cfg.timing.v_ref_mps, 5.1)   # 5.1 m/s: a maneuver's sample
    assert step.max() <= fastest * cfg.timing.dt_s + 1e-3


def test_the_run_begins_and_ends_with_the_scenario(tmp_path) -> None:
    cfg_path = tmp_path / "town.sumocfg"
    text = (TOWN_DIR / "town.sumocfg").read_text().replace('value="town.', f'value="{TOWN_DIR}/town.')
    cfg_path.write_text(text.replace("<time>", '<time>\n        <begin value="600"/>\n        <end value="950"/>'))
    cfg = _town(tmp_path, scenario={"sumocfg": str(cfg_path), "compare_no_fleet": False},
                arrivals={"vehicles": 12})
    out = tmp_path / "run"
    summary = run_scenario(cfg, out)
    r = summary["results"]
    assert r["status"] == "completed" and r["n_parked"] == 12
    assert r["sim_time_s"] == pytest.approx(350.0)   # to the scenario's end, where its traffic was cut
    assert summary["settings"]["scenario"]["begin_s"] == 600.0
    trips = pd.read_csv(out / "trips.csv")
    assert trips.depart_s.min() >= 600.0   # arrivals drawn from the begin on
    bg = r["scenario"]["background"]
    assert bg["loaded"] < 225 and bg["arrived"] < bg["loaded"]   # trips before the begin never loaded,
                                                                 # and some still drove at the end


def test_the_background_is_counted_as_sumo_loaded_it_by_class(tmp_path) -> None:
    # flows (with a period, not a number) of buses, and pedestrians: SUMO's own counts
    routes = tmp_path / "more.rou.xml"
    routes.write_text('<routes><vType id="bus" vClass="bus"/>'
                      '<flow id="b" type="bus" begin="0" end="300" period="30" from="A0B0" to="D3C3"/>'
                      '<person id="p0" depart="5"><walk from="A0B0" to="B0C0"/></person></routes>\n')
    cfg = load_config(TOWN).with_overrides(scenario={
        "sumocfg": "", "net": str(TOWN_DIR / "town.net.xml"),
        "routes": [str(TOWN_DIR / "town.rou.xml"), str(routes)], "build_dir": str(tmp_path / "build"),
        "compare_no_fleet": False}, arrivals={"vehicles": 8})
    bg = run_scenario(cfg, tmp_path / "run")["results"]["scenario"]["background"]
    assert bg["by_class"]["bus"]["loaded"] == 10 and bg["by_class"]["passenger"]["loaded"] == 225
    assert bg["loaded"] == 235 and sum(c["arrived"] for c in bg["by_class"].values()) == bg["arrived"]
    assert bg["persons"]["persons_loaded"] == 1


def test_the_default_placement_is_a_free_place_found_around_the_junction(tmp_path) -> None:
    cfg = _town(tmp_path)
    lot = context_for(cfg).lot
    prepared = prepare_scenario(cfg, lot)
    frame = prepared.merged.frame
    assert prepared.merged.auto_placed
    net = read_net(TOWN_DIR / "town.net.xml")
    assert placement_problem(cfg, lot, net, frame, "B1") is None
    # nearer to the junction than the search's clearance allows, the same turn: not free
    jx, jy = net.junctions["B1"]
    closer = type(frame)(jx + (frame.x_m - jx) * 0.8, jy + (frame.y_m - jy) * 0.8, frame.rotation_deg)
    assert placement_problem(cfg, lot, net, closer, "B1") is not None
    # the search's answer is cached beside the merged networks: the same place the second time
    assert prepare_scenario(cfg, lot).merged.frame == frame
    assert math.isfinite(frame.x_m)


def test_a_config_copied_anywhere_runs_and_no_committed_file_is_written(tmp_path) -> None:
    text = TOWN.read_text().replace('sumocfg = "../sumo_net/town/town.sumocfg"',
                                    f'sumocfg = "{TOWN_DIR / "town.sumocfg"}"\nbuild_dir = "{tmp_path / "build"}"')
    text = text.replace('out_dir = "../logs/town"', f'out_dir = "{tmp_path / "logs"}"')
    here = tmp_path / "elsewhere"
    here.mkdir()
    (here / "mine.toml").write_text(text.replace("vehicles = 48", "vehicles = 4"))
    cfg = load_config(here / "mine.toml")
    assert cfg.resolve_path(cfg.maneuvers.library) == PROJECT_ROOT / "maneuver_library" / "paper.json"
    assert run_scenario(cfg, tmp_path / "run")["results"]["n_parked"] == 4
    # a lot network for other inputs goes to the cache: the committed network is never rewritten
    committed = PROJECT_ROOT / "sumo_net" / "lot.net.xml"
    before = committed.read_bytes()
    paper = load_config(CONFIG_DIR / "paper.toml")
    other = paper.with_overrides(sumo={"min_gap_m": 2.0, "net_cache_dir": str(tmp_path / "nets")})
    files = ensure_network(other, context_for(paper).lot)
    assert files.directory.parent == tmp_path / "nets" and files.net.is_file()
    assert committed.read_bytes() == before
    shutil.rmtree(tmp_path / "nets")
