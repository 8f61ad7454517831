"""Run folders of the paper's scenario against references made before the lot was described by its
aisles and turns: the same bytes, so the general lot, the SUMO adapter and the controller's commands
changed no result (runs chosen for their deadlocks: proceed, alternatives and re-plans, 1L and 2L)."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import pytest

from fleetpark_cosim.config import load_config
from fleetpark_cosim.cosim import run_scenario
from fleetpark_cosim.paths import DEFAULT_CONFIG

pytestmark = pytest.mark.sumo
REFERENCE = json.loads((Path(__file__).parent / "data" / "reference_runs.json").read_text())


@pytest.mark.parametrize("name", sorted(REFERENCE["runs"]))
def test_the_run_folder_is_the_reference_byte_for_byte(tmp_path, name) -> None:
    ref = REFERENCE["runs"][name]
    cfg = load_config(DEFAULT_CONFIG).with_overrides(
        policy={"name": ref["policy"], "dp": ref["dp"], "lanes": ref["lanes"]},
        arrivals={"mean_headway_s": ref["mean_headway_s"]}, run={"seed": ref["seed"]})
    run_scenario(cfg, tmp_path / name)
    for f in REFERENCE["files"]:
        assert hashlib.sha256((tmp_path / name / f).read_bytes()).hexdigest() == ref["sha256"][f], f
