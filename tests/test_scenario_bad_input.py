"""Bad [scenario] input through the real command line: one line naming the value, exit code 2, no
run started and nothing written."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

from fleetpark_cosim.cli import main
from fleetpark_cosim.paths import CONFIG_DIR, PROJECT_ROOT
from fleetpark_cosim.scenario import cosim as street_cosim
from fleetpark_cosim.sumo.binaries import sumo_binary

TOWN_NET = PROJECT_ROOT / "sumo_net" / "town" / "town.net.xml"
TOWN_ROUTES = PROJECT_ROOT / "sumo_net" / "town" / "town.rou.xml"


@pytest.fixture(autouse=True)
def no_simulation(monkeypatch: pytest.MonkeyPatch) -> None:
    def refuse(*args, **kwargs):
        raise AssertionError("a run started despite the bad input")
    monkeypatch.setattr(street_cosim, "run_together", refuse)


def _config(tmp_path: Path, scenario: str) -> Path:
    text = (CONFIG_DIR / "town.toml").read_text()
    head = text.split("[scenario]")[0].replace('"../', f'"{CONFIG_DIR.parent}/')
    path = tmp_path / "bad.toml"
    path.write_text(head.replace("[run]", "") + "[scenario]\n" + scenario + f'\nbuild_dir = "{tmp_path / "build"}"\n'
                    + f'[run]\nout_dir = "{tmp_path / "logs"}"\n'
                    + f'[maneuvers]\nlibrary = "{PROJECT_ROOT / "maneuver_library" / "paper.json"}"\n'
                    + f'[sumo]\nnet_dir = "{PROJECT_ROOT / "sumo_net"}"\n')
    return path


def _one_way_street(tmp_path: Path) -> Path:
    """A one-way street e01 -> n1 -> e12 (netconvert): through junction n1, no way back."""
    (tmp_path / "n.nod.xml").write_text('<nodes><node id="n0" x="0" y="0"/><node id="n1" x="200" y="0"/>'
                                        '<node id="n2" x="400" y="0"/></nodes>')
    (tmp_path / "n.edg.xml").write_text('<edges><edge id="e01" from="n0" to="n1" numLanes="1"/>'
                                        '<edge id="e12" from="n1" to="n2" numLanes="1"/></edges>')
    subprocess.run([str(sumo_binary("netconvert")), "-n", "n.nod.xml", "-e", "n.edg.xml", "-o", "n.net.xml"],
                   cwd=tmp_path, check=True, capture_output=True)
    return tmp_path / "n.net.xml"


def _refused(tmp_path: Path, scenario: str, capsys: pytest.CaptureFixture[str]) -> str:
    out = tmp_path / "run"
    code = main(["run", "--config", str(_config(tmp_path, scenario)), "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("fleetpark: error: "), err
    assert not out.exists() and not (tmp_path / "logs").exists()
    return lines[0]


def test_a_junction_that_does_not_exist(tmp_path, capsys) -> None:
    line = _refused(tmp_path, f'net = "{TOWN_NET}"\njunction = "Z9"', capsys)
    assert "scenario.junction" in line and "'Z9'" in line


def test_an_origin_edge_that_does_not_exist(tmp_path, capsys) -> None:
    line = _refused(tmp_path, f'net = "{TOWN_NET}"\njunction = "B1"\norigins = [{{ edge = "nowhere" }}]', capsys)
    assert "scenario.origins[0].edge" in line and "'nowhere'" in line


def test_a_lot_placed_over_the_streets(tmp_path, capsys) -> None:
    # the lot's origin 10 m above the street B1-C1 (y = 200): its near row reaches down across it
    line = _refused(tmp_path, f'net = "{TOWN_NET}"\njunction = "B1"\nplacement = [330.0, 205.0, 0.0]', capsys)
    assert "scenario.placement" in line and "over the street" in line


def test_no_route_from_an_origin_to_the_lot(tmp_path, capsys) -> None:
    # a one-way street through the junction: from its second half nothing leads back to the lot
    net = _one_way_street(tmp_path)
    line = _refused(tmp_path, f'net = "{net}"\njunction = "n1"\n'
                              f'origins = [{{ edge = "e01" }}, {{ edge = "e12" }}]', capsys)
    assert "scenario.origins[1].edge" in line and "no route from 'e12'" in line


def test_route_files_that_do_not_load(tmp_path, capsys) -> None:
    broken = tmp_path / "broken.rou.xml"
    broken.write_text("<routes><vehicle id='a' depart='0'><route edges='A0B0 B0B1'/></vehicle>")
    line = _refused(tmp_path, f'net = "{TOWN_NET}"\nroutes = ["{broken}"]\njunction = "B1"', capsys)
    assert "scenario.routes" in line and "broken.rou.xml" in line
    unknown = tmp_path / "unknown.rou.xml"
    unknown.write_text("<routes><vehicle id='a' depart='0'><route edges='A0B0 nowhere'/></vehicle></routes>")
    line = _refused(tmp_path, f'net = "{TOWN_NET}"\nroutes = ["{unknown}"]\njunction = "B1"', capsys)
    assert "scenario.routes" in line and "'nowhere'" in line


def test_a_missing_net_file(tmp_path, capsys) -> None:
    line = _refused(tmp_path, f'net = "{tmp_path / "none.net.xml"}"\njunction = "B1"', capsys)
    assert "scenario.net" in line and "none.net.xml" in line


def test_neither_or_both_of_sumocfg_and_net(tmp_path, capsys) -> None:
    line = _refused(tmp_path, 'junction = "B1"', capsys)
    assert "scenario.sumocfg or scenario.net" in line


def test_access_and_egress_roads_that_would_cross_a_street(tmp_path, capsys) -> None:
    # the lot placed in the block after the next east of its junction: its roads would run across the
    # street x = 400
    line = _refused(tmp_path, f'net = "{TOWN_NET}"\njunction = "B1"\nplacement = [520.0, 230.0, 0.0]', capsys)
    assert "scenario.placement" in line and "crosses or touches the street edge" in line


def test_a_further_lot_at_a_junction_that_does_not_exist(tmp_path, capsys) -> None:
    more = f'more_lots = [{{ name = "east", config = "{CONFIG_DIR / "town.toml"}", junction = "Q7" }}]'
    line = _refused(tmp_path, f'net = "{TOWN_NET}"\njunction = "B1"\n{more}', capsys)
    assert "scenario.more_lots[0].junction" in line and "'Q7'" in line


def test_a_further_lot_placed_over_the_streets(tmp_path, capsys) -> None:
    # turned by 90 degrees just right of the street B1-B2 (x = 200): its rows reach across it
    more = (f'more_lots = [{{ name = "east", config = "{CONFIG_DIR / "town.toml"}", junction = "B1", '
            f'placement = [205.0, 300.0, 90.0] }}]')
    line = _refused(tmp_path, f'net = "{TOWN_NET}"\njunction = "B1"\n{more}', capsys)
    assert "scenario.more_lots[0].placement" in line and "over the street" in line


def test_two_lots_on_top_of_each_other(tmp_path, capsys) -> None:
    here = "placement = [320.0, 240.0, 0.0]"   # a free place up and right of B1
    more = f'more_lots = [{{ name = "twin", config = "{CONFIG_DIR / "town.toml"}", junction = "B1", {here} }}]'
    line = _refused(tmp_path, f'net = "{TOWN_NET}"\njunction = "B1"\n{here}\n{more}', capsys)
    assert "scenario.more_lots[0].placement" in line and "overlaps" in line


def _leaving_config(tmp_path: Path, scenario: str) -> Path:
    path = _config(tmp_path, scenario)
    near = "".join(f'{{ section = "near", X = {x}, Y = {y} }}, ' for x in (0, 1) for y in (0, 1))
    text = path.read_text().replace('{ section = "far", X = 21, Y = 1 },', '{ section = "far", X = 21, Y = 1 }, ' + near)
    path.write_text(text + '[demand]\nstay = "fixed"\nstay_mean_s = 600.0\n'
                    f'[departures]\nexit_library = "{PROJECT_ROOT / "maneuver_library" / "paper_exits.json"}"\n')
    return path


def _refused_path(path: Path, capsys: pytest.CaptureFixture[str], tmp_path: Path) -> str:
    out = tmp_path / "run"
    code = main(["run", "--config", str(path), "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1 and not out.exists(), err
    return err


def test_a_destination_edge_that_does_not_exist(tmp_path, capsys) -> None:
    path = _leaving_config(tmp_path, f'net = "{TOWN_NET}"\njunction = "B1"\n'
                                     f'destinations = [{{ edge = "A0B0" }}, {{ edge = "nowhere" }}]')
    err = _refused_path(path, capsys, tmp_path)
    assert "scenario.destinations[1].edge" in err and "'nowhere'" in err


def test_a_destination_weight_that_is_not_positive(tmp_path, capsys) -> None:
    path = _leaving_config(tmp_path, f'net = "{TOWN_NET}"\njunction = "B1"\n'
                                     f'destinations = [{{ edge = "A0B0", weight = 0.0 }}]')
    err = _refused_path(path, capsys, tmp_path)
    assert "scenario.destinations[0].weight" in err


def test_no_route_from_the_lot_to_a_destination(tmp_path, capsys) -> None:
    # a one-way street through the junction: its first half leads to the lot, but nothing leads back
    net = _one_way_street(tmp_path)
    path = _leaving_config(tmp_path, f'net = "{net}"\njunction = "n1"\n'
                                     f'origins = [{{ edge = "e01" }}]')
    err = _refused_path(path, capsys, tmp_path)  # back to the origin e01: no way there from the lot
    assert "scenario.destinations" in err and "'e01'" in err
    path = _leaving_config(tmp_path, f'net = "{net}"\njunction = "n1"\n'
                                     f'origins = [{{ edge = "e01" }}]\ndestinations = [{{ edge = "e01" }}]')
    err = _refused_path(path, capsys, tmp_path)
    assert "scenario.destinations[0].edge" in err and "no route" in err


def test_a_build_dir_that_is_a_file(tmp_path, capsys) -> None:
    path = _config(tmp_path, f'net = "{TOWN_NET}"\njunction = "B1"')
    notes = tmp_path / "notes.txt"
    notes.write_text("not a folder\n")
    path.write_text(path.read_text().replace(f'build_dir = "{tmp_path / "build"}"', f'build_dir = "{notes}"'))
    err = _refused_path(path, capsys, tmp_path)
    assert f"scenario.build_dir: {notes} is a file, not a folder" in err


def test_a_sumocfg_that_is_a_folder(tmp_path, capsys) -> None:
    folder = tmp_path / "town.sumocfg"
    folder.mkdir()
    line = _refused(tmp_path, f'sumocfg = "{folder}"\njunction = "B1"', capsys)
    assert f"scenario.sumocfg: {folder} is a folder, not a file" in line


@pytest.mark.parametrize("flags, message", [
    (["--out", "{tmp}"], "--out: {tmp} is a folder; give the PNG file to write"),
    (["--out", "{tmp}/town.txt"], "--out: {tmp}/town.txt is not a .png file; give the PNG file to write"),
    (["--out", "{tmp}/town.png", "--run", "{tmp}/no_run"], "--run: {tmp}/no_run is not a run folder (no summary.json)"),
])
def test_scenario_picture_with_a_bad_out_or_run(tmp_path, capsys, flags, message) -> None:
    build = tmp_path / "build"
    path = _config(tmp_path, f'net = "{TOWN_NET}"\njunction = "B1"')
    code = main(["scenario", "picture", "--config", str(path), *(f.format(tmp=tmp_path) for f in flags)])
    err = capsys.readouterr().err
    assert code == 2 and err.strip() == "fleetpark: error: " + message.format(tmp=tmp_path), err
    assert not build.exists() and not (tmp_path / "town.png").exists()  # checked before the network is built


def test_a_network_whose_ids_are_the_lots_own(tmp_path, capsys) -> None:
    # the one-way street with its first edge renamed "approach", an edge id the lot's network takes
    net = _one_way_street(tmp_path)
    net.write_text(net.read_text().replace('"e01', '"approach').replace(':e01', ':approach'))
    line = _refused(tmp_path, f'net = "{net}"\njunction = "n1"\norigins = [{{ edge = "approach" }}]', capsys)
    assert "scenario.net" in line and "edge named 'approach'" in line and "rename it" in line


def test_a_scenario_sumo_cannot_load_is_refused_with_sumos_message(tmp_path, capsys) -> None:
    # a bus stop on a lane the network lacks: SUMO refuses the merged scenario when it is built
    add = tmp_path / "stops.add.xml"
    add.write_text('<additional><busStop id="s" lane="nowhere_0" startPos="0" endPos="10"/></additional>\n')
    line = _refused(tmp_path, f'net = "{TOWN_NET}"\nroutes = ["{TOWN_ROUTES}"]\nadditional = ["{add}"]\n'
                    f'junction = "B1"', capsys)
    assert "SUMO cannot load the merged scenario" in line and "merged.sumocfg" in line and "nowhere_0" in line


def test_a_vehicle_type_of_the_users_with_the_fleets_class(tmp_path, capsys) -> None:
    routes = tmp_path / "taxis.rou.xml"
    routes.write_text('<routes><vType id="taxi" vClass="custom1"/></routes>\n')
    line = _refused(tmp_path, f'net = "{TOWN_NET}"\nroutes = ["{routes}"]\njunction = "B1"', capsys)
    assert "scenario.fleet_vclass" in line and "'taxi'" in line


def test_a_gzipped_file_that_is_not_xml(tmp_path, capsys) -> None:
    import gzip

    broken = tmp_path / "broken.rou.xml.gz"
    broken.write_bytes(gzip.compress(b"<routes><vehicle id='a'"))
    line = _refused(tmp_path, f'net = "{TOWN_NET}"\nroutes = ["{broken}"]\njunction = "B1"', capsys)
    assert "scenario.routes" in line and "broken.rou.xml.gz is not valid XML" in line


def test_without_origins_the_fringe_edges_that_reach_the_lot_are_the_origins(tmp_path) -> None:
    """No origins given: the fringe edges from which the fleet reaches the lot, not a refusal for
    one that cannot (a dead end from the network's edge that leads nowhere near the lot)."""
    from fleetpark_cosim.config import load_config
    from fleetpark_cosim.context import context_for
    from fleetpark_cosim.scenario.netfile import read_net
    from fleetpark_cosim.scenario.prepare import prepare_scenario

    # a junction n1 with a street in from the west (e01) and out to the east and south; from the
    # north edge a dead end (e45) that reaches no other street
    (tmp_path / "n.nod.xml").write_text(
        '<nodes><node id="n0" x="0" y="200"/><node id="n1" x="200" y="200"/><node id="n2" x="400" y="200"/>'
        '<node id="n3" x="200" y="0"/><node id="n4" x="200" y="400"/><node id="n5" x="60" y="330"/></nodes>')
    (tmp_path / "n.edg.xml").write_text(
        '<edges><edge id="e01" from="n0" to="n1" numLanes="1"/><edge id="e12" from="n1" to="n2" numLanes="1"/>'
        '<edge id="e13" from="n1" to="n3" numLanes="1"/><edge id="e45" from="n4" to="n5" numLanes="1"/></edges>')
    subprocess.run([str(sumo_binary("netconvert")), "-n", "n.nod.xml", "-e", "n.edg.xml", "-o", "n.net.xml"],
                   cwd=tmp_path, check=True, capture_output=True)
    net = tmp_path / "n.net.xml"
    assert read_net(net).fringe_edges("passenger") == ["e01", "e45"]
    cfg = load_config(_config(tmp_path, f'net = "{net}"\njunction = "n1"'))
    prepared = prepare_scenario(cfg, context_for(cfg).lot)
    assert [edge for edge, _ in prepared.lot_origins[0]] == ["e01"]
