"""Builds the corpus of SUMO networks the paper's lot is attached to: netgenerate grids, spiders and
random networks (1-3 lanes; traffic lights, priority and right-before-left junctions; left-hand
traffic; sidewalks, crossings and bicycle lanes), demand made by randomTrips.py (trips, routes,
flows, pedestrians and person trips; cars, buses, trucks, bicycles), step lengths from 0.05 s to
1 s, .sumocfg files with `begin` and `end`, gzipped files, several junctions, the lot placed by
the package's search (`scenario.placement = "auto"`, every case but those below) and at given turns,
a few hand-made networks, and some of SUMO's own example scenarios (tools/game).

    python sumo_net/corpus/make_corpus.py [--out build/corpus] [--group G] [--case NAME] [--list]

Every case is a folder: its network, its demand, `case.sumocfg`, `case.toml` (the config a user
would write: `[scenario]` pointing at them) and `case.json` (its group, what it covers and the
outcomes it may have, read by check.py). Everything comes from fixed seeds and settings: the same
bytes on every run. `benchmarks/bench_networks.py` runs the corpus; `tests/test_network_corpus.py`
a sample of it.
"""

from __future__ import annotations

import argparse
import gzip
import json
import os
import re
import shutil
import subprocess
import sys
import tomllib
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field, replace
from pathlib import Path

import sumo

from fleetpark_cosim.config import ScenarioConfig, from_dict
from fleetpark_cosim.layout import build_lot
from fleetpark_cosim.scenario.errors import ScenarioError
from fleetpark_cosim.scenario.netfile import NetInfo, read_net
from fleetpark_cosim.scenario.placement_search import search_placement

sys.path.insert(0, str(Path(__file__).resolve().parent))
from freespace import junctions, origins_for, placement_at_turn  # noqa: E402

SUMO_HOME = Path(sumo.SUMO_HOME)
GAME = SUMO_HOME / "tools" / "game"
HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
DEFAULT_OUT = ROOT / "build" / "corpus"
SPEED_MPS = 13.89                  # netgenerate's streets: 50 km/h
MAX_SEARCHES = 4                   # junctions tried for room for the lot before one is taken unchecked
# the lot's config in every case: the paper's lot with the town's roads (configs/town.toml)
LOT_TOML = """[lot]
lane_names = ["inner", "outer"]
approach_length_m = 40.0
exit_length_m = 50.0
always_occupied = [
    { section = "far", X = 20, Y = 0 },
    { section = "far", X = 21, Y = 0 },
    { section = "far", X = 20, Y = 1 },
    { section = "far", X = 21, Y = 1 },
]
"""


# ---------------------------------------------------------------------------------------------- specs
@dataclass(frozen=True)
class NetSpec:
    """A network made by netgenerate (kind grid, spider or rand)."""

    kind: str = "grid"
    lanes: int = 1
    junction_type: str = "traffic_light"
    size: int = 4                  # grid: junctions per side; spider: arms; rand: iterations
    spacing_m: float = 250.0       # grid: block length; spider: circle distance; rand: min distance
    circles: int = 3               # spider only
    seed: int = 1                  # rand only (grid and spider have no random part)
    lefthand: bool = False
    sidewalks: bool = False
    crossings: bool = False
    bikelanes: bool = False
    turnarounds: bool = False

    def key(self) -> str:
        return json.dumps(self.__dict__, sort_keys=True)

    def args(self) -> list[str]:
        a = [f"--{self.kind}"]
        if self.kind == "grid":
            a += ["--grid.number", str(self.size), "--grid.length", f"{self.spacing_m:g}"]
        elif self.kind == "spider":
            a += ["--spider.arm-number", str(self.size), "--spider.circle-number", str(self.circles),
                  "--spider.space-radius", f"{self.spacing_m:g}", "--spider.omit-center", "true"]
        else:
            a += ["--rand.iterations", str(self.size), "--rand.min-distance", f"{self.spacing_m:g}",
                  "--rand.max-distance", f"{2 * self.spacing_m:g}", "--seed", str(self.seed)]
        a += ["--default.lanenumber", str(self.lanes), "--default.speed", str(SPEED_MPS),
              "--default-junction-type", self.junction_type, "--no-turnarounds", str(not self.turnarounds).lower()]
        if self.lefthand:
            a.append("--lefthand")
        if self.sidewalks:
            a.append("--sidewalks.guess")
        if self.crossings:
            a.append("--crossings.guess")
        if self.bikelanes:
            a.append("--bikelanes.guess")
        return a


@dataclass(frozen=True)
class Handmade:
    """A network netconvert builds from plain node and edge files written here."""

    name: str

    def key(self) -> str:
        return f"handmade:{self.name}"


@dataclass(frozen=True)
class Example:
    """One of SUMO's example scenarios (tools/game): its network copied. Its own demand and signal
    programs are a game's (the player switches the lights): left alone they jam (SUMO alone on them:
    200-370 teleports in each), so the case's demand is made by randomTrips.py like the others."""

    name: str                      # its .sumocfg's name in tools/game
    programs: bool = False         # also its signal programs (additional files)

    def key(self) -> str:
        return f"example:{self.name}:{self.programs}"



@dataclass(frozen=True)
class Demand:
    """One randomTrips.py run (one route file)."""

    name: str = "background"
    kind: str = "routes"           # routes (-r, duarouter), trips (-o only), flows (--flows, trips)
    period_s: float = 4.0
    begin_s: float = 0.0
    end_s: float = 400.0
    flows: int = 0
    vehicle_class: str = ""        # --vehicle-class and --vclass
    persons: str = ""              # "", "pedestrians" or "persontrips"
    trip_attributes: str = ""
    min_distance_m: float = 300.0
    fringe_factor: str = "1"       # randomTrips' --fringe-factor ("max": trips from fringe to fringe)
    seed: int = 13

    def args(self, net: str, out: str) -> list[str]:
        trips = out.replace(".rou.xml", ".trips.xml")
        a = ["-n", net, "--seed", str(self.seed), "--begin", f"{self.begin_s:g}", "--end", f"{self.end_s:g}",
             "--period", f"{self.period_s:g}", "--min-distance", f"{self.min_distance_m:g}",
             "--fringe-factor", self.fringe_factor, "--prefix", self.name[:3], "--validate"]
        a += ["-o", out] if self.kind == "trips" else ["-o", trips, "-r", out]
        if self.flows:
            a += ["--flows", str(self.flows)]
        if self.vehicle_class:
            a += ["--vehicle-class", self.vehicle_class, "--vclass", self.vehicle_class]
        if self.persons:
            a.append(f"--{self.persons}")
        if self.trip_attributes:
            a += ["--trip-attributes", self.trip_attributes]
        return a


@dataclass(frozen=True)
class Site:
    """Where the lot joins (make_corpus._site): the index-th junction (freespace.junctions: inside
    or on the fringe) where the package finds room for it, or a given junction. The lot is placed
    by the package's search (placement "auto"), or turned by `rotation` at the nearest placement the
    package's check accepts (freespace.placement_at_turn), or at a given placement."""

    where: str = "inside"
    index: int = 0
    rotation: float | None = None  # a placement turned by this much, written into the case
    junction: str = ""             # given: this junction ...
    placement: tuple[float, ...] = ()   # ... and this placement (empty: "auto")


@dataclass(frozen=True)
class Case:
    name: str
    group: str
    about: str
    net: NetSpec | Handmade | Example = NetSpec()
    demand: tuple[Demand, ...] = (Demand(),)
    site: Site = Site()
    dt_s: float = 0.1
    sumocfg_step_s: float | None = None    # the .sumocfg's step-length (default: dt_s)
    begin_s: float | None = None
    end_s: float | None = None
    gz_net: bool = False
    gz_routes: bool = False
    playback: str = "per_step"
    vehicles: int = 16
    headway_s: float = 6.0
    origins: str = "listed"                # listed: up to three fringe edges with a route (or origin_edges);
                                           # fringe: none given (the software takes every fringe edge)
    origin_edges: tuple[str, ...] = ()
    compare_no_fleet: bool = False
    routes_as_additional: bool = False     # the demand listed in additional-files, not route-files
    max_sim_time_s: float = 1800.0
    expect: tuple[str, ...] = ("ok",)      # the outcomes the software may give (check.py)
    refusal: str = ""                      # where "refused" is allowed: a regex its line must match


GRID = NetSpec()
GRID_WIDE = NetSpec(spacing_m=320.0)
SPIDER = NetSpec("spider", junction_type="priority", size=6, spacing_m=160.0)
RAND = NetSpec("rand", junction_type="priority", size=60, spacing_m=150.0, seed=3)


def _cases() -> list[Case]:
    c: list[Case] = []
    add = c.append
    # netgenerate grids, spiders and random networks; lanes and junction types
    for lanes in (1, 2, 3):
        for jt in ("traffic_light", "priority", "right_before_left"):
            net = replace(GRID, lanes=lanes, junction_type=jt)
            add(Case(f"grid_{jt}_{lanes}lane", "grid", f"4 x 4 grid, 250 m blocks, {lanes} lane(s), {jt}, "
                     "lot at the junction nearest the centre", net))
    add(Case("grid_fringe_corner", "grid", "grid, the lot at a corner junction",
             GRID, site=Site("fringe")))
    add(Case("grid_fringe_second", "grid", "grid, the lot at another junction on the edge of the network",
             GRID, site=Site("fringe", index=2)))
    add(Case("grid_turnarounds", "grid", "grid with U-turns at every junction (netgenerate's default)",
             replace(GRID, turnarounds=True)))
    for name, net, about in (
            ("spider_priority_1lane", SPIDER, "spider, 6 arms, 3 circles 160 m apart, priority"),
            ("spider_tl_2lane", replace(SPIDER, lanes=2, junction_type="traffic_light"), "spider, 2 lanes, signals"),
            ("spider_rbl_1lane", replace(SPIDER, junction_type="right_before_left"), "spider, right before left")):
        add(Case(name, "spider", about + ", the lot at an inner junction", net, site=Site()))
    add(Case("spider_fringe", "spider", "spider, the lot at a junction on the outer circle", SPIDER,
             site=Site("fringe")))
    for name, net, site, about in (
            ("rand_priority_a", RAND, Site(), "random network (60 iterations), priority"),
            ("rand_priority_b", RAND, Site(index=1), "the same network, another junction"),
            ("rand_tl_2lane", replace(RAND, lanes=2, junction_type="traffic_light", seed=4), Site(),
             "random network, 2 lanes, signals"),
            ("rand_rbl", replace(RAND, junction_type="right_before_left", seed=5), Site(),
             "random network, right before left"),
            ("rand_fringe_default_origins", RAND, Site("fringe"),
             "random network, lot on the fringe, no origins given (every fringe edge)")):
        add(Case(name, "random", about, net, site=site,
                 origins="fringe" if "default_origins" in name else "listed"))
    add(Case("rand_large", "random", "random network of 400 junctions, 450 background vehicles (the benchmark's)",
             NetSpec("rand", junction_type="priority", size=400, spacing_m=100.0, seed=7),
             (Demand(period_s=600 / 450, end_s=600.0, min_distance_m=500.0),), Site(),
             vehicles=24, max_sim_time_s=3600.0))
    # left-hand traffic
    for name, net in (("lefthand_grid_tl", replace(GRID, lefthand=True)),
                      ("lefthand_grid_priority_2lane", replace(GRID, lefthand=True, lanes=2, junction_type="priority")),
                      ("lefthand_spider", replace(SPIDER, lefthand=True)),
                      ("lefthand_rand", replace(RAND, lefthand=True))):
        add(Case(name, "lefthand", f"{name.split('_')[1]} network with --lefthand", net, site=Site()))
    # sidewalks, crossings, pedestrians
    walk = replace(GRID, sidewalks=True, crossings=True)
    add(Case("sidewalks_crossings_grid", "pedestrians", "grid with --sidewalks.guess --crossings.guess, cars only",
             walk, site=Site()))
    add(Case("sidewalks_crossings_pedestrians", "pedestrians", "the same grid with walking pedestrians "
             "(randomTrips --pedestrians)", walk,
             (Demand(), Demand("pedestrians", period_s=8.0, persons="pedestrians", min_distance_m=200.0)),
             Site()))
    add(Case("sidewalks_crossings_persontrips", "pedestrians", "priority grid with sidewalks, crossings and "
             "person trips (randomTrips --persontrips)", replace(walk, junction_type="priority"),
             (Demand(), Demand("persons", period_s=8.0, persons="persontrips", min_distance_m=200.0)),
             Site()))
    add(Case("sidewalks_only_grid", "pedestrians", "grid with sidewalks but no crossings",
             replace(GRID, sidewalks=True), site=Site()))
    add(Case("sidewalks_crossings_rand", "pedestrians", "random network with sidewalks and crossings, signals",
             replace(RAND, sidewalks=True, crossings=True, junction_type="traffic_light"),
             (Demand(), Demand("pedestrians", period_s=10.0, persons="pedestrians", min_distance_m=200.0)),
             Site()))
    add(Case("pedestrians_no_sidewalks", "pedestrians", "pedestrians on a grid without sidewalks (they walk on "
             "the road lanes)", GRID, (Demand(), Demand("pedestrians", period_s=10.0, persons="pedestrians"))))
    # bicycle lanes and bicycles
    bike = replace(GRID, bikelanes=True, junction_type="priority")
    add(Case("bikelanes_grid", "bicycles", "grid with --bikelanes.guess, cars only", bike, site=Site()))
    add(Case("bikelanes_grid_bicycles", "bicycles", "the same grid with bicycle trips", bike,
             (Demand(), Demand("bicycles", period_s=8.0, vehicle_class="bicycle")), Site()))
    add(Case("bikelanes_sidewalks_grid", "bicycles", "grid with bicycle lanes, sidewalks and crossings, mixed demand",
             replace(bike, sidewalks=True, crossings=True, junction_type="traffic_light"),
             (Demand(), Demand("bicycles", period_s=10.0, vehicle_class="bicycle"),
              Demand("pedestrians", period_s=10.0, persons="pedestrians", min_distance_m=200.0)), Site()))
    add(Case("bicycles_no_bikelanes", "bicycles", "bicycles sharing the road lanes of a grid",
             demand=(Demand(), Demand("bicycles", period_s=8.0, vehicle_class="bicycle"))))
    # step lengths
    for dt in (0.05, 0.1, 0.2, 0.5, 1.0):
        add(Case(f"dt_{dt:g}", "step_length", f"signalised grid at step length {dt:g} s (timing.dt_s and the "
                 ".sumocfg's step-length)", dt_s=dt, expect=("ok",) if dt == 0.1 else ("ok", "refused"),
                 refusal=r"dt_s|step"))
    for dt in (0.05, 0.5):
        add(Case(f"dt_{dt:g}_physical", "step_length", f"step length {dt:g} s with timing.playback = physical",
                 dt_s=dt, playback="physical", expect=("ok", "refused"), refusal=r"dt_s|step|playback"))
    add(Case("dt_mismatch", "step_length", "the .sumocfg's step-length 0.2 s against timing.dt_s 0.1 s",
             sumocfg_step_s=0.2, expect=("refused",), refusal=r"step-length 0\.2 s differs from timing\.dt_s"))
    # demand: trips, routes, flows, vehicle classes
    for name, demand, about in (
            ("demand_trips", (Demand(kind="trips"),), "trips (from/to) routed by SUMO when they depart"),
            ("demand_routes", (Demand(),), "vehicles with routes (duarouter)"),
            ("demand_flows", (Demand(kind="trips", flows=12),), "12 flows with from/to (randomTrips --flows)"),
            ("demand_flows_routed", (Demand(flows=12),), "12 flows routed by duarouter"),
            ("demand_bus", (Demand(), Demand("buses", period_s=20.0, vehicle_class="bus")), "cars and buses"),
            ("demand_truck", (Demand(), Demand("trucks", period_s=15.0, vehicle_class="truck")), "cars and trucks"),
            ("demand_bus_flows", (Demand(kind="trips", flows=4, vehicle_class="bus", name="buses"),),
             "bus flows from/to"),
            ("demand_mixed", (Demand(kind="trips"), Demand("buses", kind="trips", period_s=25.0, vehicle_class="bus"),
                              Demand("trucks", period_s=20.0, vehicle_class="truck"),
                              Demand("bicycles", kind="trips", period_s=15.0, vehicle_class="bicycle")),
             "trips of cars, buses and bicycles, routes of trucks"),
            ("demand_trip_attributes", (Demand(kind="trips", trip_attributes='departLane="best" departSpeed="max" '
                                                                              'departPos="random"'),),
             "trips with --trip-attributes (departLane best, departSpeed max, departPos random)"),
            ("demand_none", (), "no background demand at all")):
        add(Case(name, "demand", about, demand=demand))
    add(Case("demand_in_additional", "demand", "the demand given in the .sumocfg's additional-files "
             "(SUMO loads routes from there too)", routes_as_additional=True))
    # the .sumocfg's time
    add(Case("begin_3600", "sumocfg_time", ".sumocfg begin 3600 (demand from 3600 s)",
             demand=(Demand(begin_s=3600.0, end_s=4000.0),), begin_s=3600.0, max_sim_time_s=7200.0))
    add(Case("end_1200", "sumocfg_time", ".sumocfg end 1200 (demand until 400 s)", end_s=1200.0))
    add(Case("end_cuts_flows", "sumocfg_time", ".sumocfg end 900 with flows that would run to 90000 s",
             demand=(Demand(kind="trips", flows=8, end_s=90000.0, period_s=6.0),), end_s=900.0))
    add(Case("begin_3600_end_4800", "sumocfg_time", ".sumocfg begin 3600 and end 4800",
             demand=(Demand(begin_s=3600.0, end_s=4000.0),), begin_s=3600.0, end_s=4800.0, max_sim_time_s=7200.0))
    # gzipped files
    add(Case("gz_net", "gzip", "the network as .net.xml.gz", gz_net=True))
    add(Case("gz_routes", "gzip", "the demand as .rou.xml.gz", gz_routes=True))
    add(Case("gz_both", "gzip", "network and demand gzipped, pedestrians on sidewalks",
             walk, (Demand(), Demand("pedestrians", period_s=10.0, persons="pedestrians", min_distance_m=200.0)),
             Site(), gz_net=True, gz_routes=True))
    # placements
    for rot in (90.0, 180.0, 270.0, 30.0, 315.0, 135.0):
        add(Case(f"placement_rot{rot:g}", "placement", f"grid of 320 m blocks, the lot turned by {rot:g} degrees",
                 GRID_WIDE, site=Site(rotation=rot)))
    add(Case("placement_default_second", "placement", "grid of 320 m blocks, the default placement (auto) at "
             "the second junction from the centre", GRID_WIDE, site=Site(index=1)))
    add(Case("placement_over_street", "placement", "a placement with the lot over a street",
             GRID_WIDE, site=Site(junction="B1", placement=(420.0, 325.0, 0.0)),
             expect=("refused",), refusal=r"placement.*lies over the street edge"))
    # hand-made networks
    add(Case("handmade_id_clash", "handmade", "a network whose edges and junctions are named like the lot's "
             "(approach, exit, lot_near, entrance, outlet)", Handmade("clash"),
             site=Site(junction="J"), origin_edges=("approach", "-exit", "-lot_near"), expect=("ok", "refused"),
             refusal=r"(?i)(clash|already|named|same (name|id)|in use|reserved|rename)"))
    add(Case("handmade_cul_de_sac", "handmade", "the lot at the dead end of a two-way road", Handmade("cul_de_sac"),
             demand=(), site=Site(junction="end"), origin_edges=("in",)))
    # SUMO's own examples (tools/game)
    # through traffic (fringe to fringe): these networks' own junctions jam least under it
    cars = (Demand(period_s=10.0, vehicle_class="passenger", fringe_factor="max"),)
    for name, about in (("bs3d", "Braunschweig (an OpenStreetMap network with rail and footways)"),
                        ("fkk_in", "Ingolstadt (a .net.xml.gz, signal programs in an additional file)"),
                        ("A10KW", "A10 motorway and its town (OpenStreetMap)"),
                        ("square", "square (signal programs in an additional file)"),
                        ("grid6", "grid6 (signal programs in an additional file)"),
                        ("cross", "cross, one signalised crossing (its signal program in an additional file)")):
        add(Case(f"example_{name}", "examples", f"SUMO's {about}; cars by randomTrips", Example(name), cars,
                 Site(), max_sim_time_s=3600.0))
    add(Case("example_square_programs", "examples", "square with its signal programs (an additional file) "
             "for the junction the lot joins", Example("square", programs=True), cars, Site(), max_sim_time_s=3600.0))
    add(Case("example_bs3d_fringe_origins", "examples", "Braunschweig with no origins given (every fringe edge)",
             Example("bs3d"), cars, Site(), origins="fringe", max_sim_time_s=3600.0))
    add(Case("example_A10KW_fringe_origins", "examples", "the A10 network with no origins given (its fringe "
             "has cycleways and footways)", Example("A10KW"), cars, Site(), origins="fringe",
             max_sim_time_s=3600.0))
    add(Case("example_cross_step_0.2", "examples", "cross at its own step length 0.2 s", Example("cross"),
             cars, Site(), dt_s=0.2, expect=("ok", "refused"), refusal=r"dt_s|step", max_sim_time_s=3600.0))
    add(Case("example_bs3d_compare_no_fleet", "examples", "Braunschweig with the run without the fleet "
             "(scenario.compare_no_fleet = true)", Example("bs3d"), cars, Site(),
             compare_no_fleet=True, max_sim_time_s=3600.0))
    return c


CASES: list[Case] = _cases()
GROUPS: list[str] = list(dict.fromkeys(case.group for case in CASES))


# ---------------------------------------------------------------------------------------------- building
def _env() -> dict[str, str]:
    return {**os.environ, "SUMO_HOME": str(SUMO_HOME)}


def _run(cmd: list[str], cwd: Path) -> None:
    result = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, env=_env())
    if result.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed in {cwd}: {result.stderr.strip()[-500:]}")


def _undated(path: Path) -> None:
    """No generation time in a file: the same settings give the same bytes."""
    path.write_text(re.sub(r"generated on [^ ]+( [0-9:.]+)? by", "generated by", path.read_text()))


def _gzip(path: Path) -> Path:
    """path.gz without a time stamp or file name in its header (the same bytes every time)."""
    out = path.with_name(path.name + ".gz")
    out.write_bytes(gzip.compress(path.read_bytes(), compresslevel=9, mtime=0))
    path.unlink()
    return out


HANDMADE = {
    # edges and junctions named like the lot's own (network.py: approach, lot_near, exit, entrance, outlet)
    "clash": ('<nodes><node id="W" x="0" y="0"/><node id="J" x="300" y="0"/><node id="E" x="600" y="0"/>'
              '<node id="entrance" x="300" y="-300"/><node id="outlet" x="600" y="-300"/></nodes>',
              '<edges><edge id="approach" from="W" to="J" numLanes="1" speed="13.89"/>'
              '<edge id="-approach" from="J" to="W" numLanes="1" speed="13.89"/>'
              '<edge id="exit" from="J" to="E" numLanes="1" speed="13.89"/>'
              '<edge id="-exit" from="E" to="J" numLanes="1" speed="13.89"/>'
              '<edge id="lot_near" from="J" to="entrance" numLanes="1" speed="13.89"/>'
              '<edge id="-lot_near" from="entrance" to="J" numLanes="1" speed="13.89"/>'
              '<edge id="lot_far" from="entrance" to="outlet" numLanes="1" speed="13.89"/>'
              '<edge id="-lot_far" from="outlet" to="entrance" numLanes="1" speed="13.89"/>'
              '<edge id="E_out" from="E" to="outlet" numLanes="1" speed="13.89"/>'
              '<edge id="-E_out" from="outlet" to="E" numLanes="1" speed="13.89"/></edges>'),
    # a two-way road from a junction to a dead end, the lot beyond its end
    "cul_de_sac": ('<nodes><node id="start" x="0" y="0"/><node id="end" x="300" y="0"/></nodes>',
                   '<edges><edge id="in" from="start" to="end" numLanes="1" speed="13.89"/>'
                   '<edge id="out" from="end" to="start" numLanes="1" speed="13.89"/></edges>'),
}


def _build_net(spec: NetSpec | Handmade, folder: Path) -> Path:
    net = folder / "net.net.xml"
    if isinstance(spec, Handmade):
        nodes, edges = HANDMADE[spec.name]
        (folder / "plain.nod.xml").write_text(nodes + "\n")
        (folder / "plain.edg.xml").write_text(edges + "\n")
        _run([str(SUMO_HOME / "bin" / "netconvert"), "-n", "plain.nod.xml", "-e", "plain.edg.xml",
              "-o", net.name, "--no-turnarounds", "true", "--no-warnings", "true"], folder)
        (folder / "plain.nod.xml").unlink()
        (folder / "plain.edg.xml").unlink()
    else:
        _run([str(SUMO_HOME / "bin" / "netgenerate"), *spec.args(), "--output-file", net.name,
              "--no-warnings", "true"], folder)
    _undated(net)
    return net


def _build_demand(demand: Demand, net: Path, folder: Path) -> Path:
    out = folder / f"{demand.name}.rou.xml"
    _run([sys.executable, str(SUMO_HOME / "tools" / "randomTrips.py"), *demand.args(net.name, out.name)], folder)
    # randomTrips.py's side products: the trips duarouter read, its alternatives, and the routes
    # --validate writes for trips and flows (randomTrips' default name)
    for extra in (out.name.replace(".rou.xml", ".trips.xml"), out.name.replace(".xml", ".alt.xml"), "routes.rou.xml"):
        if extra != out.name:
            (folder / extra).unlink(missing_ok=True)
    _undated(out)
    return out


def _copy_example(example: Example, folder: Path) -> tuple[Path, list[Path]]:
    """The example's network (and its signal programs, additional files) copied into the case."""
    cfg = ET.parse(GAME / f"{example.name}.sumocfg").getroot()
    values = {el.tag: el.attrib["value"] for el in cfg.iter() if "value" in el.attrib}
    net_src = GAME / values["net-file"]
    net = folder / net_src.name
    shutil.copyfile(net_src, net)
    programs = []
    for name in values.get("additional-files", "").split(","):  # the others are the game's outputs and demand
        if example.programs and name.endswith((".tll.xml", ".tls.add.xml")):
            shutil.copyfile(GAME / name, folder / Path(name).name)
            programs.append(folder / Path(name).name)
    return net, programs


def _case_config(case: Case, junction: str, folder: Path) -> ScenarioConfig:
    """The case's config (as case.toml has it) with the lot at `junction`, placed by "auto"."""
    return from_dict(tomllib.loads(_toml(case, junction, (), [])), base_dir=str(folder))


def _place(case: Case, folder: Path, net: NetInfo, junction: str) -> tuple[float, ...] | None:
    """The placement to write for the lot at `junction` if the package finds it free: () for "auto"
    where its search finds a place, or the nearest placement at the case's turn its check accepts
    (freespace.placement_at_turn); None where there is none."""
    cfg = _case_config(case, junction, folder)
    lot = build_lot(cfg.lot)
    if case.site.rotation is not None:
        frame = placement_at_turn(cfg, lot, net, junction, case.site.rotation)
        return None if frame is None else (frame.x_m, frame.y_m, frame.rotation_deg)
    try:
        search_placement(cfg, lot, net, junction)
    except ScenarioError:
        return None
    return ()


def _site(case: Case, folder: Path, net: NetInfo) -> tuple[str, tuple[float, ...]]:
    """(junction, placement to write; () for "auto"). Given, or of freespace.junctions (where) that
    a fringe edge for cars leads to (unless the case names its origin edges), the index-th where
    the lot fits (_place) among the first MAX_SEARCHES. If fewer of them have room for it, the
    index-th of them all with placement "auto": its run then shows the package's refusal."""
    if case.site.junction:
        return case.site.junction, case.site.placement
    candidates = junctions(net, case.site.where)
    if not case.origin_edges:  # listed origins, or the fringe's: junctions some fringe edge for cars leads to
        candidates = [j for j in candidates if origins_for(net, j)]
    if len(candidates) <= case.site.index:
        raise RuntimeError(f"{case.name}: its network has {len(candidates)} {case.site.where} junction(s) "
                           f"a car can reach, not {case.site.index + 1}")
    fitting = 0
    for j in candidates[:MAX_SEARCHES]:
        placement = _place(case, folder, net, j)
        if placement is not None:
            fitting += 1
            if fitting > case.site.index:
                return j, placement
    if case.site.rotation is not None:
        raise RuntimeError(f"{case.name}: no placement turned by {case.site.rotation:g} degrees fits at the "
                           f"first {MAX_SEARCHES} junctions")
    return candidates[case.site.index], ()


def _sumocfg(case: Case, net: str, routes: list[str], additional: list[str], step_s: float) -> str:
    lines = ["<configuration>", "    <input>", f'        <net-file value="{net}"/>']
    if routes:
        lines.append(f'        <route-files value="{",".join(routes)}"/>')
    if additional:
        lines.append(f'        <additional-files value="{",".join(additional)}"/>')
    lines += ["    </input>", "    <time>"]
    if case.begin_s is not None:
        lines.append(f'        <begin value="{case.begin_s:g}"/>')
    if case.end_s is not None:
        lines.append(f'        <end value="{case.end_s:g}"/>')
    lines += [f'        <step-length value="{step_s:g}"/>', "    </time>",
              # every vehicle's and person's route as driven (check.py: no background through the lot)
              "    <output>", '        <vehroute-output value="vehroutes.xml"/>',
              '        <vehroute-output.write-unfinished value="true"/>', "    </output>",
              "</configuration>"]
    return "\n".join(lines) + "\n"


def _toml(case: Case, junction: str, placement: tuple[float, ...], origins: list[str]) -> str:
    sc = ['sumocfg = "case.sumocfg"', f'junction = "{junction}"']
    if origins:
        sc.append("origins = [" + ", ".join(f'{{ edge = "{e}" }}' for e in origins) + "]")
    if placement:
        sc.append("placement = [" + ", ".join(f"{v:.10g}" for v in placement) + "]")
    sc += [f"compare_no_fleet = {str(case.compare_no_fleet).lower()}", 'build_dir = "merged"']
    timing = [f"dt_s = {case.dt_s:g}", f"max_sim_time_s = {case.max_sim_time_s:g}"]
    if case.playback != "per_step":
        timing.append(f'playback = "{case.playback}"')
    # the project's maneuver library and lot network, wherever the case folder is
    maneuvers = [f'library = "{ROOT / "maneuver_library" / "paper.json"}"',
                 f'cache_dir = "{ROOT / "maneuver_library" / "cache"}"']
    return "\n".join([f"# corpus case {case.name} ({case.group}): {case.about}.",
                      "# Made by sumo_net/corpus/make_corpus.py; run by sumo_net/corpus/check.py.", "",
                      LOT_TOML, "[maneuvers]", *maneuvers, "", "[sumo]", f'net_dir = "{ROOT / "sumo_net"}"', "",
                      "[timing]", *timing, "", "[arrivals]", f"vehicles = {case.vehicles}",
                      f"mean_headway_s = {case.headway_s:g}", "", "[policy]", 'name = "is"', "dp = 4", "lanes = 2",
                      'one_lane = "inner"', "", "[scenario]", *sc, "", "[run]", "seed = 1", 'out_dir = "runs"', ""])


@dataclass
class BuildCache:
    """What cases on the same network share while a corpus is written: the networks built (by
    their spec) and the sites chosen on them (by spec and Site: junction and placement)."""

    nets: dict[str, Path] = field(default_factory=dict)
    sites: dict[str, tuple[str, tuple[float, ...]]] = field(default_factory=dict)


def write_case(case: Case, out: Path, cache: BuildCache | None = None) -> Path:
    """Write one case's folder into `out` (replacing it)."""
    cache = cache if cache is not None else BuildCache()
    folder = out / case.name
    if folder.exists():
        shutil.rmtree(folder)
    folder.mkdir(parents=True)
    additional: list[Path] = []
    step = case.sumocfg_step_s if case.sumocfg_step_s is not None else case.dt_s
    if isinstance(case.net, Example):
        net_path, additional = _copy_example(case.net, folder)
    else:
        key = case.net.key()
        cached = cache.nets.get(key)
        net_path = folder / "net.net.xml"
        if cached is not None:
            shutil.copyfile(cached, net_path)
        else:
            _build_net(case.net, folder)
            cache.nets[key] = _keep(net_path, out)
    routes = [_build_demand(d, net_path, folder) for d in case.demand]
    net = read_net(net_path)
    site_key = json.dumps([case.net.key(), case.site.__dict__, case.origins, case.origin_edges])
    if site_key not in cache.sites:
        cache.sites[site_key] = _site(case, folder, net)
    junction, placement = cache.sites[site_key]
    origins = list(case.origin_edges) or (origins_for(net, junction) if case.origins == "listed" else [])
    if case.gz_net and not net_path.name.endswith(".gz"):
        net_path = _gzip(net_path)
    if case.gz_routes:
        routes = [_gzip(r) for r in routes]
    if case.routes_as_additional:
        additional, routes = [*additional, *routes], []
    (folder / "case.sumocfg").write_text(_sumocfg(case, net_path.name, [r.name for r in routes],
                                                  [a.name for a in additional], step))
    (folder / "case.toml").write_text(_toml(case, junction, placement, origins))
    meta = {"name": case.name, "group": case.group, "about": case.about, "expect": list(case.expect),
            "refusal": case.refusal, "junction": junction, "placement": list(placement), "origins": origins,
            "junctions": len(net.junctions), "edges": len(net.edges)}
    (folder / "case.json").write_text(json.dumps(meta, indent=2) + "\n")
    return folder


def _keep(net_path: Path, out: Path) -> Path:
    """A copy of a built network in the corpus's cache folder (removed at the end of write_corpus)."""
    cache = out / ".nets"
    cache.mkdir(exist_ok=True)
    dst = cache / f"{len(list(cache.iterdir()))}.net.xml"
    shutil.copyfile(net_path, dst)
    return dst


def select(groups: list[str] | None = None, names: list[str] | None = None) -> list[Case]:
    """The cases of these groups and names (both empty: every case); an unknown one is a ValueError."""
    known = {c.name for c in CASES}
    for name in names or ():
        if name not in known:
            raise ValueError(f"--case: no case {name!r} (see --list)")
    for group in groups or ():
        if group not in GROUPS:
            raise ValueError(f"--group: no group {group!r} ({', '.join(GROUPS)})")
    if not groups and not names:
        return list(CASES)
    return [c for c in CASES if c.group in (groups or ()) or c.name in (names or ())]


def write_corpus(out: Path = DEFAULT_OUT, groups: list[str] | None = None,
                 names: list[str] | None = None) -> list[Path]:
    """Write the selected cases' folders into `out`; return them in corpus order."""
    out.mkdir(parents=True, exist_ok=True)
    cache = BuildCache()
    try:
        return [write_case(case, out, cache) for case in select(groups, names)]
    finally:
        shutil.rmtree(out / ".nets", ignore_errors=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT)
    parser.add_argument("--group", action="append", help="only this group (repeatable)")
    parser.add_argument("--case", action="append", help="only this case (repeatable)")
    parser.add_argument("--list", action="store_true", help="list the cases and exit")
    args = parser.parse_args()
    try:
        chosen = select(args.group, args.case)
    except ValueError as exc:
        parser.error(str(exc))
    if args.list:
        for case in chosen:
            print(f"{case.group:13s} {case.name:34s} {case.about}")
        return
    for folder in write_corpus(args.out, args.group, args.case):
        print(folder)


if __name__ == "__main__":
    main()
