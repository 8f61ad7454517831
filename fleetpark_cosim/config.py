"""Typed, validated scenario settings, loaded from configs/*.toml.

Every section of the TOML file maps to one frozen dataclass below; each field's comment
says what it means and in which unit. Loading rejects unknown keys, wrong types and
impossible values with a `ConfigError` that names the key; the CLI turns it into one line
on stderr and exit code 2.

Relative paths in a config are relative to the config file's folder, never to the working
directory; a path starting with "@project/" is relative to the project's own folder, where its
committed files are (the defaults name the paper's maneuver library, the lot's network and the
project's logs/ and build/ that way, so a config works from any folder).
"""

from __future__ import annotations

import dataclasses
import functools
import math
import tomllib
import types
import typing
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Any, Literal, get_args, get_origin

from .geometry import VehicleShape
from .paths import PROJECT_ROOT
from .scenario.settings import DestinationConfig, OriginConfig, StreetScenarioConfig, check_scenario_values


PROJECT_PREFIX = "@project/"   # a config path relative to the project's own folder (ScenarioConfig.resolve_path)


class ConfigError(ValueError):
    """A bad configuration value; the message names the key."""


# Run seeds are integers in [0, MAX_SEED]: numpy's SeedSequence takes no negative seed, and a sweep
# keeps seeds in int64 columns. SUMO takes fewer (a signed 32-bit int): sumo/seed.py maps them.
MAX_SEED = 2**63 - 1

# Bounds that keep a config from hanging a run or filling the memory (docs/layouts.md, "Limits"):
MAX_ROAD_M = 10_000.0     # lot.approach_length_m, lot.exit_length_m: SUMO's straight roads before and after the lot
MAX_COLUMNS = 1_000       # spot columns per aisle (a 3 km aisle of 3 m spots)
MAX_VEHICLES = 10_000     # arrivals per run: arrivals.vehicles, or the expected arrivals of a rate profile
MAX_STEPS = 1_000_000     # steps per run: timing.max_sim_time_s / timing.dt_s (27.8 h at the paper's 0.1 s)
# SUMO's default driver reaction time tau (s): its car following needs steps no longer than tau (SUMO
# warns that a longer step may cause collisions); no vehicle type of the lot's network sets another.
SUMO_DEFAULT_TAU_S = 1.0


@dataclass(frozen=True)
class SpotRef:
    """A spot address: section ("near" / "far"), column X, row Y."""

    section: str
    X: int
    Y: int


@dataclass(frozen=True)
class AisleConfig:
    """One aisle (a section of the lot): a straight two-lane corridor with a row of spots on either side.

    Aisles are listed in driving order. The first one drives +x from `lot.x_start_m`; each next one
    begins where the previous one ends and drives the other way, joined to it by a U-turn (docs/layouts.md).
    """

    name: str = "near"                   # the section's name in spot addresses and outputs
    center_y_m: float = 0.0              # y of the aisle's centre line (between its two lanes)
    columns: int = 22                    # spot columns per row (N_X of this section)
    rows: tuple[str, ...] = ("left", "right")  # the sides (in the driving direction) with a row of spots


@dataclass(frozen=True)
class TurnConfig:
    """The U-turn that joins an aisle to the next one (the i-th turn joins aisles i and i + 1)."""

    inner_radius_m: float = 4.0          # centre-line radius of the lane on the inside of the turn
    outer_radius_m: float = 7.0          # ... and of the lane on the outside
    area_width_m: float = 9.0            # the turning area beyond the aisles' end, up to the wall


PAPER_AISLES = (AisleConfig("near", 0.0), AisleConfig("far", 16.0))


@dataclass(frozen=True)
class LotConfig:
    """A lot: aisles joined by U-turns into one driving path per lane (docs/layouts.md).

    Lanes are named by their side in the driving direction, the same along the whole path (lanes
    never cross in a turn): the left lane and the right lane.
    """

    x_start_m: float = -33.0             # world x of the entrance gate (the first aisle's start)
    aisles: tuple[AisleConfig, ...] = PAPER_AISLES
    turns: tuple[TurnConfig, ...] = (TurnConfig(),)  # one fewer than aisles
    spot_width_m: float = 3.0            # along the aisle
    spot_depth_m: float = 5.0            # across the aisle
    lane_width_m: float = 3.0
    lane_names: tuple[str, ...] = ("left", "right")  # how outputs and policy.one_lane name the left
                                         # and the right lane (the paper's lot: inner, outer)
    grid_margin_before_gate_m: float = 12.0   # the grid also covers this much of the approach (and of
                                              # the exit road after the outlet)
    takeover_before_gate_m: float = 7.0       # the controller takes a vehicle over when its front
                                              # bumper is this far before the entrance gate: behind every
                                              # maneuver's footprint (checked when the lot is loaded)
    approach_length_m: float = 400.0     # SUMO road before the gate where the outside queue forms
    exit_length_m: float = 60.0          # SUMO road after the outlet gate
    initially_free: int = 48             # spots free at the start of a run (the others are parked)
    always_occupied: tuple[SpotRef, ...] = ()  # spots that are never free
    search_order: tuple[str, ...] = ("far", "near")  # sections in the order SpotSearch fills them

    @property
    def n_spots(self) -> int:
        return sum(a.columns * len(a.rows) for a in self.aisles)

    @property
    def max_columns(self) -> int:
        return max(a.columns for a in self.aisles)


@dataclass(frozen=True)
class VehicleConfig:
    """Body and kinematic limits (rear-axle reference point)."""

    length_m: float = 4.7
    width_m: float = 2.0
    rear_overhang_m: float = 1.0         # body behind the rear axle
    wheelbase_m: float = 2.7
    max_steer_rad: float = 0.6
    max_accel_mps2: float = 0.4
    min_speed_mps: float = -1.0
    max_speed_mps: float = 2.0
    max_steer_rate_radps: float = 0.6

    @property
    def shape(self) -> VehicleShape:
        return VehicleShape(self.length_m - self.rear_overhang_m, self.rear_overhang_m, self.width_m / 2.0)


@dataclass(frozen=True)
class GridConfig:
    cell_m: float = 1.0                  # occupancy grid cell size
    preview_steps: int = 15              # Delta K: steps of the forward reachable set D
    footprint_ds_m: float = 0.1          # spacing (m) of the lane footprint tables along s
    footprint_s_min_m: float = -15.0     # lane footprint tables start at this s (m, on the approach)


@dataclass(frozen=True)
class TimingConfig:
    dt_s: float = 0.1                    # sampling time, also SUMO's step length
    v_ref_mps: float = 4.0               # queuing speed when not yielding (eq. 1)
    playback: Literal["per_step", "physical"] = "per_step"  # per_step: one stored sample per 0.1 s (the
                                         # paper's step); physical: at the optimizer's own times
    max_sim_time_s: float = 3600.0       # a run still going then ends as stalled


@dataclass(frozen=True)
class ArrivalConfig:
    vehicles: int = 48                   # arrivals per run
    mean_headway_s: float = 2.0          # 1/lambda, mean of the exponential inter-arrival times
    forward_probability: float = 0.5     # chance that a vehicle's final maneuver is forward parking
    left_lane_probability: float = 0.5   # 2L: chance that a vehicle picks the left lane


@dataclass(frozen=True)
class PolicyConfig:
    name: str = "is"                     # rs | is | fs | sumo (SUMO's own parking, the baseline), or
                                         # "module:attribute" of a user policy
    dp: int = 4                          # search interval Delta p (IS, FS)
    lanes: int = 1                       # lanes open: 1 (1L) or 2 (2L)
    one_lane: str = "left"               # the lane open under 1L, by its name in lot.lane_names


@dataclass(frozen=True)
class ManeuverConfig:
    library: str = "@project/maneuver_library/paper.json"  # the offline library (a config path, below),
                                         # or "auto": the one of cache_dir built for this geometry, built
                                         # on first use
    cache_dir: str = "@project/maneuver_library/cache"  # libraries of library = "auto", one per geometry hash
    start_offset_m: float = 6.0          # maneuver start: rear axle this far before the spot centre
    forward_inset_m: float = 1.0         # forward parking: rear axle this far inside the spot opening
    safety_distance_m: float = 0.05      # d_min of the optimization
    replan_max_iter: int = 300           # IPOPT iterations of an online re-plan (deadlock resolution): a
                                         # fixed budget, not a wall-clock one, so that a run's outcome does
                                         # not depend on the machine or its load (successful re-plans of the
                                         # results sweep took up to 282, docs/maneuvers.md)
    replan_max_hessian_perturbation: float = 1e20  # IPOPT's largest Hessian regularization in a re-plan
                                         # (its default); an iteration that needs more goes to the
                                         # restoration phase. 1e10 ends the rare diverging solves sooner,
                                         # but changes some re-plans' outcomes (docs/maneuvers.md)
    replan_max_multiplier: float = 1e9   # a re-plan's IPOPT solve whose largest constraint multiplier passes
                                         # this is diverging and fails at once (no successful re-plan of the
                                         # two measured grids passed 4.5e7; docs/maneuvers.md)
    replan_max_resto_iter: int = 40      # a re-plan's IPOPT solve that stays this many successive iterations
                                         # in the restoration phase fails (the successful ones of those grids
                                         # stayed at most 23; docs/maneuvers.md)
    corridor_half_length_m: float = 10.0  # a maneuver's body stays within this distance (m) along the
                                          # aisle of the target spot's centre
    min_samples: int = 50                # samples per maneuver are chosen from the warm start's duration,
    max_samples: int = 66                # clamped to [min_samples, max_samples] (the authors' 50-66)
    warm_start_sample_s: float = 0.3     # s of warm-start time per sample when choosing the sample count
    time_weight: float = 1.0             # objective: weight (1/s) of the maneuver duration
    effort_weight: float = 1.0           # objective: weight of the integral of accel^2 + steer_rate^2
    build_processes: int = 2             # parallel processes for `fleetpark maneuvers build`


@dataclass(frozen=True)
class DeadlockConfig:
    # tried in this order, each over the vehicles in priority order: "proceed" for queuing vehicles,
    # "alternative" and "replan" for maneuvering ones, "central" (last resort) for the whole lot
    # (docs/model.md, "Deadlocks"); ("alternative",) is the authors' resolution
    resolve: tuple[str, ...] = ("proceed", "alternative", "replan", "central")
    stall_steps: int = 50                # no vehicle moved for this many steps after resolution: end the run
    # A vehicle given a new maneuver by a resolution goes first from then on: the others yield to
    # its remaining maneuver (eqs. 5b, 6b), so that the new maneuver is deadlock-free.
    priority_to_resolved: bool = True


@dataclass(frozen=True)
class RulesConfig:
    """How the yield rules read the paper where its equations and Algorithm 2 differ (docs/model.md)."""

    # Algorithm 2 reserves the remaining maneuver B_M only of maneuvering vehicles whose own checks
    # hold ("clear"); eqs. (5b, 6b) read as every maneuvering vehicle's B_M ("all").
    reserve_maneuvers: Literal["clear", "all"] = "clear"
    # The point of a queuing vehicle that follows its lane centre line: the body centre (the body is
    # symmetric about the path, so a turn sweeps it evenly), or the rear axle (a car's kinematics:
    # the front swings outward in turns).
    queue_reference: Literal["body_center", "rear_axle"] = "body_center"


@dataclass(frozen=True)
class SumoConfig:
    net_dir: str = "@project/sumo_net"   # the lot's network files, used where their stamp matches the lot
    net_cache_dir: str = "@project/build/sumo_net"  # else the lot's network is built here, one folder per
                                         # hash of its inputs (a folder made for other inputs is never rewritten)
    min_gap_m: float = 2.5               # SUMO car-following gap on the approach (SUMO's default)
    accel_mps2: float = 2.6              # approach car-following (SUMO's passenger defaults)
    decel_mps2: float = 4.5
    sigma: float = 0.0                   # Krauss driver imperfection in [0, 1]; 0: deterministic queue
    depart_speed_mps: float = 0.0        # speed of an arrival inserted at the back of the queue
    parking_maneuver: bool = True        # baseline: SUMO's --parking.maneuver entering times
    mirror_lot: bool = True              # every controlled vehicle stays in SUMO until it parks; false:
                                         # it leaves SUMO once no vehicle SUMO drives can meet it (off the
                                         # road, or far enough past the gate): the same results with less
                                         # SUMO work, for sweeps; sumo-gui then shows no lot (docs/sumo.md)


@dataclass(frozen=True)
class RunConfig:
    seed: int = 0                        # root of every random choice in the run, in [0, MAX_SEED]
    out_dir: str = "@project/logs"       # run folders go below this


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


@dataclass(frozen=True)
class ScenarioConfig:
    lot: LotConfig = field(default_factory=LotConfig)
    vehicle: VehicleConfig = field(default_factory=VehicleConfig)
    grid: GridConfig = field(default_factory=GridConfig)
    timing: TimingConfig = field(default_factory=TimingConfig)
    arrivals: ArrivalConfig = field(default_factory=ArrivalConfig)
    policy: PolicyConfig = field(default_factory=PolicyConfig)
    maneuvers: ManeuverConfig = field(default_factory=ManeuverConfig)
    deadlock: DeadlockConfig = field(default_factory=DeadlockConfig)
    rules: RulesConfig = field(default_factory=RulesConfig)
    sumo: SumoConfig = field(default_factory=SumoConfig)
    run: RunConfig = field(default_factory=RunConfig)
    demand: DemandConfig = field(default_factory=DemandConfig)
    departures: DeparturesConfig = field(default_factory=DeparturesConfig)
    scenario: StreetScenarioConfig | None = None  # the lot inside the user's SUMO scenario; None: alone
    base_dir: str = "."                  # folder of the config file; set by the loader

    @property
    def has_departures(self) -> bool:
        """Whether vehicles leave in this scenario (the paper's: no)."""
        return self.demand.stay != "none" or self.demand.initial_departures != "none"

    def resolve_path(self, value: str) -> Path:
        """A config path made absolute: relative to the config file's folder, or, starting with
        "@project/", to the project's own folder (where its committed files are: the defaults)."""
        if value.startswith(PROJECT_PREFIX):
            return (PROJECT_ROOT / value[len(PROJECT_PREFIX):]).resolve()
        p = Path(value).expanduser()
        return p if p.is_absolute() else (Path(self.base_dir) / p).resolve()

    def with_overrides(self, **sections: dict[str, Any]) -> "ScenarioConfig":
        """A copy with some fields replaced, e.g. with_overrides(policy={"dp": 3}); validated."""
        data = to_dict(self)
        for name, values in sections.items():
            data.setdefault(name, {}).update(values)
        base = data.pop("base_dir")
        return from_dict(data, base_dir=base)


# --------------------------------------------------------------------------- loading

def load_config(path: str | Path) -> ScenarioConfig:
    """Read and validate a scenario TOML file."""
    from .input_files import read_text  # it raises ConfigErrors: imported here, after this module

    path = Path(path)
    text = read_text(path, noun="config file")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{path}: not valid TOML: {exc}") from None
    return from_dict(data, base_dir=str(path.resolve().parent))


def from_dict(data: dict[str, Any], base_dir: str = ".") -> ScenarioConfig:
    cfg = _build(ScenarioConfig, {**data, "base_dir": base_dir}, "")
    validate(cfg)
    return cfg


def to_dict(cfg: Any) -> dict[str, Any]:
    """A plain dict of a config (tuples of SpotRef as dicts), JSON/TOML-able; no [scenario] for a lot alone."""
    data = dataclasses.asdict(cfg)
    if "scenario" in data and data["scenario"] is None:
        del data["scenario"]
    return data


@functools.cache
def _field_types(cls: type) -> dict[str, Any]:
    """A config dataclass's field names and their resolved types, in field order (resolving the
    string annotations is most of a config's build time, and a sweep builds one per run)."""
    hints = typing.get_type_hints(cls)
    return {f.name: hints[f.name] for f in fields(cls)}


def _build(cls: type, data: Any, prefix: str) -> Any:
    if not isinstance(data, dict):
        raise ConfigError(f"{prefix or 'config'}: expected a table, got {data!r}")
    types_of = _field_types(cls)
    for key in data:
        if key not in types_of:
            raise ConfigError(f"unknown key '{prefix}{key}'")
    kwargs = {}
    for name, tp in types_of.items():
        if name in data:
            kwargs[name] = _coerce(tp, data[name], f"{prefix}{name}")
    return cls(**kwargs)


def _coerce(tp: Any, value: Any, key: str) -> Any:
    origin = get_origin(tp)
    if dataclasses.is_dataclass(tp):
        return _build(tp, value, key + ".")
    if origin is Literal:
        choices = get_args(tp)
        if value not in choices:
            raise ConfigError(f"{key}: {value!r} is not one of {', '.join(map(str, choices))}")
        return value
    if origin is tuple:
        item_tp = get_args(tp)[0]
        if not isinstance(value, (list, tuple)):
            raise ConfigError(f"{key}: expected a list, got {value!r}")
        return tuple(_coerce(item_tp, v, f"{key}[{i}]") for i, v in enumerate(value))
    if origin in (typing.Union, types.UnionType):
        options = [a for a in get_args(tp) if a is not type(None)]
        if len(options) == 1 and len(get_args(tp)) == 2:  # an optional section
            return None if value is None else _coerce(options[0], value, key)
        # a value of one of several kinds (e.g. a list of numbers or a keyword): the first that fits
        for option in options:
            try:
                return _coerce(option, value, key)
            except ConfigError:
                continue
        raise ConfigError(f"{key}: {value!r} is none of the expected kinds")
    if tp is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"{key}: expected true or false, got {value!r}")
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{key}: expected an integer, got {value!r}")
        return value
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"{key}: expected a number, got {value!r}")
        if not math.isfinite(value):
            raise ConfigError(f"{key}: expected a finite number, got {value!r}")
        return float(value)
    if tp is str:
        if not isinstance(value, str):
            raise ConfigError(f"{key}: expected a string, got {value!r}")
        return value
    raise ConfigError(f"{key}: unsupported type {tp}")


# --------------------------------------------------------------------------- validation

def _positive(key: str, value: float) -> None:
    if not value > 0:
        raise ConfigError(f"{key}: must be positive, got {value}")


ROW_SIDES = ("left", "right")  # a row's side in its aisle's driving direction; its index is the row Y


def aisle_direction(index: int) -> int:
    """+1 if the index-th aisle drives +x (the first does, from the gate), -1 if it drives back."""
    return 1 if index % 2 == 0 else -1


def validate_aisles(lot: LotConfig, veh: VehicleConfig) -> None:
    """Aisles and turns that join into one driving path, with rows that do not overlap."""
    if not lot.aisles:
        raise ConfigError("lot.aisles: a lot needs at least one aisle")
    if len(lot.turns) != len(lot.aisles) - 1:
        raise ConfigError(f"lot.turns: {len(lot.turns)} turns for {len(lot.aisles)} aisles (a U-turn joins each "
                          f"aisle to the next: need {len(lot.aisles) - 1}; the default is the paper's one turn)")
    names = [a.name for a in lot.aisles]
    w, depth = lot.lane_width_m, lot.spot_depth_m
    for i, a in enumerate(lot.aisles):
        key = f"lot.aisles[{i}]"
        if not a.name or names.count(a.name) > 1:
            raise ConfigError(f"{key}.name: {a.name!r} must be a unique, non-empty name")
        if a.columns < 1:
            raise ConfigError(f"{key}.columns: must be at least 1, got {a.columns}")
        if a.columns > MAX_COLUMNS:
            raise ConfigError(f"{key}.columns: {a.columns} is more than the {MAX_COLUMNS} columns an aisle "
                              f"may have")
        if len(set(a.rows)) != len(a.rows) or not set(a.rows) <= set(ROW_SIDES):
            raise ConfigError(f"{key}.rows: {list(a.rows)} must list 'left' and/or 'right' at most once each")
    for i, (a, b, turn) in enumerate(zip(lot.aisles, lot.aisles[1:], lot.turns)):
        key = f"lot.turns[{i}]"
        for name in ("inner_radius_m", "outer_radius_m", "area_width_m"):
            _positive(f"{key}.{name}", getattr(turn, name))
        gap = abs(b.center_y_m - a.center_y_m)
        # the rows facing each other across the gap between the two aisles' centre lines
        up = b.center_y_m > a.center_y_m
        direction = aisle_direction(i)
        # the side of each aisle that faces the other: the same side, as b drives the other way
        side = "left" if up == (direction > 0) else "right"
        need = 2 * w + depth * ((side in a.rows) + (side in b.rows))
        if gap < need - 1e-9:
            raise ConfigError(f"lot.aisles[{i + 1}].center_y_m: {b.center_y_m} m puts aisle {b.name!r} "
                              f"{gap:g} m from aisle {a.name!r}: their lanes and rows overlap (need {need:g} m)")
        if turn.outer_radius_m - turn.inner_radius_m < w - 1e-9:
            raise ConfigError(f"{key}.outer_radius_m: {turn.outer_radius_m} m puts the turn's lanes closer than "
                              f"the lane width (inner radius {turn.inner_radius_m} m + {w} m)")
        if 2 * turn.inner_radius_m > gap - w + 1e-9 or 2 * turn.outer_radius_m > gap + w + 1e-9:
            raise ConfigError(f"{key}: radii {turn.inner_radius_m} / {turn.outer_radius_m} m cannot join "
                              f"aisles {a.name!r} and {b.name!r}, {gap:g} m apart")
        if turn.outer_radius_m + veh.width_m / 2 > turn.area_width_m + 1e-9:
            raise ConfigError(f"{key}.outer_radius_m: {turn.outer_radius_m} m turn does not fit the "
                              f"{turn.area_width_m} m turning area")


def validate_demand(cfg: ScenarioConfig) -> None:
    """The [demand] and [departures] sections: a rate profile that is a profile, stays that are stays."""
    dem = cfg.demand
    if dem.profile == "piecewise":
        if not dem.times_s:
            raise ConfigError("demand.times_s: a piecewise profile needs at least one piece")
        if len(dem.rates_per_h) != len(dem.times_s):
            raise ConfigError(f"demand.rates_per_h: {len(dem.rates_per_h)} rates for {len(dem.times_s)} "
                              f"times (demand.times_s): need one rate per piece")
        if dem.times_s[0] != 0.0:
            raise ConfigError(f"demand.times_s[0]: the first piece must start at 0, got {dem.times_s[0]:g}")
        for i, (a, b) in enumerate(zip(dem.times_s, dem.times_s[1:])):
            if not b > a:
                raise ConfigError(f"demand.times_s[{i + 1}]: {b:g} s is not after {a:g} s (times must increase)")
        for i, r in enumerate(dem.rates_per_h):
            if r < 0:
                raise ConfigError(f"demand.rates_per_h[{i}]: must be >= 0, got {r:g}")
        if not dem.end_s > dem.times_s[-1]:
            raise ConfigError(f"demand.end_s: {dem.end_s:g} s is not after the last piece's start "
                              f"({dem.times_s[-1]:g} s)")
        if not any(r > 0 for r in dem.rates_per_h):
            raise ConfigError("demand.rates_per_h: every rate is 0: no vehicle would arrive")
        ends = (*dem.times_s[1:], dem.end_s)
        expected = sum(r * (b - a) for r, a, b in zip(dem.rates_per_h, dem.times_s, ends)) / 3600.0
        if expected > MAX_VEHICLES:
            raise ConfigError(f"demand.rates_per_h: {expected:.3g} arrivals expected up to demand.end_s "
                              f"({dem.end_s:g} s), more than the {MAX_VEHICLES} a run may have")
    elif dem.times_s or dem.rates_per_h:
        raise ConfigError("demand.times_s: a rate profile needs demand.profile = \"piecewise\"")
    if dem.stay in ("fixed", "exponential", "lognormal") or dem.initial_departures == "stay":
        if not dem.stay_mean_s > 0:
            raise ConfigError(f"demand.stay_mean_s: must be positive, got {dem.stay_mean_s:g}")
    if dem.stay == "lognormal" and not dem.stay_sigma > 0:
        raise ConfigError(f"demand.stay_sigma: must be positive, got {dem.stay_sigma:g}")
    if dem.stay == "csv":
        if not dem.stay_csv:
            raise ConfigError("demand.stay_csv: stay = \"csv\" needs the file of stays")
        from .demand import read_stays_csv  # reads the file: its numbers, and (constant rate) every vehicle

        ids = [f"v{i:03d}" for i in range(cfg.arrivals.vehicles)] if dem.profile == "constant" else []
        read_stays_csv(cfg.resolve_path(dem.stay_csv), ids)
    if dem.initial_departures == "stay" and dem.stay in ("none", "csv"):
        raise ConfigError(f"demand.initial_departures: \"stay\" draws from the stay distribution, but "
                          f"demand.stay is {dem.stay!r}")
    if dem.initial_departures == "uniform" and not dem.initial_stay_max_s > 0:
        raise ConfigError(f"demand.initial_stay_max_s: must be positive, got {dem.initial_stay_max_s:g}")
    _positive("departures.exit_offset_m", cfg.departures.exit_offset_m)
    if cfg.departures.requests_until_s < 0:
        raise ConfigError(f"departures.requests_until_s: must be >= 0, got {cfg.departures.requests_until_s:g}")


def validate_timing(timing: TimingConfig) -> None:
    """A step SUMO's car following can take, and a run of at most MAX_STEPS steps."""
    _positive("timing.dt_s", timing.dt_s)
    if timing.dt_s > SUMO_DEFAULT_TAU_S:
        raise ConfigError(f"timing.dt_s: {timing.dt_s:g} s is longer than SUMO's driver reaction time tau "
                          f"({SUMO_DEFAULT_TAU_S:g} s), the longest step its car following takes without "
                          f"collisions (the paper's step: 0.1 s)")
    _positive("timing.v_ref_mps", timing.v_ref_mps)
    _positive("timing.max_sim_time_s", timing.max_sim_time_s)
    if timing.max_sim_time_s / timing.dt_s > MAX_STEPS:
        raise ConfigError(f"timing.max_sim_time_s: {timing.max_sim_time_s:g} s is more than {MAX_STEPS:,} "
                          f"steps of timing.dt_s = {timing.dt_s:g} s (at most "
                          f"{MAX_STEPS * timing.dt_s:g} s)")


def validate_maneuvers(cfg: ScenarioConfig) -> None:
    """The [maneuvers] values themselves, before any library is compared with them."""
    man = cfg.maneuvers
    _positive("maneuvers.start_offset_m", man.start_offset_m)
    if not 0 <= man.forward_inset_m <= cfg.lot.spot_depth_m:
        raise ConfigError(f"maneuvers.forward_inset_m: {man.forward_inset_m} is not in [0, lot.spot_depth_m]")
    if man.safety_distance_m < 0:
        raise ConfigError(f"maneuvers.safety_distance_m: must be >= 0, got {man.safety_distance_m:g}")
    _positive("maneuvers.corridor_half_length_m", man.corridor_half_length_m)
    if man.min_samples < 2:
        raise ConfigError(f"maneuvers.min_samples: must be at least 2, got {man.min_samples}")
    if man.max_samples < man.min_samples:
        raise ConfigError(f"maneuvers.min_samples: {man.min_samples} is more than maneuvers.max_samples "
                          f"({man.max_samples})")
    _positive("maneuvers.warm_start_sample_s", man.warm_start_sample_s)
    for name in ("time_weight", "effort_weight"):
        if getattr(man, name) < 0:
            raise ConfigError(f"maneuvers.{name}: must be >= 0, got {getattr(man, name):g}")
    if man.build_processes < 1:
        raise ConfigError(f"maneuvers.build_processes: must be at least 1, got {man.build_processes}")
    if man.replan_max_iter < 1:
        raise ConfigError(f"maneuvers.replan_max_iter: must be at least 1, got {man.replan_max_iter}")
    _positive("maneuvers.replan_max_hessian_perturbation", man.replan_max_hessian_perturbation)
    _positive("maneuvers.replan_max_multiplier", man.replan_max_multiplier)
    if man.replan_max_resto_iter < 1:
        raise ConfigError(f"maneuvers.replan_max_resto_iter: must be at least 1, got {man.replan_max_resto_iter}")


def validate_sumo(cfg: ScenarioConfig) -> None:
    """The [sumo] values: those SUMO would refuse later with a less clear message, or not at all."""
    sumo = cfg.sumo
    _positive("sumo.accel_mps2", sumo.accel_mps2)
    _positive("sumo.decel_mps2", sumo.decel_mps2)
    if sumo.min_gap_m < 0:
        raise ConfigError(f"sumo.min_gap_m: must be >= 0, got {sumo.min_gap_m}")
    if not 0.0 <= sumo.sigma <= 1.0:
        raise ConfigError(f"sumo.sigma: must be in [0, 1], got {sumo.sigma}")
    if not 0.0 <= sumo.depart_speed_mps <= cfg.timing.v_ref_mps:
        raise ConfigError(f"sumo.depart_speed_mps: must be in [0, timing.v_ref_mps], got {sumo.depart_speed_mps}")


def check_output_folder(path: Path, key: str) -> None:
    """A folder the config names for files it writes (networks, merged scenarios): neither a file nor
    below one, so that it can be made when it is needed."""
    for p in (path, *path.parents):
        if p.exists():
            if not p.is_dir():
                where = "is a file" if p == path else f"is below the file {p}"
                raise ConfigError(f"{key}: {path} {where}, not a folder")
            return


def validate(cfg: ScenarioConfig) -> None:
    """Reject impossible settings with a message naming the key."""
    lot, veh = cfg.lot, cfg.vehicle
    for name in ("spot_width_m", "spot_depth_m", "lane_width_m", "approach_length_m", "exit_length_m"):
        _positive(f"lot.{name}", getattr(lot, name))
    for name in ("approach_length_m", "exit_length_m"):
        if getattr(lot, name) > MAX_ROAD_M:
            raise ConfigError(f"lot.{name}: {getattr(lot, name):g} m is longer than the {MAX_ROAD_M:g} m a "
                              f"straight road of the lot's network may have")
    for name in ("length_m", "width_m", "wheelbase_m", "max_steer_rad", "max_accel_mps2",
                 "max_speed_mps", "max_steer_rate_radps"):
        _positive(f"vehicle.{name}", getattr(veh, name))
    if not 0 <= veh.rear_overhang_m < veh.length_m:
        raise ConfigError(f"vehicle.rear_overhang_m: must be in [0, length_m), got {veh.rear_overhang_m}")
    if veh.min_speed_mps >= 0:
        raise ConfigError(f"vehicle.min_speed_mps: must be negative (reverse gear), got {veh.min_speed_mps}")
    if veh.width_m >= lot.spot_width_m:
        raise ConfigError(f"lot.spot_width_m: {lot.spot_width_m} m spot is not wider than the "
                          f"{veh.width_m} m vehicle")
    if veh.length_m >= lot.spot_depth_m:
        raise ConfigError(f"lot.spot_depth_m: {lot.spot_depth_m} m spot is not deeper than the "
                          f"{veh.length_m} m vehicle")
    if veh.width_m >= lot.lane_width_m:
        raise ConfigError(f"lot.lane_width_m: {lot.lane_width_m} m lane is not wider than the "
                          f"{veh.width_m} m vehicle")
    validate_aisles(lot, veh)
    n_spots = lot.n_spots
    if n_spots == 0:
        raise ConfigError("lot.aisles: no aisle has a row of spots (rows = []): the entrance leads to no spot")
    if not 0 < lot.initially_free <= n_spots - len(lot.always_occupied):
        spots = " + ".join(f"{a.columns * len(a.rows)} ({a.name!r}{', rows = []' if not a.rows else ''})"
                           for a in lot.aisles)
        raise ConfigError(f"lot.initially_free: {lot.initially_free} is not in "
                          f"[1, {n_spots - len(lot.always_occupied)}]: the aisles have {spots} spots, "
                          f"{len(lot.always_occupied)} of them always occupied")
    names = [a.name for a in lot.aisles]
    for i, ref in enumerate(lot.always_occupied):
        aisle = next((a for a in lot.aisles if a.name == ref.section), None)
        if aisle is None or not 0 <= ref.X < aisle.columns or ref.Y not in (0, 1) \
                or ROW_SIDES[ref.Y] not in aisle.rows:
            raise ConfigError(f"lot.always_occupied[{i}]: no spot {ref.section} X={ref.X} Y={ref.Y}")
    if sorted(lot.search_order) != sorted(names):
        raise ConfigError(f"lot.search_order: must name every aisle once ({', '.join(names)}), "
                          f"got {list(lot.search_order)}")
    if len(lot.lane_names) != 2 or len(set(lot.lane_names)) != 2 or not all(lot.lane_names):
        raise ConfigError(f"lot.lane_names: must be two different names (left lane, right lane), "
                          f"got {list(lot.lane_names)}")
    if lot.takeover_before_gate_m < 0 or lot.takeover_before_gate_m > lot.grid_margin_before_gate_m:
        raise ConfigError(f"lot.takeover_before_gate_m: {lot.takeover_before_gate_m} must be in "
                          f"[0, lot.grid_margin_before_gate_m]")
    _positive("grid.cell_m", cfg.grid.cell_m)
    if cfg.grid.preview_steps < 0:
        raise ConfigError(f"grid.preview_steps: must be >= 0, got {cfg.grid.preview_steps}")
    _positive("grid.footprint_ds_m", cfg.grid.footprint_ds_m)
    validate_timing(cfg.timing)
    arr = cfg.arrivals
    if arr.vehicles < 1:
        raise ConfigError(f"arrivals.vehicles: must be at least 1, got {arr.vehicles}")
    if arr.vehicles > MAX_VEHICLES:
        raise ConfigError(f"arrivals.vehicles: {arr.vehicles} is more than the {MAX_VEHICLES} arrivals a run "
                          f"may have")
    validate_demand(cfg)
    if arr.vehicles > lot.initially_free and cfg.demand.profile == "constant" and not cfg.has_departures:
        raise ConfigError(f"arrivals.vehicles: {arr.vehicles} vehicles but only "
                          f"{lot.initially_free} free spots (lot.initially_free)")
    _positive("arrivals.mean_headway_s", arr.mean_headway_s)
    # A mean gap longer than the time limit leaves most runs without a single arrival (and numbers
    # near the float range overflow the arrival times): such a setting is a mistake, not a scenario.
    if arr.mean_headway_s > cfg.timing.max_sim_time_s:
        raise ConfigError(f"arrivals.mean_headway_s: {arr.mean_headway_s:g} s is longer than "
                          f"timing.max_sim_time_s ({cfg.timing.max_sim_time_s:g} s)")
    for name in ("forward_probability", "left_lane_probability"):
        p = getattr(arr, name)
        if not 0.0 <= p <= 1.0:
            raise ConfigError(f"arrivals.{name}: must be in [0, 1], got {p}")
    pol = cfg.policy
    if pol.name not in ("rs", "is", "fs", "sumo") and ":" not in pol.name:
        raise ConfigError(f"policy.name: {pol.name!r} is not rs, is, fs, sumo or 'module:attribute'")
    if not 0 <= pol.dp < lot.max_columns:
        raise ConfigError(f"policy.dp: {pol.dp} is not in [0, {lot.max_columns - 1}]")
    if pol.one_lane not in lot.lane_names:
        raise ConfigError(f"policy.one_lane: {pol.one_lane!r} is not a lane of the lot "
                          f"({', '.join(lot.lane_names)}, lot.lane_names)")
    if pol.lanes not in (1, 2):
        raise ConfigError(f"policy.lanes: must be 1 or 2, got {pol.lanes}")
    if pol.name == "sumo" and (cfg.has_departures or cfg.demand.profile != "constant"):
        raise ConfigError("policy.name: 'sumo' (SUMO's own parking, the baseline) models arrivals at a constant "
                          "rate only: no [demand] profile, stays or departures")
    validate_maneuvers(cfg)
    for i, step in enumerate(cfg.deadlock.resolve):
        if step not in ("alternative", "replan", "proceed", "central"):
            raise ConfigError(f"deadlock.resolve[{i}]: {step!r} is not 'alternative', 'replan', 'proceed' "
                              "or 'central'")
    if cfg.deadlock.stall_steps < 1:
        raise ConfigError(f"deadlock.stall_steps: must be at least 1, got {cfg.deadlock.stall_steps}")
    if not 0 <= cfg.run.seed <= MAX_SEED:
        raise ConfigError(f"run.seed: {cfg.run.seed} is not in [0, 2**63 - 1]")
    validate_sumo(cfg)
    check_output_folder(cfg.resolve_path(cfg.sumo.net_dir), "sumo.net_dir")
    check_output_folder(cfg.resolve_path(cfg.sumo.net_cache_dir), "sumo.net_cache_dir")
    if cfg.scenario is not None and (problem := check_scenario_values(cfg.scenario, cfg.policy.name)):
        raise ConfigError(problem)
    if cfg.scenario is not None:
        check_output_folder(cfg.resolve_path(cfg.scenario.build_dir), "scenario.build_dir")


__all__ = [
    "AisleConfig", "ArrivalConfig", "ConfigError", "DeadlockConfig", "DemandConfig", "DeparturesConfig", "DestinationConfig", "GridConfig", "LotConfig", "MAX_SEED",
    "ManeuverConfig",
    "OriginConfig", "PolicyConfig", "RulesConfig", "RunConfig", "ScenarioConfig", "SpotRef", "StreetScenarioConfig",
    "SumoConfig", "TimingConfig",
    "TurnConfig", "VehicleConfig", "from_dict", "load_config", "replace", "to_dict", "validate",
]
