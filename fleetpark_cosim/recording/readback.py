"""Read a recording back with Rerun's own reader: what the viewer shows of the vehicles and plans
at a time, entities, blueprint presence."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
from rerun.chunk import RrdReader

from . import style
from .target import RecordingError

_TIME_TOL_S = 1e-6
_SHOWN_COLUMNS = ["t_s", "vehicle_id", "x", "y", "heading", "r", "g", "b"]


def _vehicle_entities(paths: style.EntityPaths) -> tuple[str, str]:
    return f"/{paths.vehicles_active}", f"/{paths.vehicles_parked}"


def _reader(path: Path) -> RrdReader:
    if not Path(path).is_file():
        raise RecordingError(f"recording not found: {path}")
    try:
        return RrdReader(Path(path))
    except Exception as exc:  # the reader raises its own error types for a damaged file
        raise RecordingError(f"{path}: not a readable .rrd file ({exc})") from None


def _seconds(batch: pa.RecordBatch) -> np.ndarray:
    return batch.column(style.TIMELINE).to_numpy().astype("timedelta64[ns]").astype(np.int64) / 1e9


def _entity_rows(path: Path, entity: str, columns: tuple[str, ...]) -> tuple[np.ndarray, list[tuple]]:
    """Times and values (one list per column) of every temporal row of `entity` that holds `columns`,
    ordered as the viewer resolves them: by time, and at equal times the row sent later last."""
    times, rows = [], []
    for chunk in _reader(path).stream():
        if chunk.entity_path != entity or chunk.is_static:
            continue
        batch = chunk.to_record_batch()
        if not set(columns) <= set(batch.schema.names):
            continue
        times.append(_seconds(batch))
        rows.extend(zip(*(batch.column(c).to_pylist() for c in columns)))
    t = np.concatenate(times) if times else np.zeros(0)
    order = np.argsort(t, kind="stable")
    return t[order], [rows[i] for i in order]


def vehicles_at(path: Path, times: np.ndarray, paths: style.EntityPaths = style.MAIN_LOT) -> pd.DataFrame:
    """The vehicles the viewer shows at each time (the latest row at or before it of each vehicle
    entity of the lot `paths`): t_s, vehicle_id, x, y, heading (body centre, that lot's frame,
    radians), r, g, b (0-255)."""
    records = []
    columns = ("LineStrips2D:labels", "Arrows2D:origins", "Arrows2D:vectors", "LineStrips2D:colors")
    for entity in _vehicle_entities(paths):
        row_t, rows = _entity_rows(path, entity, columns)
        idx = np.searchsorted(row_t, np.asarray(times, dtype=float) + _TIME_TOL_S, side="right") - 1
        for t, i in zip(times, idx):
            if i < 0:
                continue
            labels, origins, vectors, colors = rows[i]
            for vid, o, v, c in zip(labels, origins, vectors, colors):
                records.append((float(t), vid, o[0], o[1], float(np.arctan2(v[1], v[0])),
                                c >> 24, (c >> 16) & 255, (c >> 8) & 255))
    return pd.DataFrame(records, columns=_SHOWN_COLUMNS).sort_values(["vehicle_id", "t_s"], ignore_index=True)


def _vehicle_row_times(path: Path, paths: style.EntityPaths = style.MAIN_LOT) -> np.ndarray:
    times = [_entity_rows(path, e, ("Arrows2D:origins",))[0] for e in _vehicle_entities(paths)]
    return np.unique(np.concatenate(times))


def vehicle_poses(path: Path, paths: style.EntityPaths = style.MAIN_LOT) -> pd.DataFrame:
    """The vehicle poses shown at every time a vehicle row was logged (of the lot `paths`): t_s,
    vehicle_id, x, y, heading."""
    return vehicles_at(path, _vehicle_row_times(path, paths), paths)[["t_s", "vehicle_id", "x", "y", "heading"]]


def vehicle_colors(path: Path) -> pd.DataFrame:
    """The body colours shown at every time a vehicle row was logged: t_s, vehicle_id, r, g, b."""
    return vehicles_at(path, _vehicle_row_times(path))[["t_s", "vehicle_id", "r", "g", "b"]]


def vehicle_outlines(path: Path) -> dict[str, list[np.ndarray]]:
    """Every logged vehicle body outline per vehicle id: the points (k, 2) of each strip, in log order."""
    out: dict[str, list[np.ndarray]] = {}
    for entity in _vehicle_entities(style.MAIN_LOT):
        for labels, strips in _entity_rows(path, entity, ("LineStrips2D:labels", "LineStrips2D:strips"))[1]:
            for vid, strip in zip(labels, strips):
                out.setdefault(vid, []).append(np.asarray(strip, dtype=float))
    return out


def vehicle_row_counts(path: Path) -> dict[str, int]:
    """Rows logged per vehicle entity path."""
    return {e: len(_entity_rows(path, e, ("Arrows2D:origins",))[0]) for e in _vehicle_entities(style.MAIN_LOT)}


def plans_at(path: Path, t_s: float) -> list[np.ndarray]:
    """The plans the viewer shows at t_s: the points (M, 2) of each strip of the latest plans row."""
    row_t, rows = _entity_rows(path, f"/{style.PLANS}", ("LineStrips2D:strips",))
    i = np.searchsorted(row_t, t_s + _TIME_TOL_S, side="right") - 1
    return [] if i < 0 else [np.asarray(strip, dtype=float) for strip in rows[i][0]]


def grid_images(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """Times and images (k, ny * nx) of the grid's temporal rows, in the order the viewer resolves them."""
    t, rows = _entity_rows(path, f"/{style.GRID}", ("SegmentationImage:buffer",))
    return t, np.array([row[0][0] for row in rows], dtype=np.uint8).reshape(len(t), -1)


def series(path: Path, entity: str) -> tuple[np.ndarray, np.ndarray]:
    """Times and values of a time series entity (e.g. style.STAT_PARKED), in time order."""
    t, rows = _entity_rows(path, f"/{entity}", ("Scalars:scalars",))
    return t, np.array([row[0][0] for row in rows], dtype=float)


def entity_paths(path: Path, *, static: bool) -> set[str]:
    """Entity paths holding static (or temporal) data in the recording."""
    return {c.entity_path for c in _reader(path).stream() if c.is_static == static}


def blueprint_entities(path: Path) -> set[str]:
    """Entity paths of the blueprint stored with the recording (empty if there is none)."""
    reader = _reader(path)
    out: set[str] = set()
    for store in reader.blueprints():
        out |= {c.entity_path for c in reader.stream(store=store)}
    return out


def latest_at(poses: pd.DataFrame, vehicle_id: str, times: np.ndarray) -> np.ndarray:
    """The pose (x, y, heading) shown at each time: the latest logged at or before it; NaN before any."""
    g = poses[poses["vehicle_id"] == vehicle_id].sort_values("t_s")
    idx = np.searchsorted(g["t_s"].to_numpy(), np.asarray(times) + 1e-6, side="right") - 1
    vals = g[["x", "y", "heading"]].to_numpy(float)
    out = np.full((len(idx), 3), np.nan)
    ok = idx >= 0
    out[ok] = vals[idx[ok]]
    return out
