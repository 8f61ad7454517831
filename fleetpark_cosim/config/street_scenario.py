"""The [scenario] section: the user's SUMO scenario the lot joins, where and how.

Absent from a config, a run is the lot alone (the paper's setting). Present, the lot's network is
merged into the user's (scenario/merge.py) and the fleet arrives through the user's streets
(docs/scenarios.md). Validation of what needs the network (the junction exists, the lot clears the
streets, routes exist) happens when the scenario is built (scenario/prepare.py); here only the values
themselves are checked (what they allow of the other sections: cross.py).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from .errors import ConfigError


@dataclass(frozen=True)
class OriginConfig:
    """An edge of the user's network where fleet vehicles enter, with its share of them."""

    edge: str = ""
    weight: float = 1.0


@dataclass(frozen=True)
class DestinationConfig:
    """An edge of the user's network where fleet vehicles that leave the lot end their trip, with its share."""

    edge: str = ""
    weight: float = 1.0


@dataclass(frozen=True)
class MoreLotConfig:
    """A further lot in the same network, with its own controller, grid and maneuver library."""

    name: str = ""                       # prefix of its SUMO ids and its run-folder part (letters, digits)
    config: str = ""                     # a config file whose [lot], [vehicle], [grid], [maneuvers],
                                         # [policy], [rules], [deadlock] and [sumo] describe it
    junction: str = ""
    placement: tuple[float, ...] | str = "auto"  # as scenario.placement
    share: float = 1.0                   # its share of the fleet (against scenario.share)


# SUMO's classes that neither its default vehicle types nor netconvert's road types use: a fleet of
# one of them is told apart from every background vehicle by its class alone
FLEET_VCLASSES = ("custom1", "custom2")


@dataclass(frozen=True)
class StreetScenarioConfig:
    """The user's scenario and where the lot joins it (paths relative to the config file)."""

    sumocfg: str = ""                    # the user's .sumocfg (net, route and additional files), or ...
    net: str = ""                        # ... its net file,
    routes: tuple[str, ...] = ()         # route files (background demand; may be empty)
    additional: tuple[str, ...] = ()     # and additional files
    junction: str = ""                   # the network junction where the lot's access road begins and
                                         # its egress road ends
    placement: tuple[float, ...] | str = "auto"  # (x, y, rotation_deg): the lot's origin in the network's
                                         # coordinates and the turn of its x axis (CCW); "auto": the nearest
                                         # free place around the junction (placement_search.py)
    clearance_m: float = 15.0            # no street lane closer than half of this to the lot
    placement_search_m: float = 300.0    # "auto": how far from the junction the search looks (m)
    placement_rotation_step_deg: float = 15.0  # "auto": the turns of the lot it tries
    road_lead_m: float = 10.0            # the access road's straight piece into the approach, and the egress
                                         # road's out of the exit road (m)
    road_turn_radius_m: float = 10.0     # the access and egress roads' bends: centre-line radius (m; less
                                         # where a road is shorter)
    fleet_vclass: str = "custom1"        # the fleet's SUMO vehicle class: the lot's roads allow it alone, and
                                         # it may use every lane a passenger car may (docs/scenarios.md)
    origins: tuple[OriginConfig, ...] = ()  # where fleet vehicles enter; empty: every fringe edge of the
                                         # network (an edge with no incoming edge), equal weights
    destinations: tuple[DestinationConfig, ...] = ()  # where vehicles that leave the lot drive to (with
                                         # [demand] stays); empty: back to the vehicle's origin edge
    fleet_vtypes: tuple[str, ...] = ()   # vehicles of the user's route files of these types are fleet
                                         # vehicles too (as is any with a stop at a lot parkingArea)
    street_max_speed_mps: float = 55.55  # a fleet vehicle's top speed in the streets (SUMO's passenger
                                         # default: the speed limits decide)
    queue_gap_m: float = 30.0            # spillback: halting fleet vehicles this close (front to back) belong
                                         # to one queue: spans a signalised junction and a waiting car
    queue_sample_s: float = 1.0          # spillback.csv: one row per this many seconds
    compare_no_fleet: bool = True        # also run the background alone and report the lot's cost
    access_speed_mps: float = 8.33       # speed limit of the roads between the junction and the lot's
                                         # approach and exit (a driveway's 30 km/h)
    build_dir: str = "@project/build/scenarios"  # merged networks, one folder per hash of their inputs
    more_lots: tuple[MoreLotConfig, ...] = ()  # further lots in the network (docs/scenarios.md)
    share: float = 1.0                   # with more_lots: this config's lot's share of the fleet
    assign: Literal["share", "nearest"] = "share"  # with more_lots: a fleet vehicle goes to a lot by the
                                         # shares, or to the lot nearest its origin (shortest route)

    def check(self) -> None:
        """The [scenario] values: one network, a junction, placements, positive lengths and speeds, a
        fleet class of its own, origins and destinations with positive weights, further lots."""
        if bool(self.sumocfg) == bool(self.net):
            raise ConfigError("scenario: give either scenario.sumocfg or scenario.net (exactly one)")
        if self.sumocfg and (self.routes or self.additional):
            raise ConfigError("scenario.routes: with scenario.sumocfg the route and additional files come from it")
        if not self.junction:
            raise ConfigError("scenario.junction: name the network junction where the lot joins")
        _check_placement(self.placement, "scenario.placement")
        for name in ("placement_search_m", "placement_rotation_step_deg", "road_lead_m", "road_turn_radius_m"):
            value = getattr(self, name)
            if not (value > 0 and math.isfinite(value)):
                raise ConfigError(f"scenario.{name}: must be positive, got {value}")
        if self.placement_rotation_step_deg > 360:
            raise ConfigError(f"scenario.placement_rotation_step_deg: at most 360, "
                              f"got {self.placement_rotation_step_deg}")
        if self.fleet_vclass not in FLEET_VCLASSES:
            raise ConfigError(f"scenario.fleet_vclass: {self.fleet_vclass!r} is not one of "
                              f"{', '.join(FLEET_VCLASSES)} (SUMO's classes no road or vehicle uses by default)")
        if not (self.clearance_m > 0 and math.isfinite(self.clearance_m)):
            raise ConfigError(f"scenario.clearance_m: must be positive, got {self.clearance_m}")
        for kind, ends in (("origins", self.origins), ("destinations", self.destinations)):
            for i, end in enumerate(ends):
                if not end.edge:
                    raise ConfigError(f"scenario.{kind}[{i}].edge: must name an edge")
                if not end.weight > 0:
                    raise ConfigError(f"scenario.{kind}[{i}].weight: must be positive, got {end.weight}")
        names = set()
        for i, more in enumerate(self.more_lots):
            key = f"scenario.more_lots[{i}]"
            if not more.name.isalnum() or more.name in names:
                raise ConfigError(f"{key}.name: {more.name!r} must be a unique name of letters and digits")
            names.add(more.name)
            if not more.config or not more.junction:
                raise ConfigError(f"{key}: name its config and its junction")
            _check_placement(more.placement, f"{key}.placement")
            if not more.share > 0:
                raise ConfigError(f"{key}.share: must be positive, got {more.share}")
        for name in ("street_max_speed_mps", "queue_gap_m", "queue_sample_s", "access_speed_mps", "share"):
            if not getattr(self, name) > 0:
                raise ConfigError(f"scenario.{name}: must be positive, got {getattr(self, name)}")


def _check_placement(placement: tuple[float, ...] | str, key: str) -> None:
    """A placement: "auto", or three numbers (x, y, rotation_deg)."""
    if isinstance(placement, str):
        if placement != "auto":
            raise ConfigError(f"{key}: expected \"auto\" or [x, y, rotation_deg], got {placement!r}")
        return
    if len(placement) != 3:
        raise ConfigError(f"{key}: expected [x, y, rotation_deg], got {list(placement)}")
