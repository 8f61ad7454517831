"""The recording's vocabulary: entity paths, timeline, colours and draw orders.

Colours follow the paper's figures where they have one (parked cars orange, reachable sets
green); the rest are chosen to stay distinguishable on the viewer's dark background.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

from ..frames import Mode

TIMELINE = "sim_time"  # simulation time, a duration in seconds

# Entity paths. Everything drawn in the lot view lives under LOT (world frame, metres).
LOT = "lot"
STREETS = f"{LOT}/streets"              # a lot inside a wider network: its streets' lanes (static) ...
BACKGROUND = f"{LOT}/background"        # ... and the vehicles SUMO drives that are not the fleet's
LOTS = f"{LOT}/lots"                    # several lots in one network: each further lot under LOTS/<name>
EVENTS = "events"
STATS = "stats"


@dataclass(frozen=True)
class EntityPaths:
    """One lot's entity paths. The main lot's lie under LOT (the module's constants below); a further
    lot's under LOTS/<name> (placed in the main lot's frame by a transform there), its series and
    events under <name> below the main lot's, so the default views show every lot."""

    name: str                # the further lot's name ("" for the main lot)
    lot: str
    spots: str
    parked_cars: str         # the cars standing in initially occupied spots
    lanes: str
    walls: str
    gates: str
    grid: str
    vehicles_active: str     # the vehicles with a row at that time (recording/vehicles.py)
    vehicles_parked: str     # the vehicles seen before without one, as last seen
    plans: str               # every vehicle's current plan
    stat_outside: str
    stat_in_lot: str
    stat_parked: str
    stat_mtt: str
    events: str

    @staticmethod
    def under(lot: str, name: str = "") -> "EntityPaths":
        """The paths of a lot whose entities lie under `lot`; `name` files its series and events."""
        sub = f"/{name}" if name else ""
        return EntityPaths(name=name, lot=lot, spots=f"{lot}/spots", parked_cars=f"{lot}/parked_cars",
                           lanes=f"{lot}/lanes", walls=f"{lot}/walls", gates=f"{lot}/gates", grid=f"{lot}/grid",
                           vehicles_active=f"{lot}/vehicles/active", vehicles_parked=f"{lot}/vehicles/parked",
                           plans=f"{lot}/plans", stat_outside=f"{STATS}/counts{sub}/outside_queue",
                           stat_in_lot=f"{STATS}/counts{sub}/in_lot", stat_parked=f"{STATS}/counts{sub}/parked",
                           stat_mtt=f"{STATS}/mtt{sub}/running_mtt_s", events=f"{EVENTS}{sub}")

    @staticmethod
    def of_lot(name: str) -> "EntityPaths":
        return EntityPaths.under(f"{LOTS}/{name}", name)

    @property
    def is_main(self) -> bool:
        return self.lot == LOT

    @property
    def stats(self) -> tuple[str, str, str, str]:
        return self.stat_outside, self.stat_in_lot, self.stat_parked, self.stat_mtt


MAIN_LOT = EntityPaths.under(LOT)
SPOTS, PARKED_CARS, LANES, WALLS, GATES, GRID = (MAIN_LOT.spots, MAIN_LOT.parked_cars, MAIN_LOT.lanes, MAIN_LOT.walls,
                                                 MAIN_LOT.gates, MAIN_LOT.grid)
VEHICLES_ACTIVE, VEHICLES_PARKED, PLANS = MAIN_LOT.vehicles_active, MAIN_LOT.vehicles_parked, MAIN_LOT.plans
STAT_OUTSIDE, STAT_IN_LOT, STAT_PARKED, STAT_MTT = MAIN_LOT.stats


class VehicleLook(str, Enum):
    """What a vehicle's colour says: its mode, with yielding shown over queuing/maneuvering."""

    OUTSIDE = "outside"
    QUEUING = "queuing"
    MANEUVERING = "maneuvering"
    YIELDING = "yielding"
    PARKED = "parked"
    EXITING = "exiting"          # a leaving vehicle on its exit maneuver
    LEAVING = "leaving"          # a leaving vehicle on its lane to the outlet

    @staticmethod
    def of(mode: Mode, yielding: bool) -> "VehicleLook":
        if yielding and mode in (Mode.QUEUING, Mode.MANEUVERING):
            return VehicleLook.YIELDING
        return VehicleLook(mode.value)


VEHICLE_RGB: dict[VehicleLook, tuple[int, int, int]] = {
    VehicleLook.OUTSIDE: (150, 150, 150),
    VehicleLook.QUEUING: (70, 160, 255),
    VehicleLook.MANEUVERING: (255, 210, 60),
    VehicleLook.YIELDING: (240, 60, 60),
    VehicleLook.PARKED: (90, 200, 110),
    VehicleLook.EXITING: (255, 120, 220),
    VehicleLook.LEAVING: (190, 90, 255),
}


class SpotState(str, Enum):
    FREE = "free"
    INITIALLY_OCCUPIED = "initially_occupied"
    ASSIGNED = "assigned"


SPOT_RGB: dict[SpotState, tuple[int, int, int]] = {
    SpotState.FREE: (200, 200, 200),
    SpotState.INITIALLY_OCCUPIED: (240, 140, 40),  # orange, as the paper's Fig. 4
    SpotState.ASSIGNED: (170, 110, 255),
}
PARKED_CAR_RGB = (200, 110, 30)
LANE_RGB = (90, 90, 110)
STREET_RGB = (70, 70, 80)
BACKGROUND_RGBA = (150, 150, 150, 120)  # dim: the fleet is what the recording is about
WALL_RGB = (235, 235, 235)
ENTRANCE_RGB = (60, 220, 90)
OUTLET_RGB = (230, 70, 70)

# Occupancy layers, one bit each in the grid image: B (bodies), D (reachable), B_M (reserved).
GRID_BITS = {"B": 1, "D": 2, "B_M": 4}
GRID_RGBA: dict[int, tuple[int, int, int, int]] = {
    0: (0, 0, 0, 0),
    1: (255, 80, 80, 255),    # B
    2: (80, 220, 80, 255),    # D
    3: (230, 230, 60, 255),   # B and D
    4: (80, 120, 255, 255),   # B_M
    5: (220, 80, 220, 255),   # B and B_M
    6: (60, 200, 220, 255),   # D and B_M
    7: (255, 255, 255, 255),  # all three
}
GRID_OPACITY = 0.45

# Draw orders: higher is drawn on top.
ORDER_GRID = -10.0
ORDER_LOT = 0.0
ORDER_PLAN = 5.0
ORDER_VEHICLE = 10.0

HEADING_ARROW_M = 2.0  # length of the heading arrow drawn from each body centre
