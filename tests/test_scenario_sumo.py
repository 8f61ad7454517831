"""The lot inside the bundled town (configs/town.toml, configs/town_heavy.toml), with the real SUMO."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

import pandas as pd
import pytest

from bodies import overlaps_in_run
from fleetpark_cosim.config import load_config
from fleetpark_cosim.context import context_for
from fleetpark_cosim.run import run_scenario
from fleetpark_cosim.paths import CONFIG_DIR, PROJECT_ROOT
from fleetpark_cosim.scenario.cosim import StreetCoSimulation, run_together
from fleetpark_cosim.scenario.reference import run_background_only
from fleetpark_cosim.scenario.merge import lot_route
from fleetpark_cosim.scenario.prepare import prepare_scenario
from fleetpark_cosim.sumo.convert import pose_to_sumo

pytestmark = pytest.mark.sumo
TOWN = CONFIG_DIR / "town.toml"
HEAVY = CONFIG_DIR / "town_heavy.toml"
ROUTES = PROJECT_ROOT / "sumo_net" / "town" / "town.rou.xml"


def _background_routes() -> dict[str, list[str]]:
    return {v.attrib["id"]: v.find("route").attrib["edges"].split()
            for v in ET.parse(ROUTES).getroot().iter("vehicle")}


@pytest.fixture(scope="module")
def town_run(tmp_path_factory) -> tuple[dict, Path]:
    out = tmp_path_factory.mktemp("town") / "run"
    return run_scenario(load_config(TOWN), out), out


@pytest.fixture(scope="module")
def heavy_run(tmp_path_factory) -> tuple[dict, Path]:
    out = tmp_path_factory.mktemp("heavy") / "run"
    return run_scenario(load_config(HEAVY), out), out


def test_in_the_town_every_fleet_vehicle_parks_and_the_background_arrives(town_run) -> None:
    summary, out = town_run
    r = summary["results"]
    assert r["status"] == "completed" and r["n_parked"] == r["n_vehicles"] == 48
    bg = r["scenario"]["background"]
    assert bg["loaded"] == len(_background_routes()) and bg["arrived"] == bg["loaded"]
    assert r["sumo_teleports"] == 0 and r["sumo_collisions"] == 0
    trips = pd.read_csv(out / "trips.csv")
    # a trip from the origin is the street part plus the lot part, and the street part took time
    assert (trips.street_s > 0).all()
    assert ((trips.parked_s - trips.depart_s) - trips.trip_s).abs().max() < 1e-6
    vehicles = pd.read_csv(out / "vehicles.csv")
    assert (vehicles.arrival_s == trips.arrival_s).all()   # task time starts at the approach


def test_in_the_town_no_two_bodies_overlap(town_run) -> None:
    _, out = town_run
    pairs, checked = overlaps_in_run(out)
    assert checked > 0 and pairs == []


def test_a_background_vehicle_past_the_lots_junction_is_never_taken_over(tmp_path) -> None:
    cfg = load_config(TOWN)
    ctx = context_for(cfg)
    sim = StreetCoSimulation(cfg, ctx, prepare_scenario(cfg, ctx.lot), detailed=False)
    taken: list[str] = []
    seen_at_junction: set[str] = set()
    into_b1 = {e.edge_id for e in sim.prepared.user_net.edges.values() if e.to_node == "B1"}
    step = sim.step

    def watched_step() -> bool:
        stalled = step()
        for edge in into_b1:
            seen_at_junction.update(v for v in sim.streets.on_edge(edge) if v not in sim.vehicles)
        return stalled

    sim.step = watched_step
    attach = sim.attach

    def watched_attach(adapter, road):
        take_over = adapter.take_over
        adapter.take_over = lambda vid: (taken.append(vid), take_over(vid))[1]
        attach(adapter, road)

    sim.attach = watched_attach
    run_together([sim])
    assert len(seen_at_junction) > 50          # background traffic drove through the lot's junction ...
    assert sorted(taken) == sorted(sim.vehicles)  # ... and only the fleet was taken over, each vehicle once


def test_heavy_demand_spills_the_queue_into_the_town_and_slows_its_traffic(heavy_run) -> None:
    summary, out = heavy_run
    r = summary["results"]
    assert r["status"] == "completed" and r["n_parked"] == 48
    cfg = load_config(HEAVY)
    lot_edges = set(lot_route(context_for(cfg).lot))
    spill = pd.read_csv(out / "spillback.csv").fillna("")
    streets = {e for edges in spill.edges for e in edges.split()} - lot_edges
    assert streets and set(r["scenario"]["queue_edges"]) - lot_edges == streets
    # past the approach and the access road
    access_m = cfg.lot.approach_length_m + 20.0
    assert r["scenario"]["max_queue_m"] > access_m
    # the town's vehicles that use a street the queue reached, with and without the fleet
    ctx = context_for(cfg)
    _, alone, _ = run_background_only(cfg, ctx, prepare_scenario(cfg, ctx.lot))
    with_fleet = pd.read_csv(out / "background.csv").set_index("vehicle_id")
    alone = alone.set_index("vehicle_id")
    ids = [v for v, edges in _background_routes().items() if streets & set(edges)]
    assert len(ids) > 30
    slower = with_fleet.loc[ids].duration_s.mean() - alone.loc[ids].duration_s.mean()
    assert slower > 2.0, slower
    assert r["scenario"]["lot_cost"]["extra_mean_time_loss_s"] > 0


def test_a_turned_and_shifted_lot_is_where_the_controller_has_it(tmp_path) -> None:
    """SUMO's pose of every controlled vehicle, in the network's coordinates, is the controller's
    pose of the step before (applied by SUMO's next step) moved by the lot's frame."""
    cfg = load_config(TOWN).with_overrides(scenario={"placement": [310.0, 285.0, 30.0]},
                                           arrivals={"vehicles": 12}, timing={"max_sim_time_s": 600.0})
    ctx = context_for(cfg)
    prepared = prepare_scenario(cfg, ctx.lot)
    frame = prepared.merged.frame
    assert frame.rotation_deg == 30.0
    sim = StreetCoSimulation(cfg, ctx, prepared, detailed=False)
    shape = cfg.vehicle.shape
    sent: dict[str, tuple[float, float, float]] = {}
    worst = [0.0, 0.0]
    compared = [0]
    step = sim.step

    def checked_step() -> bool:
        stalled = step()
        api = sim.bridge.api
        on_road = set(api.vehicle.getIDList())
        for vid, (x, y, angle) in sent.items():
            if vid in on_road and sim.bridge.state_of(vid).name in ("PLACED", "ON_LANE", "CRUISING"):
                nx, ny, na = frame.sumo_to_net(x, y, angle)
                sx, sy = api.vehicle.getPosition(vid)
                worst[0] = max(worst[0], math.hypot(sx - nx, sy - ny))
                worst[1] = max(worst[1], abs((api.vehicle.getAngle(vid) - na + 180.0) % 360.0 - 180.0))
                compared[0] += 1
        sent.clear()
        for agent in sim.controller.agents:
            sent[agent.vehicle_id] = pose_to_sumo(agent.pose(), shape)
        return stalled

    sim.step = checked_step
    sim.run()
    assert sim.n_parked == 12
    assert compared[0] > 1000
    assert worst[0] < 1e-3 and worst[1] < 0.01, worst   # the nets' 0.1 mm coordinates


def test_vehicles_of_the_users_demand_bound_for_the_lot_join_the_fleet_and_park(tmp_path) -> None:
    """A named vType, and a trip with a stop at one of the lot's parkingAreas."""
    extra = tmp_path / "bound.rou.xml"
    extra.write_text("""<routes>
    <vType id="resident" length="4.7" width="2.0"/>
    <vehicle id="res0" type="resident" depart="20"><route edges="A0B0 B0C0 C0C1"/></vehicle>
    <vehicle id="res1" type="resident" depart="60"><route edges="D3C3 C3C2 C2B2"/></vehicle>
    <trip id="guest0" depart="100" from="A3B3" to="lot_far"><stop parkingArea="pa_far_0" duration="600"/></trip>
</routes>
""")
    cfg = load_config(TOWN).with_overrides(
        arrivals={"vehicles": 10},
        scenario={"sumocfg": "", "net": str(ROUTES.with_name("town.net.xml")), "routes": [str(ROUTES), str(extra)],
                  "fleet_vtypes": ["resident"], "compare_no_fleet": False})
    summary = run_scenario(cfg, tmp_path / "run")
    r = summary["results"]
    assert r["status"] == "completed" and r["n_parked"] == r["n_vehicles"] == 13
    trips = pd.read_csv(tmp_path / "run" / "trips.csv").set_index("vehicle_id")
    assert trips.loc[["res0", "res1", "guest0"], "parked_s"].notna().all()
    assert trips.loc["guest0", "origin"] == "A3B3"
    assert r["scenario"]["background"]["arrived"] == r["scenario"]["background"]["loaded"] == len(_background_routes())


def test_two_lots_in_the_town_each_park_their_part_of_the_fleet(tmp_path) -> None:
    """configs/town_two_lots.toml: the paper's lot at B1 and another at C2, one SUMO, two controllers."""
    out = tmp_path / "run"
    summary = run_scenario(load_config(CONFIG_DIR / "town_two_lots.toml"), out)
    r = summary["results"]
    lots = r["scenario"]["lots"]
    assert set(lots) == {"lot", "east"} and lots["east"]["junction"] == "C2"
    assert sum(x["n_vehicles"] for x in lots.values()) == 48
    assert all(x["status"] == "completed" and x["n_parked"] == x["n_vehicles"] == 24 for x in lots.values())
    assert r["sumo_teleports"] == 0 and r["sumo_collisions"] == 0
    bg = r["scenario"]["background"]
    assert bg["arrived"] == bg["loaded"] == len(_background_routes())
    for folder, prefix in ((out, "v"), (out / "lots" / "east", "east_v")):
        vehicles = pd.read_csv(folder / "vehicles.csv")
        assert len(vehicles) == 24 and vehicles.vehicle_id.str.startswith(prefix).all()
        assert vehicles.parked_s.notna().all()
        pairs, checked = overlaps_in_run(folder)
        assert checked > 0 and pairs == []
    # the second lot's fleet took the streets to C2, the first's to B1: their trips differ
    trips = pd.read_csv(out / "lots" / "east" / "trips.csv")
    assert (trips.street_s > 0).all()


def test_with_two_lots_a_trip_to_a_lots_parking_area_joins_that_lot(tmp_path) -> None:
    extra = tmp_path / "bound.rou.xml"
    extra.write_text("""<routes>
    <trip id="guestE" depart="100" from="A3B3" to="east_lot_far"><stop parkingArea="east_pa_far_0" duration="600"/></trip>
    <trip id="guestW" depart="120" from="A3B3" to="lot_far"><stop parkingArea="pa_far_0" duration="600"/></trip>
</routes>
""")
    cfg = load_config(CONFIG_DIR / "town_two_lots.toml").with_overrides(
        arrivals={"vehicles": 10},
        scenario={"sumocfg": "", "net": str(ROUTES.with_name("town.net.xml")), "routes": [str(ROUTES), str(extra)],
                  "compare_no_fleet": False})
    out = tmp_path / "run"
    lots = run_scenario(cfg, out)["results"]["scenario"]["lots"]
    assert all(x["n_parked"] == x["n_vehicles"] == 6 for x in lots.values())
    assert "guestW" in set(pd.read_csv(out / "trips.csv").vehicle_id)
    assert "guestE" in set(pd.read_csv(out / "lots" / "east" / "trips.csv").vehicle_id)


def test_with_one_lane_open_every_fleet_vehicle_queues_and_enters_on_it(tmp_path) -> None:
    cfg = load_config(TOWN).with_overrides(policy={"lanes": 1}, scenario={"compare_no_fleet": False})
    r = run_scenario(cfg, tmp_path / "run")["results"]
    assert r["status"] == "completed" and r["n_parked"] == 48
    vehicles = pd.read_csv(tmp_path / "run" / "vehicles.csv")
    assert (vehicles.lane == cfg.policy.one_lane).all()
