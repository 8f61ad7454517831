"""The committed library: every check, its metadata, loading rules, a re-solve from scratch."""

import json
import shutil

import numpy as np
import pytest

from run_compare import TIME_TOLERANCE_S, pose_differences
from fleetpark_cosim.config import ConfigError, load_config
from fleetpark_cosim.layout import LaneId, ParkPose, RowSide
from fleetpark_cosim.maneuvers import (ALL_CASES, FrameGeometry, LibraryError, ManeuverCase, ManeuverError,
                                       ManeuverLibrary, build_case, check_maneuver, library_geometry_hash)
from fleetpark_cosim.paths import DEFAULT_CONFIG


@pytest.fixture(scope="module")
def cfg():
    return load_config(DEFAULT_CONFIG)


@pytest.fixture(scope="module")
def lib(cfg):
    return ManeuverLibrary.load(cfg)


def test_committed_library_passes_every_check(cfg, lib):
    for case in ALL_CASES:
        m = lib.get(case)
        report = check_maneuver(cfg, m)
        assert report.passed, (case.name, report.failures)
        assert report.substeps >= 10
        assert report.dynamics_residual <= 1e-6
        assert report.start_error <= 1e-4 and report.end_error <= 1e-4
        assert report.min_clearance_m >= 0.0
        assert m.info.solver_success and m.info.solver_status == "Solve_Succeeded"
        assert m.t_s[0] == 0.0 and np.all(np.diff(m.t_s) > 0)
        assert 50 <= m.n_samples <= 66
        assert 1 <= m.gear_changes <= 2


def test_metadata_names_versions_and_geometry(cfg, lib):
    data = json.loads(cfg.resolve_path(cfg.maneuvers.library).read_text())
    assert data["geometry_hash"] == library_geometry_hash(cfg)
    assert data["solver"]["casadi"] and data["solver"]["ipopt"] not in ("", "unknown")
    assert len(data["maneuvers"]) == 8
    assert all(d["info"]["checks"]["failures"] == [] for d in data["maneuvers"])
    assert len(lib.library_id) == 12


def test_reverse_parking_ends_on_the_back_line(cfg, lib):
    geo = FrameGeometry.from_config(cfg)
    m = lib.get(ManeuverCase(LaneId.LEFT, RowSide.OWN, ParkPose.REVERSE))
    rear_y = m.y[-1] - geo.shape.rear_m * np.sin(m.heading[-1])
    assert rear_y == pytest.approx(cfg.lot.lane_width_m + cfg.lot.spot_depth_m, abs=1e-4)


def _copy_config(cfg, tmp_path, **maneuvers):
    """A config file in tmp_path whose library is a copy of the committed one."""
    shutil.copy(cfg.resolve_path(cfg.maneuvers.library), tmp_path / "lib.json")
    text = DEFAULT_CONFIG.read_text().replace('library = "../maneuver_library/paper.json"', 'library = "lib.json"')
    for key, value in maneuvers.items():
        text = text.replace(f"\n{key} = ", f"\n{key} = {value}\n_old_{key} = ", 1)
    text = "\n".join(line for line in text.splitlines() if not line.startswith("_old_"))
    (tmp_path / "c.toml").write_text(text)
    return load_config(tmp_path / "c.toml")


def test_geometry_mismatch_is_refused_naming_the_build_command(cfg, tmp_path):
    other = _copy_config(cfg, tmp_path, start_offset_m=7.0)
    with pytest.raises(LibraryError, match="fleetpark maneuvers build") as exc:
        ManeuverLibrary.load(other)
    assert "\n" not in str(exc.value)


def test_missing_and_tampered_files_are_refused(cfg, tmp_path):
    mine = _copy_config(cfg, tmp_path)
    assert ManeuverLibrary.load(mine).library_id
    data = json.loads((tmp_path / "lib.json").read_text())
    data["maneuvers"][0]["x"][3] += 0.5
    (tmp_path / "lib.json").write_text(json.dumps(data))
    with pytest.raises(LibraryError, match="does not match its library_id"):
        ManeuverLibrary.load(mine)
    (tmp_path / "lib.json").unlink()
    with pytest.raises(LibraryError, match="not found.*fleetpark maneuvers build"):
        ManeuverLibrary.load(mine)


def test_resolve_one_case_from_scratch(cfg, lib):
    case = ManeuverCase(LaneId.RIGHT, RowSide.OWN, ParkPose.REVERSE)
    fresh = build_case(cfg, case)
    assert fresh.info.checks.passed, fresh.info.checks.failures
    stored = lib.get(case)
    # the search's choices exactly, what IPOPT computed within the tolerances that hold between processors
    assert fresh.n_samples == stored.n_samples
    assert fresh.gear_changes == stored.gear_changes
    assert pose_differences("re-solved against stored", np.asarray(fresh.states), np.asarray(stored.states)) == []
    assert fresh.duration_s == pytest.approx(stored.duration_s, abs=TIME_TOLERANCE_S)


def test_spot_narrower_than_the_car_is_a_config_error(cfg):
    with pytest.raises(ConfigError, match="lot.spot_width_m"):
        cfg.with_overrides(lot={"spot_width_m": 1.9})


def test_spot_without_room_for_the_safety_distance_is_a_clear_error(cfg):
    tight = cfg.with_overrides(lot={"spot_width_m": 2.06})     # passes the config, not the maneuvers
    with pytest.raises(ManeuverError, match=r"lot.spot_width_m: 2.06 m spot"):
        build_case(tight, ALL_CASES[0])
