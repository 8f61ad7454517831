"""One record per fleet vehicle of a co-simulated run: its phase, where it is and what it was given.

The loop (cosim.py, scenario/cosim.py) keeps every vehicle of its fleet in one map, SUMO id ->
FleetVehicle, and moves a vehicle's phase where the vehicle changes hands: SUMO drives it, the
controller has it, it stands in its spot, SUMO drives it again. The vehicles.csv row
(outputs.VehicleRecord) is the record's `row`, filled in as the phases go by.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

from .arrivals import Arrival
from .geometry import Pose2D
from .layout import LaneId, ParkPose, Spot
from .outputs import VehicleRecord


class Phase(Enum):
    """Where a fleet vehicle is in its run."""

    EXPECTED = "expected"        # arrives later (in a scenario: not inserted yet, or on the streets to the lot)
    OUTSIDE = "outside"          # arrived: SUMO drives it to the takeover line
    HELD = "held"                # at the takeover line, waiting for a free spot
    IN_LOT = "in_lot"            # the controller drives it to its spot
    PARKED = "parked"            # in its spot (SUMO does not see it)
    LEAVING = "leaving"          # asked to leave: the controller drives it to the outlet
    HANDED_BACK = "handed_back"  # past the outlet: SUMO drives it (the exit road, then the streets)
    GONE = "gone"                # at its destination in the streets

    # Members are singletons: hashing by identity spares Enum's Python-level __hash__.
    __hash__ = object.__hash__


# the phases of a vehicle that asked to leave
ASKED_TO_LEAVE = frozenset({Phase.LEAVING, Phase.HANDED_BACK, Phase.GONE})


@dataclass(slots=True, eq=False)
class FleetVehicle:
    """A fleet vehicle of one lot: its SUMO id, phase, arrival, spot and vehicles.csv row."""

    id: str                          # its SUMO id (the lot's prefix first)
    row: VehicleRecord               # its row of vehicles.csv
    lot: str = ""                    # the lot's prefix ("" the config's own lot)
    phase: Phase = Phase.EXPECTED
    # its demand (lane, priority, pose, time at the system); None for a vehicle parked at the start.
    # In a scenario its lane and priority are those it has when it is taken over.
    arrival: Arrival | None = None
    spot: Spot | None = None         # its spot, from its admission (or the start) on
    parked_pose: ParkPose | None = None  # how it stands in its spot, once parked
    stay_s: float | None = None      # its drawn stay (where vehicles leave and it arrives)
    standing: Pose2D | None = None   # where it stands while nobody moves it: at the takeover line (HELD)
    #                                  or where it was handed to SUMO, until SUMO inserts it there
    placements: tuple | None = None  # its maneuver's poses and their SUMO placements
    released: bool = False           # sumo.mirror_lot = false: out of SUMO while the controller has it
    capture_lane: int = -1           # its lane's index in the step capture
    origin: str | None = None        # a scenario's: the edge it departs from
    destination: str | None = None   # ... and the one it leaves to
    keeps_lane: bool = False         # seen on the driveway: SUMO keeps it in its lane
    on_exit_road: bool = False       # handed to SUMO and not past the exit road yet (it keeps its lane)

    @property
    def lane(self) -> LaneId | None:
        """The lane it arrived on (None: parked at the start)."""
        return None if self.arrival is None else self.arrival.lane
