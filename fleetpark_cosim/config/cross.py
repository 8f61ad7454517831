"""The checks that relate two or more sections: each section's own values are checked by its
dataclass (`check`); these run after all of them (scenario_config.validate), in this order."""

from __future__ import annotations

from .demand import ArrivalConfig, DemandConfig
from .errors import ConfigError
from .lot import LotConfig
from .maneuvers import ManeuverConfig
from .policy import PolicyConfig
from .sumo import SumoConfig
from .timing import TimingConfig
from .vehicle import VehicleConfig


def check_vehicle_fits_lot(veh: VehicleConfig, lot: LotConfig) -> None:
    """Spots wider and deeper, and lanes wider, than the vehicle; turns it can drive through."""
    if veh.width_m >= lot.spot_width_m:
        raise ConfigError(f"lot.spot_width_m: {lot.spot_width_m} m spot is not wider than the "
                          f"{veh.width_m} m vehicle")
    if veh.length_m >= lot.spot_depth_m:
        raise ConfigError(f"lot.spot_depth_m: {lot.spot_depth_m} m spot is not deeper than the "
                          f"{veh.length_m} m vehicle")
    if veh.width_m >= lot.lane_width_m:
        raise ConfigError(f"lot.lane_width_m: {lot.lane_width_m} m lane is not wider than the "
                          f"{veh.width_m} m vehicle")
    for i, turn in enumerate(lot.turns):
        if turn.outer_radius_m + veh.width_m / 2 > turn.area_width_m + 1e-9:
            raise ConfigError(f"lot.turns[{i}].outer_radius_m: {turn.outer_radius_m} m turn does not fit the "
                              f"{turn.area_width_m} m turning area")


def check_arrivals_fit(arr: ArrivalConfig, dem: DemandConfig, lot: LotConfig, timing: TimingConfig) -> None:
    """Arrivals the lot can take where none leave, at a headway within the run."""
    if arr.vehicles > lot.initially_free and dem.profile == "constant" and not dem.has_departures:
        raise ConfigError(f"arrivals.vehicles: {arr.vehicles} vehicles but only "
                          f"{lot.initially_free} free spots (lot.initially_free)")
    # A mean gap longer than the time limit leaves most runs without a single arrival (and numbers
    # near the float range overflow the arrival times): such a setting is a mistake, not a scenario.
    if arr.mean_headway_s > timing.max_sim_time_s:
        raise ConfigError(f"arrivals.mean_headway_s: {arr.mean_headway_s:g} s is longer than "
                          f"timing.max_sim_time_s ({timing.max_sim_time_s:g} s)")


def check_policy_fits(pol: PolicyConfig, lot: LotConfig, dem: DemandConfig) -> None:
    """A search interval within the lot, a lane of the lot; the SUMO baseline only for the paper's
    constant-rate arrivals."""
    if not 0 <= pol.dp < lot.max_columns:
        raise ConfigError(f"policy.dp: {pol.dp} is not in [0, {lot.max_columns - 1}]")
    if pol.one_lane not in lot.lane_names:
        raise ConfigError(f"policy.one_lane: {pol.one_lane!r} is not a lane of the lot "
                          f"({', '.join(lot.lane_names)}, lot.lane_names)")
    if pol.name == "sumo" and (dem.has_departures or dem.profile != "constant"):
        raise ConfigError("policy.name: 'sumo' (SUMO's own parking, the baseline) models arrivals at a constant "
                          "rate only: no [demand] profile, stays or departures")


def check_maneuvers_fit(man: ManeuverConfig, lot: LotConfig) -> None:
    """A forward-parking inset within the spot."""
    if not 0 <= man.forward_inset_m <= lot.spot_depth_m:
        raise ConfigError(f"maneuvers.forward_inset_m: {man.forward_inset_m} is not in [0, lot.spot_depth_m]")


def check_sumo_fits(sumo: SumoConfig, timing: TimingConfig) -> None:
    """Arrivals inserted no faster than the queue drives."""
    if not 0.0 <= sumo.depart_speed_mps <= timing.v_ref_mps:
        raise ConfigError(f"sumo.depart_speed_mps: must be in [0, timing.v_ref_mps], got {sumo.depart_speed_mps}")


def check_scenario_fits(pol: PolicyConfig) -> None:
    """A street scenario (the config has a [scenario]) is driven by the controller."""
    if pol.name == "sumo":
        raise ConfigError("policy.name: 'sumo' (SUMO's own parking) runs the lot alone; a [scenario] config "
                          "needs rs, is or fs")
