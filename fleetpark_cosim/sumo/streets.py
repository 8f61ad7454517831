"""What a run in a wider network asks SUMO besides the adapter's verbs: routes between edges, who
is on an edge, a vehicle's speed, road and lane, and the lane-change modes of fleet vehicles on the
lot's roads (they keep the lane their route's branch took) and after them."""

from __future__ import annotations

from types import ModuleType

LANE_CHANGE_MODE_KEEP = 0     # never change lanes on SUMO's own initiative
LANE_CHANGE_MODE_SUMO = 1621  # SUMO's default: a vehicle changes lanes as any of SUMO's own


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

    def drive_as_sumo(self, vehicle_id: str, type_id: str) -> None:
        """Past the lot's roads: SUMO changes this vehicle's lanes as it does any of its own (a vehicle
        it drives on a route of ours), and it takes the streets' type again."""
        veh = self._api.vehicle
        veh.setLaneChangeMode(vehicle_id, LANE_CHANGE_MODE_SUMO)
        veh.setType(vehicle_id, type_id)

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

    def keep_lane(self, vehicle_id: str, type_id: str) -> None:
        """On the lot's roads: SUMO changes none of this vehicle's lanes on its own from now on, and it
        takes the lot roads' type (which never teleports)."""
        veh = self._api.vehicle
        veh.setLaneChangeMode(vehicle_id, LANE_CHANGE_MODE_KEEP)
        veh.setType(vehicle_id, type_id)

    def positions(self, skip: set[str]) -> list[tuple[float, float]]:
        """Positions (front bumper, the network's coordinates) of every vehicle on the road but `skip`."""
        pos = self._api.vehicle.getPosition
        return [pos(v) for v in self._api.vehicle.getIDList() if v not in skip]

    def join_class(self, vehicle_id: str, vehicle_class: str) -> None:
        """A vehicle of the user's that joins the fleet takes the fleet's class (its own type's copy)."""
        self._api.vehicle.setVehicleClass(vehicle_id, vehicle_class)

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
