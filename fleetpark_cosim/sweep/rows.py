"""One results-table row per run: the schema, and rows from a summary or from a failure.

The schema is fixed so that every Parquet file of the dataset has the same column types
(a failed run has nulls where a finished run has numbers).
"""

from __future__ import annotations

import json
import math
from typing import Any, Mapping

import pyarrow as pa

from .spec import RunSpec, RunStatus

# summary["results"] figures copied into the row, with their Arrow types
RESULT_FIELDS: tuple[tuple[str, pa.DataType], ...] = (
    ("mtt_s", pa.float64()),
    ("mql", pa.float64()),
    ("n_vehicles", pa.int64()),
    ("n_parked", pa.int64()),
    ("deadlocks", pa.int64()),
    ("deadlocks_unresolved", pa.int64()),
    ("deadlocks_proceed", pa.int64()),      # deadlocks by the resolution that got them moving
    ("deadlocks_alternative", pa.int64()),
    ("deadlocks_replan", pa.int64()),
    ("deadlocks_central", pa.int64()),
    ("sim_time_s", pa.float64()),
    ("wall_time_s", pa.float64()),
    ("stuck_vehicles", pa.int64()),
    ("sumo_collisions", pa.int64()),   # SUMO's own safety counters: 0 in a correct run
    ("sumo_teleports", pa.int64()),
)

# the departure results of scenarios where vehicles leave (docs/model.md, "A day in the lot")
DEPARTURE_FIELDS: tuple[tuple[str, pa.DataType], ...] = (
    ("n_departure_requests", pa.int64()),
    ("n_left", pa.int64()),
    ("mean_time_to_leave_s", pa.float64()),
    ("p95_time_to_leave_s", pa.float64()),
)

SCHEMA = pa.schema(
    [
        ("run_key", pa.string()),
        ("setting_key", pa.string()),
        ("policy", pa.string()),
        ("dp", pa.int64()),                # null for RS and SUMO
        ("lanes", pa.int64()),
        ("mean_headway_s", pa.float64()),
        ("playback", pa.string()),         # null for SUMO
        ("run_index", pa.int64()),
        ("seed", pa.int64()),
        ("root_seed", pa.int64()),
        ("status", pa.string()),           # RunStatus
        ("run_status", pa.string()),       # the summary's own status word, as reported by the run
        ("error", pa.string()),
        *RESULT_FIELDS,
        ("layout_id", pa.string()),
        ("maneuver_library_id", pa.string()),
        ("worker_wall_s", pa.float64()),   # wall time of the run in its worker, setup included
        ("attempts", pa.int64()),          # tries the run took: more than 1 where a worker died under one
        ("worker", pa.string()),           # host:pid that ran it
        ("axes", pa.string()),             # the further grid axes' values (JSON), null without axes
        *DEPARTURE_FIELDS,                 # null where vehicles do not leave
    ]
)
COLUMNS: tuple[str, ...] = tuple(SCHEMA.names)

# summary status words mapped to the table's vocabulary; anything else is recorded as failed
_STATUS_WORDS = {
    "ok": RunStatus.OK,
    "completed": RunStatus.OK,
    "stalled": RunStatus.STALLED,
    "timeout": RunStatus.TIMEOUT,
}


def base_row(spec: RunSpec) -> dict[str, Any]:
    """The columns known before the run: its setting, index and seeds; everything else null."""
    s = spec.setting
    row: dict[str, Any] = {name: None for name in COLUMNS}
    row.update(
        run_key=spec.key,
        setting_key=s.key,
        policy=s.policy.value,
        dp=s.dp,
        lanes=s.lanes,
        mean_headway_s=float(s.mean_headway_s),
        playback=s.playback.value if s.playback is not None else None,
        run_index=spec.run_index,
        seed=spec.seed,
        root_seed=spec.root_seed,
        attempts=1,
        axes=json.dumps({k: list(v) if isinstance(v, tuple) else v for k, v in s.extra}) if s.extra else None,
    )
    return row


def row_from_summary(spec: RunSpec, summary: Mapping[str, Any]) -> dict[str, Any]:
    """A finished run's row from its summary.json dict."""
    row = base_row(spec)
    results = summary.get("results")
    if not isinstance(results, Mapping):
        return failed_row(spec, "summary has no 'results' table")
    for name, dtype in RESULT_FIELDS + DEPARTURE_FIELDS:
        row[name] = _as(dtype, results.get(name))
    settings = summary.get("settings", {})
    if isinstance(settings, Mapping):
        for name in ("layout_id", "maneuver_library_id"):
            value = settings.get(name)
            row[name] = None if value is None else str(value)
    word = results.get("status")
    row["run_status"] = None if word is None else str(word)
    status = _STATUS_WORDS.get(str(word).lower()) if word is not None else RunStatus.OK
    if status is None:
        row["status"] = RunStatus.FAILED.value
        row["error"] = f"run ended with status {word!r}"
    else:
        row["status"] = status.value
    return row


def failed_row(spec: RunSpec, error: str, status: RunStatus = RunStatus.FAILED) -> dict[str, Any]:
    row = base_row(spec)
    row["status"] = status.value
    row["error"] = error
    return row


def _as(dtype: pa.DataType, value: Any) -> Any:
    """Coerce a summary value to the column type; lists count their items (stuck vehicles)."""
    if value is None:
        return None
    if isinstance(value, (list, tuple, set)):
        value = len(value)
    if pa.types.is_integer(dtype):
        return int(value)
    number = float(value)
    return number if math.isfinite(number) else None
