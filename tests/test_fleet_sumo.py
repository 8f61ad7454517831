"""The fleet's records (fleet.py) after a town day with the real SUMO: each vehicle's phase is the
last one its row shows, and each carries its SUMO id, lot, spot, origin and destination."""

from __future__ import annotations

import pytest

from fleetpark_cosim.config import load_config
from fleetpark_cosim.context import context_for
from fleetpark_cosim.fleet import Phase
from fleetpark_cosim.paths import CONFIG_DIR
from fleetpark_cosim.scenario.cosim import StreetCoSimulation, run_together
from fleetpark_cosim.scenario.prepare import prepare_scenario

pytestmark = pytest.mark.sumo


def test_after_a_town_day_every_vehicle_is_in_the_phase_its_row_shows() -> None:
    """Two free spots and eight arrivals (the others held at the takeover line) in the town day:
    vehicles that left are handed back (or gone, once at their destinations), the others parked."""
    cfg = load_config(CONFIG_DIR / "town_day.toml").with_overrides(
        lot={"initially_free": 2}, arrivals={"vehicles": 8, "mean_headway_s": 15.0},
        demand={"initial_stay_max_s": 12000.0}, departures={"requests_until_s": 1500.0},
        scenario={"compare_no_fleet": False})
    ctx = context_for(cfg)
    sim = StreetCoSimulation(cfg, ctx, prepare_scenario(cfg, ctx.lot), detailed=False)
    run_together([sim])
    assert sim.n_parked == 8 and sim.n_entered == 8 and not sim._held and not sim._handed
    trips = sim.trips_out.trips
    gone = 0
    for vid, fv in sim.vehicles.items():
        row = fv.row
        assert fv.id == vid == row.vehicle_id and fv.lot == "" and fv.spot is not None
        assert fv.spot.spot_id == row.spot_id and fv.destination is not None
        assert (fv.arrival is None) == row.parked_at_start == (fv.origin is None)
        if row.outlet_s is not None:
            arrived = trips[vid].arrived_s is not None
            assert fv.phase is (Phase.GONE if arrived else Phase.HANDED_BACK)
            gone += arrived
        elif row.request_s is not None:
            assert fv.phase is Phase.LEAVING
        else:
            assert fv.phase is Phase.PARKED and (row.parked_s is not None or row.parked_at_start)
    assert gone > 0
