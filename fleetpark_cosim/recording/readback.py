"""Read a recording back with Rerun's own reader: vehicle poses, entities, blueprint presence."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
from rerun.chunk import RrdReader

from . import style
from .target import RecordingError

_VEHICLE_PREFIX = f"/{style.VEHICLES}/"


def _reader(path: Path) -> RrdReader:
    if not Path(path).is_file():
        raise RecordingError(f"recording not found: {path}")
    try:
        return RrdReader(Path(path))
    except Exception as exc:  # the reader raises its own error types for a damaged file
        raise RecordingError(f"{path}: not a readable .rrd file ({exc})") from None


def _vehicle_batches(path: Path, column: str) -> Iterator[tuple[str, pa.RecordBatch]]:
    """(vehicle id, record batch) of every temporal vehicle chunk that holds `column`."""
    for chunk in _reader(path).stream():
        if not chunk.entity_path.startswith(_VEHICLE_PREFIX) or chunk.is_static:
            continue
        batch = chunk.to_record_batch()
        if column in batch.schema.names:
            yield chunk.entity_path[len(_VEHICLE_PREFIX):], batch


def vehicle_poses(path: Path) -> pd.DataFrame:
    """Every logged vehicle pose: t_s, vehicle_id, x, y, heading (body centre, world frame, radians)."""
    parts = []
    for vid, batch in _vehicle_batches(path, "Arrows2D:origins"):
        t = batch.column(style.TIMELINE).to_numpy().astype("timedelta64[ns]").astype(np.int64) / 1e9
        origins = np.array([row[0] for row in batch.column("Arrows2D:origins").to_pylist()], dtype=float)
        vectors = np.array([row[0] for row in batch.column("Arrows2D:vectors").to_pylist()], dtype=float)
        parts.append(pd.DataFrame({"t_s": t, "vehicle_id": vid, "x": origins[:, 0], "y": origins[:, 1],
                                   "heading": np.arctan2(vectors[:, 1], vectors[:, 0])}))
    if not parts:
        return pd.DataFrame(columns=["t_s", "vehicle_id", "x", "y", "heading"])
    return pd.concat(parts, ignore_index=True).sort_values(["vehicle_id", "t_s"], ignore_index=True)


def vehicle_outlines(path: Path) -> dict[str, list[np.ndarray]]:
    """Every logged vehicle body outline per vehicle id: the points (k, 2) of each strip, in log order."""
    out: dict[str, list[np.ndarray]] = {}
    for vid, batch in _vehicle_batches(path, "LineStrips2D:strips"):
        for row in batch.column("LineStrips2D:strips").to_pylist():
            if row:
                out.setdefault(vid, []).extend(np.asarray(strip, dtype=float) for strip in row)
    return out


def vehicle_colors(path: Path) -> pd.DataFrame:
    """Every logged body colour: t_s, vehicle_id, r, g, b (0-255)."""
    parts = []
    for vid, batch in _vehicle_batches(path, "LineStrips2D:colors"):
        t = batch.column(style.TIMELINE).to_numpy().astype("timedelta64[ns]").astype(np.int64) / 1e9
        rgba = np.array([row[0] for row in batch.column("LineStrips2D:colors").to_pylist()], dtype=np.uint32)
        parts.append(pd.DataFrame({"t_s": t, "vehicle_id": vid, "r": rgba >> 24, "g": (rgba >> 16) & 255,
                                   "b": (rgba >> 8) & 255}))
    if not parts:
        return pd.DataFrame(columns=["t_s", "vehicle_id", "r", "g", "b"])
    return pd.concat(parts, ignore_index=True).sort_values(["vehicle_id", "t_s"], ignore_index=True)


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
