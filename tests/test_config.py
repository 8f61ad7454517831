"""Config loading and validation, and the CLI's one-line errors with exit code 2."""

from __future__ import annotations

import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from fleetpark_cosim.config import ConfigError, from_dict, load_config
from fleetpark_cosim.paths import DEFAULT_CONFIG


def paper_dict() -> dict:
    return tomllib.loads(DEFAULT_CONFIG.read_text())


def test_paper_config_holds_the_spec_values():
    cfg = load_config(DEFAULT_CONFIG)
    assert [(a.name, a.center_y_m, a.columns) for a in cfg.lot.aisles] == [("near", 0.0, 22), ("far", 16.0, 22)]
    assert (cfg.lot.spot_width_m, cfg.lot.spot_depth_m, cfg.lot.n_spots) == (3.0, 5.0, 88)
    assert [(t.inner_radius_m, t.outer_radius_m, t.area_width_m) for t in cfg.lot.turns] == [(4.0, 7.0, 9.0)]
    assert (cfg.vehicle.length_m, cfg.vehicle.width_m, cfg.vehicle.wheelbase_m) == (4.7, 2.0, 2.7)
    assert cfg.vehicle.shape.front_m == pytest.approx(3.7) and cfg.vehicle.shape.rear_m == 1.0
    assert (cfg.grid.cell_m, cfg.grid.preview_steps) == (1.0, 15)
    assert (cfg.timing.dt_s, cfg.timing.v_ref_mps, cfg.timing.playback) == (0.1, 4.0, "per_step")
    assert (cfg.arrivals.vehicles, cfg.lot.initially_free) == (48, 48)
    assert len(cfg.lot.always_occupied) == 4
    assert cfg.resolve_path(cfg.sumo.net_dir) == (DEFAULT_CONFIG.parent.parent / "sumo_net").resolve()


@pytest.mark.parametrize("section,key,value,needle", [
    ("lot", "colums", 22, "unknown key 'lot.colums'"),
    ("policy", "dp", "four", "policy.dp: expected an integer"),
    ("policy", "dp", 22, "policy.dp: 22 is not in [0, 21]"),
    ("policy", "lanes", 3, "policy.lanes: must be 1 or 2"),
    ("policy", "name", "greedy", "policy.name: 'greedy'"),
    ("arrivals", "mean_headway_s", -2.0, "arrivals.mean_headway_s: must be positive"),
    ("arrivals", "vehicles", 60, "arrivals.vehicles: 60 vehicles but only 48 free spots"),
    ("lot", "spot_width_m", 1.8, "lot.spot_width_m: 1.8 m spot is not wider than the 2.0 m vehicle"),
    ("lot", "search_order", ["far"], "lot.search_order: must name every aisle once"),
    ("timing", "playback", "fast", "timing.playback: 'fast' is not one of per_step, physical"),
    ("vehicle", "width_m", True, "vehicle.width_m: expected a number"),
    ("maneuvers", "replan_max_iter", 0, "maneuvers.replan_max_iter: must be at least 1, got 0"),
    ("maneuvers", "replan_max_hessian_perturbation", 0.0,
     "maneuvers.replan_max_hessian_perturbation: must be positive, got 0.0"),
    ("maneuvers", "replan_max_hessian_perturbation", float("inf"),
     "maneuvers.replan_max_hessian_perturbation: expected a finite number, got inf"),
    ("maneuvers", "replan_max_resto_iter", 0, "maneuvers.replan_max_resto_iter: must be at least 1, got 0"),
    ("maneuvers", "replan_time_limit_s", 10.0, "unknown key 'maneuvers.replan_time_limit_s'"),
])
def test_bad_values_name_their_key(section, key, value, needle):
    data = paper_dict()
    data[section][key] = value
    with pytest.raises(ConfigError) as err:
        from_dict(data)
    assert needle in str(err.value)
    assert "\n" not in str(err.value)


def test_with_overrides_validates():
    cfg = load_config(DEFAULT_CONFIG)
    assert cfg.with_overrides(policy={"dp": 3}).policy.dp == 3
    with pytest.raises(ConfigError, match="policy.dp"):
        cfg.with_overrides(policy={"dp": -1})


def _cli(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "fleetpark_cosim.cli", *args], capture_output=True, text=True,
                          cwd=cwd, timeout=120)


@pytest.mark.parametrize("args,needle", [
    (["run", "--lanes", "3"], "policy.lanes: must be 1 or 2, got 3"),
    (["run", "--dp", "30"], "policy.dp: 30 is not in [0, 21]"),
    (["run", "--policy", "nearest"], "policy.name: 'nearest'"),
    (["run", "--headway", "0"], "arrivals.mean_headway_s: must be positive, got 0.0"),
    (["run", "--vehicles", "0"], "arrivals.vehicles: must be at least 1, got 0"),
    (["run", "--playback", "slow"], "timing.playback: 'slow'"),
    (["run", "--config", "/nonexistent/paper.toml"], "config file not found: /nonexistent/paper.toml"),
])
def test_cli_user_errors_are_one_line_exit_2(args, needle):
    proc = _cli(*args)
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0], proc.stderr
    assert "Traceback" not in proc.stderr


def test_cli_bad_toml_and_unknown_key(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[lot\ncolumns = 22\n")
    proc = _cli("run", "--config", str(bad))
    assert proc.returncode == 2 and "not valid TOML" in proc.stderr and len(proc.stderr.strip().splitlines()) == 1
    text = DEFAULT_CONFIG.read_text().replace("[grid]\n", "[grid]\nsize = 2\n")
    unknown = tmp_path / "unknown.toml"
    unknown.write_text(text)
    proc = _cli("run", "--config", str(unknown))
    assert proc.returncode == 2 and "unknown key 'grid.size'" in proc.stderr


@pytest.mark.parametrize("preset,expect", [(None, "1"), ("3", "3")])
def test_numerical_libraries_get_one_thread_unless_the_user_chose(preset, expect):
    import os

    env = {k: v for k, v in os.environ.items() if k != "OPENBLAS_NUM_THREADS"}
    if preset is not None:
        env["OPENBLAS_NUM_THREADS"] = preset
    out = subprocess.run([sys.executable, "-c", "import os, fleetpark_cosim; print(os.environ['OPENBLAS_NUM_THREADS'])"],
                         capture_output=True, text=True, env=env, check=True)
    assert out.stdout.strip() == expect


def test_the_default_deadlock_resolution_ends_with_the_central_order():
    """configs/paper.toml and the dataclass default agree: the last resort that never stalls is on."""
    from fleetpark_cosim.config import DeadlockConfig

    assert DeadlockConfig().resolve == ("proceed", "alternative", "replan", "central")
    assert load_config(DEFAULT_CONFIG).deadlock.resolve == DeadlockConfig().resolve


def test_the_papers_resolutions_stay_selectable_and_unknown_ones_are_refused():
    cfg = load_config(DEFAULT_CONFIG)
    assert cfg.with_overrides(deadlock={"resolve": ["alternative"]}).deadlock.resolve == ("alternative",)
    with pytest.raises(ConfigError, match="deadlock.resolve"):
        cfg.with_overrides(deadlock={"resolve": ["proceed", "teleport"]})
    with pytest.raises(ConfigError, match="replan_max_multiplier"):
        cfg.with_overrides(maneuvers={"replan_max_multiplier": 0.0})
