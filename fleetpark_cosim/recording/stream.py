"""Per-step logging of a run to Rerun, cheap enough to run inside the co-simulation loop.

A step only appends what changed to Python lists; every `flush_steps` steps (and at close)
the buffers go out with one `send_columns` call per entity and component, which costs far
less than one `log` call per vehicle per step. A vehicle whose pose, mode and yielding flag
did not change is not logged again: the viewer shows the latest value, so the picture is the
same.

Per vehicle entity (lot/vehicles/<id>): LineStrips2D (the rotated body, coloured by mode,
labelled with the id) and Arrows2D (origin = body centre, vector along the heading).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
import rerun as rr

from ..config import ScenarioConfig
from ..frames import Event, EventKind, Mode, StepFrame, VehicleFrame
from ..geometry import body_corners
from ..layout import Lot
from . import scene, style
from .blueprint import build_blueprint
from .events import event_text
from .target import RecordingError, RecordingTarget, open_stream

DEFAULT_FLUSH_STEPS = 1000  # steps buffered between sends (100 s of simulated time at dt = 0.1 s;
                            # a fraction of a second of wall time, so a live viewer still follows)
_SPOT_IN_DETAIL = re.compile(r"\bspot=(\d+)\b")
_STAT_PATHS = (style.STAT_OUTSIDE, style.STAT_IN_LOT, style.STAT_PARKED, style.STAT_MTT)
_STAT_NAMES = ("outside queue", "in the lot", "parked", "running MTT [s]")


def _as_u8(layer: np.ndarray) -> np.ndarray:
    return layer.view(np.uint8) if layer.dtype == np.bool_ else layer.astype(np.uint8)


@dataclass
class _VehicleBuffer:
    """Changed poses and looks of one vehicle since the last flush."""

    pose_t: list[float] = field(default_factory=list)
    pose: list[tuple[float, float, float]] = field(default_factory=list)
    look_t: list[float] = field(default_factory=list)
    look: list[style.VehicleLook] = field(default_factory=list)


class RunRecorder:
    """Streams one run to Rerun: static lot, vehicles, plans, occupancy grid, events, time series.

    Call `log_static` once before the first step, `log_plan` whenever a vehicle's plan is made or
    changes, `log_step` every step, and `close` at the end (also after an error).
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
        self._last: dict[str, tuple[float, float, float, Mode, bool]] = {}
        self._last_frame: dict[str, VehicleFrame] = {}
        self._vehicles: dict[str, _VehicleBuffer] = {}
        self._grid_t: list[float] = []
        self._grid_img: list[np.ndarray] = []
        self._last_grid: np.ndarray | None = None
        self._last_layers: tuple[np.ndarray, ...] | None = None
        self._grid_format_sent = False
        self._stats_t: list[float] = []
        self._stats: list[tuple[int, int, int, float]] = []
        self._event_t: list[float] = []
        self._event_text: list[str] = []
        self._event_level: list[str] = []
        self._arrival: dict[str, float] = {}
        self._done_sum_s = 0.0
        self._done_n = 0
        self._spot_row: dict[int, int] = {}
        self._spot_states: list[style.SpotState] = []
        self._spot_of_vehicle: dict[str, int] = {}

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
        self._rec.set_time(style.TIMELINE, duration=t_s)
        color = style.VEHICLE_RGB[style.VehicleLook.QUEUING]
        self._rec.log(style.plan_path(vehicle_id),
                      rr.LineStrips2D([xy], radii=0.07, colors=[color], draw_order=style.ORDER_PLAN))

    def log_step(self, frame: StepFrame) -> None:
        """One simulation step: only what changed since the previous step is buffered."""
        t = frame.t_s
        last = self._last
        last_frame = self._last_frame
        for v in frame.vehicles:
            if last_frame.get(v.vehicle_id) is v:
                continue  # the loop passes the same frame while nothing changed
            last_frame[v.vehicle_id] = v
            state = (v.x, v.y, v.heading, v.mode, v.yielding)
            prev = last.get(v.vehicle_id)
            if prev == state:
                continue
            last[v.vehicle_id] = state
            buf = self._vehicles.get(v.vehicle_id)
            if buf is None:
                buf = self._vehicles[v.vehicle_id] = _VehicleBuffer()
            buf.pose_t.append(t)
            buf.pose.append((v.x, v.y, v.heading))
            if prev is None or prev[3] is not v.mode or prev[4] != v.yielding:
                buf.look_t.append(t)
                buf.look.append(style.VehicleLook.of(v.mode, v.yielding))
                if v.mode is Mode.PARKED:
                    self._rec.set_time(style.TIMELINE, duration=t)
                    self._rec.log(style.plan_path(v.vehicle_id), rr.Clear(recursive=False))
        self._buffer_grid(t, frame)
        for ev in frame.events:
            self._buffer_event(ev)
        mtt = self._done_sum_s / self._done_n if self._done_n else math.nan
        self._stats_t.append(t)
        self._stats.append((frame.outside_queue, frame.in_lot, frame.parked, mtt))
        self._steps_buffered += 1
        if self._steps_buffered >= self._flush_steps:
            self.flush()

    def flush(self) -> None:
        """Send everything buffered."""
        self._flush_vehicles()
        self._flush_grid()
        self._flush_stats()
        self._flush_events()
        self._steps_buffered = 0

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

    def _buffer_grid(self, t: float, frame: StepFrame) -> None:
        layers = (frame.bodies, frame.reach, frame.reserved)
        if self._last_layers is not None and all(a is b for a, b in zip(layers, self._last_layers)):
            return  # the same arrays as the last step: unchanged
        self._last_layers = layers
        ny, nx = self._grid[4], self._grid[3]
        if frame.bodies.shape != (ny, nx):
            raise RecordingError(f"grid layer at t={t}: shape {frame.bodies.shape}, expected {(ny, nx)}")
        # Bool arrays viewed as uint8 (no copy), one bit per layer.
        code = _as_u8(frame.bodies) | (_as_u8(frame.reach) << 1) | (_as_u8(frame.reserved) << 2)
        if self._last_grid is not None and np.array_equal(code, self._last_grid):
            return
        self._last_grid = code
        self._grid_t.append(t)
        self._grid_img.append(code)

    def _buffer_event(self, ev: Event) -> None:
        if ev.kind is EventKind.ARRIVED:
            self._arrival.setdefault(ev.vehicle_id, ev.t_s)
        elif ev.kind is EventKind.PARKED and ev.vehicle_id in self._arrival:
            self._done_sum_s += ev.t_s - self._arrival[ev.vehicle_id]
            self._done_n += 1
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
        self._rec.set_time(style.TIMELINE, duration=ev.t_s)
        self._rec.log(style.SPOTS, rr.LineStrips2D.from_fields(colors=scene.spot_colors(self._spot_states)))

    # ------------------------------------------------------------------ sending

    def _flush_vehicles(self) -> None:
        for vid, buf in self._vehicles.items():
            if not buf.pose_t:
                continue
            path = style.vehicle_path(vid)
            pose = np.asarray(buf.pose, dtype=float)
            n = len(pose)
            times = [rr.TimeColumn(style.TIMELINE, duration=np.asarray(buf.pose_t))]
            corners = scene.closed(body_corners(pose[:, 0], pose[:, 1], pose[:, 2], self._shape))
            self._rec.send_columns(path, indexes=times,
                                   columns=rr.LineStrips2D.columns(strips=corners.reshape(n, 1, 5, 2))
                                   .partition(np.ones(n, dtype=np.int32)))
            vectors = style.HEADING_ARROW_M * np.stack([np.cos(pose[:, 2]), np.sin(pose[:, 2])], axis=1)
            self._rec.send_columns(path, indexes=times,
                                   columns=rr.Arrows2D.columns(origins=pose[:, :2], vectors=vectors))
            if buf.look_t:
                colors = np.array([style.VEHICLE_RGB[k] for k in buf.look], dtype=np.uint8)
                look_times = [rr.TimeColumn(style.TIMELINE, duration=np.asarray(buf.look_t))]
                m = len(colors)
                self._rec.send_columns(path, indexes=look_times, columns=[
                    *rr.LineStrips2D.columns(colors=colors, labels=[vid] * m, radii=np.full(m, 0.1),
                                             draw_order=np.full(m, style.ORDER_VEHICLE)),
                    *rr.Arrows2D.columns(colors=colors, draw_order=np.full(m, style.ORDER_VEHICLE)),
                ])
            buf.pose_t, buf.pose, buf.look_t, buf.look = [], [], [], []

    def _flush_grid(self) -> None:
        if not self._grid_t:
            return
        nx, ny = self._grid[3], self._grid[4]
        if not self._grid_format_sent:
            self._rec.log(style.GRID, rr.SegmentationImage.from_fields(
                format=rr.components.ImageFormat(width=nx, height=ny, channel_datatype="U8"),
                opacity=style.GRID_OPACITY, draw_order=style.ORDER_GRID), static=True)
            self._grid_format_sent = True
        buffer = np.stack(self._grid_img).reshape(len(self._grid_img), -1)
        self._rec.send_columns(style.GRID, indexes=[rr.TimeColumn(style.TIMELINE, duration=self._grid_t)],
                               columns=rr.SegmentationImage.columns(buffer=buffer))
        self._grid_t, self._grid_img = [], []

    def _flush_stats(self) -> None:
        if not self._stats_t:
            return
        t = np.asarray(self._stats_t)
        values = np.asarray(self._stats, dtype=float)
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
                               columns=rr.TextLog.columns(text=self._event_text, level=self._event_level))
        self._event_t, self._event_text, self._event_level = [], [], []
