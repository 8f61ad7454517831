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
SPOTS = f"{LOT}/spots"
PARKED_CARS = f"{LOT}/parked_cars"  # the cars standing in initially occupied spots
LANES = f"{LOT}/lanes"
WALLS = f"{LOT}/walls"
GATES = f"{LOT}/gates"
GRID = f"{LOT}/grid"
VEHICLES = f"{LOT}/vehicles"
VEHICLES_ACTIVE = f"{VEHICLES}/active"  # the vehicles with a row at that time (recording/vehicles.py)
VEHICLES_PARKED = f"{VEHICLES}/parked"  # the vehicles seen before without one, as last seen
PLANS = f"{LOT}/plans"                  # every vehicle's current plan
STREETS = f"{LOT}/streets"              # a lot inside a wider network: its streets' lanes (static) ...
BACKGROUND = f"{LOT}/background"        # ... and the vehicles SUMO drives that are not the fleet's
EVENTS = "events"
STATS = "stats"
STAT_OUTSIDE = f"{STATS}/counts/outside_queue"
STAT_IN_LOT = f"{STATS}/counts/in_lot"
STAT_PARKED = f"{STATS}/counts/parked"
STAT_MTT = f"{STATS}/mtt/running_mtt_s"
LOTS = f"{LOT}/lots"                    # several lots in one network: each further lot under LOTS/<name>


@dataclass(frozen=True)
class EntityPaths:
    """One lot's entity paths. The main lot's are the module's constants; a further lot's lie under
    LOTS/<name> (placed in the main lot's frame by a transform there), its series and events under
    <name> below the main lot's, so the default views show every lot."""

    lot: str = LOT
    stat_outside: str = STAT_OUTSIDE
    stat_in_lot: str = STAT_IN_LOT
    stat_parked: str = STAT_PARKED
    stat_mtt: str = STAT_MTT
    events: str = EVENTS
    name: str = ""                      # the further lot's name ("" for the main lot)

    @staticmethod
    def of_lot(name: str) -> "EntityPaths":
        return EntityPaths(f"{LOTS}/{name}", f"{STATS}/counts/{name}/outside_queue", f"{STATS}/counts/{name}/in_lot",
                           f"{STATS}/counts/{name}/parked", f"{STATS}/mtt/{name}/running_mtt_s", f"{EVENTS}/{name}",
                           name)

    @property
    def is_main(self) -> bool:
        return self.lot == LOT

    @property
    def spots(self) -> str:
        return f"{self.lot}/spots"

    @property
    def parked_cars(self) -> str:
        return f"{self.lot}/parked_cars"

    @property
    def lanes(self) -> str:
        return f"{self.lot}/lanes"

    @property
    def walls(self) -> str:
        return f"{self.lot}/walls"

    @property
    def gates(self) -> str:
        return f"{self.lot}/gates"

    @property
    def grid(self) -> str:
        return f"{self.lot}/grid"

    @property
    def vehicles_active(self) -> str:
        return f"{self.lot}/vehicles/active"

    @property
    def vehicles_parked(self) -> str:
        return f"{self.lot}/vehicles/parked"

    @property
    def plans(self) -> str:
        return f"{self.lot}/plans"

    @property
    def stats(self) -> tuple[str, str, str, str]:
        return self.stat_outside, self.stat_in_lot, self.stat_parked, self.stat_mtt


MAIN_LOT = EntityPaths()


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
