"""The sweep grid, seeds, sweep config files and the command line's one-line errors."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import pytest

from fleetpark_cosim.config import load_config
from fleetpark_cosim.paths import CONFIG_DIR
from fleetpark_cosim.sweep import (Playback, Policy, SweepError, SweepGrid, commands, load_sweep_config, read_results,
                                   run_seed)
from fleetpark_cosim.sweep.grid import parse_int_list


def cli_main(argv: list[str]) -> int:
    """`fleetpark sweep ...` as the top-level CLI runs it: a ValueError subclass is one line, exit 2."""
    parser = argparse.ArgumentParser(prog="fleetpark")
    commands.register(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except ValueError as exc:
        assert type(exc) is not ValueError
        print(f"fleetpark: error: {exc}", file=sys.stderr)
        return 2


def test_the_paper_sweep_has_360_settings_and_52800_runs() -> None:
    cfg = load_sweep_config(CONFIG_DIR / "paper_sweep.toml")
    settings = cfg.grid.settings()
    assert len(settings) == 360 and len({s.key for s in settings}) == 360
    specs = cfg.grid.run_specs(cfg.load_base())
    assert len(specs) == 52_800 and len({s.key for s in specs}) == 52_800
    rs = [s for s in specs if s.setting.policy is Policy.RS]
    assert len(rs) == 8 * 2200


def test_run_seeds_depend_on_root_and_run_index_only() -> None:
    grid = SweepGrid(policies=(Policy.RS, Policy.FS), headways_s=(1.0, 4.0), lanes=(1, 2), dp=(0, 5),
                     runs=3, rs_runs=5, seed=11)
    specs = grid.run_specs(load_config(CONFIG_DIR / "paper.toml"))
    by_run: dict[int, set[int]] = {}
    for s in specs:
        by_run.setdefault(s.run_index, set()).add(s.seed)
        assert s.seed == run_seed(11, s.run_index)
    assert all(len(v) == 1 for v in by_run.values())
    assert len({next(iter(v)) for v in by_run.values()}) == 5
    assert run_seed(11, 0) != run_seed(12, 0) and 0 <= run_seed(2**40, 10**6) < 2**31


def test_a_spec_builds_the_run_config() -> None:
    grid = SweepGrid(policies=(Policy.FS, Policy.SUMO), headways_s=(7.0,), lanes=(2,), dp=(3,), runs=1,
                     playback=(Playback.PHYSICAL,), seed=1)
    base = load_config(CONFIG_DIR / "paper.toml")
    fs, sumo = grid.run_specs(base)
    cfg = fs.config()
    assert (cfg.policy.name, cfg.policy.dp, cfg.policy.lanes) == ("fs", 3, 2)
    assert cfg.arrivals.mean_headway_s == 7.0 and cfg.timing.playback == "physical" and cfg.run.seed == fs.seed
    assert sumo.setting.dp is None and sumo.setting.playback is None and sumo.key == "sumo-2L-h7#0"
    assert sumo.config().policy.lanes == 2


def test_ranges_and_lists() -> None:
    assert parse_int_list("0-3,7", "dp") == (0, 1, 2, 3, 7)
    assert parse_int_list("5", "dp") == (5,)


@pytest.mark.parametrize("flag, value, message", [
    ("--dp", "3-1", "--dp: range '3-1' runs backwards"),
    ("--dp", "0-22", "dp: 22 is not in 0-21"),
    ("--dp", "a", "--dp: 'a' is not an integer"),
    ("--lanes", "1,3", "lanes: 3 is not 1 or 2"),
    ("--headways", "1,-2", "headways: -2 is not a positive number"),
    ("--headways", "1,,2", "--headways: '1,,2' is not a comma-separated list"),
    ("--policies", "rs,xs", "policies: 'xs' is not one of rs, is, fs, sumo"),
    ("--playback", "slow", "playback: 'slow' is not one of per_step, physical"),
    ("--runs", "0", "runs: must be at least 1, got 0"),
    ("--workers", "0", "--workers: must be at least 1, got 0"),
])
def test_bad_flags_give_one_line_and_exit_code_2(flag: str, value: str, message: str, tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    code = cli_main(["sweep", "--config", str(CONFIG_DIR / "paper_sweep.toml"), "--out", str(tmp_path / "s"),
                     flag, value])
    err = capsys.readouterr().err
    assert code == 2 and message in err and err.count("\n") == 1
    assert not (tmp_path / "s").exists()


def test_bad_sweep_files(tmp_path: Path) -> None:
    f = tmp_path / "s.toml"
    f.write_text('[sweep]\nbase_config = "nope.toml"\n[grid]\nruns = 2\n')
    with pytest.raises(SweepError, match="config file not found"):
        load_sweep_config(f).load_base()
    f.write_text(f'[sweep]\nbase_config = "{CONFIG_DIR / "paper.toml"}"\n[grid]\nrun = 2\n')
    with pytest.raises(SweepError, match="unknown key 'run'"):
        load_sweep_config(f)
    f.write_text(f'[sweep]\nbase_config = "{CONFIG_DIR / "paper.toml"}"\nrun_timeout_s = -1\n')
    with pytest.raises(SweepError, match="run_timeout_s must be a number >= 0, got -1"):
        load_sweep_config(f)


def test_scheduler_without_dask_is_a_one_line_error(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "dask.distributed", None)  # what an install without the extra sees
    code = cli_main(["sweep", "--config", str(CONFIG_DIR / "example_sweep.toml"), "--out", str(tmp_path / "s"),
                     "--scheduler", "tcp://127.0.0.1:8786"])
    err = capsys.readouterr().err
    assert code == 2 and "dask.distributed is not installed" in err and err.count("\n") == 1


def test_runs_start_longest_first_and_none_is_lost():
    from fleetpark_cosim.sweep.driver import longest_first

    grid = SweepGrid(policies=(Policy.RS, Policy.IS, Policy.SUMO), headways_s=(2.0, 4.0), lanes=(1, 2),
                     dp=(3,), runs=2, rs_runs=2, playback=(Playback.PER_STEP, Playback.PHYSICAL))
    specs = grid.run_specs(load_config(CONFIG_DIR / "paper.toml"))
    ordered = longest_first(specs)
    assert sorted(s.key for s in ordered) == sorted(s.key for s in specs)
    assert [s.run_index for s in ordered] == sorted(s.run_index for s in specs)  # run index first
    last = [s for s in ordered if s.run_index == 1]
    slow = [s.setting.policy is Policy.SUMO or s.setting.playback is Playback.PHYSICAL for s in last]
    assert slow == sorted(slow, reverse=True)           # slow playbacks before any per-step run
    per_step = [s.setting for s, is_slow in zip(last, slow) if not is_slow]
    assert (per_step[0].lanes, per_step[0].mean_headway_s) == (2, 2.0)
    assert (per_step[-1].lanes, per_step[-1].mean_headway_s) == (1, 4.0)


def test_the_sweep_files_scenario_table_changes_the_base_scenario(tmp_path: Path) -> None:
    f = tmp_path / "s.toml"
    base = f'[sweep]\nbase_config = "{CONFIG_DIR / "paper.toml"}"\n'
    f.write_text(base + '[scenario.sumo]\nmirror_lot = true\n[scenario.arrivals]\nvehicles = 12\n')
    cfg = load_sweep_config(f).load_base()
    assert cfg.sumo.mirror_lot is True and cfg.arrivals.vehicles == 12
    assert load_config(CONFIG_DIR / "paper.toml").sumo.mirror_lot is False   # the file itself is unchanged
    f.write_text(base + '[scenario.sumo]\nmirror_lots = false\n')
    with pytest.raises(SweepError, match=r"\[scenario\] of the sweep: unknown key 'sumo.mirror_lots'"):
        load_sweep_config(f).load_base()
    f.write_text(base + '[scenario]\nsumo = 3\n')
    with pytest.raises(SweepError, match="scenario.sumo must be a table of settings, got 3"):
        load_sweep_config(f)


def test_sweep_without_config_uses_the_paper_sweep(tmp_path: Path) -> None:
    parser = argparse.ArgumentParser(prog="fleetpark")
    commands.register(parser.add_subparsers(dest="command", required=True))
    args = parser.parse_args(["sweep", "--out", str(tmp_path / "s")])
    assert args.config == CONFIG_DIR / "paper_sweep.toml" and args.config.is_file()
    assert load_sweep_config(args.config).grid == load_sweep_config(CONFIG_DIR / "paper_sweep.toml").grid


@pytest.mark.sumo
def test_sweep_with_flags_alone_runs_the_paper_scenario(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "s"
    code = cli_main(["sweep", "--out", str(out), "--policies", "is", "--dp", "4", "--headways", "2", "--lanes", "1",
                     "--runs", "1", "--workers", "1", "--no-progress"])
    assert code == 0, capsys.readouterr().err
    df = read_results(out)
    assert list(df["setting_key"]) == ["is-dp4-1L-h2-per_step"] and list(df["status"]) == ["ok"]
    assert df["n_parked"].iloc[0] == 48


def test_the_day_sweep_crosses_its_axes_into_the_run_configs() -> None:
    sweep = load_sweep_config(CONFIG_DIR / "day_sweep.toml")
    base = sweep.load_base()
    settings = sweep.grid.settings()
    assert len(settings) == 3 * 2 * 2 * 2   # policies x lanes x peak rates x mean stays
    assert len({s.key for s in settings}) == len(settings)
    specs = sweep.grid.run_specs(base)
    seen = {(tuple(s.config().demand.rates_per_h), s.config().demand.stay_mean_s) for s in specs}
    assert seen == {((40.0, 70.0, 40.0, 30.0), 1800.0), ((40.0, 70.0, 40.0, 30.0), 3600.0),
                    ((40.0, 110.0, 40.0, 30.0), 1800.0), ((40.0, 110.0, 40.0, 30.0), 3600.0)}
    one = next(s for s in specs if "rates_per_h40_110_40_30-stay_mean_s3600" in s.key)
    assert one.config().demand.rates_per_h[1] == 110.0 and one.config().policy.name == one.setting.policy.value
    from fleetpark_cosim.sweep.rows import base_row
    assert base_row(one)["axes"] == '{"demand.rates_per_h": [40.0, 110.0, 40.0, 30.0], "demand.stay_mean_s": 3600.0}'
    assert "axes" in sweep.grid.to_dict() and "axes" not in SweepGrid().to_dict()


@pytest.mark.parametrize("axes, message", [
    ({"demand.stay_mean_s": [-1.0]}, r"axes: demand.stay_mean_s: must be positive, got -1"),
    ({"stay_mean_s": [60.0]}, r"axes: 'stay_mean_s' is not 'section.field'"),
    ({"policy.dp": [1, 2]}, r"axes: 'policy.dp' is a grid list of its own \(dp\)"),
    ({"demand.stay_mean_s": []}, r"axes.demand.stay_mean_s: the list is empty"),
])
def test_bad_axes_name_the_value(axes, message) -> None:
    base = load_config(CONFIG_DIR / "day.toml")
    with pytest.raises(SweepError, match=message):
        SweepGrid.from_dict({"axes": axes}).run_specs(base)


def test_a_day_sweep_refuses_sumos_own_parking() -> None:
    base = load_config(CONFIG_DIR / "day.toml")
    with pytest.raises(SweepError, match="policies: sumo"):
        SweepGrid.from_dict({"policies": ["is", "sumo"], "dp": [4]}).run_specs(base)
