"""Vehicles that leave the lot in a wider network: where each drives to, its route there, and its trip out.

A leaving vehicle handed to SUMO at the outlet (cosim.CoSimulation._departure_step) enters the lot's
exit road on a route that goes on through `lot_egress` and the streets to its destination edge, and
SUMO drives it there like any of its vehicles. Its destination is drawn by weight from
scenario.destinations, or (none given) is the edge it came from, its origin; a vehicle parked at the
start has no origin and draws one of the destinations (or origins) by weight. These draws come from
streams of their own (further children of the run seed's SeedSequence), so every other draw of the
run is what it was (docs/scenarios.md, "Vehicles that leave").
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .. import seed_streams
from ..arrivals import STREAMS
from ..config import ScenarioConfig
from ..demand import DEMAND_STREAMS
from ..layout import LaneId
from .errors import ScenarioError
from .driveway import egress_edges
from .netfile import NetInfo

# children of the run seed's SeedSequence after the lot's (arrivals.STREAMS) and the demand's streams
FIRST_FREE_CHILD = len(STREAMS) + len(DEMAND_STREAMS)
ORIGINS_WITH_PIECEWISE_CHILD = FIRST_FREE_CHILD      # the origins' stream where the demand takes their child
DESTINATIONS_CHILD = FIRST_FREE_CHILD + 1            # arrivals' destinations (scenario.destinations given)
START_DESTINATIONS_CHILD = FIRST_FREE_CHILD + 2      # destinations of the vehicles parked at the start


def child_stream(seed: int, child: int) -> np.random.Generator:
    return seed_streams.child(seed, child)


def draw_edges(edges: list[tuple[str, float]], n: int, rng: np.random.Generator) -> list[str]:
    """n edges drawn by weight."""
    w = np.array([wt for _, wt in edges], dtype=float)
    picks = rng.choice(len(edges), size=n, p=w / w.sum())
    return [edges[i][0] for i in picks]


def check_destinations(cfg: ScenarioConfig, merged: NetInfo, user_net: NetInfo,
                       origins: list[tuple[str, float]]) -> list[tuple[str, float]]:
    """(edge, weight) of scenario.destinations (empty: vehicles drive back to their origins), each
    reached from the lot's egress road; else a ScenarioError naming it."""
    sc = cfg.scenario
    assert sc is not None
    if sc.destinations:
        out = [(d.edge, d.weight) for d in sc.destinations]
        for i, (edge, _) in enumerate(out):
            key = f"scenario.destinations[{i}].edge"
            if edge not in user_net.edges:
                raise ScenarioError(f"{key}: {edge!r} is not an edge of the network")
            if not all(merged.reaches(e, edge, sc.fleet_vclass) for e in egress_edges()):
                raise ScenarioError(f"{key}: no route from the lot at junction {sc.junction!r} to {edge!r}")
        return out
    for edge, _ in origins:
        if not all(merged.reaches(e, edge, sc.fleet_vclass) for e in egress_edges()):
            raise ScenarioError(f"scenario.destinations: vehicles that leave drive back to their origin, but no "
                                f"route leads from the lot to origin {edge!r}; list scenario.destinations")
    return []


def assign_destinations(origin_of: dict[str, str], parked_at_start: list[str], destinations: list[tuple[str, float]],
                        origins: list[tuple[str, float]], seed: int) -> dict[str, str]:
    """Every vehicle's destination: arrivals (origin_of, in arrival order) by weight from the
    destinations or their own origin; vehicles parked at the start by weight from the destinations
    or the origins."""
    if destinations:
        out = dict(zip(origin_of, draw_edges(destinations, len(origin_of), child_stream(seed, DESTINATIONS_CHILD))))
    else:
        out = dict(origin_of)
    start = draw_edges(destinations or origins, len(parked_at_start), child_stream(seed, START_DESTINATIONS_CHILD))
    out.update(zip(parked_at_start, start))
    return out


def exit_route_id(destination: str, prefix: str = "", lane: LaneId = LaneId.RIGHT) -> str:
    return f"{prefix}fleet_to_{destination}_{lane.value}"


@dataclass
class TripOut:
    """A leaving vehicle's trip from the outlet to its destination, as SUMO drove it."""

    destination: str
    handed_s: float                    # handed to SUMO at the outlet (vehicles.csv outlet_s)
    sumo_depart_s: float | None = None  # SUMO inserted it on the exit road (later if the road was full)
    arrived_s: float | None = None     # SUMO's arrived list had it (the end of its route, the destination)


@dataclass
class TripsOut:
    """Every leaving vehicle's trip out; fed from SUMO's departed and arrived lists each step."""

    trips: dict[str, TripOut] = field(default_factory=dict)
    sumo: dict[str, tuple[str, float]] = field(default_factory=dict)  # SUMO's tripinfo after the run:
                                                                      # (edge it arrived on, time loss)
    _on_road: set[str] = field(default_factory=set)

    def handed(self, vehicle_id: str, destination: str, t_s: float) -> None:
        self.trips[vehicle_id] = TripOut(destination, t_s)
        self._on_road.add(vehicle_id)

    @property
    def driving(self) -> bool:
        return bool(self._on_road)

    def note(self, t_s: float, departed: tuple[str, ...], arrived: tuple[str, ...]) -> None:
        trips, on_road = self.trips, self._on_road
        for vid in departed:
            if vid in on_road and trips[vid].sumo_depart_s is None:
                trips[vid].sumo_depart_s = t_s
        for vid in arrived:
            if vid in on_road:
                trips[vid].arrived_s = t_s
                on_road.discard(vid)

    def results(self) -> dict:
        """The summary's trip-out results (s): from the outlet to the destination."""
        out = np.array([t.arrived_s - t.handed_s for t in self.trips.values() if t.arrived_s is not None])
        loss = np.array([v[1] for v in self.sumo.values()])
        # SUMO inserted these later than they were handed over: the exit road was full back to the outlet
        late = sum(t.sumo_depart_s is None or t.sumo_depart_s > t.handed_s + 1e-6 for t in self.trips.values())
        return {"n_handed_to_streets": len(self.trips), "n_reached_destination": len(out), "n_inserted_late": late,
                "mean_trip_out_s": round(float(out.mean()), 6) if len(out) else None,
                "max_trip_out_s": round(float(out.max()), 6) if len(out) else None,
                "mean_trip_out_time_loss_s": round(float(loss.mean()), 3) if len(loss) else None}


__all__ = ["TripOut", "TripsOut", "assign_destinations", "check_destinations", "child_stream", "draw_edges",
           "exit_route_id"]
