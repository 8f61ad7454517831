"""The [arrivals], [demand] and [departures] sections: who arrives and when, how long each stays, and
how a vehicle leaves (docs/model.md, "A day in the lot")."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from .errors import ConfigError, check_positive

MAX_VEHICLES = 10_000     # arrivals per run: arrivals.vehicles, or the expected arrivals of a rate profile


@dataclass(frozen=True)
class ArrivalConfig:
    """The paper's arrivals: how many, how often, and how each parks."""

    vehicles: int = 48                   # arrivals per run
    mean_headway_s: float = 2.0          # 1/lambda, mean of the exponential inter-arrival times
    forward_probability: float = 0.5     # chance that a vehicle's final maneuver is forward parking
    left_lane_probability: float = 0.5   # 2L: chance that a vehicle picks the left lane

    def check(self) -> None:
        """At least one arrival and at most MAX_VEHICLES, a positive headway, and probabilities. What
        the lot and the time limit allow is checked across sections (cross.py)."""
        if self.vehicles < 1:
            raise ConfigError(f"arrivals.vehicles: must be at least 1, got {self.vehicles}")
        if self.vehicles > MAX_VEHICLES:
            raise ConfigError(f"arrivals.vehicles: {self.vehicles} is more than the {MAX_VEHICLES} arrivals a "
                              f"run may have")
        check_positive("arrivals.mean_headway_s", self.mean_headway_s)
        for name in ("forward_probability", "left_lane_probability"):
            p = getattr(self, name)
            if not 0.0 <= p <= 1.0:
                raise ConfigError(f"arrivals.{name}: must be in [0, 1], got {p}")


@dataclass(frozen=True)
class DemandConfig:
    """Arrivals over a day and how long each vehicle stays (docs/model.md, "A day in the lot").

    profile "constant" is the paper's Poisson process (arrivals.vehicles vehicles at the mean headway
    arrivals.mean_headway_s); "piecewise" a non-homogeneous Poisson process whose rate is rates_per_h[i]
    from times_s[i] to the next time (the last piece ends at end_s), drawn piece by piece.
    """

    profile: Literal["constant", "piecewise"] = "constant"
    times_s: tuple[float, ...] = ()      # piecewise: start of each piece (s); the first is 0, increasing
    rates_per_h: tuple[float, ...] = ()  # piecewise: arrivals per hour in each piece, >= 0
    end_s: float = 0.0                   # piecewise: end of the last piece (s); no arrival after it
    # each arrival's stay in its spot (parked to the request to leave): none (the paper: it never
    # leaves), a fixed time, exponential or lognormal times of mean stay_mean_s, or a CSV of stays
    stay: Literal["none", "fixed", "exponential", "lognormal", "csv"] = "none"
    stay_mean_s: float = 3600.0          # fixed, exponential, lognormal: the mean stay (s)
    stay_sigma: float = 0.5              # lognormal: standard deviation of the stay's logarithm
    stay_csv: str = ""                   # csv: columns vehicle_id, stay_s (relative to the config file)
    # vehicles parked at the start (lot.initially_free spots are free; the others, chosen at random from
    # the run seed, are parked): none (they never leave), their remaining stay drawn uniformly from
    # [0, initial_stay_max_s], or from the stay distribution
    initial_departures: Literal["none", "uniform", "stay"] = "none"
    initial_stay_max_s: float = 3600.0

    @property
    def has_departures(self) -> bool:
        """Whether vehicles leave (the paper's: no)."""
        return self.stay != "none" or self.initial_departures != "none"

    def check(self) -> None:
        """A rate profile that is a profile, stays that are stays. A stays CSV must be named here; the
        file itself is read when the config is loaded (scenario_config.check_files)."""
        if self.profile == "piecewise":
            self._check_profile()
        elif self.times_s or self.rates_per_h:
            raise ConfigError("demand.times_s: a rate profile needs demand.profile = \"piecewise\"")
        if self.stay in ("fixed", "exponential", "lognormal") or self.initial_departures == "stay":
            if not self.stay_mean_s > 0:
                raise ConfigError(f"demand.stay_mean_s: must be positive, got {self.stay_mean_s:g}")
        if self.stay == "lognormal" and not self.stay_sigma > 0:
            raise ConfigError(f"demand.stay_sigma: must be positive, got {self.stay_sigma:g}")
        if self.stay == "csv" and not self.stay_csv:
            raise ConfigError("demand.stay_csv: stay = \"csv\" needs the file of stays")
        if self.initial_departures == "stay" and self.stay in ("none", "csv"):
            raise ConfigError(f"demand.initial_departures: \"stay\" draws from the stay distribution, but "
                              f"demand.stay is {self.stay!r}")
        if self.initial_departures == "uniform" and not self.initial_stay_max_s > 0:
            raise ConfigError(f"demand.initial_stay_max_s: must be positive, got {self.initial_stay_max_s:g}")

    def _check_profile(self) -> None:
        """Pieces that start at 0 and follow each other, rates >= 0 (not all 0), and at most
        MAX_VEHICLES arrivals expected."""
        if not self.times_s:
            raise ConfigError("demand.times_s: a piecewise profile needs at least one piece")
        if len(self.rates_per_h) != len(self.times_s):
            raise ConfigError(f"demand.rates_per_h: {len(self.rates_per_h)} rates for {len(self.times_s)} "
                              f"times (demand.times_s): need one rate per piece")
        if self.times_s[0] != 0.0:
            raise ConfigError(f"demand.times_s[0]: the first piece must start at 0, got {self.times_s[0]:g}")
        for i, (a, b) in enumerate(zip(self.times_s, self.times_s[1:])):
            if not b > a:
                raise ConfigError(f"demand.times_s[{i + 1}]: {b:g} s is not after {a:g} s (times must increase)")
        for i, r in enumerate(self.rates_per_h):
            if r < 0:
                raise ConfigError(f"demand.rates_per_h[{i}]: must be >= 0, got {r:g}")
        if not self.end_s > self.times_s[-1]:
            raise ConfigError(f"demand.end_s: {self.end_s:g} s is not after the last piece's start "
                              f"({self.times_s[-1]:g} s)")
        if not any(r > 0 for r in self.rates_per_h):
            raise ConfigError("demand.rates_per_h: every rate is 0: no vehicle would arrive")
        ends = (*self.times_s[1:], self.end_s)
        expected = sum(r * (b - a) for r, a, b in zip(self.rates_per_h, self.times_s, ends)) / 3600.0
        if expected > MAX_VEHICLES:
            raise ConfigError(f"demand.rates_per_h: {expected:.3g} arrivals expected up to demand.end_s "
                              f"({self.end_s:g} s), more than the {MAX_VEHICLES} a run may have")


@dataclass(frozen=True)
class DeparturesConfig:
    """How a vehicle leaves: its exit maneuver, its lane, and its right of way (docs/model.md)."""

    exit_library: str = "auto"           # the exit maneuvers (relative to the config file), or "auto": the
                                         # cache's file for this geometry (maneuvers.cache_dir), built on first use
    exit_offset_m: float = 6.0           # an exit ends with the rear axle this far past the spot centre, on the
                                         # lane centre line, heading along the lane
    exit_lane: Literal["own", "arrival"] = "own"  # own: the lane next to the spot's row; arrival: the lane it
                                         # arrived on (vehicles parked at the start: their own)
    # who goes first where a leaving and an arriving vehicle want the same cells (eqs. 5b, 6b): the
    # leaving vehicle, as in ParkSim and AutoValetParking (it frees a spot and clears the aisle), or the arriving one
    priority: Literal["leaving", "arriving"] = "leaving"
    requests_until_s: float = 0.0        # no vehicle asks to leave at or after this time (s; the end of the
                                         # day); 0: until timing.max_sim_time_s

    def check(self) -> None:
        """A positive exit offset, and a request deadline >= 0."""
        check_positive("departures.exit_offset_m", self.exit_offset_m)
        if self.requests_until_s < 0:
            raise ConfigError(f"departures.requests_until_s: must be >= 0, got {self.requests_until_s:g}")
