"""Vehicles that leave the lot inside the town (configs/town_day.toml), with the real SUMO: each
drives from the lot's exit road through the streets to its destination."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest

from bodies import overlaps_in_run
from fleetpark_cosim.cli import main
from fleetpark_cosim.config import load_config
from fleetpark_cosim.context import context_for
from fleetpark_cosim.run import run_scenario
from fleetpark_cosim.paths import CONFIG_DIR
from fleetpark_cosim.scenario.cosim import StreetCoSimulation
from fleetpark_cosim.scenario.prepare import prepare_scenario

pytestmark = pytest.mark.sumo
TOWN_DAY = CONFIG_DIR / "town_day.toml"


@pytest.fixture(scope="module")
def day_run(tmp_path_factory) -> tuple[dict, Path]:
    """`fleetpark run --config configs/town_day.toml`, headless, as a user runs it."""
    out = tmp_path_factory.mktemp("town_day") / "run"
    assert main(["run", "--config", str(TOWN_DAY), "--out", str(out)]) == 0
    return json.loads((out / "summary.json").read_text()), out


def _left(trips: pd.DataFrame) -> pd.DataFrame:
    return trips[trips.request_s.notna()]


def test_every_vehicle_that_asked_to_leave_reaches_its_destination_in_the_town(day_run) -> None:
    summary, out = day_run
    r = summary["results"]
    assert r["status"] == "completed" and r["n_parked"] == r["n_vehicles"]
    assert r["n_departure_requests"] > 40 and r["n_left"] == r["n_departure_requests"]
    trips = pd.read_csv(out / "trips.csv")
    left = _left(trips)
    assert len(left) == r["n_departure_requests"]
    assert left.outlet_s.notna().all() and (left.outlet_s > left.request_s).all()
    # SUMO inserted each on the exit road when it was handed over, and its arrived list had it later
    assert (left.sumo_depart_s >= left.outlet_s - 1e-9).all()
    assert left.destination_s.notna().all() and (left.trip_out_s > 0).all()
    # SUMO's tripinfo: the trip out ended on the vehicle's destination edge
    assert (left.arrival_edge == left.destination).all()
    sc = r["scenario"]
    assert sc["n_reached_destination"] == sc["n_handed_to_streets"] == len(left)
    assert sc["n_inserted_late"] == ((left.sumo_depart_s > left.outlet_s + 1e-6).sum()) == 0
    assert sc["mean_trip_out_s"] == pytest.approx(left.trip_out_s.mean(), abs=1e-6)
    # by default an arrival drives back to the edge it came from; vehicles parked at the start to an origin
    arrivals = left[left.origin.notna()]
    assert len(arrivals) > 0 and (arrivals.destination == arrivals.origin).all()
    origins = {o.edge for o in load_config(TOWN_DAY).scenario.origins}
    assert set(left[left.origin.isna()].destination) <= origins


def test_in_the_town_day_no_teleport_and_the_background_arrives(day_run) -> None:
    summary, _ = day_run
    r = summary["results"]
    assert r["sumo_teleports"] == 0 and r["sumo_collisions"] == 0
    bg = r["scenario"]["background"]
    assert bg["arrived"] == bg["loaded"] == 225
    # the reference is the background alone: the same vehicles
    assert r["scenario"]["background_no_fleet"]["arrived"] == 225


def test_in_the_town_day_no_two_bodies_overlap(day_run) -> None:
    _, out = day_run
    pairs, checked = overlaps_in_run(out)
    assert checked > 0 and pairs == []


def test_destinations_and_a_schedule_that_outlasts_the_arrivals(tmp_path) -> None:
    """Five arrivals park within minutes and the town's traffic is gone after about 20 minutes, but the
    vehicles parked at the start ask to leave for 40: the run goes on until the last of them reached
    its destination, the one edge of scenario.destinations."""
    base = load_config(TOWN_DAY)
    sc = {"destinations": [{"edge": "B3C3", "weight": 1.0}], "compare_no_fleet": False}
    cfg = base.with_overrides(arrivals={"vehicles": 5, "mean_headway_s": 30.0}, scenario=sc)
    summary = run_scenario(cfg, tmp_path / "run")
    trips = pd.read_csv(tmp_path / "run" / "trips.csv")
    background = pd.read_csv(tmp_path / "run" / "background.csv")
    left = _left(trips)
    last_request = left.request_s.max()
    assert last_request > trips.parked_s.max() + 600 and last_request > background.arrival_s.max() + 600
    assert (left.destination == "B3C3").all() and (left.arrival_edge == "B3C3").all()
    assert summary["results"]["n_left"] == summary["results"]["n_departure_requests"] == len(left)
    assert summary["results"]["sim_time_s"] >= left.destination_s.max()


def test_destinations_leave_every_other_draw_of_the_run_as_it_was() -> None:
    """The fleet's arrival times, lanes, poses and origins and the lot's occupancy do not depend on
    whether vehicles leave or where they go."""
    base = load_config(TOWN_DAY)
    stays = base.with_overrides(scenario={"destinations": [{"edge": "B3C3", "weight": 1.0}]})
    none = base.with_overrides(demand={"stay": "none", "initial_departures": "none"}, lot={"initially_free": 40},
                               arrivals={"vehicles": 40})
    sims = []
    for cfg in (base, stays, none):
        ctx = context_for(cfg)
        sims.append(StreetCoSimulation(cfg, ctx, prepare_scenario(cfg, ctx.lot), detailed=False))
    first = sims[0]

    def origins(sim: StreetCoSimulation) -> list[str | None]:
        return [sim.vehicles[a.vehicle_id].origin for a in sim.arrivals]

    def destinations(sim: StreetCoSimulation) -> set[str]:
        return {fv.destination for fv in sim.vehicles.values() if fv.destination is not None}

    for other in sims[1:]:
        assert other.arrivals == first.arrivals and origins(other) == origins(first)
        assert other.occupied == first.occupied
    assert destinations(sims[1]) == {"B3C3"} and destinations(sims[2]) == set()


def test_a_full_lot_holds_arrivals_at_the_line_until_a_vehicle_leaves(tmp_path) -> None:
    """Two free spots and eight arrivals: the others wait at the takeover line (longer than the
    town's 300 s time to teleport) until vehicles parked at the start leave; none teleports, no two
    bodies overlap, and every vehicle that left reached its destination."""
    cfg = load_config(TOWN_DAY).with_overrides(
        lot={"initially_free": 2}, arrivals={"vehicles": 8, "mean_headway_s": 15.0},
        demand={"initial_stay_max_s": 12000.0}, departures={"requests_until_s": 1500.0},
        scenario={"compare_no_fleet": False})
    out = tmp_path / "run"
    r = run_scenario(cfg, out)["results"]
    assert r["status"] == "completed" and r["n_parked"] == 8 and r["sumo_teleports"] == 0
    trips = pd.read_csv(out / "trips.csv")
    arrivals = trips[trips.origin.notna()]
    waits = arrivals.enter_lot_s - arrivals.arrival_s
    assert waits.max() > 300.0   # held at the line while the lot was full
    # each held vehicle entered only once a spot had been freed by a vehicle that asked to leave before
    vehicles = pd.read_csv(out / "vehicles.csv")
    freed = sorted(vehicles.spot_freed_s.dropna())
    for k, enter in enumerate(sorted(arrivals.enter_lot_s)[2:]):
        assert freed[k] <= enter + 1e-9
    left = _left(trips)
    assert len(left) == r["n_left"] > 0 and (left.arrival_edge == left.destination).all()
    pairs, checked = overlaps_in_run(out)
    assert checked > 0 and pairs == []


def test_a_burst_of_departures_waits_at_the_outlet_for_the_full_exit_road(tmp_path) -> None:
    """The 40 vehicles parked at the start ask to leave within two minutes, all for one street: a short exit
    road (10 m) fills back to the outlet (its vehicles yield at the lot's junction), a vehicle handed over
    waits there until SUMO can insert it, and the lot's vehicles behind keep clear of it and of SUMO's
    vehicles on the exit road."""
    cfg = load_config(TOWN_DAY).with_overrides(
        arrivals={"vehicles": 10, "mean_headway_s": 20.0}, demand={"initial_stay_max_s": 120.0},
        departures={"requests_until_s": 1500.0}, lot={"exit_length_m": 10.0},
        scenario={"compare_no_fleet": False, "destinations": [{"edge": "A0B0"}]})
    out = tmp_path / "run"
    r = run_scenario(cfg, out)["results"]
    assert r["status"] == "completed" and r["sumo_teleports"] == 0 and r["n_left"] == r["n_departure_requests"]
    left = _left(pd.read_csv(out / "trips.csv"))
    assert r["scenario"]["n_inserted_late"] > 0 and (left.sumo_depart_s > left.outlet_s + 1e-6).sum() > 0
    assert (left.arrival_edge == left.destination).all()
    pairs, checked = overlaps_in_run(out)
    assert checked > 0 and pairs == []


def test_vehicles_leave_each_of_two_lots_to_their_destinations(tmp_path) -> None:
    """configs/town_two_lots_day.toml as a user runs it: both lots' vehicles (the further lot's with its
    prefix, parked-at-start ones too) ask to leave, leave and end their trips on their destination
    edges in the one SUMO; no two bodies overlap in either lot; the printed lots show both."""
    out = tmp_path / "run"
    assert main(["run", "--config", str(CONFIG_DIR / "town_two_lots_day.toml"), "--out", str(out)]) == 0
    top = json.loads((out / "summary.json").read_text())
    assert top["results"]["sumo_teleports"] == 0 and top["results"]["sumo_collisions"] == 0
    lots = top["results"]["scenario"]["lots"]
    assert set(lots) == {"lot", "east"}
    for name, folder, prefix in (("lot", out, ""), ("east", out / "lots" / "east", "east_")):
        r = json.loads((folder / "summary.json").read_text())["results"]
        assert r["status"] == "completed" and r["n_parked"] == r["n_vehicles"] > 10, name
        assert r["n_departure_requests"] > 20 and r["n_left"] == r["n_departure_requests"], name
        assert lots[name]["n_left"] == r["n_left"], name
        left = _left(pd.read_csv(folder / "trips.csv"))
        assert len(left) == r["n_departure_requests"], name
        assert left.vehicle_id.str.startswith(prefix).all() and left.vehicle_id.str.contains("p").any(), name
        assert (left.arrival_edge == left.destination).all(), name
        assert r["scenario"]["n_reached_destination"] == len(left), name
        pairs, checked = overlaps_in_run(folder)
        assert checked > 0 and pairs == [], name
    east_ids = set(pd.read_csv(out / "lots" / "east" / "vehicles.csv").vehicle_id)
    assert east_ids.isdisjoint(pd.read_csv(out / "vehicles.csv").vehicle_id)
