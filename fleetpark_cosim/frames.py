"""What a step leaves for the outputs and the recorder: plain values, no behaviour.

The co-simulation loop captures steps column-wise (`capture.StepCapture`, `capture.StepBatch`);
a `StepFrame` is one step as objects, which `recording` rebuilds from a run folder and which
other simulators or tests can hand to the recorder (`RunRecorder.log_step`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

import numpy as np


class Mode(str, Enum):
    """A vehicle's mode in trajectories.parquet (SPEC)."""

    OUTSIDE = "outside"          # SUMO drives it on the approach (in the outside queue)
    QUEUING = "queuing"          # in the lot on its lane, eq. (1)
    MANEUVERING = "maneuvering"  # replaying its parking maneuver
    PARKED = "parked"
    EXITING = "exiting"          # replaying its exit maneuver out of its spot (a leaving vehicle)
    LEAVING = "leaving"          # on its lane to the outlet (a leaving vehicle)


class EventKind(str, Enum):
    ARRIVED = "arrived"          # reached the system (joined the outside queue or the gate)
    ASSIGNED = "assigned"        # entered the lot: lane, spot and pose chosen
    YIELD = "yield"              # started to yield, or yields for another reason/vehicle than before
    GO = "go"                    # stopped yielding
    MANEUVER_START = "maneuver_start"
    DEADLOCK = "deadlock"        # every active vehicle yields
    RESOLVED = "resolved"        # a deadlock resolution was applied (detail says which)
    RESOLUTION_FAILED = "resolution_failed"  # a resolution could not be applied (detail says why)
    UNRESOLVED = "unresolved"    # the resolution failed; the run ends stalled
    PARKED = "parked"
    DEPARTURE_REQUESTED = "departure_requested"  # a parked vehicle asks to leave
    EXIT_START = "exit_start"    # its exit maneuver moves for the first time
    SPOT_FREED = "spot_freed"    # its body is out of its spot: the spot is free for allocation
    LEFT = "left"                # it passed the outlet: handed to SUMO on the exit road


class Rule(str, Enum):
    """The yield constraint that failed (paper eqs. 5a, 5b, 6a, 6b)."""

    QUEUE_BODY = "5a"        # D of a queuing vehicle meets another vehicle's body
    QUEUE_MANEUVER = "5b"    # D of a queuing vehicle meets an earlier vehicle's remaining maneuver
    MANEUVER_BODY = "6a"     # D_M of a maneuvering vehicle meets another vehicle's body
    MANEUVER_MANEUVER = "6b"  # D_M meets an earlier vehicle's remaining maneuver


@dataclass(frozen=True)
class Event:
    """One line of events.csv."""

    t_s: float
    vehicle_id: str
    kind: EventKind
    detail: str = ""             # e.g. "spot=57 lane=inner pose=reverse", "alternative maneuver"
    other_vehicle_id: str = ""   # the vehicle yielded to, where there is one
    rule: str = ""               # Rule value for yields


@dataclass(frozen=True)
class VehicleFrame:
    """A vehicle at one step: body-centre pose in the world frame."""

    vehicle_id: str
    x: float
    y: float
    heading: float
    mode: Mode
    yielding: bool


@dataclass
class StepFrame:
    """Everything about one step that the outputs and the recorder use.

    Grid layers are boolean arrays of shape (ny, nx), row iy = 0 at the grid's lowest y
    (`grid.Grid` gives origin and cell size): bodies B of active vehicles, reachable sets D
    and D_M of vehicles that move this step, and the reserved remaining maneuvers B_M.
    """

    t_s: float
    vehicles: list[VehicleFrame]
    bodies: np.ndarray
    reach: np.ndarray
    reserved: np.ndarray
    events: list[Event] = field(default_factory=list)
    outside_queue: int = 0
    in_lot: int = 0
    parked: int = 0
