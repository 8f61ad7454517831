"""A scenario ready to run: the user's files read and checked, the merged network built, the
origins' routes checked, and SUMO's command line for it. Everything here fails with a
ScenarioError before a run folder is written."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from ..config import ScenarioConfig
from ..layout import LaneId, Lot
from ..sumo.binaries import sumo_binary
from ..sumo.seed import sumo_seed
from .errors import ScenarioError
from .leaving import check_destinations
from .driveway import access_edge, driveway_edges
from .merge import MergedFiles, check_origins, ensure_merged, read_merged
from .netfile import NetInfo, UserScenario, open_xml, read_net, read_user_scenario, vehicle_classes

ROUTE_EDGE_ATTRS = ("edges", "from", "to", "via")


@dataclass(frozen=True)
class PreparedScenario:
    user: UserScenario
    user_net: NetInfo
    merged: MergedFiles
    origins: list[tuple[str, float]]
    configs: list[ScenarioConfig]      # every lot's config (lots.py): [cfg] for a single lot
    lot_origins: list[list[tuple[str, float]]]  # each lot's origins (all of them, but with assign = "nearest")
    destinations: list[tuple[str, float]] = field(default_factory=list)  # scenario.destinations (vehicles
                                                                        # that leave); empty: their origins
    lefthand: bool = False             # the network keeps left (SUMO numbers its lanes from the left)


def prepare_scenario(cfg: ScenarioConfig, lot: Lot) -> PreparedScenario:
    user = read_user_scenario(cfg)
    step = user.options.get("step-length")
    if step is not None and abs(float(step) - cfg.timing.dt_s) > 1e-9:
        raise ScenarioError(f"scenario.sumocfg: step-length {step} s differs from timing.dt_s "
                            f"{cfg.timing.dt_s:g} s (the lot's step; SUMO runs at one step length)")
    user_net = read_net(user.net)
    check_fleet_class(cfg, user)
    from .lots import lot_configs, more_sites, nearest_lots

    configs = lot_configs(cfg)
    more = more_sites(cfg)
    # the lot's edges count: a trip may end at a lot parkingArea
    check_route_files(user, set(user_net.edges) | driveway_edges(lot) |
                      {e for site in more for e in driveway_edges(site.lot, site.prefix)})
    merged = ensure_merged(configs[0], lot, user, user_net, more)
    merged_net = read_merged(merged)
    origins = check_origins(cfg, merged_net, user_net)
    for prefix, _, _ in merged.more:
        check_origins(cfg, merged_net, user_net, prefix)
    lot_origins = [origins] * len(configs)
    if len(configs) > 1 and cfg.scenario.assign == "nearest":  # each origin's fleet to its nearest lot
        accesses = [prefix + access_edge(LaneId.RIGHT) for prefix in ("", *(p for p, _, _ in merged.more))]
        lot_origins = nearest_lots(origins, accesses, merged_net, cfg.scenario.fleet_vclass)
        configs = lot_configs(cfg, [sum(w for _, w in per) for per in lot_origins])
    destinations = check_destinations(cfg, merged_net, user_net, origins) if cfg.has_departures else []
    return PreparedScenario(user, user_net, merged, origins, configs, lot_origins, destinations,
                            merged_net.lefthand)


def check_fleet_class(cfg: ScenarioConfig, user: UserScenario) -> None:
    """No vehicle type of the user's files has the fleet's class (the lot's roads allow it alone)."""
    vclass = cfg.scenario.fleet_vclass
    for vtype, cls in vehicle_classes((*user.routes, *user.additional), "scenario.routes").items():
        if cls == vclass:
            raise ScenarioError(f"scenario.fleet_vclass: {vclass!r} is the class of the scenario's vehicle type "
                                f"{vtype!r}; give the fleet another class (custom1 or custom2)")


def check_route_files(user: UserScenario, edges: set[str]) -> None:
    """Route files that SUMO could not load: not XML, or naming an edge the merged network will lack."""
    for path in user.routes:
        root = open_xml(path, "scenario.routes")
        for el in root.iter():
            for attr in ROUTE_EDGE_ATTRS:
                for edge in el.attrib.get(attr, "").split() if el.tag in ("route", "trip", "flow", "vehicle") else ():
                    if edge not in edges:
                        raise ScenarioError(f"scenario.routes: {path.name} does not load: "
                                            f"{el.tag} {el.attrib.get('id', '')!r} uses edge {edge!r}, "
                                            f"not in the network")


def statistics_path(tripinfo: Path) -> Path:
    """SUMO's statistic output of a run, beside its tripinfo."""
    return tripinfo.with_name("statistics.xml")


def scenario_command(cfg: ScenarioConfig, prepared: PreparedScenario, seed: int, tripinfo: Path,
                     gui: bool = False) -> list[str]:
    """SUMO's command line: the user's own .sumocfg (so its options hold) with the merged network,
    the user's demand and additionals and the lot's files. The lot sets only what it must: the step
    length (checked against the scenario's), Euler integration unless the scenario chose otherwise
    (the placed type's action step would switch SUMO to ballistic), the seed, and output files.
    Teleporting and collision handling stay the scenario's."""
    user, merged = prepared.user, prepared.merged
    cmd = [str(sumo_binary("sumo-gui" if gui else "sumo"))]
    if cfg.scenario is not None and cfg.scenario.sumocfg:
        cmd += ["-c", str(cfg.resolve_path(cfg.scenario.sumocfg))]
    additional = [*(str(p) for p in merged.additional), str(merged.parking),
                  *(str(parking) for _, _, parking in merged.more), str(merged.fleet)]
    cmd += ["--net-file", str(merged.net), "--additional-files", ",".join(additional),
            "--step-length", repr(cfg.timing.dt_s), "--seed", str(sumo_seed(seed)),
            "--tripinfo-output", str(tripinfo), "--statistic-output", str(statistics_path(tripinfo)),
            "--no-step-log", "true", "--duration-log.disable", "true"]
    if merged.routes:
        cmd += ["--route-files", ",".join(str(p) for p in merged.routes)]
    if "step-method.ballistic" not in user.options:
        cmd += ["--step-method.ballistic", "false"]
    if gui:  # start at once and close at the end: the run drives the steps
        cmd += ["--start", "true", "--quit-on-end", "true", "--window-size", "1400,900"]
    return cmd
