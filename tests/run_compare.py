"""A run folder against a reference: what the run decided exactly, its poses within a tolerance.

What holds between machines (docs/results.md, "Reproducibility"): on one machine the same seed gives
byte-identical files; on any machine the same decisions (vehicles.csv, events.csv and spots.csv to the
last character, every cell of occupancy.npz, the rows of trajectories.parquet with their t_s,
vehicle_id, mode and yielding) and poses within POSE_TOLERANCE_M / POSE_TOLERANCE_RAD, since online
re-plans (CasADi + IPOPT) round differently on different processors. One thing in events.csv is no
decision: the status IPOPT ended a failed re-plan's solve with (`FAILED_REPLAN_STATUS`).

The references live in tests/data/reference_runs/ (one Parquet file per kind of content, a `run`
column naming the run), made by tests/make_reference_runs.py.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from fleetpark_cosim.capture import LAYERS
from fleetpark_cosim.outputs import TRAJECTORY_COLUMNS

# The tolerance of a pose between processors. Rounding differences of a re-plan stay near 1e-14 m, and
# a re-plan whose IPOPT iterations went another way lands up to about 2e-6 m away (the measurements:
# docs/results.md, "Reproducibility"): a difference above 1e-6 is no rounding difference.
POSE_TOLERANCE_M = 1e-6      # x, y
POSE_TOLERANCE_RAD = 1e-6    # heading (compared modulo 2 pi)
TIME_TOLERANCE_S = 1e-6      # a maneuver's duration as IPOPT chose it (the maneuver library)

DECISION_CSVS = ("vehicles.csv", "events.csv", "spots.csv")
GRID_META = ("origin_x", "origin_y", "cell_m", "nx", "ny")
ROW_KEYS = ["vehicle_id", "t_s"]              # a trajectory row: both exactly
FLAG_COLUMNS = ("mode", "yielding")           # exactly
POSE_TOLERANCES = {"x": POSE_TOLERANCE_M, "y": POSE_TOLERANCE_M, "heading": POSE_TOLERANCE_RAD}
# A failed re-plan's event names the stage that failed and, for the optimizer, the status IPOPT ended
# with. Where a solve fails, its iterates (and so that status: Diverging, Maximum_Iterations_Exceeded)
# depend on the processor; the failure and what follows it do not.
FAILED_REPLAN_STATUS = re.compile(r"^(re-plan failed: optimizer): .*$")
SHOWN = 3   # differing rows or cells quoted per difference

REFERENCE_DIR = Path(__file__).parent / "data" / "reference_runs"


@dataclass(frozen=True)
class RunFiles:
    """What is compared of a run folder.

    csvs: file name -> every cell as written (str); occupancy: t_s, the grid's GRID_META and the
    packed layers (K, nbytes); trajectories: TRAJECTORY_COLUMNS sorted by vehicle_id, t_s.
    """

    csvs: dict[str, pd.DataFrame]
    occupancy: dict[str, np.ndarray]
    trajectories: pd.DataFrame


# --------------------------------------------------------------------------- reading and writing

def read_csv_cells(path: Path) -> pd.DataFrame:
    """Every cell of a CSV as the text written (an empty cell as "")."""
    return pd.read_csv(path, dtype=str, keep_default_na=False)


def sorted_trajectories(df: pd.DataFrame) -> pd.DataFrame:
    return df[list(TRAJECTORY_COLUMNS)].sort_values(ROW_KEYS, kind="stable").reset_index(drop=True)


def read_run(folder: Path) -> RunFiles:
    """The compared content of run folder `folder`."""
    folder = Path(folder)
    with np.load(folder / "occupancy.npz") as z:
        occupancy = {k: z[k] for k in z.files}
    return RunFiles({name: read_csv_cells(folder / name) for name in DECISION_CSVS}, occupancy,
                    sorted_trajectories(pd.read_parquet(folder / "trajectories.parquet")))


def write_run(files: RunFiles, folder: Path) -> None:
    """The files of a run folder from `files`, written as the run writes them (the decision files
    come out byte for byte; the trajectories sorted by vehicle and time)."""
    folder.mkdir(parents=True, exist_ok=True)
    for name, cells in files.csvs.items():
        cells.to_csv(folder / name, index=False)
    occ = files.occupancy
    np.savez_compressed(folder / "occupancy.npz", t_s=occ["t_s"], **{k: occ[k] for k in GRID_META},
                        **{k: occ[k] for k in LAYERS})
    files.trajectories.to_parquet(folder / "trajectories.parquet", index=False)


def reference_names() -> list[str]:
    return sorted(pd.read_parquet(REFERENCE_DIR / "spots.parquet", columns=["run"])["run"].unique())


def load_reference(name: str) -> RunFiles:
    """The committed reference of run `name`."""
    def rows(kind: str) -> pd.DataFrame:
        df = pd.read_parquet(REFERENCE_DIR / f"{kind}.parquet", filters=[("run", "==", name)])
        if df.empty:
            raise KeyError(f"{REFERENCE_DIR / kind}.parquet has no run {name!r}")
        return df.drop(columns="run").reset_index(drop=True)

    csvs = {name_: rows(name_.removesuffix(".csv")).astype(str) for name_ in DECISION_CSVS}
    occ = pq.read_table(REFERENCE_DIR / "occupancy.parquet", filters=[("run", "==", name)])
    occupancy = {"t_s": occ["t_s"].to_numpy()}
    for k in GRID_META:
        occupancy[k] = np.asarray(occ[k][0].as_py(), dtype=np.int64 if k in ("nx", "ny") else float)
    for k in LAYERS:
        column = occ[k].combine_chunks()
        occupancy[k] = np.frombuffer(column.buffers()[1], np.uint8).reshape(len(column), column.type.byte_width)
    return RunFiles(csvs, occupancy, sorted_trajectories(rows("trajectories")))


def save_references(runs: dict[str, RunFiles], kinds: tuple[str, ...]) -> None:
    """Write the references of `runs`: `kinds` among "decisions" (the CSVs and the grid layers) and
    "poses" (the trajectories). Floats as float64, their bytes split by position for zstd."""
    REFERENCE_DIR.mkdir(parents=True, exist_ok=True)
    names = sorted(runs)

    def write(kind: str, df: pd.DataFrame, **options) -> None:
        pq.write_table(pa.Table.from_pandas(df, preserve_index=False), REFERENCE_DIR / f"{kind}.parquet",
                       compression="zstd", compression_level=19, **options)

    if "decisions" in kinds:
        for csv in DECISION_CSVS:
            write(csv.removesuffix(".csv"), pd.concat([runs[n].csvs[csv].assign(run=n) for n in names],
                                                      ignore_index=True).pipe(_run_first))
        tables = []
        for n in names:
            occ = runs[n].occupancy
            k = len(occ["t_s"])
            tables.append(pa.table({"run": [n] * k, "t_s": occ["t_s"],
                                    **{m: np.repeat(occ[m], k) for m in GRID_META},
                                    **{m: pa.array(list(map(bytes, occ[m])), pa.binary(occ[m].shape[1]))
                                       for m in LAYERS}}))
        pq.write_table(pa.concat_tables(tables), REFERENCE_DIR / "occupancy.parquet", compression="zstd",
                       compression_level=19, use_dictionary=["run"], use_byte_stream_split=list(LAYERS))
    if "poses" in kinds:
        traj = pd.concat([runs[n].trajectories.assign(run=n) for n in names], ignore_index=True).pipe(_run_first)
        write("trajectories", traj, use_dictionary=["run", "vehicle_id", "mode"],
              use_byte_stream_split=["t_s", "x", "y", "heading"])


def _run_first(df: pd.DataFrame) -> pd.DataFrame:
    return df[["run"] + [c for c in df.columns if c != "run"]]


# --------------------------------------------------------------------------- comparing

def differences(run: RunFiles, ref: RunFiles) -> list[str]:
    """Every way `run` is not `ref` (empty when the guarantee holds), one line each."""
    out: list[str] = []
    for name in DECISION_CSVS:
        out += csv_differences(name, run.csvs[name], ref.csvs[name])
    out += occupancy_differences(run.occupancy, ref.occupancy)
    out += trajectory_differences(run.trajectories, ref.trajectories)
    return out


def assert_same_run(run: RunFiles, ref: RunFiles, name: str) -> None:
    found = differences(run, ref)
    assert not found, f"run {name} is not its reference:\n  " + "\n  ".join(found)


def csv_differences(name: str, run: pd.DataFrame, ref: pd.DataFrame) -> list[str]:
    """The CSV's cells, exactly (events.csv: a failed re-plan's optimizer status aside)."""
    if list(run.columns) != list(ref.columns):
        return [f"{name}: columns {list(run.columns)} in the run, {list(ref.columns)} in the reference"]
    out = []
    if len(run) != len(ref):
        out.append(f"{name}: {len(run)} rows in the run, {len(ref)} in the reference")
    n = min(len(run), len(ref))
    a, b = run.iloc[:n].reset_index(drop=True), ref.iloc[:n].reset_index(drop=True)
    if name == "events.csv":
        a, b = a.assign(detail=a["detail"].map(_decided)), b.assign(detail=b["detail"].map(_decided))
    differ = (a != b).to_numpy()
    rows = np.flatnonzero(differ.any(axis=1))
    if len(rows):
        shown = [f"row {i + 2} ({_row_label(run.iloc[i])}): "
                 + ", ".join(f"{col} {run.iloc[i][col]!r} / {ref.iloc[i][col]!r}" for col in run.columns[differ[i]])
                 for i in rows[:SHOWN]]
        out.append(f"{name}: {len(rows)} rows differ (the run's value / the reference's); " + "; ".join(shown))
    return out


def _decided(detail: str) -> str:
    """An event's detail without what is no decision (a failed re-plan's optimizer status)."""
    return FAILED_REPLAN_STATUS.sub(r"\1", detail)


def _row_label(row: pd.Series) -> str:
    """A row's first two cells (vehicle_id and arrival_s, t_s and vehicle_id, spot_id and section), to find it by."""
    return ", ".join(f"{k} {v}" for k, v in list(row.items())[:2])


def occupancy_differences(run: dict[str, np.ndarray], ref: dict[str, np.ndarray]) -> list[str]:
    """The grid and its steps exactly, every layer to the last cell."""
    out = [f"occupancy.npz: {k} {run[k]} in the run, {ref[k]} in the reference"
           for k in GRID_META if not np.array_equal(run[k], ref[k])]
    if out:
        return out
    if not np.array_equal(run["t_s"], ref["t_s"]):
        return [f"occupancy.npz: {len(run['t_s'])} steps in the run, {len(ref['t_s'])} in the reference "
                f"(t_s {_first_difference(run['t_s'], ref['t_s'])})"]
    nx, n_cells = int(ref["nx"]), int(ref["nx"]) * int(ref["ny"])
    for layer in LAYERS:
        steps = np.flatnonzero((run[layer] != ref[layer]).any(axis=1))
        if not len(steps):
            continue
        k = steps[0]
        flipped = np.flatnonzero(np.unpackbits(run[layer][k] ^ ref[layer][k])[:n_cells])
        on_in_run = np.unpackbits(run[layer][k])[flipped]
        cells = ", ".join(f"(ix {c % nx}, iy {c // nx}) {'set' if s else 'clear'} in the run"
                          for c, s in zip(flipped[:SHOWN], on_in_run[:SHOWN]))
        out.append(f"occupancy.npz: layer {layer} differs at {len(steps)} steps; at t = {ref['t_s'][k]:.1f} s "
                   f"{len(flipped)} cells: {cells}")
    return out


def _first_difference(a: np.ndarray, b: np.ndarray) -> str:
    n = min(len(a), len(b))
    i = int(np.argmax(a[:n] != b[:n])) if (a[:n] != b[:n]).any() else n
    return f"first different at step {i}: " + (_values(a[i], b[i]) if i < n else "one is a prefix of the other")


def trajectory_differences(run: pd.DataFrame, ref: pd.DataFrame) -> list[str]:
    """The same rows (vehicle_id, t_s), mode and yielding exactly, the poses within POSE_TOLERANCES."""
    run, ref = sorted_trajectories(run), sorted_trajectories(ref)
    if len(run) != len(ref) or not run[ROW_KEYS].equals(ref[ROW_KEYS]):
        both = run[ROW_KEYS].merge(ref[ROW_KEYS], how="outer", indicator=True)
        only = {side: both[both["_merge"] == side] for side in ("left_only", "right_only")}
        return [f"trajectories.parquet: {len(only['left_only'])} rows only in the run"
                f"{_first_key(only['left_only'])}, {len(only['right_only'])} only in the reference"
                f"{_first_key(only['right_only'])}"]
    out = []
    for col in FLAG_COLUMNS:
        rows = np.flatnonzero((run[col] != ref[col]).to_numpy())
        if len(rows):
            out.append(f"trajectories.parquet: {col} differs at {len(rows)} rows, first {_at(run, rows[0])}: "
                       + _values(run[col][rows[0]], ref[col][rows[0]]))
    for col, tol in POSE_TOLERANCES.items():
        d = pose_difference(col, run[col].to_numpy(), ref[col].to_numpy())
        rows = np.flatnonzero(~(d <= tol))      # NaN counts as different
        if len(rows):
            worst = rows[np.argmax(np.nan_to_num(d[rows], nan=np.inf))]
            out.append(f"trajectories.parquet: {col} differs by more than {tol:g} at {len(rows)} rows, the most "
                       f"({d[worst]:.3g}) at {_at(run, worst)}: " + _values(run[col][worst], ref[col][worst]))
    return out


def pose_difference(col: str, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """|a - b|, a heading's modulo 2 pi (a heading of pi on one processor may be -pi on another)."""
    d = np.asarray(a, float) - np.asarray(b, float)
    return np.abs((d + np.pi) % (2 * np.pi) - np.pi) if col == "heading" else np.abs(d)


def pose_differences(what: str, a: np.ndarray, b: np.ndarray) -> list[str]:
    """Poses (N, >= 3: x, y, heading) `a` against `b` within POSE_TOLERANCES, one line per column."""
    if a.shape != b.shape:
        return [f"{what}: shape {a.shape} against {b.shape}"]
    out = []
    for i, (col, tol) in enumerate(POSE_TOLERANCES.items()):
        d = pose_difference(col, a[:, i], b[:, i])
        if not (d <= tol).all():
            k = int(np.argmax(np.nan_to_num(d, nan=np.inf)))
            out.append(f"{what}: {col} differs by {d[k]:.3g} (more than {tol:g}) at sample {k}")
    return out


def _values(in_run, in_ref) -> str:
    def plain(v):   # a numpy scalar as its Python value, shown without its numpy type
        return v.item() if isinstance(v, np.generic) else v

    return f"{plain(in_run)!r} in the run, {plain(in_ref)!r} in the reference"


def value_differences(what: str, run: Mapping, ref: Mapping, keys: tuple[str, ...]) -> list[str]:
    """Decisions of a run's results (counts, MTT: a mean of times on the step grid) against published
    ones, exactly."""
    return [f"{what}: {k} {_values(run[k], ref[k])}" for k in keys if run[k] != ref[k]]


def _at(df: pd.DataFrame, i: int) -> str:
    return f"{df['vehicle_id'][i]} at t = {df['t_s'][i]:.1f} s"


def _first_key(df: pd.DataFrame) -> str:
    return f" (first {df['vehicle_id'].iloc[0]} at t = {df['t_s'].iloc[0]:.1f} s)" if len(df) else ""

