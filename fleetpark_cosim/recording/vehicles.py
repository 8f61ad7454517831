"""What the viewer shows of the vehicles at each time, computed for whole step batches with numpy.

All vehicles share two entities instead of one each, so a flush sends two `send_columns` calls
whatever the fleet size:

- ACTIVE: the vehicles that have a row at that time (a vehicle from its insertion until the step
  after it parked), at that row's pose and look;
- PARKED: every vehicle seen before that has no row at that time, at its last row's pose and look
  (in a co-simulated run: the vehicles parked by then).

Together they show every vehicle seen so far at its latest row: the picture one entity per
vehicle would give. A row of an entity is sent only at a time its content (which vehicles, their
poses and looks) differs from the time before. Instances are in the order the vehicles were first
seen.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..capture import VehicleRows
from ..frames import Mode
from . import style

LOOKS: tuple[style.VehicleLook, ...] = tuple(style.VehicleLook)  # a look's code is its index here
_LOOK_CODE = {look: i for i, look in enumerate(LOOKS)}
PARKED_LOOK = _LOOK_CODE[style.VehicleLook.PARKED]
OUTSIDE_LOOK = _LOOK_CODE[style.VehicleLook.OUTSIDE]
X, Y, HEADING, LOOK = range(4)  # columns of a state row


@dataclass(frozen=True)
class ShownRows:
    """Rows of one entity: row r holds counts[r] instances, the vehicles' states in order."""

    t_s: np.ndarray      # (R,) row times
    counts: np.ndarray   # (R,) instances per row
    vehicle: np.ndarray  # (M,) vehicle index (VehicleTable.ids) of each instance
    state: np.ndarray    # (M, 4) x, y, heading, look code

    @staticmethod
    def concat(parts: list["ShownRows"]) -> "ShownRows":
        return ShownRows(*(np.concatenate([getattr(p, n) for p in parts]) for n in ("t_s", "counts", "vehicle", "state")))


def look_codes(mode: np.ndarray, yielding: np.ndarray) -> np.ndarray:
    """The look code of each row: its mode's, or yielding for a yielding queuing/maneuvering vehicle."""
    codes, modes = pd.factorize(mode)  # a handful of distinct modes: the Python work is per mode
    if not len(modes):
        return np.zeros(0, dtype=np.int64)
    plain = np.array([_LOOK_CODE[style.VehicleLook.of(Mode(m), False)] for m in modes], dtype=np.int64)
    shown_yielding = np.array([style.VehicleLook.of(Mode(m), True) is style.VehicleLook.YIELDING for m in modes])
    return np.where(np.asarray(yielding, dtype=bool) & shown_yielding[codes],
                    _LOOK_CODE[style.VehicleLook.YIELDING], plain[codes])


@dataclass(frozen=True)
class BatchRows:
    """What one batch adds: the rows of both entities and the times vehicles turned parked."""

    active: ShownRows
    parked: ShownRows
    parked_t: np.ndarray        # (P,) times a vehicle's look turned parked
    parked_vehicle: np.ndarray  # (P,) its vehicle index


class VehicleTable:
    """The vehicles seen so far and their latest rows; turns row batches into entity rows."""

    def __init__(self) -> None:
        self.ids: list[str] = []                    # vehicle index -> id, in the order first seen
        self._index: dict[str, int] = {}
        self._state = np.zeros((0, 4))              # each vehicle's latest row
        self._present = np.zeros(0, dtype=bool)     # whether it had a row at the latest time so far

    def add(self, rows: VehicleRows) -> BatchRows:
        """The entity rows of `rows` (steps after those added before, in time order)."""
        if not len(rows):  # a time without rows changes nothing shown
            empty = ShownRows(np.zeros(0), np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64), np.zeros((0, 4)))
            return BatchRows(empty, empty, np.zeros(0), np.zeros(0, dtype=np.int64))
        n_before = len(self.ids)
        local, ids = pd.factorize(rows.vehicle_id)
        vehicle_of_local = np.array([self._index_of(v) for v in ids], dtype=np.int64)  # per distinct vehicle
        if len(self.ids) > n_before:
            grow = len(self.ids) - n_before
            self._state = np.vstack([self._state, np.full((grow, 4), np.nan)])
            self._present = np.concatenate([self._present, np.zeros(grow, dtype=bool)])
        # Columns: the batch's vehicles and those active before it (they may leave at its first time).
        cols = np.union1d(vehicle_of_local, np.flatnonzero(self._present))
        col = np.searchsorted(cols, vehicle_of_local)[local]
        times, step = np.unique(rows.t_s, return_inverse=True)
        n_t, n_c = len(times), len(cols)
        # The last row of each vehicle at each time (a later row at the same time replaces an earlier one).
        last = np.full(n_t * n_c, -1, dtype=np.int64)
        np.maximum.at(last, step * n_c + col, np.arange(len(rows)))
        last = last.reshape(n_t, n_c)
        present = last >= 0
        # Each row's state, and a NaN row last that `last == -1` (no row) picks.
        values = np.empty((len(rows) + 1, 4))
        values[:-1, X], values[:-1, Y], values[:-1, HEADING] = rows.x, rows.y, rows.heading
        values[:-1, LOOK] = look_codes(rows.mode, rows.yielding)
        values[-1] = np.nan
        state = values[last]  # (n_t, n_c, 4)

        before_present = self._present[cols]
        before_state = self._state[cols]
        was = np.vstack([before_present[None], present[:-1]])
        # A state as one 32-byte value: a moved or restyled vehicle differs in its bytes (a vehicle
        # that is not present compares its NaN row, and presence is compared on its own).
        same = np.empty((n_t, n_c), dtype=bool)
        as_bytes = state.view(np.dtype((np.void, 32)))[..., 0]
        same[1:] = as_bytes[1:] == as_bytes[:-1]
        same[0] = (state[0] == before_state).all(axis=1)
        active_changed = ((present != was) | (present & ~same)).any(axis=1)
        k, c = np.nonzero(present[active_changed])
        active = ShownRows(times[active_changed], present[active_changed].sum(axis=1), cols[c],
                           values[last[active_changed][k, c]])

        # Held: seen at an earlier time (before the batch or in it) and without a row now.
        seen_prior = cols < n_before
        seen = np.logical_or.accumulate(np.vstack([seen_prior[None], present[:-1]]), axis=0)
        held = seen & ~present
        was_held = np.vstack([(seen_prior & ~before_present)[None], held[:-1]])
        held_changed = np.flatnonzero((held != was_held).any(axis=1))
        # The time index of each vehicle's latest row at or before each time (-1: none in the batch).
        latest = np.maximum.accumulate(np.where(present, np.arange(n_t)[:, None], -1), axis=0)
        n_v = len(self.ids)
        shown = np.ones((len(held_changed), n_v), dtype=bool)  # vehicles outside the columns are all held
        shown[:, cols] = held[held_changed]
        held_state = np.broadcast_to(self._state, (len(held_changed), n_v, 4)).copy()
        sub = held_state[:, cols]
        at = latest[held_changed]
        i, j = np.nonzero(at >= 0)
        sub[i, j] = state[at[i, j], j]
        held_state[:, cols] = sub
        # a vehicle last seen outside the lot and without a row now has left the road (a leaving vehicle
        # at the exit road's end): it is not held
        shown &= held_state[:, :, LOOK] != OUTSIDE_LOOK
        r, v = np.nonzero(shown)
        parked = ShownRows(times[held_changed], shown.sum(axis=1), v, held_state[r, v])

        # Looks turning parked (a plan ends there): a parked row after a row that was not (few rows).
        tk, tc = np.nonzero(state[:, :, LOOK] == PARKED_LOOK)
        prev_at = np.where(tk > 0, latest[np.maximum(tk - 1, 0), tc], -1)
        prev_look = np.where(prev_at >= 0, state[np.maximum(prev_at, 0), tc, LOOK], before_state[tc, LOOK])
        turned = prev_look != PARKED_LOOK
        tk, tc = tk[turned], tc[turned]

        end = latest[-1]
        has = end >= 0
        self._state[cols[has]] = state[end[has], np.flatnonzero(has)]
        self._present[:] = False
        self._present[cols] = present[-1]
        return BatchRows(active, parked, times[tk], cols[tc])

    def _index_of(self, vehicle_id: str) -> int:
        i = self._index.get(vehicle_id)
        if i is None:
            i = self._index[vehicle_id] = len(self.ids)
            self.ids.append(vehicle_id)
        return i
