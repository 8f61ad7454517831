"""What a run in a wider network asks SUMO besides the adapter's verbs: routes between edges, who
is on an edge, a vehicle's speed, road and lane, and the command given to a fleet vehicle when it
reaches the lot's approach (the lane it heads for)."""

from __future__ import annotations

from types import ModuleType

LANE_REQUEST_S = 1.0e6   # a lane request that holds until the vehicle is taken over
# SUMO's default lane-change mode (1621) but for the TraCI request: change only into gaps the new
# follower can keep (bits 8-9 = 11), instead of squeezing in and adapting speed (10).
LANE_CHANGE_MODE_POLITE = 1621 + 256
LANE_CHANGE_MODE_SUMO = 1621  # SUMO's default: a vehicle changes lanes as any of SUMO's own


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

    def arrived(self) -> tuple[str, ...]:
        """Vehicles that ended their route in the last step (SUMO removed them)."""
        return self._api.simulation.getArrivedIDList()

    def drive_as_sumo(self, vehicle_id: str) -> None:
        """SUMO changes this vehicle's lanes as it does any of its own (a vehicle it drives on a route of ours)."""
        self._api.vehicle.setLaneChangeMode(vehicle_id, LANE_CHANGE_MODE_SUMO)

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

    def enter_approach(self, vehicle_id: str, lane_index: int) -> None:
        """On the lot's approach: heading for its lane (the approach's speed limit is the queue's speed)."""
        veh = self._api.vehicle
        veh.setLaneChangeMode(vehicle_id, LANE_CHANGE_MODE_POLITE)
        veh.changeLane(vehicle_id, lane_index, LANE_REQUEST_S)

    def drop_lane_request(self, vehicle_id: str) -> None:
        """End the approach's lane request (before a takeover: SUMO would still carry it out, moving a
        vehicle the controller places to the other lane)."""
        veh = self._api.vehicle
        veh.changeLane(vehicle_id, veh.getLaneIndex(vehicle_id), 0.0)

    def positions(self, skip: set[str]) -> list[tuple[float, float]]:
        """Positions (front bumper, the network's coordinates) of every vehicle on the road but `skip`."""
        pos = self._api.vehicle.getPosition
        return [pos(v) for v in self._api.vehicle.getIDList() if v not in skip]

    def close_lane(self, lane_id: str, vehicle_class: str = "passenger") -> None:
        """A lane the fleet's vehicle class may not use from now on (SUMO's lane permissions)."""
        self._api.lane.setDisallowed(lane_id, [vehicle_class])

    def expected(self) -> int:
        return self._api.simulation.getMinExpectedNumber()
