"""Demand over a day: arrival times from a rate profile, stays, and the vehicles parked at the start.

Everything is drawn from the run's seed, in streams of its own (`demand_streams`) next to the
paper's (arrivals.py), so that a run without departures draws exactly what it drew before, and
changing a stay setting never moves an arrival.

- profile "constant": arrivals.make_arrivals, the paper's process (unchanged);
- profile "piecewise": a non-homogeneous Poisson process with a piecewise-constant rate, drawn piece
  by piece: exponential gaps at the piece's rate from its start; a gap that passes the piece's end is
  dropped and the next piece starts afresh at its own start (memoryless, so this is exact);
- stays: one per arrival (none, fixed, exponential, lognormal, or read from a CSV);
- the vehicles parked at the start stand in the spots `initial_occupancy` chose (uniformly at random
  from the run seed, lot.initially_free left free), each named p<spot id>, with a pose drawn with
  arrivals.forward_probability and a remaining stay (demand.initial_departures).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import seed_streams
from .arrivals import Arrival, arrivals_at, make_arrivals
from .config import ScenarioConfig
from .config.stays import read_stays_csv
from .layout import Lot, ParkPose

DEMAND_STREAMS = seed_streams.DEMAND_STREAMS


def demand_streams(seed: int) -> dict[str, np.random.Generator]:
    """Generators for the demand's draws: the children of the run seed after the paper's streams
    (a SeedSequence child depends only on its index, so the paper's streams stay what they were)."""
    return seed_streams.demand_streams(seed)


def piecewise_times(times_s: tuple[float, ...], rates_per_h: tuple[float, ...], end_s: float,
                    rng: np.random.Generator) -> list[float]:
    """Arrival times (s) of a Poisson process with rate rates_per_h[i] on [times_s[i], next start)."""
    out: list[float] = []
    ends = list(times_s[1:]) + [end_s]
    for start, end, rate in zip(times_s, ends, rates_per_h):
        if rate <= 0:
            continue
        mean_gap = 3600.0 / rate
        t = start + rng.exponential(mean_gap)
        while t < end:
            out.append(float(t))
            t += rng.exponential(mean_gap)
    return out


def make_demand_arrivals(cfg: ScenarioConfig, streams: dict[str, np.random.Generator],
                         dstreams: dict[str, np.random.Generator]) -> list[Arrival]:
    """The run's arrivals: the paper's constant-rate process, or the piecewise profile's."""
    if cfg.demand.profile == "constant":
        return make_arrivals(cfg, streams)
    dem = cfg.demand
    return arrivals_at(cfg, piecewise_times(dem.times_s, dem.rates_per_h, dem.end_s, dstreams["piecewise_arrivals"]),
                       streams)


def draw_stays(cfg: ScenarioConfig, kind: str, n: int, rng: np.random.Generator) -> np.ndarray:
    """n stays (s) of a distribution: fixed, exponential or lognormal of mean demand.stay_mean_s."""
    mean = cfg.demand.stay_mean_s
    if kind == "fixed":
        return np.full(n, mean)
    if kind == "exponential":
        return rng.exponential(mean, size=n)
    if kind == "lognormal":
        sigma = cfg.demand.stay_sigma
        return rng.lognormal(math.log(mean) - sigma * sigma / 2.0, sigma, size=n)  # mean exactly `mean`
    raise ValueError(f"no stay distribution {kind!r}")


def arrival_stays(cfg: ScenarioConfig, arrivals: list[Arrival],
                  dstreams: dict[str, np.random.Generator]) -> dict[str, float]:
    """Each arrival's stay (s) by vehicle id; empty if vehicles do not leave (demand.stay = none)."""
    kind = cfg.demand.stay
    if kind == "none":
        return {}
    ids = [a.vehicle_id for a in arrivals]
    if kind == "csv":
        stays = read_stays_csv(cfg.resolve_path(cfg.demand.stay_csv), ids)
        return {v: stays[v] for v in ids}
    return dict(zip(ids, (float(s) for s in draw_stays(cfg, kind, len(ids), dstreams["stays"]))))


@dataclass(frozen=True)
class ParkedAtStart:
    """A vehicle parked when the run starts, and when it asks to leave (None: never)."""

    vehicle_id: str
    spot_id: int
    pose: ParkPose
    departure_s: float | None


def parked_at_start(cfg: ScenarioConfig, lot: Lot, occupied: frozenset[int],
                    dstreams: dict[str, np.random.Generator]) -> list[ParkedAtStart]:
    """The vehicles in the initially occupied spots (not lot.always_occupied) that will leave; empty
    unless demand.initial_departures is set. Ascending spot id; departures on the step grid."""
    kind = cfg.demand.initial_departures
    if kind == "none":
        return []
    ids = sorted(s for s in occupied if s not in lot.always_occupied)
    n = len(ids)
    poses = dstreams["initial_poses"].random(n)
    if kind == "uniform":
        stays = dstreams["initial_stays"].uniform(0.0, cfg.demand.initial_stay_max_s, size=n)
    else:
        stays = draw_stays(cfg, cfg.demand.stay, n, dstreams["initial_stays"])
    dt = cfg.timing.dt_s
    out = []
    for i, spot_id in enumerate(ids):
        pose = ParkPose.FORWARD if poses[i] < cfg.arrivals.forward_probability else ParkPose.REVERSE
        t = round(max(1, math.ceil(float(stays[i]) / dt - 1e-9)) * dt, 9)
        out.append(ParkedAtStart(f"p{spot_id:03d}", spot_id, pose, t))
    return out
