"""The lot attached to a sample of the network corpus (sumo_net/corpus), each case run as a user
would (`fleetpark run` in a subprocess) and checked by sumo_net/corpus/check.py; and the checker's
own checks on planted data. The whole corpus: benchmarks/bench_networks.py."""

from __future__ import annotations

import importlib.util
import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from fleetpark_cosim.paths import CONFIG_DIR, PROJECT_ROOT
from fleetpark_cosim.sumo.binaries import sumo_binary

sys.path.insert(0, str(PROJECT_ROOT / "sumo_net" / "corpus"))
from check import check_run, demand_count, find_jumps, fleetpark_command, run_case, through_the_lot  # noqa: E402
from make_corpus import write_corpus  # noqa: E402

OSM = PROJECT_ROOT / "sumo_net" / "osm"


# (case, what it covers)
SAMPLE = [
    pytest.param("grid_traffic_light_1lane", id="traffic_lights"),
    pytest.param("sidewalks_crossings_pedestrians", id="sidewalks_crossings"),
    pytest.param("lefthand_grid_tl", id="lefthand"),
    pytest.param("gz_both", id="gz_files"),
    pytest.param("begin_3600", id="begin_3600"),
    pytest.param("demand_bus_flows", id="bus_flows"),
    pytest.param("bikelanes_grid_bicycles", id="bicycles"),
    pytest.param("placement_rot90", id="rotated_placement"),
    pytest.param("example_cross", id="sumo_example"),
    pytest.param("dt_mismatch", id="step_length_refused"),
]
NAMES = [p.values[0] for p in SAMPLE]


@pytest.fixture(scope="module")
def corpus(tmp_path_factory) -> dict[str, Path]:
    folders = write_corpus(tmp_path_factory.mktemp("corpus"), names=NAMES)
    return {f.name: f for f in folders}


@pytest.mark.sumo
@pytest.mark.slow
@pytest.mark.parametrize("name", SAMPLE)
def test_a_corpus_case_runs_as_it_should(name: str, corpus, tmp_path) -> None:
    """The outcome is one the case allows (ok; where a refusal is allowed, one line saying why)."""
    result = run_case(corpus[name], tmp_path, timeout_s=150.0)
    assert result.passed, f"{result.line()} | {' / '.join(result.printed[:3])}"


@pytest.mark.sumo
def test_the_corpus_is_the_same_bytes_on_every_build(tmp_path) -> None:
    """Two builds of the same cases (netgenerate, randomTrips.py, a copied SUMO example) in different
    folders give the same files."""
    names = ["demand_flows", "gz_net", "example_cross"]
    a = write_corpus(tmp_path / "a", names=names)
    b = write_corpus(tmp_path / "b", names=names)
    files = 0
    for fa, fb in zip(a, b):
        for path in sorted(fa.iterdir()):
            assert path.read_bytes() == (fb / path.name).read_bytes(), path.name
            files += 1
    assert files >= 3 * 4 and sorted(p.name for p in a[1].iterdir())[-1] == "net.net.xml.gz"


@pytest.mark.sumo
def test_the_openstreetmap_district_is_rebuilt_byte_for_byte(tmp_path) -> None:
    spec = importlib.util.spec_from_file_location("make_osm", OSM / "make_osm.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    written = module.make_osm(tmp_path)
    assert [p.name for p in written] == ["osm_district.net.xml", "osm_district.rou.xml", "osm_district.ped.rou.xml",
                                         "osm_district.sumocfg"]
    for path in written:
        assert path.read_bytes() == (OSM / path.name).read_bytes(), path.name
    net = written[0].read_text()
    assert net.count('function="crossing"') > 50 and '<tlLogic' in net   # sidewalks, crossings, a signal


@pytest.mark.sumo
@pytest.mark.slow
def test_the_openstreetmap_district_runs(tmp_path) -> None:
    """configs/osm_district.toml as a user runs it: every fleet vehicle parks, no body overlaps, no
    jump, the background counted and arrived (check.py's checks of a run folder)."""
    out = tmp_path / "run"
    done = subprocess.run(fleetpark_command(CONFIG_DIR / "osm_district.toml", out), capture_output=True, text=True,
                          timeout=300)
    assert done.returncode == 0, done.stderr[-500:]
    assert check_run(out) == []
    results = json.loads((out / "summary.json").read_text())["results"]
    assert results["sumo_teleports"] == 0 and results["scenario"]["background"]["persons"]["persons_jammed"] == 0


@pytest.mark.sumo
@pytest.mark.slow
def test_the_openstreetmap_district_alone_runs_its_hour_without_a_teleport() -> None:
    """The district's own demand in SUMO alone for 3600 s: no car waits long enough to be teleported
    and no pedestrian jams (its signal's programs are netconvert's, make_osm.py)."""
    done = subprocess.run([str(sumo_binary("sumo")), "-c", "osm_district.sumocfg", "--end", "3600", "--no-step-log",
                           "--duration-log.statistics"], cwd=OSM, capture_output=True, text=True, timeout=120)
    printed = done.stdout + done.stderr
    assert done.returncode == 0, printed[-500:]
    assert "Teleporting" not in printed and " is jammed" not in printed, printed[-500:]
    assert re.search(r"Vehicles:\n Inserted: 120.*\n Running: 0\n", printed), printed[-500:]


def test_a_sideways_step_is_a_lane_change_and_a_fast_one_a_jump() -> None:
    t = np.round(np.arange(6) * 0.1, 9)
    rows = pd.DataFrame({"t_s": np.concatenate([t, t]), "vehicle_id": ["a"] * 6 + ["b"] * 6,
                         "x": [0, 0.4, 0.8, 1.2, 1.6, 2.0] + [0, 0.4, 0.8, 5.0, 5.4, 5.8],
                         "y": [0, 0, 3.0, 3.0, 3.0, 3.0] + [0] * 6,
                         "heading": [0.0] * 12, "mode": ["outside"] * 6 + ["maneuvering"] * 6})
    jumps = find_jumps(rows, v_max=5.0)
    assert [k for k, _ in jumps] == ["jump", "lane-change jump"]
    assert jumps[0][1].startswith("b moved 4.20 m") and "at t=0.3" in jumps[0][1]
    assert find_jumps(rows[rows.vehicle_id == "a"].iloc[2:], v_max=5.0) == []


def test_the_demand_count_reads_vehicles_trips_flows_and_the_time_window(tmp_path) -> None:
    (tmp_path / "a.rou.xml").write_text(
        '<routes><vehicle id="v" depart="10"><route edges="e"/></vehicle><trip id="t" depart="5000" from="e" to="f"/>'
        '<flow id="f" begin="0" end="100" period="10" from="e" to="f"/>'
        '<person id="p" depart="0"><walk from="e" to="f"/></person></routes>')
    (tmp_path / "b.add.xml").write_text('<additional><flow id="n" begin="0" end="50" number="7" from="e" to="f"/>'
                                        '</additional>')
    cfg = tmp_path / "c.sumocfg"
    cfg.write_text('<configuration><input><net-file value="x.net.xml"/><route-files value="a.rou.xml"/>'
                   '<additional-files value="b.add.xml"/></input><time><end value="3600"/></time></configuration>')
    assert demand_count(cfg) == 1 + 10 + 7          # the trip at 5000 s is after the end; persons are not vehicles
    (tmp_path / "b.add.xml").write_text('<additional><flow id="q" begin="0" end="50" probability="0.1" from="e" '
                                        'to="f"/></additional>')
    assert demand_count(cfg) is None                # by probability: no fixed number


def test_a_background_route_over_a_lot_edge_is_named(tmp_path) -> None:
    cfg = tmp_path / "c.sumocfg"
    cfg.write_text('<configuration><output><vehroute-output value="r.xml"/></output></configuration>')
    (tmp_path / "r.xml").write_text(
        '<routes><vehicle id="v000" depart="1"><route edges="A lot_access approach lot_near"/></vehicle>'
        '<vehicle id="bg1" depart="2"><route edges="A B"/></vehicle>'
        '<vehicle id="bg2" depart="3"><routeDistribution><route edges="A lot_access"/>'
        '<route edges="A lot_access approach lot_far exit lot_egress B"/></routeDistribution></vehicle>'
        '<person id="p1" depart="0"><walk edges="B lot_egress"/></person></routes>')
    found = through_the_lot(cfg, {"v000"})
    assert len(found) == 1 and found[0].startswith("through the lot: 2 background")
    assert "vehicle bg2 via lot_access approach lot_far exit lot_egress" in found[0]
    assert through_the_lot(cfg, {"v000", "bg2", "p1"}) == []
