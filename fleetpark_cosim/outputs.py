"""The run folder (SPEC "The data a run leaves"): what a run collects and how it is written.

Files: summary.json, vehicles.csv, spots.csv, trajectories.parquet, events.csv, occupancy.npz.
CSV floats are written with a fixed format, so one seed gives byte-identical CSVs. They are times
(steps of the time grid, drawn stays) and the lot's geometry, never a pose or an optimizer's result,
so the CSVs are the same on any machine too (docs/results.md, "Reproducibility").
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, fields
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from .capture import LAYERS, StepBatch, VehicleRows
from .frames import Event, Mode
from .layout import Lot
from .tables import Table

if TYPE_CHECKING:
    import pandas as pd

VEHICLE_COLUMNS = ["vehicle_id", "arrival_s", "enter_lot_s", "maneuver_start_s", "parked_s", "lane",
                   "section", "X", "Y", "spot_id", "pose", "wait_s"]
# vehicles.csv of a scenario where vehicles leave also has these (docs/model.md, "A day in the lot")
DEPARTURE_VEHICLE_COLUMNS = ["parked_at_start", "stay_s", "request_s", "exit_start_s", "spot_freed_s", "outlet_s",
                             "time_to_leave_s", "exit_lane"]
SPOT_COLUMNS = ["spot_id", "section", "X", "Y", "x_center", "y_center", "width", "depth",
                "initially_occupied", "assigned_to"]
EVENT_COLUMNS = ["t_s", "vehicle_id", "kind", "detail", "other_vehicle_id", "rule"]
DEPARTURE_EVENT_COLUMNS = ["leaving"]   # events.csv where vehicles leave: the event's vehicle was leaving
TRAJECTORY_COLUMNS = ["t_s", "vehicle_id", "x", "y", "heading", "mode", "yielding"]
FLOAT_FORMAT = "%.6f"


@dataclass
class VehicleRecord:
    """One row of vehicles.csv; filled in as the vehicle goes through its modes."""

    vehicle_id: str
    arrival_s: float
    lane: str
    pose: str
    enter_lot_s: float | None = None
    maneuver_start_s: float | None = None
    parked_s: float | None = None
    section: str | None = None
    X: int | None = None
    Y: int | None = None
    spot_id: int | None = None
    wait_s: float = 0.0
    parked_at_start: bool = False        # the columns of DEPARTURE_VEHICLE_COLUMNS
    stay_s: float | None = None
    request_s: float | None = None
    exit_start_s: float | None = None
    spot_freed_s: float | None = None
    outlet_s: float | None = None
    time_to_leave_s: float | None = None
    exit_lane: str | None = None


class TrajectoryBuffer:
    """Rows of trajectories.parquet, taken from the loop's step batches."""

    def __init__(self) -> None:
        self.parts: list[VehicleRows] = []

    def add(self, rows: VehicleRows) -> None:
        self.parts.append(rows)

    def to_frame(self) -> pd.DataFrame:
        return self.to_table().to_frame()

    def to_table(self) -> Table:
        rows = VehicleRows.concat(self.parts)
        return Table({"t_s": np.round(rows.t_s, 9), "vehicle_id": rows.vehicle_id.astype(str),
                      "x": rows.x, "y": rows.y, "heading": rows.heading,
                      "mode": [_VALUE_OF[m] for m in rows.mode], "yielding": rows.yielding})


_VALUE_OF = {m: m.value for m in Mode}  # a dict lookup a row: Enum.value is a property


class OccupancyBuffer:
    """Grid layers per loop step, bit-packed (occupancy.npz), taken from the loop's step batches."""

    def __init__(self, origin_x: float, origin_y: float, cell_m: float, nx: int, ny: int) -> None:
        self.meta = dict(origin_x=origin_x, origin_y=origin_y, cell_m=cell_m, nx=nx, ny=ny)
        self.t: list[np.ndarray] = []
        self.packed: list[np.ndarray] = []   # (K, 3, nbytes) per batch

    def add(self, batch: StepBatch) -> None:
        """Keep the loop steps of `batch`; a batch with none (a run that ended on a batch boundary,
        or only the extra t + dt entry of a vehicle that parked) adds nothing."""
        loop = batch.loop_step
        if not loop.any():
            return
        self.t.append(batch.t_s[loop])
        layers = batch.layers[loop]
        n_cells = self.meta["nx"] * self.meta["ny"]
        if layers.shape[1:] != (3, self.meta["ny"], self.meta["nx"]):
            raise ValueError(f"occupancy: layers of shape {layers.shape[1:]}, the grid has "
                             f"(3, {self.meta['ny']}, {self.meta['nx']})")
        self.packed.append(np.packbits(layers.reshape(len(layers), 3, n_cells), axis=-1))

    def write(self, path: Path) -> None:
        n_bytes = math.ceil(self.meta["nx"] * self.meta["ny"] / 8)
        packed = np.concatenate(self.packed) if self.packed else np.zeros((0, 3, n_bytes), np.uint8)
        t = np.concatenate(self.t) if self.t else np.zeros(0)
        np.savez_compressed(path, t_s=np.asarray(t, dtype=float),
                            **{k: np.asarray(v) for k, v in self.meta.items()},
                            **{name: packed[:, i] for i, name in enumerate(LAYERS)})


# The frames below are pandas DataFrames (the recorder and SUMO's baseline use them); a run writes
# its files from the tables (tables.py), the same bytes without pandas.

def spots_frame(lot: Lot, initially_occupied: frozenset[int], assigned_to: dict[int, str]) -> pd.DataFrame:
    return spots_table(lot, initially_occupied, assigned_to).to_frame()


def spots_table(lot: Lot, initially_occupied: frozenset[int], assigned_to: dict[int, str]) -> Table:
    rows = [{"spot_id": s.spot_id, "section": s.section, "X": s.X, "Y": s.Y, "x_center": s.x_center,
             "y_center": s.y_center, "width": s.width, "depth": s.depth,
             "initially_occupied": s.spot_id in initially_occupied, "assigned_to": assigned_to.get(s.spot_id, "")}
            for s in lot.spots]
    return Table.from_records(rows, SPOT_COLUMNS)


def vehicles_table(records: list[VehicleRecord], departures: bool = False) -> Table:
    columns = VEHICLE_COLUMNS + (DEPARTURE_VEHICLE_COLUMNS if departures else [])
    rows: list[dict[str, Any]] = [{f.name: getattr(r, f.name) for f in fields(r)} for r in records]
    return Table.from_records(rows, columns, nullable_int=("X", "Y", "spot_id"))


def events_frame(events: list[Event], leaving: list[bool] | None = None) -> pd.DataFrame:
    """events.csv; with `leaving` (one flag per event, scenarios where vehicles leave) its column too."""
    return events_table(events, leaving).to_frame()


def events_table(events: list[Event], leaving: list[bool] | None = None) -> Table:
    """events.csv's table; `leaving` as in events_frame."""
    rows = [{"t_s": e.t_s, "vehicle_id": e.vehicle_id, "kind": e.kind.value, "detail": e.detail,
             "other_vehicle_id": e.other_vehicle_id, "rule": e.rule} for e in events]
    table = Table.from_records(rows, EVENT_COLUMNS)
    if leaving is not None:
        if len(leaving) != len(events):
            raise ValueError(f"events: {len(leaving)} leaving flags for {len(events)} events")
        table.columns["leaving"] = np.asarray(leaving, dtype=bool)
    return table


def write_run_folder(out_dir: Path, summary: dict, vehicles: pd.DataFrame | Table, spots: pd.DataFrame | Table,
                     trajectories: pd.DataFrame | Table, events: pd.DataFrame | Table,
                     occupancy: OccupancyBuffer | None) -> None:
    """Write every file of a run folder (from DataFrames or Tables); each file appears complete or not at all."""
    out_dir.mkdir(parents=True, exist_ok=True)
    _atomic(out_dir / "vehicles.csv", lambda p: vehicles.to_csv(p, index=False, float_format=FLOAT_FORMAT))
    _atomic(out_dir / "spots.csv", lambda p: spots.to_csv(p, index=False, float_format=FLOAT_FORMAT))
    _atomic(out_dir / "events.csv", lambda p: events.to_csv(p, index=False, float_format=FLOAT_FORMAT))
    _atomic(out_dir / "trajectories.parquet", lambda p: trajectories.to_parquet(p, index=False))
    if occupancy is not None:
        _atomic(out_dir / "occupancy.npz", lambda p: occupancy.write(p))
    # summary.json last: its presence says the folder is complete.
    _atomic(out_dir / "summary.json", lambda p: p.write_text(json.dumps(summary, indent=2, default=_json_default)))


def _atomic(path: Path, write) -> None:
    tmp = path.with_name(path.name + ".tmp")
    if path.suffix == ".npz":
        tmp = path.with_name(path.stem + ".tmp.npz")
    write(tmp)
    os.replace(tmp, path)


def _json_default(value):
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (np.floating,)):
        return float(value)
    if isinstance(value, (set, frozenset, tuple)):
        return list(value)
    return str(value)
