"""Run folders of the paper's scenario against references made before the lot was described by its
aisles and turns: the same decisions, so the general lot, the SUMO adapter and the controller's commands
changed no result (runs chosen for their deadlocks: proceed, alternatives and re-plans, 1L and 2L).

What must agree on any machine is what tests/run_compare.py checks: the decision files exactly (made on
another processor than this one's: their sha256 in tests/data/reference_runs.json), the poses within
POSE_TOLERANCE_M / POSE_TOLERANCE_RAD (made by tests/make_reference_runs.py)."""

from __future__ import annotations

import hashlib
import json

import pytest

from make_reference_runs import RUNS_JSON, reference_config
from run_compare import assert_same_run, load_reference, read_run, reference_names, write_run
from fleetpark_cosim.run import run_scenario

REFERENCE = json.loads(RUNS_JSON.read_text())


def test_every_run_of_the_json_has_a_reference() -> None:
    assert reference_names() == sorted(REFERENCE["runs"])


@pytest.mark.sumo
@pytest.mark.parametrize("name", sorted(REFERENCE["runs"]))
def test_the_run_folder_makes_the_references_decisions_and_poses(tmp_path, name) -> None:
    run_scenario(reference_config(REFERENCE["runs"][name]), tmp_path / name)
    assert_same_run(read_run(tmp_path / name), load_reference(name), name)


@pytest.mark.parametrize("name", sorted(REFERENCE["runs"]))
def test_the_decision_references_are_the_files_the_json_records(tmp_path, name) -> None:
    """Written out, the committed decisions are the bytes whose sha256 the JSON records."""
    write_run(load_reference(name), tmp_path)
    for f, sha in REFERENCE["runs"][name]["sha256"].items():
        assert hashlib.sha256((tmp_path / f).read_bytes()).hexdigest() == sha, f
