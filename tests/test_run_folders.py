"""Run folders are written whole: a second run into a folder another run is writing is refused, a
finished run folder is replaced only with a word on stderr, a run killed on the way leaves nothing
under the folder's name, and a run that did not complete exits with its own code."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from paper_config import paper_config

from fleetpark_cosim.cli import EXIT_STALLED, EXIT_TIMEOUT, main, run_exit_code
from fleetpark_cosim.guard import EXIT_CRASHED

pytestmark = pytest.mark.sumo

TESTS = Path(__file__).resolve().parent
RUN_FILES = {"summary.json", "vehicles.csv", "spots.csv", "trajectories.parquet", "events.csv", "occupancy.npz"}


def _config(tmp_path: Path, *changes: tuple[str, str]) -> Path:
    return paper_config(tmp_path, *changes, name="config.toml")


def _held_run(tmp_path: Path, out: Path) -> tuple[subprocess.Popen, Path]:
    """A `fleetpark run` into `out` in its own process, held at its first spot assignment (gated_policy.py)
    until the returned gate file is made; returned once its folder is being written."""
    gate = tmp_path / "gate"
    config = _config(tmp_path, ('name = "is"', 'name = "gated_policy:factory"'))
    env = {**os.environ, "FLEETPARK_TEST_GATE": str(gate),
           "PYTHONPATH": os.pathsep.join([str(TESTS), os.environ.get("PYTHONPATH", "")])}
    proc = subprocess.Popen([sys.executable, "-m", "fleetpark_cosim.cli", "run", "--config", str(config),
                             "--out", str(out)], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    partial = out.with_name(f".{out.name}.partial")
    deadline = time.monotonic() + 120
    while not partial.is_dir():
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, "the run never began to write its folder"
        time.sleep(0.05)
    return proc, gate


def _one_error_line(capsys: pytest.CaptureFixture[str]) -> str:
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("fleetpark: error: "), lines
    return lines[0]


def test_a_second_run_into_a_folder_being_written_is_refused(tmp_path: Path, capsys) -> None:
    out = tmp_path / "run"
    first, gate = _held_run(tmp_path, out)
    try:
        assert not out.exists()  # half a run is never under the folder's name
        assert main(["run", "--out", str(out)]) == 2
        assert f"--out: {out}: another run is writing this folder" in _one_error_line(capsys)
    finally:
        gate.touch()
    stdout, stderr = first.communicate(timeout=300)
    assert first.returncode == 0, stderr
    assert {p.name for p in out.iterdir()} == RUN_FILES
    assert json.loads((out / "summary.json").read_text())["settings"]["policy"] == "gated_policy:factory"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["config.toml", "gate", "run"]  # no lock, no partial


def test_a_run_killed_on_the_way_leaves_no_folder_under_its_name(tmp_path: Path, capsys) -> None:
    out = tmp_path / "run"
    proc, _ = _held_run(tmp_path, out)
    proc.send_signal(signal.SIGKILL)
    proc.communicate(timeout=60)
    assert not out.exists()
    # the next run into the folder clears what the killed one left
    assert main(["run", "--out", str(out), "--vehicles", "4"]) == 0
    assert {p.name for p in out.iterdir()} == RUN_FILES
    assert sorted(p.name for p in tmp_path.iterdir()) == ["config.toml", "run"]


def test_a_finished_run_folder_is_replaced_with_a_word(tmp_path: Path, capsys) -> None:
    out = tmp_path / "run"
    assert main(["run", "--out", str(out), "--vehicles", "4", "--seed", "1"]) == 0
    assert capsys.readouterr().err == ""
    (out / "report").mkdir()  # what was made from the earlier run goes with it
    assert main(["run", "--out", str(out), "--vehicles", "5", "--seed", "2"]) == 0
    assert capsys.readouterr().err.strip().splitlines() == [f"fleetpark: replaced the earlier run in {out}"]
    assert {p.name for p in out.iterdir()} == RUN_FILES
    assert json.loads((out / "summary.json").read_text())["results"]["n_vehicles"] == 5
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]
    empty = tmp_path / "empty"
    empty.mkdir()
    assert main(["run", "--out", str(empty), "--vehicles", "4"]) == 0  # an empty folder: nothing replaced
    assert capsys.readouterr().err == "" and {p.name for p in empty.iterdir()} == RUN_FILES


def test_a_run_that_times_out_exits_with_its_code_and_writes_its_folder(tmp_path: Path, capsys) -> None:
    out = tmp_path / "run"
    config = _config(tmp_path, ("max_sim_time_s = 3600.0", "max_sim_time_s = 60.0"))
    assert main(["run", "--config", str(config), "--out", str(out), "--record"]) == EXIT_TIMEOUT
    assert {p.name for p in out.iterdir()} == RUN_FILES | {"recording.rrd"}
    results = json.loads((out / "summary.json").read_text())["results"]
    assert results["status"] == "timeout" and 0 < results["n_parked"] < 48 and results["sim_time_s"] == 60.0
    assert "status timeout" in capsys.readouterr().out


def test_the_exit_code_of_a_run_is_its_worst_lot_status() -> None:
    assert run_exit_code({"status": "completed"}) == 0
    assert run_exit_code({"status": "stalled"}) == EXIT_STALLED
    lots = {"a": {"status": "completed"}, "b": {"status": "timeout"}}
    assert run_exit_code({"status": "completed", "scenario": {"lots": lots}}) == EXIT_TIMEOUT
    lots["a"]["status"] = "stalled"
    assert run_exit_code({"status": "timeout", "scenario": {"lots": lots}}) == EXIT_STALLED


def test_a_run_whose_simulation_crashes_says_so_and_leaves_no_folder(tmp_path: Path, monkeypatch,
                                                                        capsys) -> None:
    # the crash is planted in the run's own process (a policy that raises SIGSEGV when it is first
    # asked, as SUMO does when a network crashes it): the run says which run crashed, with what
    monkeypatch.syspath_prepend(str(TESTS))
    config = _config(tmp_path, ('name = "is"', 'name = "crashing_policy:factory"'))
    out = tmp_path / "run"
    assert main(["run", "--config", str(config), "--out", str(out), "--seed", "7"]) == EXIT_CRASHED
    line = _one_error_line(capsys)
    assert "crashed (SIGSEGV" in line and str(config) in line and "seed 7" in line
    assert not out.exists() and not list(tmp_path.glob(".run*"))
