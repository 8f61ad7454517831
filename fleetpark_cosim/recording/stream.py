"""Logging of a run to Rerun, cheap enough to run inside the co-simulation loop.

The loop hands over step batches (`capture.StepBatch`: numpy columns of many steps); only what
changed is kept, and every `flush_steps` steps or FLUSH_INTERVAL_S of wall time (and at close)
the buffers go out as Arrow columns built from numpy (`arrow.py`): per vehicle one
`send_columns` call for its body, heading and colours and one for its plans, which costs far
less than one `log` call per vehicle per step. A vehicle whose pose, mode and yielding flag did
not change since its previous row is not logged again, nor is an unchanged grid: the viewer
shows the latest value, so the picture is the same.

Per vehicle entity (lot/vehicles/<id>): LineStrips2D (the rotated body, coloured by mode,
labelled with the id) and Arrows2D (origin = body centre, vector along the heading).
"""

from __future__ import annotations

import math
import re
import time
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
import pyarrow as pa
import rerun as rr

from ..capture import StepBatch, VehicleRows
from ..config import ScenarioConfig
from ..frames import Event, EventKind, Mode, StepFrame
from ..geometry import body_corners
from ..layout import Lot
from . import arrow, scene, style
from .blueprint import build_blueprint
from .events import event_text
from .target import RecordingError, RecordingTarget, open_stream

DEFAULT_FLUSH_STEPS = 5000  # steps buffered at most between sends (500 s of simulated time at dt = 0.1 s)
FLUSH_INTERVAL_S = 1.0      # ... and wall time at most, so a live viewer follows a slow run
_SPOT_IN_DETAIL = re.compile(r"\bspot=(\d+)\b")
_STAT_PATHS = (style.STAT_OUTSIDE, style.STAT_IN_LOT, style.STAT_PARKED, style.STAT_MTT)
_STAT_NAMES = ("outside queue", "in the lot", "parked", "running MTT [s]")
# What never changes per vehicle and per plan, sent once (static) with prebuilt batches
_VEHICLE_STRIP_STYLE = rr.LineStrips2D.from_fields(radii=0.1, draw_order=style.ORDER_VEHICLE).as_component_batches()
_VEHICLE_ARROW_STYLE = rr.Arrows2D.from_fields(draw_order=style.ORDER_VEHICLE).as_component_batches()
_PLAN_STYLE = rr.LineStrips2D.from_fields(radii=0.07, colors=[style.VEHICLE_RGB[style.VehicleLook.QUEUING]],
                                          draw_order=style.ORDER_PLAN).as_component_batches()
_STRIPS, _STRIP_COLORS = rr.LineStrips2D.descriptor_strips(), rr.LineStrips2D.descriptor_colors()
_LABELS = rr.LineStrips2D.descriptor_labels()
_ORIGINS, _VECTORS, _ARROW_COLORS = (rr.Arrows2D.descriptor_origins(), rr.Arrows2D.descriptor_vectors(),
                                     rr.Arrows2D.descriptor_colors())
_TEXT, _LEVEL = rr.TextLog.descriptor_text(), rr.TextLog.descriptor_level()
_NO_POINTS = np.zeros((0, 2))


@dataclass
class _VehicleBuffer:
    """Changed poses and looks of one vehicle since the last flush."""

    pose_t: list[np.ndarray] = field(default_factory=list)
    pose: list[np.ndarray] = field(default_factory=list)     # (n, 3) body centre x, y, heading
    rgb: list[np.ndarray] = field(default_factory=list)      # (n, 3) the colour of its look, row for row
    plan_t: list[float] = field(default_factory=list)
    plan: list[np.ndarray] = field(default_factory=list)  # (M, 2); empty once it parked (nothing drawn)


class RunRecorder:
    """Streams one run to Rerun: static lot, vehicles, plans, occupancy grid, events, time series.

    Call `log_static` once before the first step, `log_plan` whenever a vehicle's plan is made or
    changes, `log_batch` with the steps in order (or `log_step` per step), and `close` at the end
    (also after an error).
    """

    def __init__(self, cfg: ScenarioConfig, lot: Lot, grid_origin_x: float, grid_origin_y: float,
                 cell_m: float, nx: int, ny: int, target: RecordingTarget, run_name: str,
                 *, flush_steps: int = DEFAULT_FLUSH_STEPS) -> None:
        if nx < 1 or ny < 1 or not cell_m > 0:
            raise RecordingError(f"grid: nx={nx}, ny={ny}, cell_m={cell_m} do not describe a grid")
        if flush_steps < 1:
            raise RecordingError(f"flush_steps: must be at least 1, got {flush_steps}")
        self._cfg = cfg
        self._lot = lot
        self._shape = scene.center_shape(cfg.vehicle)
        self._grid = (float(grid_origin_x), float(grid_origin_y), float(cell_m), int(nx), int(ny))
        self._flush_steps = flush_steps
        self._rec = open_stream(target, run_name, build_blueprint(lot))
        self._rec.send_recording_name(run_name)
        for path, name in zip(_STAT_PATHS, _STAT_NAMES):
            self._rec.log(path, rr.SeriesLines(names=name), static=True)
        self._closed = False
        self._steps_buffered = 0
        self._last_flush = time.monotonic()
        self._last: dict[str, tuple[float, float, float, Mode, bool]] = {}
        self._last_rgb: dict[str, np.ndarray] = {}
        self._vehicles: dict[str, _VehicleBuffer] = {}
        self._styled: set[str] = set()              # vehicles whose static label and style were sent
        self._plan_styled: set[str] = set()
        self._grid_t: list[np.ndarray] = []
        self._grid_img: list[np.ndarray] = []       # (k, ny * nx) layer codes
        self._last_grid: np.ndarray | None = None
        self._grid_format_sent = False
        self._stats_t: list[np.ndarray] = []
        self._stats: list[np.ndarray] = []          # (k, 4): outside queue, in the lot, parked, MTT
        self._mtt_t: list[float] = []               # times of the parked events, and the running MTT after each
        self._mtt: list[float] = []
        self._event_t: list[float] = []
        self._event_text: list[str] = []
        self._event_level: list[str] = []
        self._arrival: dict[str, float] = {}
        self._done_sum_s = 0.0
        self._done_n = 0
        self._spot_row: dict[int, int] = {}
        self._spot_states: list[style.SpotState] = []
        self._spot_of_vehicle: dict[str, int] = {}
        self._spot_t: list[float] = []               # times of assignments, and all spot colours after each
        self._spot_colors: list[np.ndarray] = []

    # ------------------------------------------------------------------ public API

    def log_static(self, spots: pd.DataFrame) -> None:
        """The lot and the spots table (spots.csv columns); spots turn 'assigned' with ASSIGNED events.

        The spot of an assignment is read from the event's `spot=<id>` detail, or else from the
        table's assigned_to column.
        """
        missing = {"spot_id", "x_center", "y_center", "width", "depth", "initially_occupied"} - set(spots.columns)
        if missing:
            raise RecordingError(f"spots table: missing columns {', '.join(sorted(missing))}")
        scene.log_scene(self._rec, self._lot, self._cfg.vehicle, spots)
        scene.log_grid_placement(self._rec, *self._grid[:3])
        self._spot_row = {int(s): i for i, s in enumerate(spots["spot_id"])}
        self._spot_states = scene.spot_states(spots)
        if "assigned_to" in spots.columns:
            for sid, vid in zip(spots["spot_id"], spots["assigned_to"]):
                if isinstance(vid, str) and vid:
                    self._spot_of_vehicle[vid] = int(sid)
        # Spot colours are temporal: they change as vehicles are assigned.
        self._rec.set_time(style.TIMELINE, duration=0.0)
        self._rec.log(style.SPOTS, rr.LineStrips2D.from_fields(colors=scene.spot_colors(self._spot_states)))

    def log_plan(self, t_s: float, vehicle_id: str, path_xy: np.ndarray) -> None:
        """A vehicle's remaining plan: (M, 2) body-centre points, metres; drawn until it parks."""
        xy = np.asarray(path_xy, dtype=float)
        if xy.ndim != 2 or xy.shape[1] != 2:
            raise RecordingError(f"plan of {vehicle_id}: expected an (M, 2) array, got shape {xy.shape}")
        buf = self._buffer_of(vehicle_id)
        buf.plan_t.append(float(t_s))
        buf.plan.append(xy)

    def log_step(self, frame: StepFrame) -> None:
        """One simulation step (a run folder read back, synthetic runs): see `log_batch`."""
        self.log_batch(StepBatch.from_frames([frame]))

    def log_batch(self, batch: StepBatch) -> None:
        """Consecutive steps, after those of the previous call; only what changed is buffered."""
        ny, nx = self._grid[4], self._grid[3]
        if len(batch) and batch.layers.shape[1:] != (3, ny, nx):
            raise RecordingError(f"grid layers at t={batch.t_s[0]}: shape {batch.layers.shape[2:]}, "
                                 f"expected {(ny, nx)}")
        self._buffer_vehicles(batch.vehicles)
        self._buffer_grid(batch)
        for ev in batch.events:
            self._buffer_event(ev)
        self._buffer_stats(batch)
        self._steps_buffered += len(batch)
        if self._steps_buffered >= self._flush_steps or time.monotonic() - self._last_flush >= FLUSH_INTERVAL_S:
            self.flush()

    def flush(self) -> None:
        """Send everything buffered."""
        self._flush_vehicles()
        self._flush_spots()
        self._flush_grid()
        self._flush_stats()
        self._flush_events()
        self._steps_buffered = 0
        self._last_flush = time.monotonic()

    def close(self) -> None:
        """Send what is left and close every sink (the .rrd file is complete afterwards)."""
        if self._closed:
            return
        self._closed = True
        self.flush()
        self._rec.flush()
        self._rec.disconnect()

    def __enter__(self) -> "RunRecorder":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ------------------------------------------------------------------ buffering

    def _buffer_vehicles(self, rows: VehicleRows) -> None:
        """Per vehicle, the rows whose pose, mode or yielding flag differ from its previous row."""
        if not len(rows):
            return
        codes, ids = pd.factorize(rows.vehicle_id)
        order = np.argsort(codes, kind="stable")            # each vehicle's rows, in time order
        bounds = np.searchsorted(codes[order], np.arange(len(ids) + 1))
        for k, vid in enumerate(ids):
            idx = order[bounds[k]:bounds[k + 1]]
            t, x, y, h = rows.t_s[idx], rows.x[idx], rows.y[idx], rows.heading[idx]
            mode, yielding = rows.mode[idx], rows.yielding[idx]
            prev = self._last.get(vid)
            look_changed = np.empty(len(idx), dtype=bool)
            look_changed[1:] = (mode[1:] != mode[:-1]) | (yielding[1:] != yielding[:-1])
            look_changed[0] = prev is None or prev[3] is not mode[0] or prev[4] != yielding[0]
            changed = look_changed.copy()
            changed[1:] |= (x[1:] != x[:-1]) | (y[1:] != y[:-1]) | (h[1:] != h[:-1])
            changed[0] |= prev is not None and prev[:3] != (x[0], y[0], h[0])
            self._last[vid] = (x[-1], y[-1], h[-1], mode[-1], bool(yielding[-1]))
            if not changed.any():
                continue
            # The colour of each row: that of the latest look change at or before it (the rows before
            # this batch's first change keep the look of the vehicle's previous row).
            turns = np.flatnonzero(look_changed)
            rgb_at_turn = np.array([style.VEHICLE_RGB[style.VehicleLook.of(mode[j], bool(yielding[j]))]
                                    for j in turns], dtype=np.uint8).reshape(-1, 3)
            since = np.searchsorted(turns, np.arange(len(idx)), side="right") - 1
            rgb = rgb_at_turn[np.maximum(since, 0)] if len(turns) else np.empty((len(idx), 3), dtype=np.uint8)
            rgb[since < 0] = self._last_rgb.get(vid, 0)
            self._last_rgb[vid] = rgb[-1]
            buf = self._buffer_of(vid)
            buf.pose_t.append(t[changed])
            buf.pose.append(np.column_stack([x, y, h])[changed])
            buf.rgb.append(rgb[changed])
            for j in turns:
                if mode[j] is Mode.PARKED:  # its plan is done
                    buf.plan_t.append(float(t[j]))
                    buf.plan.append(_NO_POINTS)

    def _buffer_of(self, vehicle_id: str) -> _VehicleBuffer:
        buf = self._vehicles.get(vehicle_id)
        if buf is None:
            buf = self._vehicles[vehicle_id] = _VehicleBuffer()
        return buf

    def _buffer_grid(self, batch: StepBatch) -> None:
        """The steps whose layers differ from the step before, as one code per cell (bit per layer)."""
        if not len(batch):
            return
        layers = batch.layers.astype(np.uint8)
        code = (layers[:, 0] | (layers[:, 1] << 1) | (layers[:, 2] << 2)).reshape(len(batch), -1)
        changed = np.empty(len(code), dtype=bool)
        changed[1:] = (code[1:] != code[:-1]).any(axis=1)
        changed[0] = self._last_grid is None or not np.array_equal(code[0], self._last_grid)
        self._last_grid = code[-1].copy()
        if changed.any():
            self._grid_t.append(batch.t_s[changed])
            self._grid_img.append(code[changed])

    def _buffer_stats(self, batch: StepBatch) -> None:
        """Counts per step, and the running MTT over the vehicles parked by then."""
        if not len(batch):
            return
        mtt = np.full(len(batch), math.nan)
        if self._mtt_t:
            done = np.searchsorted(np.asarray(self._mtt_t), batch.t_s + 1e-9, side="right") - 1
            ok = done >= 0
            mtt[ok] = np.asarray(self._mtt)[done[ok]]
        self._stats_t.append(batch.t_s)
        self._stats.append(np.column_stack([batch.outside_queue, batch.in_lot, batch.parked, mtt]))

    def _buffer_event(self, ev: Event) -> None:
        if ev.kind is EventKind.ARRIVED:
            self._arrival.setdefault(ev.vehicle_id, ev.t_s)
        elif ev.kind is EventKind.PARKED and ev.vehicle_id in self._arrival:
            self._done_sum_s += ev.t_s - self._arrival[ev.vehicle_id]
            self._done_n += 1
            self._mtt_t.append(ev.t_s)
            self._mtt.append(self._done_sum_s / self._done_n)
        elif ev.kind is EventKind.ASSIGNED:
            self._mark_assigned(ev)
        text, level = event_text(ev)
        self._event_t.append(ev.t_s)
        self._event_text.append(text)
        self._event_level.append(level)

    def _mark_assigned(self, ev: Event) -> None:
        m = _SPOT_IN_DETAIL.search(ev.detail)
        spot = int(m.group(1)) if m else self._spot_of_vehicle.get(ev.vehicle_id)
        row = self._spot_row.get(spot) if spot is not None else None
        if row is None:
            return
        self._spot_states[row] = style.SpotState.ASSIGNED
        self._spot_t.append(ev.t_s)
        self._spot_colors.append(np.asarray(scene.spot_colors(self._spot_states), dtype=np.uint8))

    # ------------------------------------------------------------------ sending

    def _flush_vehicles(self) -> None:
        for vid, buf in self._vehicles.items():
            if buf.pose_t:
                self._send_vehicle(vid, buf)
            if buf.plan_t:
                self._send_plan(vid, buf)
            buf.pose_t, buf.pose, buf.rgb, buf.plan_t, buf.plan = [], [], [], [], []

    def _send_vehicle(self, vid: str, buf: _VehicleBuffer) -> None:
        """Body outlines, heading arrows and their colours of the buffered rows."""
        path = style.vehicle_path(vid)
        pose = np.concatenate(buf.pose)
        times = [rr.TimeColumn(style.TIMELINE, duration=np.concatenate(buf.pose_t))]
        # One closed strip of 5 points per row.
        corners = scene.closed(body_corners(pose[:, 0], pose[:, 1], pose[:, 2], self._shape))  # (n, 5, 2)
        vectors = style.HEADING_ARROW_M * np.stack([np.cos(pose[:, 2]), np.sin(pose[:, 2])], axis=1)
        rgb = arrow.colors(np.concatenate(buf.rgb))
        self._rec.send_columns(path, indexes=times, columns=[
            arrow.column(_STRIPS, arrow.strips2d(corners)), arrow.column(_ORIGINS, arrow.points2d(pose[:, :2])),
            arrow.column(_VECTORS, arrow.points2d(vectors)), arrow.column(_STRIP_COLORS, rgb),
            arrow.column(_ARROW_COLORS, rgb)])
        if vid not in self._styled:  # what never changes: once, static
            self._styled.add(vid)
            label = arrow.batch(_LABELS, pa.array([vid], type=pa.utf8()))
            self._rec.log(path, [*_VEHICLE_STRIP_STYLE, label, *_VEHICLE_ARROW_STYLE], static=True)

    def _send_plan(self, vid: str, buf: _VehicleBuffer) -> None:
        """A vehicle's plans from the times they were made; no strip from the time it parked."""
        path = style.plan_path(vid)
        if vid not in self._plan_styled:
            self._plan_styled.add(vid)
            self._rec.log(path, _PLAN_STYLE, static=True)
        lengths = np.array([len(xy) for xy in buf.plan])
        points = np.concatenate(buf.plan)
        strips = arrow.strips2d(points, lengths[lengths > 0])
        self._rec.send_columns(path, indexes=[rr.TimeColumn(style.TIMELINE, duration=np.asarray(buf.plan_t))],
                               columns=[arrow.column(_STRIPS, strips, lengths=(lengths > 0).astype(np.int32))])

    def _flush_spots(self) -> None:
        if not self._spot_t:
            return
        rgb = arrow.colors(np.concatenate(self._spot_colors))
        self._rec.send_columns(style.SPOTS, indexes=[rr.TimeColumn(style.TIMELINE, duration=np.asarray(self._spot_t))],
                               columns=[arrow.column(_STRIP_COLORS, rgb, lengths=[len(c) for c in self._spot_colors])])
        self._spot_t, self._spot_colors = [], []

    def _flush_grid(self) -> None:
        if not self._grid_t:
            return
        nx, ny = self._grid[3], self._grid[4]
        if not self._grid_format_sent:
            self._rec.log(style.GRID, rr.SegmentationImage.from_fields(
                format=rr.components.ImageFormat(width=nx, height=ny, channel_datatype="U8"),
                opacity=style.GRID_OPACITY, draw_order=style.ORDER_GRID), static=True)
            self._grid_format_sent = True
        buffer = np.concatenate(self._grid_img)
        times = np.concatenate(self._grid_t)
        self._rec.send_columns(style.GRID, indexes=[rr.TimeColumn(style.TIMELINE, duration=times)],
                               columns=rr.SegmentationImage.columns(buffer=buffer))
        self._grid_t, self._grid_img = [], []

    def _flush_stats(self) -> None:
        if not self._stats_t:
            return
        t = np.concatenate(self._stats_t)
        values = np.concatenate(self._stats).astype(float)
        for i, path in enumerate(_STAT_PATHS):
            col = values[:, i]
            keep = ~np.isnan(col)  # no running MTT before the first vehicle parks
            if keep.any():
                self._rec.send_columns(path, indexes=[rr.TimeColumn(style.TIMELINE, duration=t[keep])],
                                       columns=rr.Scalars.columns(scalars=col[keep]))
        self._stats_t, self._stats = [], []

    def _flush_events(self) -> None:
        if not self._event_t:
            return
        self._rec.send_columns(style.EVENTS, indexes=[rr.TimeColumn(style.TIMELINE, duration=self._event_t)],
                               columns=[arrow.column(_TEXT, pa.array(self._event_text, type=pa.utf8())),
                                        arrow.column(_LEVEL, pa.array(self._event_level, type=pa.utf8()))])
        self._event_t, self._event_text, self._event_level = [], [], []
