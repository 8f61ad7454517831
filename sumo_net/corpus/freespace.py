"""Where a lot can join a SUMO network: its junctions in a fixed order, the fringe edges from which
cars reach each (candidates for `scenario.origins`), and where the lot fits by the package's own
checks (fleetpark_cosim.scenario.placement_search for `placement = "auto"`, placement.placement_problem
for a placement at a given turn), so that a place listed here is one the run accepts.

The corpus (make_corpus.py) chooses its junctions and origins with it and its turned placements;
run it on your own network to list candidates:

    python sumo_net/corpus/freespace.py NET.net.xml[.gz] [--config FILE] [--where inside|fringe]
                                        [--junction J ...] [--rotation DEG] [--limit 10] [--origins 4]

For each of the first --limit junctions (or each --junction) it prints where `placement = "auto"`
puts the lot (or, with --rotation, the nearest placement at that turn the check accepts; or the
check's reason why none fits) and up to --origins fringe edges from which cars reach the junction. The lot and the
[scenario] settings (clearance, search radius, roads) are those of --config (default:
configs/town.toml, the paper's lot with a 40 m approach and a 50 m exit road).
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

from fleetpark_cosim.config import ConfigError, ScenarioConfig, load_config
from fleetpark_cosim.layout import Lot, build_lot
from fleetpark_cosim.paths import CONFIG_DIR
from fleetpark_cosim.scenario.errors import ScenarioError
from fleetpark_cosim.sumo.frame import LotFrame
from fleetpark_cosim.scenario.netfile import NetInfo, read_net
from fleetpark_cosim.scenario.placement import (JunctionSite, StreetGeometry, approach_start, exit_end,
                                                placement_problem)
from fleetpark_cosim.scenario.placement_search import search_placement

CAR = "passenger"          # the class whose streets the fleet drives (it may use every lane a car may)
TURN_STEP_M = 5.0          # placement_at_turn: the lot's origin on a grid of this spacing ...
TURN_REACH_M = 150.0       # ... within this distance of the junction


# --------------------------------------------------------------------------- junctions and origins

def _on_box(net: NetInfo) -> set[str]:
    """The junctions on the network's bounding box (where NetInfo.fringe_edges starts)."""
    xs = [p[0] for p in net.junctions.values()]
    ys = [p[1] for p in net.junctions.values()]
    lo_x, hi_x, lo_y, hi_y = min(xs), max(xs), min(ys), max(ys)
    return {j for j, (x, y) in net.junctions.items()
            if min(abs(x - lo_x), abs(x - hi_x), abs(y - lo_y), abs(y - hi_y)) < 1.0}


def junctions(net: NetInfo, where: str = "inside") -> list[str]:
    """The junctions with a street for cars in and one out, in a fixed order: "inside" (not on the
    bounding box) nearest the network's centre first, "fringe" (on it) by id."""
    car_edges = [e for e in net.edges.values() if e.lanes_allowing(CAR)]
    into, out = {e.to_node for e in car_edges}, {e.from_node for e in car_edges}
    drivable = sorted(j for j in net.junctions if j in into and j in out)
    box = _on_box(net)
    if where == "fringe":
        return [j for j in drivable if j in box]
    if where != "inside":
        raise ValueError(f"where: {where!r} is not 'inside' or 'fringe'")
    xs = [p[0] for p in net.junctions.values()]
    ys = [p[1] for p in net.junctions.values()]
    centre = ((min(xs) + max(xs)) / 2, (min(ys) + max(ys)) / 2)
    return sorted((j for j in drivable if j not in box),
                  key=lambda j: (round(math.dist(net.junctions[j], centre), 3), j))


def origins_for(net: NetInfo, junction: str, n: int = 3) -> list[str]:
    """Up to n fringe edges (NetInfo.fringe_edges for cars) from which a car can drive into the
    junction, spread over their sorted list (first, middle, last): where fleet vehicles can enter."""
    into = sorted(e.edge_id for e in net.edges.values() if e.to_node == junction and e.lanes_allowing(CAR))
    fringe = [e for e in net.fringe_edges(CAR)
              if e not in into and any(net.reaches(e, goal, CAR) for goal in into)]
    if len(fringe) <= n:
        return fringe
    return [fringe[round(i * (len(fringe) - 1) / (n - 1))] for i in range(n)]


# --------------------------------------------------------------------------- where the lot fits

def with_site(cfg: ScenarioConfig, net_path: Path, junction: str) -> ScenarioConfig:
    """cfg's lot and [scenario] settings at `junction` of the network `net_path`."""
    return cfg.with_overrides(scenario={"sumocfg": "", "net": str(net_path), "routes": (), "additional": (),
                                        "junction": junction, "placement": "auto"})


def placement_at_turn(cfg: ScenarioConfig, lot: Lot, net: NetInfo, junction: str, rotation_deg: float,
                      step_m: float = TURN_STEP_M, reach_m: float = TURN_REACH_M) -> LotFrame | None:
    """The nearest placement with the lot turned by `rotation_deg` that placement_problem accepts:
    the lot's origin on a grid of `step_m` around the junction (within `reach_m`), tried in the
    order of the straight distances from the junction to the approach's start and from the exit
    road's end back (then by the offset, so the order is fixed); None if none is accepted."""
    jx, jy = net.junctions[junction]
    start, end = np.array(approach_start(cfg, lot)), np.array(exit_end(cfg, lot))
    c, s = math.cos(math.radians(rotation_deg)), math.sin(math.radians(rotation_deg))
    turn = np.array([[c, -s], [s, c]])
    k = int(reach_m // step_m)
    grid = np.arange(-k, k + 1) * step_m
    ox, oy = (a.ravel() for a in np.meshgrid(grid, grid, indexing="ij"))
    inside = np.hypot(ox, oy) <= reach_m
    ox, oy = ox[inside], oy[inside]
    offsets = np.column_stack([ox, oy])
    score = (np.hypot(*(offsets + turn @ start).T) + np.hypot(*(offsets + turn @ end).T)).round(6)
    streets = StreetGeometry.of(net)
    site = JunctionSite.of(net, junction, cfg.lot.lane_width_m)
    for i in np.lexsort((oy, ox, score)):
        frame = LotFrame(round(jx + float(ox[i]), 3), round(jy + float(oy[i]), 3), float(rotation_deg))
        if placement_problem(cfg, lot, net, frame, junction, streets, site) is None:
            return frame
    return None


def placement_text(frame: LotFrame) -> str:
    return f"[{frame.x_m:g}, {frame.y_m:g}, {frame.rotation_deg:g}]"


# --------------------------------------------------------------------------- the listing

def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("net", type=Path)
    parser.add_argument("--config", type=Path, default=CONFIG_DIR / "town.toml",
                        help="the lot and [scenario] settings to fit (default: configs/town.toml)")
    parser.add_argument("--where", choices=("inside", "fringe"), default="inside")
    parser.add_argument("--junction", action="append", help="only this junction (repeatable)")
    parser.add_argument("--rotation", type=float, help="the nearest placement at this turn (degrees) instead of auto")
    parser.add_argument("--limit", type=int, default=10, help="junctions to list")
    parser.add_argument("--origins", type=int, default=4, help="fringe edges to list per junction (0: none)")
    args = parser.parse_args()
    try:
        net = read_net(args.net, "net")
        base = load_config(args.config)
    except (ScenarioError, ConfigError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    unknown = [j for j in args.junction or () if j not in net.junctions]
    if unknown:
        print(f"error: --junction: {unknown[0]!r} is not a junction of {args.net}", file=sys.stderr)
        return 2
    for junction in args.junction or junctions(net, args.where)[:args.limit]:
        cfg = with_site(base, args.net, junction)
        lot = build_lot(cfg.lot)
        line = f'junction = "{junction}"   '
        if args.rotation is None:
            try:
                line += f'placement = "auto": the lot at {placement_text(search_placement(cfg, lot, net, junction))}'
            except ScenarioError as exc:
                line += f"no place: {exc}"
        else:
            frame = placement_at_turn(cfg, lot, net, junction, args.rotation)
            line += (f"placement = {placement_text(frame)}" if frame is not None else
                     f"no placement turned by {args.rotation:g} degrees within {TURN_REACH_M:g} m")
        if args.origins:
            line += "\n    origins = [" + ", ".join(f'{{ edge = "{e}" }}'
                                                    for e in origins_for(net, junction, args.origins)) + "]"
        print(line, flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
