"""What allocation sees of the lot: which spots are taken, and the initial occupancy of a run."""

from __future__ import annotations

from typing import Protocol

import numpy as np

from ..layout import Lot, Spot
from .errors import AllocationError


class LotView(Protocol):
    """What a spot policy may see of the lot."""

    lot: Lot
    last_assigned: Spot | None   # the spot of the previously assigned vehicle (x^{i-1} in the paper)

    def is_taken(self, spot_id: int) -> bool:
        """Whether the spot is initially occupied or already assigned to a vehicle."""
        ...

    def free_spot_ids(self) -> list[int]:
        """The spots not taken, ascending id."""
        ...


class LotState:
    """The coordinator's record of the lot during a run: a concrete `LotView`.

    Starts from the initially occupied spots (plus `lot.always_occupied`, which are never free)
    and marks each spot taken as it is assigned.
    """

    def __init__(self, lot: Lot, initially_occupied: frozenset[int]) -> None:
        n = len(lot.spots)
        for spot_id in initially_occupied:
            if not _is_spot_id(spot_id, n):
                raise AllocationError(f"initially_occupied: no spot with id {spot_id!r} (ids are 0..{n - 1})")
        self.lot: Lot = lot
        self.initially_occupied: frozenset[int] = frozenset(int(i) for i in initially_occupied) | lot.always_occupied
        self.assigned_to: dict[int, str] = {}     # spot id -> vehicle id
        self.last_assigned: Spot | None = None
        self._taken: set[int] = set(self.initially_occupied)
        self._vehicles: set[str] = set()
        self.released: list[tuple[int, str]] = []  # (spot id, vehicle that held it) in the order freed

    def is_taken(self, spot_id: int) -> bool:
        """Whether the spot is initially occupied or already assigned to a vehicle."""
        return spot_id in self._taken

    def free_spot_ids(self) -> list[int]:
        """The spots not taken, ascending id."""
        return [s.spot_id for s in self.lot.spots if s.spot_id not in self._taken]

    def assign(self, vehicle_id: str, spot: Spot) -> None:
        """Give `spot` to `vehicle_id`: mark it taken and remember it as the last assignment.

        Raises AllocationError (a ValueError) if the spot is not this lot's, is already taken,
        or the vehicle already has a spot.
        """
        n = len(self.lot.spots)
        if not _is_spot_id(spot.spot_id, n) or self.lot.spots[spot.spot_id] != spot:
            raise AllocationError(f"assign: {spot!r} is not a spot of this lot")
        if spot.spot_id in self._taken:
            owner = self.assigned_to.get(spot.spot_id, "initially occupied")
            raise AllocationError(f"assign: spot {spot.spot_id} ({spot.section} X={spot.X} Y={spot.Y}) "
                                  f"for vehicle {vehicle_id!r} is already taken ({owner})")
        if vehicle_id in self._vehicles:
            raise AllocationError(f"assign: vehicle {vehicle_id!r} already has a spot")
        self._taken.add(spot.spot_id)
        self._vehicles.add(vehicle_id)
        self.assigned_to[spot.spot_id] = vehicle_id
        self.last_assigned = spot

    def release(self, spot: Spot) -> None:
        """The spot's vehicle has driven out of it: free for allocation again.

        Raises AllocationError if the spot is not taken or is one of lot.always_occupied."""
        if spot.spot_id not in self._taken or spot.spot_id in self.lot.always_occupied:
            raise AllocationError(f"release: spot {spot.spot_id} ({spot.section} X={spot.X} Y={spot.Y}) "
                                  f"is not held by a vehicle that can leave")
        self._taken.discard(spot.spot_id)
        owner = self.assigned_to.pop(spot.spot_id, None)
        if owner is not None:
            self._vehicles.discard(owner)
            self.released.append((spot.spot_id, owner))
        else:
            self.released.append((spot.spot_id, ""))

    def has_free_spot(self) -> bool:
        return len(self._taken) < len(self.lot.spots)


def initial_occupancy(lot: Lot, n_free: int, rng: np.random.Generator) -> frozenset[int]:
    """The spot ids occupied at the start of a run: all but `n_free` spots chosen uniformly at random.

    The spots of `lot.always_occupied` are never among the free ones (SPEC "Initial occupancy").
    """
    candidates = np.array([s.spot_id for s in lot.spots if s.spot_id not in lot.always_occupied], dtype=int)
    if isinstance(n_free, bool) or not isinstance(n_free, (int, np.integer)) or not 0 <= n_free <= len(candidates):
        raise AllocationError(f"lot.initially_free: {n_free!r} is not in [0, {len(candidates)}] "
                              f"(spots that may be free)")
    free = rng.choice(candidates, size=int(n_free), replace=False)
    return frozenset(s.spot_id for s in lot.spots) - frozenset(int(i) for i in free)


def _is_spot_id(value: object, n: int) -> bool:
    return isinstance(value, (int, np.integer)) and not isinstance(value, bool) and 0 <= value < n
