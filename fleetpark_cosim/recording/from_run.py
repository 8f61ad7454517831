"""Rebuild a run's step frames from its run folder, and record them like a live run.

The run folder is the one `outputs` writes (summary.json, vehicles.csv, spots.csv,
trajectories.parquet, events.csv, occupancy.npz). The frames rebuilt here are fed to the same
`RunRecorder` the co-simulation uses, so both ways give the same picture. A vehicle's plan is
its future trajectory rows, logged when it is assigned and again after a deadlock resolution
gives it a new maneuver (the moments the loop calls `log_plan`).
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from ..capture import StepBatch
from ..config import ConfigError, ScenarioConfig, from_dict
from ..frames import Event, EventKind, Mode, StepFrame, VehicleFrame
from ..layout import Lot, build_lot
from ..outdir import ensure_writable_dir
from .stream import RunRecorder
from .target import RecordingError, RecordingTarget

RECORDING_FILE = "recording.rrd"
RUN_FILES = ("summary.json", "vehicles.csv", "spots.csv", "trajectories.parquet", "events.csv", "occupancy.npz")
TIME_TOL_S = 1e-6  # times within this are the same step
BATCH_STEPS = 1000  # frames handed to the recorder at once
_PLAN_EVENTS = (EventKind.ASSIGNED, EventKind.RESOLVED)


@dataclass(frozen=True)
class GridSpec:
    """The occupancy grid's placement: lower-left corner (m), cell size (m), cells along x and y."""

    origin_x: float
    origin_y: float
    cell_m: float
    nx: int
    ny: int


@dataclass(frozen=True)
class PlanCall:
    """One `log_plan` call: a vehicle's remaining body-centre path (M, 2) from time t_s."""

    t_s: float
    vehicle_id: str
    path_xy: np.ndarray


@dataclass(frozen=True)
class RunFolder:
    """A run folder's files, loaded and checked."""

    path: Path
    cfg: ScenarioConfig
    lot: Lot
    grid: GridSpec
    spots: pd.DataFrame
    vehicles: pd.DataFrame
    trajectories: pd.DataFrame
    events: pd.DataFrame
    occupancy_t: np.ndarray
    layers: dict[str, np.ndarray]   # name -> (K, nbytes) packed layers
    settings: dict = field(default_factory=dict)  # summary.json settings

    @property
    def run_name(self) -> str:
        return self.path.name


def load_run_folder(run_dir: Path) -> RunFolder:
    """Read a run folder; a missing or malformed file raises RecordingError naming it."""
    run_dir = Path(run_dir)
    if not run_dir.is_dir():
        raise RecordingError(f"run folder not found: {run_dir}")
    for name in RUN_FILES:
        if not (run_dir / name).is_file():
            if name == "occupancy.npz" and _policy_of(run_dir) == "sumo":
                raise RecordingError(f"{run_dir}: a run of policy sumo (SUMO's own parking) has no grid "
                                     f"layers (occupancy.npz), so no recording")
            raise RecordingError(f"{run_dir}: not a run folder (no {name})")
    try:
        summary = json.loads((run_dir / "summary.json").read_text())
        settings = summary["settings"]
        cfg_dict = dict(settings["config"])
    except (json.JSONDecodeError, KeyError, TypeError) as exc:
        raise RecordingError(f"{run_dir / 'summary.json'}: no settings.config ({exc})") from None
    base = str(cfg_dict.pop("base_dir", "."))
    try:
        cfg = from_dict(cfg_dict, base_dir=base)
    except ConfigError as exc:
        raise RecordingError(f"{run_dir / 'summary.json'}: {exc}") from None
    try:
        npz = np.load(run_dir / "occupancy.npz")
        grid = GridSpec(float(npz["origin_x"]), float(npz["origin_y"]), float(npz["cell_m"]),
                        int(npz["nx"]), int(npz["ny"]))
        occ_t = np.asarray(npz["t_s"], dtype=float)
        layers = {k: np.asarray(npz[k]) for k in ("bodies", "reach", "reserved")}
    except (KeyError, ValueError, OSError) as exc:
        raise RecordingError(f"{run_dir / 'occupancy.npz'}: {exc}") from None
    nbytes = math.ceil(grid.nx * grid.ny / 8)
    for k, arr in layers.items():
        if arr.shape != (len(occ_t), nbytes):
            raise RecordingError(f"{run_dir / 'occupancy.npz'}: {k} has shape {arr.shape}, "
                                 f"expected {(len(occ_t), nbytes)}")
    traj = pd.read_parquet(run_dir / "trajectories.parquet")
    _require(traj, run_dir / "trajectories.parquet", ("t_s", "vehicle_id", "x", "y", "heading", "mode", "yielding"))
    traj["vehicle_id"] = traj["vehicle_id"].astype(str)
    events = pd.read_csv(run_dir / "events.csv", dtype={"vehicle_id": str, "other_vehicle_id": str,
                                                       "detail": str, "rule": str, "kind": str})
    _require(events, run_dir / "events.csv", ("t_s", "vehicle_id", "kind", "detail", "other_vehicle_id", "rule"))
    events = events.fillna({"vehicle_id": "", "other_vehicle_id": "", "detail": "", "rule": ""})
    spots = pd.read_csv(run_dir / "spots.csv", dtype={"assigned_to": str})
    vehicles = pd.read_csv(run_dir / "vehicles.csv", dtype={"vehicle_id": str})
    _require(vehicles, run_dir / "vehicles.csv", ("vehicle_id", "arrival_s", "enter_lot_s", "parked_s"))
    return RunFolder(run_dir, cfg, build_lot(cfg.lot), grid, spots, vehicles, traj, events, occ_t, layers,
                     settings)


def _require(df: pd.DataFrame, path: Path, columns: tuple[str, ...]) -> None:
    missing = [c for c in columns if c not in df.columns]
    if missing:
        raise RecordingError(f"{path}: missing columns {', '.join(missing)}")


def _events(run: RunFolder) -> list[Event]:
    out = []
    for row in run.events.itertuples(index=False):
        try:
            kind = EventKind(row.kind)
        except ValueError:
            raise RecordingError(f"{run.path / 'events.csv'}: unknown event kind {row.kind!r}") from None
        out.append(Event(float(row.t_s), row.vehicle_id, kind, row.detail, row.other_vehicle_id, row.rule))
    return out


def plan_calls(run: RunFolder) -> list[PlanCall]:
    """The plans a live run logs: at assignment and at a resolution, the vehicle's future path."""
    by_vehicle = {vid: g.sort_values("t_s") for vid, g in run.trajectories.groupby("vehicle_id", sort=False)}
    calls = []
    planned: set[str] = set()
    for ev in _events(run):
        if ev.kind not in _PLAN_EVENTS or ev.vehicle_id not in by_vehicle:
            continue
        g = by_vehicle[ev.vehicle_id]
        future = g[(g["t_s"] >= ev.t_s - TIME_TOL_S) & (g["mode"] != Mode.OUTSIDE.value)]
        if len(future):
            calls.append(PlanCall(ev.t_s, ev.vehicle_id, future[["x", "y"]].to_numpy(float)))
            planned.add(ev.vehicle_id)
    # A run folder without assignment events still shows each vehicle's path from the lot on.
    for vid, g in by_vehicle.items():
        if vid not in planned:
            inside = g[g["mode"] != Mode.OUTSIDE.value]
            if len(inside):
                calls.append(PlanCall(float(inside["t_s"].iloc[0]), vid, inside[["x", "y"]].to_numpy(float)))
    return sorted(calls, key=lambda c: c.t_s)


def _counts(run: RunFolder, times: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Outside queue (arrived, not in the lot), in the lot (entered, not parked), parked, at each time."""
    def reached(col: str) -> np.ndarray:
        t = pd.to_numeric(run.vehicles[col], errors="coerce").to_numpy(float)
        t = np.sort(t[~np.isnan(t)])
        return np.searchsorted(t, times + TIME_TOL_S, side="right")

    arrived, entered, parked = reached("arrival_s"), reached("enter_lot_s"), reached("parked_s")
    return arrived - entered, entered - parked, parked


def frames(run: RunFolder) -> Iterator[StepFrame]:
    """The run's step frames in time order (one per occupancy row, else one per trajectory time)."""
    g = run.grid
    # Every step of the grid layers, and the times of trajectory rows after the last one (the final pose
    # of the vehicle that parks in the run's last step).
    times = np.union1d(np.round(run.occupancy_t, 9), np.round(run.trajectories["t_s"].to_numpy(float), 9))
    layer_row = np.searchsorted(run.occupancy_t, times + TIME_TOL_S, side="right") - 1
    traj = run.trajectories.sort_values(["t_s"], kind="stable")
    t_col = traj["t_s"].to_numpy(float)
    step_of_row = np.searchsorted(times, t_col - TIME_TOL_S, side="left")
    rows = list(zip(traj["vehicle_id"], traj["x"].to_numpy(float), traj["y"].to_numpy(float),
                    traj["heading"].to_numpy(float), traj["mode"], traj["yielding"].to_numpy(bool)))
    bounds = np.searchsorted(step_of_row, np.arange(len(times) + 1), side="left")
    events = _events(run)
    ev_t = np.array([e.t_s for e in events], dtype=float)
    ev_step = np.searchsorted(times, ev_t - TIME_TOL_S, side="left")
    ev_bounds = np.searchsorted(ev_step, np.arange(len(times) + 1), side="left") if len(events) else None
    outside, in_lot, parked = _counts(run, times)
    blank = np.zeros((g.ny, g.nx), dtype=bool)
    modes = {m.value: m for m in Mode}
    for k, t in enumerate(times):
        vehicles = [VehicleFrame(vid, x, y, h, modes[m], bool(yl))
                    for vid, x, y, h, m, yl in rows[bounds[k]:bounds[k + 1]]]
        row = layer_row[k]
        layers = [_unpack(run.layers[n][row], g) if row >= 0 else blank for n in ("bodies", "reach", "reserved")]
        step_events = events[ev_bounds[k]:ev_bounds[k + 1]] if ev_bounds is not None else []
        yield StepFrame(float(t), vehicles, *layers, events=list(step_events),
                        outside_queue=int(outside[k]), in_lot=int(in_lot[k]), parked=int(parked[k]))


def _unpack(packed: np.ndarray, g: GridSpec) -> np.ndarray:
    return np.unpackbits(packed, count=g.nx * g.ny).reshape(g.ny, g.nx).astype(bool)


def _policy_of(run_dir: Path) -> str | None:
    """The policy a run folder's summary.json names, if it can be read."""
    try:
        return json.loads((run_dir / "summary.json").read_text())["settings"]["policy"]
    except (OSError, ValueError, KeyError, TypeError):
        return None


def record_run_dir(run_dir: Path, out: Path | None = None) -> Path:
    """Build the run's recording (default: RUN_DIR/recording.rrd) from its files; returns its path."""
    run = load_run_folder(Path(run_dir))
    out_path = Path(out) if out is not None else run.path / RECORDING_FILE
    if out_path.parent.exists():  # a missing folder is the recorder's one-line error
        ensure_writable_dir(out_path.parent, "--out" if out is not None else "RUN_DIR")
    g = run.grid
    rec = RunRecorder(run.cfg, run.lot, g.origin_x, g.origin_y, g.cell_m, g.nx, g.ny,
                      RecordingTarget(path=out_path), run.run_name)
    try:
        rec.log_static(run.spots)
        if run.cfg.scenario is not None:  # a lot inside a wider network: its streets, if still built
            from ..scenario.merge import run_street_lanes

            lanes = run_street_lanes(run.cfg, run.lot, run.settings)
            if lanes:
                rec.log_streets(lanes)
        for call in plan_calls(run):  # logged at their own times, like the loop's log_plan calls
            rec.log_plan(call.t_s, call.vehicle_id, call.path_xy)
        chunk: list[StepFrame] = []
        for frame in frames(run):
            chunk.append(frame)
            if len(chunk) == BATCH_STEPS:
                rec.log_batch(StepBatch.from_frames(chunk))
                chunk = []
        if chunk:
            rec.log_batch(StepBatch.from_frames(chunk))
    finally:
        rec.close()
    return out_path
