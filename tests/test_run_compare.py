"""tests/run_compare.py on planted changes of a committed reference, written out as a run folder and read
back: a last-bit change of a re-planned pose passes, a changed decision fails naming what differs."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from run_compare import (POSE_TOLERANCE_M, POSE_TOLERANCE_RAD, RunFiles, differences, load_reference,
                         pose_differences, read_run, write_run)

# the reference with re-plans: v002 and v006 drive re-planned maneuvers
NAME = "rs0_2L_h1_s1"
REPLANNED = ("v002", 76.0)     # a vehicle and a time within its re-planned maneuver


@pytest.fixture(scope="module")
def reference() -> RunFiles:
    return load_reference(NAME)


def _written_and_read(files: RunFiles, folder: Path) -> RunFiles:
    write_run(files, folder)
    return read_run(folder)


def _replanned_row(traj: pd.DataFrame) -> int:
    vehicle, t = REPLANNED
    rows = np.flatnonzero((traj["vehicle_id"] == vehicle) & np.isclose(traj["t_s"], t))
    assert len(rows) == 1 and traj["mode"][rows[0]] == "maneuvering"
    return int(rows[0])


def _with_pose(files: RunFiles, col: str, change) -> RunFiles:
    traj = files.trajectories.copy()
    i = _replanned_row(traj)
    traj.loc[i, col] = change(traj[col][i])
    return RunFiles(files.csvs, files.occupancy, traj)


def test_the_reference_is_its_own_run_folder(reference, tmp_path) -> None:
    assert differences(_written_and_read(reference, tmp_path), reference) == []


@pytest.mark.parametrize("col", ["x", "y", "heading"])
def test_a_one_ulp_change_of_a_replanned_pose_passes(reference, tmp_path, col) -> None:
    run = _written_and_read(_with_pose(reference, col, lambda v: np.nextafter(v, np.inf)), tmp_path)
    assert not run.trajectories[col].equals(reference.trajectories[col])   # the change was written
    assert differences(run, reference) == []


@pytest.mark.parametrize("col, tol", [("x", POSE_TOLERANCE_M), ("heading", POSE_TOLERANCE_RAD)])
def test_a_pose_within_the_tolerance_passes_and_one_beyond_fails_naming_vehicle_time_and_size(reference, tmp_path,
                                                                                              col, tol) -> None:
    within = _written_and_read(_with_pose(reference, col, lambda v: v + 0.5 * tol), tmp_path / "within")
    assert differences(within, reference) == []
    beyond = _written_and_read(_with_pose(reference, col, lambda v: v + 2.5 * tol), tmp_path / "beyond")
    [found] = differences(beyond, reference)
    assert found.startswith(f"trajectories.parquet: {col} differs by more than {tol:g} at 1 rows, the most (2.5e-06)")
    assert "v002 at t = 76.0 s" in found


def test_a_heading_near_pi_against_one_near_minus_pi_is_the_same_heading(reference, tmp_path) -> None:
    traj = reference.trajectories.copy()
    i = int(np.argmax(traj["heading"].abs()))
    assert abs(traj["heading"][i]) > 3.14
    traj.loc[i, "heading"] -= np.sign(traj["heading"][i]) * 2 * np.pi
    run = _written_and_read(RunFiles(reference.csvs, reference.occupancy, traj), tmp_path)
    assert differences(run, reference) == []


def _changed_csv(files: RunFiles, name: str, row: int, col: str, value: str) -> RunFiles:
    cells = files.csvs[name].copy()
    cells.loc[row, col] = value
    return RunFiles({**files.csvs, name: cells}, files.occupancy, files.trajectories)


def test_a_changed_event_fails_naming_the_event(reference, tmp_path) -> None:
    events = reference.csvs["events.csv"]
    i = int(np.flatnonzero(events["kind"] == "parked")[0])
    vehicle = events["vehicle_id"][i]
    run = _written_and_read(_changed_csv(reference, "events.csv", i, "vehicle_id", "v047"), tmp_path)
    [found] = differences(run, reference)
    assert found == (f"events.csv: 1 rows differ (the run's value / the reference's); row {i + 2} "
                     f"(t_s {events['t_s'][i]}, vehicle_id v047): vehicle_id 'v047' / '{vehicle}'")


def test_an_event_one_step_later_fails(reference, tmp_path) -> None:
    events = reference.csvs["events.csv"]
    i = int(np.flatnonzero(events["kind"] == "resolved")[0])
    later = f"{float(events['t_s'][i]) + 0.1:.6f}"
    [found] = differences(_written_and_read(_changed_csv(reference, "events.csv", i, "t_s", later), tmp_path),
                          reference)
    assert f"t_s '{later}' / '{events['t_s'][i]}'" in found


def test_a_vehicle_in_another_spot_fails_naming_vehicle_and_spot(reference, tmp_path) -> None:
    vehicles = reference.csvs["vehicles.csv"]
    spot = vehicles["spot_id"][5]
    other = str(int(spot) + 1)
    [found] = differences(_written_and_read(_changed_csv(reference, "vehicles.csv", 5, "spot_id", other), tmp_path),
                          reference)
    assert found == (f"vehicles.csv: 1 rows differ (the run's value / the reference's); row 7 (vehicle_id "
                     f"{vehicles['vehicle_id'][5]}, arrival_s {vehicles['arrival_s'][5]}): "
                     f"spot_id '{other}' / '{spot}'")


def test_one_grid_cell_fails_naming_layer_time_and_cell(reference, tmp_path) -> None:
    occ = dict(reference.occupancy)
    reach = occ["reach"].copy()
    k, nx = 500, int(occ["nx"])
    cell = 7 * nx + 12                      # ix 12, iy 7
    reach[k, cell // 8] ^= np.uint8(0x80 >> (cell % 8))
    occ["reach"] = reach
    run = _written_and_read(RunFiles(reference.csvs, occ, reference.trajectories), tmp_path)
    [found] = differences(run, reference)
    assert re.fullmatch(rf"occupancy.npz: layer reach differs at 1 steps; at t = {occ['t_s'][k]:.1f} s 1 cells: "
                        r"\(ix 12, iy 7\) (set|clear) in the run", found), found


def test_a_changed_mode_fails_naming_vehicle_and_time(reference, tmp_path) -> None:
    run = _with_pose(reference, "mode", lambda v: "queuing")
    [found] = differences(_written_and_read(run, tmp_path), reference)
    assert found == ("trajectories.parquet: mode differs at 1 rows, first v002 at t = 76.0 s: 'queuing' in the run, "
                     "'maneuvering' in the reference")


def test_a_missing_trajectory_row_fails_naming_it(reference, tmp_path) -> None:
    traj = reference.trajectories
    run = traj.drop(index=_replanned_row(traj)).reset_index(drop=True)
    [found] = differences(_written_and_read(RunFiles(reference.csvs, reference.occupancy, run), tmp_path), reference)
    assert found == ("trajectories.parquet: 0 rows only in the run, 1 only in the reference "
                     "(first v002 at t = 76.0 s)")


def _with_failed_replan(files: RunFiles, detail: str) -> RunFiles:
    events = files.csvs["events.csv"]
    i = int(np.flatnonzero(events["kind"] == "resolved")[0])
    files = _changed_csv(files, "events.csv", i, "kind", "resolution_failed")
    return _changed_csv(files, "events.csv", i, "detail", detail)


def test_a_failed_replans_optimizer_status_is_no_decision_but_its_stage_is(reference, tmp_path) -> None:
    ref = _with_failed_replan(reference, "re-plan failed: optimizer: Maximum_Iterations_Exceeded")
    other_status = _with_failed_replan(reference, "re-plan failed: optimizer: Diverging")
    assert differences(_written_and_read(other_status, tmp_path / "a"), ref) == []
    other_stage = _with_failed_replan(reference, "re-plan failed: warm-start search: the search space was exhausted "
                                                 "without reaching the goal")
    [found] = differences(_written_and_read(other_stage, tmp_path / "b"), ref)
    assert "detail 're-plan failed: warm-start search:" in found and "/ 're-plan failed: optimizer: Maximum_" in found


def test_pose_differences_of_two_maneuvers_name_column_and_sample() -> None:
    a = np.array([[1.0, 2.0, np.pi], [1.5, 2.0, 3.0]])
    assert pose_differences("m", a, np.array([[1.0, 2.0, -np.pi], [np.nextafter(1.5, 2), 2.0, 3.0]])) == []
    b = a.copy()
    b[1, 1] += 3e-6
    assert pose_differences("m", a, b) == ["m: y differs by 3e-06 (more than 1e-06) at sample 1"]
