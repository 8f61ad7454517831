"""What a run in a wider network reads of SUMO besides the adapter's verbs: routes between edges, who
is on an edge, a vehicle's speed, road, lane, type and stops, who SUMO loaded. It changes no vehicle:
that goes through the adapter's verbs and their state checks."""

from __future__ import annotations

from collections.abc import Container, Sequence
from types import ModuleType


class Streets:
    def __init__(self, api: ModuleType) -> None:
        self._api = api
        self._on_edge = api.edge.getLastStepVehicleIDs
        self._speed = api.vehicle.getSpeed
        self._road = api.vehicle.getRoadID

    def route_edges(self, from_edge: str, to_edge: str, vtype: str) -> list[str]:
        """SUMO's fastest route for a vehicle of type `vtype` (edge ids, both ends included); empty if there is none."""
        return list(self._api.simulation.findRoute(from_edge, to_edge, vType=vtype).edges)

    def add_route(self, route_id: str, edges: list[str]) -> None:
        self._api.route.add(route_id, edges)

    def on_edge(self, edge_id: str) -> tuple[str, ...]:
        return self._on_edge(edge_id)

    def speed(self, vehicle_id: str) -> float:
        return self._speed(vehicle_id)

    def road(self, vehicle_id: str) -> str:
        return self._road(vehicle_id)

    def lane_index(self, vehicle_id: str) -> int:
        return self._api.vehicle.getLaneIndex(vehicle_id)

    def departed(self) -> tuple[str, ...]:
        return self._api.simulation.getDepartedIDList()

    def arrived(self) -> tuple[str, ...]:
        """Vehicles that ended their route in the last step (SUMO removed them)."""
        return self._api.simulation.getArrivedIDList()

    def type_of(self, vehicle_id: str) -> str:
        return self._api.vehicle.getTypeID(vehicle_id)

    def stops_at(self, vehicle_id: str) -> list[str]:
        """The stopping places (parkingArea ids among them) of a vehicle's remaining stops."""
        return [s.stoppingPlaceID for s in self._api.vehicle.getStops(vehicle_id)]

    def positions(self, skip: Sequence[Container[str]]) -> list[tuple[float, float]]:
        """Positions (front bumper, the network's coordinates) of every vehicle on the road but those
        in any of `skip` (each lot's fleet, as it is: nothing is copied per step)."""
        pos = self._api.vehicle.getPosition
        return [pos(v) for v in self._api.vehicle.getIDList() if not any(v in s for s in skip)]

    def loaded(self) -> tuple[str, ...]:
        """Vehicles SUMO loaded in the last step (from route files, flows as their vehicles are made)."""
        return self._api.simulation.getLoadedIDList()

    def vehicle_class(self, vehicle_id: str) -> str | None:
        """A vehicle's class; None for one SUMO does not know (findRoute's own probe vehicle is
        among the loaded ones of its step)."""
        try:
            return self._api.vehicle.getVehicleClass(vehicle_id)
        except self._api.TraCIException:
            return None

    def expected(self) -> int:
        return self._api.simulation.getMinExpectedNumber()
