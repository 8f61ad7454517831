"""Logging of a run to Rerun, cheap enough to run inside the co-simulation loop.

The loop hands over step batches (`capture.StepBatch`: numpy columns of many steps). The
recorder turns them with numpy alone into what the viewer shows (`vehicles.py`: all vehicles
in two entities, ACTIVE and PARKED; an unchanged grid image dropped), and every `flush_steps`
steps or FLUSH_INTERVAL_S of wall time (and at close) sends its buffers as Arrow columns built
from numpy (`arrow.py`): one `send_columns` call per entity and flush, whatever the fleet size.

Vehicles (lot/vehicles/active, lot/vehicles/parked): LineStrips2D (the rotated bodies, coloured
by look, labelled with the ids) and Arrows2D (origin = body centre, vector along the heading),
one instance per vehicle. Plans (lot/plans): the current plan of every vehicle, one strip each.
"""

from __future__ import annotations

import math
import re
import time
from dataclasses import dataclass

import numpy as np
import pandas as pd
import pyarrow as pa
import rerun as rr

from ..capture import StepBatch
from ..config import ScenarioConfig
from ..frames import Event, EventKind, StepFrame
from ..geometry import VehicleShape, body_corners
from ..layout import Lot
from . import arrow, scene, style
from .blueprint import build_blueprint
from .events import event_text
from .target import RecordingError, RecordingTarget, open_stream
from .vehicles import LOOK, LOOKS, ShownRows, VehicleTable

# Steps buffered at most between sends: the co-simulation's capture batch, so Rerun encodes and
# writes one batch on its own threads while the loop computes the next
DEFAULT_FLUSH_STEPS = 1000
FLUSH_INTERVAL_S = 1.0      # ... and wall time at most, so a live viewer follows a slow run
_SPOT_IN_DETAIL = re.compile(r"\bspot=(\d+)\b")
_STAT_NAMES = ("outside queue", "in the lot", "parked", "running MTT [s]")
# What never changes on the vehicle and plan entities, sent once (static) with prebuilt batches;
# the ids' labels shown whatever the number of vehicles in the entity
_VEHICLE_STRIP_STYLE = rr.LineStrips2D.from_fields(radii=0.1, draw_order=style.ORDER_VEHICLE,
                                                   show_labels=True).as_component_batches()
_VEHICLE_ARROW_STYLE = rr.Arrows2D.from_fields(draw_order=style.ORDER_VEHICLE).as_component_batches()
_PLAN_STYLE = rr.LineStrips2D.from_fields(radii=0.07, colors=[style.VEHICLE_RGB[style.VehicleLook.QUEUING]],
                                          draw_order=style.ORDER_PLAN).as_component_batches()
_STRIPS, _STRIP_COLORS = rr.LineStrips2D.descriptor_strips(), rr.LineStrips2D.descriptor_colors()
_LABELS = rr.LineStrips2D.descriptor_labels()
_ORIGINS, _VECTORS, _ARROW_COLORS = (rr.Arrows2D.descriptor_origins(), rr.Arrows2D.descriptor_vectors(),
                                     rr.Arrows2D.descriptor_colors())
_GRID_BUFFER = rr.SegmentationImage.descriptor_buffer()
_SCALARS = rr.Scalars.descriptor_scalars()
_TEXT, _LEVEL = rr.TextLog.descriptor_text(), rr.TextLog.descriptor_level()
_LOOK_RGBA = arrow.colors(np.array([style.VEHICLE_RGB[look] for look in LOOKS])).to_numpy()  # by look code
_TIME_TOL_S = 1e-9


@dataclass
class _PlanEvent:
    """A plan made (points (M, 2)) or ended (None: the vehicle parked) at t_s."""

    t_s: float
    vehicle_id: str
    points: np.ndarray | None


def _sim_time(t_s: "np.ndarray | list[float]") -> rr.TimeColumn:
    """The sim_time column of `t_s` seconds, rounded to the nanosecond (TimeColumn truncates a numpy
    array: 32.3 s would become 32.299999999 s, and a list of floats is converted row by row)."""
    ns = np.round(np.asarray(t_s, dtype=float) * 1e9).astype("timedelta64[ns]")
    return rr.TimeColumn(style.TIMELINE, duration=ns)


def _line_points(v: np.ndarray) -> np.ndarray:
    """Which points of a series the plotted line needs: the first and last, and each end of a run of
    equal values (the points inside a run lie on the line between its ends, so the line is the same)."""
    need = np.ones(len(v), dtype=bool)
    if len(v) > 2:
        step = v[1:] != v[:-1]
        need[1:-1] = step[:-1] | step[1:]
    return need


def _layer_codes(layers: np.ndarray) -> np.ndarray:
    """(K, 3, ny, nx) bool -> (K, w) codes B | D << 1 | B_M << 2, one byte per cell; w words of
    eight cells (uint64: each byte is 0 or 1, so the shifts stay in their byte) where the cells
    fill whole words, else w = ny * nx bytes (uint8)."""
    k = len(layers)
    u = np.ascontiguousarray(layers).view(np.uint8).reshape(k, 3, -1)
    if u.shape[2] % 8 == 0:
        u = u.view(np.uint64)
    code = np.left_shift(u[:, 1], 1)
    code |= u[:, 0]
    code |= np.left_shift(u[:, 2], 2)
    return code


def _closed_bodies(xy: np.ndarray, cos_sin: np.ndarray, shape: VehicleShape) -> np.ndarray:
    """(M, 5, 2) float32 closed body outlines (geometry.body_corners' corners, the first again)."""
    local = body_corners(0.0, 0.0, 0.0, shape)  # (4, 2) about the pose
    local = np.concatenate([local, local[:1]])
    # corner = xy + cos * local + sin * (local turned by 90 degrees): one (M, 2) x (2, 10) product
    turned = np.stack([-local[:, 1], local[:, 0]], axis=1)
    out = (cos_sin @ np.stack([local.reshape(-1), turned.reshape(-1)])).reshape(-1, 5, 2)
    out += xy[:, None, :]
    return out.astype(np.float32)


class RunRecorder:
    """Streams one run to Rerun: static lot, vehicles, plans, occupancy grid, events, time series.

    Call `log_static` once before the first step, `log_plan` whenever a vehicle's plan is made or
    changes, `log_batch` with the steps in order (or `log_step` per step), and `close` at the end
    (also after an error).

    Several lots in one network: the main lot's recorder opens the stream (`extent`: the part of
    its frame the lot view frames, every lot's bounds); each further lot's recorder (`for_lot`)
    writes into the same stream under its own paths, placed in the main lot's frame.
    """

    def __init__(self, cfg: ScenarioConfig, lot: Lot, grid_origin_x: float, grid_origin_y: float,
                 cell_m: float, nx: int, ny: int, target: RecordingTarget, run_name: str,
                 *, flush_steps: int = DEFAULT_FLUSH_STEPS, extent: tuple[float, float, float, float] | None = None,
                 paths: style.EntityPaths = style.MAIN_LOT, placement: tuple[float, float, float] = (0.0, 0.0, 0.0),
                 stream: rr.RecordingStream | None = None) -> None:
        if nx < 1 or ny < 1 or not cell_m > 0:
            raise RecordingError(f"grid: nx={nx}, ny={ny}, cell_m={cell_m} do not describe a grid")
        if flush_steps < 1:
            raise RecordingError(f"flush_steps: must be at least 1, got {flush_steps}")
        self._cfg = cfg
        self._lot = lot
        self._shape = scene.center_shape(cfg.vehicle)
        self._grid = (float(grid_origin_x), float(grid_origin_y), float(cell_m), int(nx), int(ny))
        self._flush_steps = flush_steps
        self._target, self._run_name = target, run_name
        self._paths, self._placement = paths, placement
        self._owns_stream = stream is None
        if stream is None:
            self._rec = open_stream(target, run_name, build_blueprint(lot, extent))
            self._rec.send_recording_name(run_name)
        else:
            self._rec = stream
        suffix = f" ({paths.name})" if paths.name else ""
        for path, name in zip(paths.stats, _STAT_NAMES):
            self._rec.log(path, rr.SeriesLines(names=name + suffix), static=True)
        self._closed = False
        self._steps_buffered = 0
        self._last_flush = time.monotonic()
        self._table = VehicleTable()
        self._active: list[ShownRows] = []          # rows of VEHICLES_ACTIVE / VEHICLES_PARKED not sent yet
        self._parked: list[ShownRows] = []
        self._vehicles_styled = False
        self._plan_events: list[_PlanEvent] = []    # in the order logged; sent once their time is covered
        self._plans: dict[str, np.ndarray] = {}     # each vehicle's current plan, as of _plans_sent_t
        self._plans_sent_t = -math.inf
        self._steps_t = -math.inf                   # the latest step time logged
        self._plans_styled = False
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
        self._spot_rgb = np.zeros((0, 3), dtype=np.uint8)  # each spot's colour now
        self._spot_of_vehicle: dict[str, int] = {}
        self._spot_t: list[float] = []               # times of assignments, and all spot colours after each
        self._spot_colors: list[np.ndarray] = []
        self._background_styled = False

    # ------------------------------------------------------------------ public API

    def for_lot(self, cfg: ScenarioConfig, lot: Lot, grid_origin_x: float, grid_origin_y: float, cell_m: float,
                nx: int, ny: int, name: str, placement: tuple[float, float, float]) -> "RunRecorder":
        """A further lot's recorder on this recorder's stream: its entities under LOTS/<name>, its
        frame at `placement` (x, y, rotation in degrees) in this lot's. Close it before this one."""
        return RunRecorder(cfg, lot, grid_origin_x, grid_origin_y, cell_m, nx, ny, self._target, self._run_name,
                           flush_steps=self._flush_steps, paths=style.EntityPaths.of_lot(name), placement=placement,
                           stream=self._rec)

    def log_static(self, spots: pd.DataFrame) -> None:
        """The lot and the spots table (spots.csv columns); spots turn 'assigned' with ASSIGNED events.

        The spot of an assignment is read from the event's `spot=<id>` detail, or else from the
        table's assigned_to column.
        """
        missing = {"spot_id", "x_center", "y_center", "width", "depth", "initially_occupied"} - set(spots.columns)
        if missing:
            raise RecordingError(f"spots table: missing columns {', '.join(sorted(missing))}")
        scene.log_scene(self._rec, self._lot, self._cfg.vehicle, spots, self._grid[:3], self._paths, self._placement)
        self._spot_row = {int(s): i for i, s in enumerate(spots["spot_id"])}
        self._spot_rgb = scene.spot_colors(scene.spot_states(spots))
        if "assigned_to" in spots.columns:
            for sid, vid in zip(spots["spot_id"], spots["assigned_to"]):
                if isinstance(vid, str) and vid:
                    self._spot_of_vehicle[vid] = int(sid)
        # Spot colours are temporal: they change as vehicles are assigned.
        self._rec.set_time(style.TIMELINE, duration=0.0)
        self._rec.log(self._paths.spots, rr.LineStrips2D.from_fields(colors=self._spot_rgb))

    def log_streets(self, lanes: list[np.ndarray]) -> None:
        """The streets of a wider network around the lot: lane centre lines, (M, 2) each, lot frame."""
        self._rec.log(style.STREETS, rr.LineStrips2D(lanes, radii=1.4, colors=style.STREET_RGB,
                                                     draw_order=style.ORDER_GRID - 1.0), static=True)

    def log_background(self, t_s: np.ndarray, xy: list[np.ndarray]) -> None:
        """The other traffic's vehicles over steps `t_s`: per step an (n, 2) array of front-bumper
        positions, lot frame; drawn dim. One send_columns call per batch of steps."""
        if not len(t_s):
            return
        if not self._background_styled:
            self._rec.log(style.BACKGROUND, rr.Points2D.from_fields(radii=1.0, colors=style.BACKGROUND_RGBA,
                                                                    draw_order=style.ORDER_PLAN - 1.0), static=True)
            self._background_styled = True
        lengths = np.array([len(p) for p in xy], dtype=np.int64)
        flat = np.concatenate([np.asarray(p, dtype=float).reshape(-1, 2) for p in xy])
        self._rec.send_columns(style.BACKGROUND, indexes=[_sim_time(t_s)],
                               columns=rr.Points2D.columns(positions=flat).partition(lengths))

    def log_plan(self, t_s: float, vehicle_id: str, path_xy: np.ndarray) -> None:
        """A vehicle's remaining plan: (M, 2) body-centre points, metres; drawn until it parks."""
        xy = np.asarray(path_xy, dtype=float)
        if xy.ndim != 2 or xy.shape[1] != 2:
            raise RecordingError(f"plan of {vehicle_id}: expected an (M, 2) array, got shape {xy.shape}")
        if t_s < self._plans_sent_t - _TIME_TOL_S:  # its row would carry later plans of the others
            raise RecordingError(f"plan of {vehicle_id} at t={t_s}: plans up to t={self._plans_sent_t} "
                                 f"were sent already; log plans in time order")
        self._plan_events.append(_PlanEvent(float(t_s), vehicle_id, xy))

    def log_step(self, frame: StepFrame) -> None:
        """One simulation step (a run folder read back, synthetic runs): see `log_batch`."""
        self.log_batch(StepBatch.from_frames([frame]))

    def log_batch(self, batch: StepBatch) -> None:
        """Consecutive steps, after those of the previous call; only what changed is buffered."""
        ny, nx = self._grid[4], self._grid[3]
        if len(batch) and batch.layers.shape[1:] != (3, ny, nx):
            raise RecordingError(f"grid layers at t={batch.t_s[0]}: shape {batch.layers.shape[2:]}, "
                                 f"expected {(ny, nx)}")
        self._buffer_vehicles(batch)
        self._buffer_grid(batch)
        for ev in batch.events:
            self._buffer_event(ev)
        self._buffer_stats(batch)
        self._steps_buffered += len(batch)
        if self._steps_buffered >= self._flush_steps or time.monotonic() - self._last_flush >= FLUSH_INTERVAL_S:
            self.flush()

    def flush(self, *, final: bool = False) -> None:
        """Send everything buffered (plans up to the latest step logged, or all if final)."""
        self._flush_vehicles()
        self._flush_plans(final)
        self._flush_spots()
        self._flush_grid()
        self._flush_stats()
        self._flush_events()
        self._steps_buffered = 0
        self._last_flush = time.monotonic()

    def close(self) -> None:
        """Send what is left and close every sink (the .rrd file is complete afterwards); a further
        lot's recorder sends what is left, and the main lot's closes the stream."""
        if self._closed:
            return
        self._closed = True
        self.flush(final=True)
        if self._owns_stream:
            self._rec.flush()
            self._rec.disconnect()

    def __enter__(self) -> "RunRecorder":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ------------------------------------------------------------------ buffering

    def _buffer_vehicles(self, batch: StepBatch) -> None:
        """The rows of both vehicle entities, and the ends of plans where vehicles park."""
        if len(batch):
            self._steps_t = max(self._steps_t, float(batch.t_s.max()))
        if not len(batch.vehicles):
            return
        out = self._table.add(batch.vehicles)
        self._active.append(out.active)
        self._parked.append(out.parked)
        ids = self._table.ids
        self._plan_events.extend(_PlanEvent(float(t), ids[v], None)  # per vehicle that parks, not per step
                                 for t, v in zip(out.parked_t, out.parked_vehicle))

    def _buffer_grid(self, batch: StepBatch) -> None:
        """The steps whose layers differ from the step before, as one code per cell (bit per layer)."""
        if not len(batch):
            return
        code = _layer_codes(batch.layers)
        changed = np.empty(len(code), dtype=bool)
        changed[1:] = (code[1:] != code[:-1]).any(axis=1)
        changed[0] = self._last_grid is None or not np.array_equal(code[0], self._last_grid)
        self._last_grid = code[-1].copy()
        if changed.any():
            self._grid_t.append(batch.t_s[changed])
            self._grid_img.append(code[changed].view(np.uint8))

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
        self._spot_rgb[row] = style.SPOT_RGB[style.SpotState.ASSIGNED]
        self._spot_t.append(ev.t_s)
        self._spot_colors.append(self._spot_rgb.copy())

    # ------------------------------------------------------------------ sending

    def _flush_vehicles(self) -> None:
        if not self._active:
            return
        if not self._vehicles_styled:  # what never changes: once, static
            self._vehicles_styled = True
            for path in (self._paths.vehicles_active, self._paths.vehicles_parked):
                self._rec.log(path, [*_VEHICLE_STRIP_STYLE, *_VEHICLE_ARROW_STYLE], static=True)
        labels = pa.array(self._table.ids, type=pa.utf8())
        for path, parts in ((self._paths.vehicles_active, self._active), (self._paths.vehicles_parked, self._parked)):
            rows = ShownRows.concat(parts)
            if len(rows.t_s):
                self._send_vehicles(path, rows, labels)
        self._active, self._parked = [], []

    def _send_vehicles(self, path: str, rows: ShownRows, labels: pa.Array) -> None:
        """Body outlines, heading arrows, colours and labels: all rows of one entity in one call."""
        h = rows.state[:, 2]
        cos_sin = np.stack([np.cos(h), np.sin(h)], axis=1)
        corners = _closed_bodies(rows.state[:, :2], cos_sin, self._shape)
        vectors = style.HEADING_ARROW_M * cos_sin
        rgba = pa.array(_LOOK_RGBA[rows.state[:, LOOK].astype(np.int64)], type=pa.uint32())
        n = rows.counts
        self._rec.send_columns(path, indexes=[_sim_time(rows.t_s)], columns=[
            arrow.column(_STRIPS, arrow.strips2d(corners), lengths=n),
            arrow.column(_ORIGINS, arrow.points2d(rows.state[:, :2]), lengths=n),
            arrow.column(_VECTORS, arrow.points2d(vectors), lengths=n),
            arrow.column(_STRIP_COLORS, rgba, lengths=n), arrow.column(_ARROW_COLORS, rgba, lengths=n),
            arrow.column(_LABELS, labels.take(pa.array(rows.vehicle)), lengths=n)])

    def _flush_plans(self, final: bool) -> None:
        """One row per time a plan was made or ended, with every vehicle's current plan."""
        due = [e for e in self._plan_events if final or e.t_s <= self._steps_t + _TIME_TOL_S]
        if not due:
            return
        self._plan_events = [e for e in self._plan_events if not (final or e.t_s <= self._steps_t + _TIME_TOL_S)]
        due.sort(key=lambda e: e.t_s)  # stable: at equal times, in the order logged
        times: list[float] = []
        strips: list[np.ndarray] = []
        counts: list[int] = []
        for i, ev in enumerate(due):  # per plan made or ended: a handful per vehicle and run
            if ev.points is None or not len(ev.points):
                self._plans.pop(ev.vehicle_id, None)
            else:
                self._plans[ev.vehicle_id] = ev.points
            if i + 1 < len(due) and due[i + 1].t_s == ev.t_s:
                continue  # the row shows the state after all changes at this time
            times.append(ev.t_s)
            strips.extend(self._plans.values())
            counts.append(len(self._plans))
        self._plans_sent_t = times[-1]
        if not self._plans_styled:
            self._plans_styled = True
            self._rec.log(self._paths.plans, _PLAN_STYLE, static=True)
        lengths = np.array([len(xy) for xy in strips], dtype=np.int64)
        points = np.concatenate(strips) if strips else np.zeros((0, 2))
        self._rec.send_columns(self._paths.plans, indexes=[_sim_time(times)],
                               columns=[arrow.column(_STRIPS, arrow.strips2d(points, lengths),
                                                     lengths=np.asarray(counts, dtype=np.int64))])

    def _flush_spots(self) -> None:
        if not self._spot_t:
            return
        rgb = arrow.colors(np.concatenate(self._spot_colors))
        self._rec.send_columns(self._paths.spots, indexes=[_sim_time(self._spot_t)],
                               columns=[arrow.column(_STRIP_COLORS, rgb, lengths=[len(c) for c in self._spot_colors])])
        self._spot_t, self._spot_colors = [], []

    def _flush_grid(self) -> None:
        if not self._grid_t:
            return
        nx, ny = self._grid[3], self._grid[4]
        if not self._grid_format_sent:
            self._rec.log(self._paths.grid, rr.SegmentationImage.from_fields(
                format=rr.components.ImageFormat(width=nx, height=ny, channel_datatype="U8"),
                opacity=style.GRID_OPACITY, draw_order=style.ORDER_GRID), static=True)
            self._grid_format_sent = True
        buffer = np.concatenate(self._grid_img)
        times = np.concatenate(self._grid_t)
        self._rec.send_columns(self._paths.grid, indexes=[_sim_time(times)],
                               columns=[arrow.column(_GRID_BUFFER, arrow.blobs(buffer))])
        self._grid_t, self._grid_img = [], []

    def _flush_stats(self) -> None:
        if not self._stats_t:
            return
        t = np.concatenate(self._stats_t)
        values = np.concatenate(self._stats).astype(float)
        for i, path in enumerate(self._paths.stats):
            col = values[:, i]
            keep = ~np.isnan(col)  # no running MTT before the first vehicle parks
            keep[keep] = _line_points(col[keep])
            if keep.any():
                self._rec.send_columns(path, indexes=[_sim_time(t[keep])],
                                       columns=[arrow.column(_SCALARS, pa.array(col[keep], type=pa.float64()))])
        self._stats_t, self._stats = [], []

    def _flush_events(self) -> None:
        if not self._event_t:
            return
        self._rec.send_columns(self._paths.events, indexes=[_sim_time(self._event_t)],
                               columns=[arrow.column(_TEXT, pa.array(self._event_text, type=pa.utf8())),
                                        arrow.column(_LEVEL, pa.array(self._event_level, type=pa.utf8()))])
        self._event_t, self._event_text, self._event_level = [], [], []
