"""The [scenario] section of a config: the user's SUMO scenario the lot joins, where and how.

Absent from a config, a run is the lot alone (the paper's setting). Present, the lot's network is
merged into the user's (merge.py) and the fleet arrives through the user's streets (docs/scenarios.md).
Validation of what needs the network (the junction exists, the lot clears the streets, routes
exist) happens when the scenario is built; here only the values themselves are checked.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal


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
    placement: tuple[float, ...] = ()    # as scenario.placement
    share: float = 1.0                   # its share of the fleet (against scenario.share)


@dataclass(frozen=True)
class StreetScenarioConfig:
    """The user's scenario and where the lot joins it (paths relative to the config file)."""

    sumocfg: str = ""                    # the user's .sumocfg (net, route and additional files), or ...
    net: str = ""                        # ... its net file,
    routes: tuple[str, ...] = ()         # route files (background demand; may be empty)
    additional: tuple[str, ...] = ()     # and additional files
    junction: str = ""                   # the network junction where the lot's access road begins and
                                         # its egress road ends
    placement: tuple[float, ...] = ()    # (x, y, rotation_deg): the lot's origin in the network's
                                         # coordinates and the turn of its x axis (CCW); empty: the lot
                                         # in the block up and right of the junction (placement.py)
    clearance_m: float = 15.0            # default placement: the lot's corner this far from the junction
                                         # on both axes; and no street lane closer than half of it to the lot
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
    build_dir: str = "../build/scenarios"  # merged networks, one folder per hash of their inputs
    more_lots: tuple[MoreLotConfig, ...] = ()  # further lots in the network (docs/scenarios.md)
    share: float = 1.0                   # with more_lots: this config's lot's share of the fleet
    assign: Literal["share", "nearest"] = "share"  # with more_lots: a fleet vehicle goes to a lot by the
                                         # shares, or to the lot nearest its origin (shortest route)


def check_scenario_values(sc: StreetScenarioConfig, policy: str = "") -> str | None:
    """The first bad value as a message naming its key, or None."""
    if policy == "sumo":
        return "policy.name: 'sumo' (SUMO's own parking) runs the lot alone; a [scenario] config needs rs, is or fs"
    if bool(sc.sumocfg) == bool(sc.net):
        return "scenario: give either scenario.sumocfg or scenario.net (exactly one)"
    if sc.sumocfg and (sc.routes or sc.additional):
        return "scenario.routes: with scenario.sumocfg the route and additional files come from it"
    if not sc.junction:
        return "scenario.junction: name the network junction where the lot joins"
    if sc.placement and len(sc.placement) != 3:
        return f"scenario.placement: expected [x, y, rotation_deg], got {list(sc.placement)}"
    if not (sc.clearance_m > 0 and math.isfinite(sc.clearance_m)):
        return f"scenario.clearance_m: must be positive, got {sc.clearance_m}"
    for i, o in enumerate(sc.origins):
        if not o.edge:
            return f"scenario.origins[{i}].edge: must name an edge"
        if not o.weight > 0:
            return f"scenario.origins[{i}].weight: must be positive, got {o.weight}"
    for i, d in enumerate(sc.destinations):
        if not d.edge:
            return f"scenario.destinations[{i}].edge: must name an edge"
        if not d.weight > 0:
            return f"scenario.destinations[{i}].weight: must be positive, got {d.weight}"
    names = set()
    for i, more in enumerate(sc.more_lots):
        key = f"scenario.more_lots[{i}]"
        if not more.name.isalnum() or more.name in names:
            return f"{key}.name: {more.name!r} must be a unique name of letters and digits"
        names.add(more.name)
        if not more.config or not more.junction:
            return f"{key}: name its config and its junction"
        if more.placement and len(more.placement) != 3:
            return f"{key}.placement: expected [x, y, rotation_deg], got {list(more.placement)}"
        if not more.share > 0:
            return f"{key}.share: must be positive, got {more.share}"
    for name in ("street_max_speed_mps", "queue_gap_m", "queue_sample_s", "access_speed_mps", "share"):
        if not getattr(sc, name) > 0:
            return f"scenario.{name}: must be positive, got {getattr(sc, name)}"
    return None
