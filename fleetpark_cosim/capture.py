"""The loop's record of every step for the run folder and the recorder, cheap inside the loop.

A step appends plain Python values (one tuple per vehicle, three grid bitsets, three counts);
`StepCapture.take` turns the steps buffered so far into a `StepBatch` of numpy columns in one
go. A vehicle on its lane (outside, or queuing) is captured by its arc length on the lane path
alone, and its pose is computed for all such rows at once in `take`. Both consumers take
batches: `outputs` writes trajectories.parquet and occupancy.npz from them, and
`recording.RunRecorder.log_batch` streams them to Rerun, so the loop never builds a per-vehicle
object or a grid image per step.
"""

from __future__ import annotations

import operator
from dataclasses import dataclass
from typing import Mapping, Sequence

import numpy as np

from .frames import Event, Mode, StepFrame
from .geometry import Pose2D, VehicleShape, wrap_angle
from .grid import Grid
from .layout import LaneId, LanePath, point_ahead

LayerBits = tuple[int, int, int]   # bitsets of B, D (and D_M), B_M on the grid
LAYERS = ("bodies", "reach", "reserved")
_XYH = operator.attrgetter("x", "y", "heading")


@dataclass(frozen=True)
class VehicleRows:
    """Vehicle poses of one or more steps: one row per vehicle and step, in the order logged.

    Poses are body centres in the world frame, headings wrapped to [-pi, pi) (maneuvers keep
    theirs continuous; the outputs do not).
    """

    t_s: np.ndarray          # (N,) float
    vehicle_id: np.ndarray   # (N,) str objects
    x: np.ndarray
    y: np.ndarray
    heading: np.ndarray
    mode: np.ndarray         # (N,) Mode objects
    yielding: np.ndarray     # (N,) bool

    def __len__(self) -> int:
        return len(self.t_s)

    @staticmethod
    def empty() -> "VehicleRows":
        f = np.zeros(0, dtype=float)
        return VehicleRows(f, np.zeros(0, dtype=object), f, f, f, np.zeros(0, dtype=object),
                           np.zeros(0, dtype=bool))

    @staticmethod
    def concat(parts: Sequence["VehicleRows"]) -> "VehicleRows":
        if not parts:
            return VehicleRows.empty()
        return VehicleRows(*(np.concatenate([getattr(p, name) for p in parts])
                             for name in ("t_s", "vehicle_id", "x", "y", "heading", "mode", "yielding")))


@dataclass(frozen=True)
class StepBatch:
    """Consecutive steps: their times, grid layers, counts and events, and the vehicle rows.

    `loop_step` is False for the extra entry at t + dt that shows a vehicle which parked in the
    step at t (its last pose); the run folder's grid layers have loop steps only.
    """

    t_s: np.ndarray          # (K,) float
    loop_step: np.ndarray    # (K,) bool
    layers: np.ndarray       # (K, 3, ny, nx) bool: B, D, B_M (row 0 at the grid's lowest y)
    outside_queue: np.ndarray  # (K,) int
    in_lot: np.ndarray
    parked: np.ndarray
    events: list[Event]
    vehicles: VehicleRows

    def __len__(self) -> int:
        return len(self.t_s)

    @staticmethod
    def from_frames(frames: Sequence[StepFrame]) -> "StepBatch":
        """The batch of already built step frames (a run folder read back, synthetic runs, tests)."""
        rows = [(f.t_s, v.vehicle_id, v.x, v.y, v.heading, v.mode, v.yielding) for f in frames for v in f.vehicles]
        if rows:
            t, vid, x, y, h, mode, yielding = zip(*rows)
            vehicles = VehicleRows(np.asarray(t, dtype=float), _objects(vid), np.asarray(x, dtype=float),
                                   np.asarray(y, dtype=float), np.asarray(h, dtype=float), _objects(mode),
                                   np.asarray(yielding, dtype=bool))
        else:
            vehicles = VehicleRows.empty()
        layers = np.stack([np.stack([f.bodies, f.reach, f.reserved]) for f in frames]).astype(bool) \
            if frames else np.zeros((0, 3, 0, 0), dtype=bool)
        return StepBatch(np.asarray([f.t_s for f in frames], dtype=float), np.ones(len(frames), dtype=bool),
                         layers, np.asarray([f.outside_queue for f in frames], dtype=int),
                         np.asarray([f.in_lot for f in frames], dtype=int),
                         np.asarray([f.parked for f in frames], dtype=int),
                         [e for f in frames for e in f.events], vehicles)


VehicleRow = tuple[float, str, Mode, "Pose2D | None", int, float]
EXPLICIT = -1   # the lane index of a row that carries its pose


class StepCapture:
    """Buffers steps as plain values; `take` returns them as a StepBatch and starts afresh.

    lanes: the lane paths; reference_m: rear axle -> the point of the body whose arc length a
    lane row gives, along the heading (the controller's queuing reference point).
    """

    def __init__(self, grid: Grid, shape: VehicleShape, lanes: Mapping[LaneId, LanePath],
                 reference_m: float) -> None:
        self._grid = grid
        self._center_offset = shape.center_offset_m
        self._lanes = list(lanes.values())
        self.lane_index = {lane: i for i, lane in enumerate(lanes)}  # what a lane row names its lane by
        self._reference_m = reference_m
        self._clear()

    def _clear(self) -> None:
        self._t: list[float] = []
        self._loop: list[bool] = []
        self._bits: list[LayerBits] = []
        self._counts: list[tuple[int, int, int]] = []
        self._events: list[Event] = []
        # Appended directly by the loop: (t, vehicle id, mode, rear-axle pose, EXPLICIT, 0.0), or for
        # a vehicle on its lane (t, vehicle id, mode, None, lane_index[lane], arc length of its
        # reference point); and, row for row, whether the vehicle yields in that step (known only
        # after the rules ran).
        self.rows: list[VehicleRow] = []
        self.yielding: list[bool] = []
        self._rows_done = 0  # rows of the steps ended with `step`

    def __len__(self) -> int:
        return len(self._t)

    def step(self, t_s: float, bits: LayerBits, outside_queue: int, in_lot: int, parked: int,
             events: Sequence[Event] = (), *, loop_step: bool = True) -> None:
        self._t.append(t_s)
        self._loop.append(loop_step)
        self._bits.append(bits)
        self._counts.append((outside_queue, in_lot, parked))
        self._events.extend(events)
        self._rows_done = len(self.rows)

    def drop_unfinished_step(self) -> None:
        """Forget the vehicle rows of a step that never reached `step` (an error or an interrupt
        inside it): the steps before it stay whole."""
        del self.rows[self._rows_done:]
        del self.yielding[self._rows_done:]

    def take(self) -> StepBatch:
        batch = StepBatch(np.asarray(self._t, dtype=float), np.asarray(self._loop, dtype=bool),
                          self._layers(), *np.asarray(self._counts, dtype=int).reshape(-1, 3).T,
                          self._events, self._vehicle_rows())
        self._clear()
        return batch

    def _vehicle_rows(self) -> VehicleRows:
        if not self.rows:
            return VehicleRows.empty()
        if len(self.yielding) != len(self.rows):
            raise ValueError(f"capture: {len(self.rows)} vehicle rows but {len(self.yielding)} yielding flags")
        t, vid, mode, poses, lanes, s = zip(*self.rows)
        n = len(t)
        x, y, h = np.empty(n), np.empty(n), np.empty(n)
        # Rear-axle -> body-centre shift along the heading, for rows with a pose and for lane rows.
        shift = np.full(n, self._center_offset)
        lane_of = np.asarray(lanes, dtype=int)
        explicit = np.flatnonzero(lane_of == EXPLICIT)
        if len(explicit):
            xyh = np.array([_XYH(poses[i]) for i in explicit], dtype=float)
            x[explicit], y[explicit], h[explicit] = xyh.T
        arc = np.asarray(s, dtype=float)
        for i, path in enumerate(self._lanes):
            on = np.flatnonzero(lane_of == i)
            if len(on):
                x[on], y[on], h[on] = path.pose_at(arc[on])
                shift[on] = self._center_offset - self._reference_m
        cx, cy, h = point_ahead(x, y, h, shift)
        return VehicleRows(np.asarray(t, dtype=float), _objects(vid), cx, cy, wrap_angle(h), _objects(mode),
                           np.asarray(self.yielding, dtype=bool))

    def _layers(self) -> np.ndarray:
        """(K, 3, ny, nx) bool masks of the buffered bitsets, each distinct triple unpacked once."""
        g = self._grid
        if not self._bits:
            return np.zeros((0, 3, g.ny, g.nx), dtype=bool)
        index: dict[LayerBits, int] = {}
        which = [index.setdefault(b, len(index)) for b in self._bits]
        nbytes = (g.n_cells + 7) // 8
        raw = b"".join(bits.to_bytes(nbytes, "little") for triple in index for bits in triple)
        packed = np.frombuffer(raw, dtype=np.uint8).reshape(len(index), 3, nbytes)
        masks = np.unpackbits(packed, axis=-1, bitorder="little", count=g.n_cells).astype(bool)
        return masks[np.asarray(which)].reshape(len(which), 3, g.ny, g.nx)


def _objects(values: Sequence[object]) -> np.ndarray:
    out = np.empty(len(values), dtype=object)
    out[:] = values
    return out
