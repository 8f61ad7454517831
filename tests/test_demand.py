"""Demand over a day: the rate profile's arrivals, stays, the vehicles parked at the start, bad settings."""

from __future__ import annotations

import numpy as np
import pytest

from fleetpark_cosim.allocation import initial_occupancy
from fleetpark_cosim.arrivals import make_arrivals, run_streams
from fleetpark_cosim.config import ConfigError, load_config
from fleetpark_cosim.demand import (arrival_stays, demand_streams, make_demand_arrivals, parked_at_start,
                                    piecewise_times, read_stays_csv)
from fleetpark_cosim.layout import build_lot
from fleetpark_cosim.paths import CONFIG_DIR, DEFAULT_CONFIG


@pytest.fixture(scope="module")
def day():
    return load_config(CONFIG_DIR / "day.toml")


def test_the_constant_profile_draws_exactly_the_papers_arrivals() -> None:
    cfg = load_config(DEFAULT_CONFIG)
    paper = make_arrivals(cfg, run_streams(7))
    assert make_demand_arrivals(cfg, run_streams(7), demand_streams(7)) == paper


def test_demand_streams_leave_the_papers_streams_alone() -> None:
    # a SeedSequence child depends only on its index: the demand's come after the paper's five
    a = run_streams(3)["poses"].random(4)
    b = np.random.default_rng(np.random.SeedSequence(3).spawn(9)[3]).random(4)
    assert np.array_equal(a, b)
    assert not np.array_equal(demand_streams(3)["stays"].random(4), run_streams(3)["arrivals"].random(4))


def test_piecewise_arrivals_follow_the_rates_of_their_pieces() -> None:
    rng = np.random.default_rng(0)
    times, rates = (0.0, 3600.0, 7200.0), (60.0, 0.0, 240.0)
    counts = np.zeros(3)
    runs = 200
    for _ in range(runs):
        t = np.array(piecewise_times(times, rates, 9000.0, rng))
        assert np.all(np.diff(t) > 0) and t.min() >= 0 and t.max() < 9000.0
        counts += np.histogram(t, [0.0, 3600.0, 7200.0, 9000.0])[0]
    expected = np.array([60.0, 0.0, 240.0 * 0.5]) * runs
    assert counts[1] == 0
    # Poisson counts: within 4 standard deviations of their means
    assert np.all(np.abs(counts - expected) <= 4 * np.sqrt(np.maximum(expected, 1)))


def test_the_day_draws_the_same_demand_from_the_same_seed_and_another_from_another(day) -> None:
    def demand(seed):
        a = make_demand_arrivals(day, run_streams(seed), demand_streams(seed))
        return [(x.vehicle_id, x.t_s, x.lane, x.pose) for x in a], arrival_stays(day, a, demand_streams(seed))
    assert demand(5) == demand(5)
    assert demand(5) != demand(6)
    arrivals, stays = demand(5)
    assert set(stays) == {a[0] for a in arrivals} and 100 < len(arrivals) < 260
    times = [a[1] for a in arrivals]
    assert times == sorted(times) and times[-1] < day.demand.end_s
    dt = day.timing.dt_s
    assert all(abs(t / dt - round(t / dt)) < 1e-6 for t in times)


def test_stays_have_the_configured_means(day) -> None:
    ids = [type("A", (), {"vehicle_id": f"v{i:03d}"})() for i in range(20000)]
    for kind in ("fixed", "exponential", "lognormal"):
        cfg = day.with_overrides(demand={"stay": kind, "stay_mean_s": 1800.0})
        stays = np.array(list(arrival_stays(cfg, ids, demand_streams(1)).values()))
        assert abs(stays.mean() - 1800.0) < 0.03 * 1800.0, kind
        assert (stays.std() < 1e-9) == (kind == "fixed")
    assert arrival_stays(day.with_overrides(demand={"stay": "none", "initial_departures": "none"}), ids,
                         demand_streams(1)) == {}


def test_vehicles_parked_at_start_stand_in_the_occupied_spots_and_leave_in_the_window(day) -> None:
    lot = build_lot(day.lot)
    occupied = initial_occupancy(lot, day.lot.initially_free, run_streams(2)["occupancy"])
    parked = parked_at_start(day, lot, occupied, demand_streams(2))
    assert {p.spot_id for p in parked} == set(occupied) - set(lot.always_occupied)
    assert len(parked) == len(lot.spots) - len(lot.always_occupied) - day.lot.initially_free
    assert all(0 < p.departure_s <= day.demand.initial_stay_max_s + day.timing.dt_s for p in parked)
    assert len({p.pose for p in parked}) == 2


def test_a_stays_csv_must_name_every_vehicle_with_a_number(tmp_path) -> None:
    path = tmp_path / "stays.csv"
    path.write_text("vehicle_id,stay_s\nv000,60\nv001,75.5\n")
    assert read_stays_csv(path, ["v000", "v001"]) == {"v000": 60.0, "v001": 75.5}
    with pytest.raises(ConfigError, match="no stay for vehicle v002"):
        read_stays_csv(path, ["v000", "v001", "v002"])
    path.write_text("vehicle_id,stay_s\nv000,-3\n")
    with pytest.raises(ConfigError, match="line 2: stay_s '-3'"):
        read_stays_csv(path, ["v000"])
    path.write_text("vehicle,stay\nv000,3\n")
    with pytest.raises(ConfigError, match="columns vehicle_id and stay_s"):
        read_stays_csv(path, ["v000"])


@pytest.mark.parametrize("demand, message", [
    ({"times_s": [0.0, 3600.0, 1800.0, 10800.0]}, r"demand.times_s\[2\]: 1800 s is not after 3600 s"),
    ({"times_s": [-60.0, 3600.0, 7200.0, 10800.0]}, r"demand.times_s\[0\]: the first piece must start at 0"),
    ({"rates_per_h": [40.0, -1.0, 40.0, 30.0]}, r"demand.rates_per_h\[1\]: must be >= 0, got -1"),
    ({"rates_per_h": [40.0, 70.0]}, r"demand.rates_per_h: 2 rates for 4 times"),
    ({"end_s": 9000.0}, r"demand.end_s: 9000 s is not after"),
    ({"stay_sigma": 0.0}, r"demand.stay_sigma: must be positive, got 0"),
    ({"stay_mean_s": -5.0}, r"demand.stay_mean_s: must be positive, got -5"),
    ({"initial_stay_max_s": 0.0}, r"demand.initial_stay_max_s: must be positive"),
    ({"stay": "gamma"}, r"demand.stay: 'gamma' is not one of"),
])
def test_bad_demand_settings_name_the_value(day, demand, message) -> None:
    with pytest.raises(ConfigError, match=message):
        day.with_overrides(demand=demand)


def test_vehicles_parked_at_start_can_draw_their_stays_from_the_stay_distribution(day) -> None:
    cfg = day.with_overrides(demand={"initial_departures": "stay", "stay": "fixed", "stay_mean_s": 600.0})
    lot = build_lot(cfg.lot)
    occupied = initial_occupancy(lot, cfg.lot.initially_free, run_streams(2)["occupancy"])
    assert {p.departure_s for p in parked_at_start(cfg, lot, occupied, demand_streams(2))} == {600.0}
    none = day.with_overrides(demand={"initial_departures": "none"})
    assert parked_at_start(none, lot, occupied, demand_streams(2)) == []
