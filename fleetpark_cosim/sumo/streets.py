"""What a run in a wider network asks SUMO besides the adapter's verbs: routes between edges, who
is on an edge, a vehicle's speed, road and lane, and the two commands given to a fleet vehicle when
it reaches the lot's approach (its type there, and the lane it heads for)."""

from __future__ import annotations

from types import ModuleType

LANE_REQUEST_S = 1.0e6   # a lane request that holds until the vehicle is taken over


class Streets:
    def __init__(self, api: ModuleType) -> None:
        self._api = api
        self._on_edge = api.edge.getLastStepVehicleIDs
        self._speed = api.vehicle.getSpeed
        self._road = api.vehicle.getRoadID

    def route_edges(self, from_edge: str, to_edge: str) -> list[str]:
        """SUMO's fastest route (edge ids, both ends included); empty if there is none."""
        return list(self._api.simulation.findRoute(from_edge, to_edge).edges)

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

    def type_of(self, vehicle_id: str) -> str:
        return self._api.vehicle.getTypeID(vehicle_id)

    def stops_at(self, vehicle_id: str) -> list[str]:
        """The stopping places (parkingArea ids among them) of a vehicle's remaining stops."""
        return [s.stoppingPlaceID for s in self._api.vehicle.getStops(vehicle_id)]

    def reroute_to(self, vehicle_id: str, edges: list[str]) -> None:
        """Drop the vehicle's stops and give it a new route from its current edge."""
        veh = self._api.vehicle
        for i in reversed(range(len(veh.getStops(vehicle_id)))):
            veh.replaceStop(vehicle_id, i, "")
        veh.setRoute(vehicle_id, edges)

    def enter_approach(self, vehicle_id: str, vehicle_type: str, lane_index: int) -> None:
        """On the lot's approach: the lot's queue type, heading for its lane."""
        veh = self._api.vehicle
        veh.setType(vehicle_id, vehicle_type)
        veh.changeLane(vehicle_id, lane_index, LANE_REQUEST_S)

    def expected(self) -> int:
        return self._api.simulation.getMinExpectedNumber()
