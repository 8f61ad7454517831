"""Every bad input through the real command line: one line on stderr naming the value, exit code 2,
and nothing simulated or written first."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator
from pathlib import Path

import pytest

from fleetpark_cosim import cosim
from fleetpark_cosim.cli import main
from fleetpark_cosim.config import load_config
from fleetpark_cosim.layout import build_lot
from fleetpark_cosim.paths import CONFIG_DIR, DEFAULT_CONFIG, PROJECT_ROOT
from fleetpark_cosim.recording.synthetic import synthetic_run, write_run_folder
from fleetpark_cosim.sweep.store import ResultsStore

SWEEP = str(CONFIG_DIR / "paper_sweep.toml")


def _error_line(argv: list[str], capsys: pytest.CaptureFixture[str]) -> str:
    """The one stderr line of a command that must exit with code 2."""
    code = main(argv)
    err = capsys.readouterr().err
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("fleetpark: error: "), err
    return lines[0]


@pytest.fixture(autouse=True)
def no_simulation(monkeypatch: pytest.MonkeyPatch) -> None:
    """A bad input is refused before any run starts."""
    def refuse(*args, **kwargs):
        raise AssertionError("a run started despite the bad input")
    monkeypatch.setattr(cosim, "run_scenario", refuse)


@pytest.fixture
def a_file(tmp_path: Path) -> Path:
    path = tmp_path / "notes.txt"
    path.write_text("not a folder\n")
    return path


@pytest.fixture
def read_only_dir(tmp_path: Path) -> Iterator[Path]:
    """A folder no file can be created in: permission bits for a user, a kernel folder for root
    (whom permission bits do not stop)."""
    if os.geteuid() != 0:
        path = tmp_path / "ro"
        path.mkdir()
        path.chmod(0o555)
        yield path
        path.chmod(0o755)
        return
    path = Path("/sys")
    try:
        tempfile.NamedTemporaryFile(dir=path).close()
    except OSError:
        yield path
        return
    pytest.skip("no read-only folder for root on this machine")


@pytest.mark.parametrize("seed", ["-1", "9223372036854775808", "99999999999999999999999"])
def test_a_seed_outside_the_documented_range(seed: str, capsys: pytest.CaptureFixture[str]) -> None:
    line = _error_line(["run", "--seed", seed], capsys)
    assert f"run.seed: {seed} is not in [0, 2**63 - 1]" in line


@pytest.mark.parametrize("headway, shown", [("1e308", "1e+308"), ("1e6", "1e+06"), ("3600.5", "3600.5")])
def test_a_mean_headway_longer_than_the_time_limit(headway: str, shown: str,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    line = _error_line(["run", "--headway", headway], capsys)
    assert f"arrivals.mean_headway_s: {shown} s is longer than timing.max_sim_time_s (3600 s)" in line


def test_run_out_naming_a_file(a_file: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert f"--out: {a_file} is a file, not a folder" in _error_line(["run", "--out", str(a_file)], capsys)
    line = _error_line(["run", "--out", str(a_file / "run")], capsys)
    assert f"--out: cannot write to {a_file / 'run'}" in line


def test_run_out_in_a_read_only_folder(read_only_dir: Path, capsys: pytest.CaptureFixture[str]) -> None:
    for out in (read_only_dir, read_only_dir / "run"):
        assert f"--out: cannot write to {out} (" in _error_line(["run", "--out", str(out)], capsys)


def test_maneuvers_export_into_a_file_or_a_read_only_folder(a_file: Path, read_only_dir: Path,
                                                            capsys: pytest.CaptureFixture[str]) -> None:
    line = _error_line(["maneuvers", "export", str(a_file)], capsys)
    assert f"OUT_DIR: {a_file} is a file, not a folder" in line
    line = _error_line(["maneuvers", "export", str(read_only_dir)], capsys)
    assert f"OUT_DIR: cannot write to {read_only_dir} (" in line


def test_sweep_out_naming_a_file_or_a_read_only_folder(a_file: Path, read_only_dir: Path,
                                                       capsys: pytest.CaptureFixture[str]) -> None:
    line = _error_line(["sweep", "--config", SWEEP, "--out", str(a_file)], capsys)
    assert f"--out: {a_file} is a file, not a folder" in line
    line = _error_line(["sweep", "--config", SWEEP, "--out", str(read_only_dir / "s")], capsys)
    assert f"--out: cannot write to {read_only_dir / 's'} (" in line


def test_sweep_seed_and_headway_out_of_range(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "s"
    line = _error_line(["sweep", "--config", SWEEP, "--out", str(out), "--seed", str(2**63)], capsys)
    assert f"seed: {2**63} is not in [0, 2**63 - 1]" in line
    line = _error_line(["sweep", "--config", SWEEP, "--out", str(out), "--headways", "2,1e6"], capsys)
    assert "arrivals.mean_headway_s: 1e+06 s is longer than timing.max_sim_time_s" in line
    assert not out.exists()


def test_sweep_out_empty_writes_nothing_into_the_current_folder(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                               capsys: pytest.CaptureFixture[str]) -> None:
    sweep = _sweep_file(tmp_path / "config", DEFAULT_CONFIG)
    (tmp_path / "here").mkdir()
    monkeypatch.chdir(tmp_path / "here")
    line = _error_line(["sweep", "--config", str(sweep), "--out", ""], capsys)
    assert "--out: an empty path names no folder" in line
    assert list((tmp_path / "here").iterdir()) == []


@pytest.fixture
def closed_port() -> Iterator[int]:
    """A local port bound by nobody's server: a connection to it is refused at once."""
    import socket

    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))  # bound, never listening: nothing else gets the port meanwhile
        yield sock.getsockname()[1]


@pytest.mark.parametrize("address, message", [
    ("tcp://127.0.0.1:{port}", "cannot connect (Connection refused)"),
    ("garbage", "not a scheduler address (missing port number in address 'garbage')"),
    ("tcp://no-such-host.invalid:8786", "cannot connect ("),
])
def test_sweep_scheduler_with_no_scheduler_there_writes_nothing(address: str, message: str, closed_port: int,
                                                                tmp_path: Path,
                                                                capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("dask.distributed")
    address = address.format(port=closed_port)
    out = tmp_path / "s"
    line = _error_line(["sweep", "--config", SWEEP, "--out", str(out), "--scheduler", address], capsys)
    assert f"--scheduler {address}: {message}" in line
    assert not out.exists()


def _paper_config(tmp_path: Path, old: str, new: str) -> Path:
    """configs/paper.toml with one setting replaced (paths made absolute), in tmp_path."""
    text = DEFAULT_CONFIG.read_text().replace('"../', f'"{PROJECT_ROOT}/')
    assert old in text
    path = tmp_path / "paper.toml"
    path.write_text(text.replace(old, new))
    return path


def _sweep_file(folder: Path, base: Path, axes: str = "") -> Path:
    """A sweep of four short runs (IS and SUMO's parking) of `base`, in folder."""
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "sweep.toml"
    path.write_text(f'[sweep]\nbase_config = "{base}"\n\n[grid]\npolicies = ["is", "sumo"]\nheadways_s = [2.0]\n'
                    f'lanes = [1]\ndp = [4]\nruns = 2\n{axes}')
    return path


def test_a_sweep_refuses_the_base_scenario_a_run_refuses_with_the_same_line(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    base = _paper_config(tmp_path, "sigma = 0.0", "sigma = 5")
    run_line = _error_line(["run", "--config", str(base), "--out", str(tmp_path / "run")], capsys)
    assert run_line == "fleetpark: error: sumo.sigma: must be in [0, 1], got 5.0"
    line = _error_line(["sweep", "--config", str(_sweep_file(tmp_path, base)), "--out", str(tmp_path / "s")],
                       capsys)
    assert line == "fleetpark: error: base scenario: sumo.sigma: must be in [0, 1], got 5.0"
    assert not (tmp_path / "run").exists() and not (tmp_path / "s").exists()


def test_a_sweep_refuses_a_setting_a_run_refuses(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    sweep = _sweep_file(tmp_path, DEFAULT_CONFIG, '\n[grid.axes]\n"sumo.sigma" = [0.5, 5.0]\n')
    line = _error_line(["sweep", "--config", str(sweep), "--out", str(tmp_path / "s")], capsys)
    assert line.endswith("-sigma5: sumo.sigma: must be in [0, 1], got 5.0")
    assert line.startswith("fleetpark: error: setting ")
    assert not (tmp_path / "s").exists()


@pytest.mark.parametrize("content", ["[]", "null", "3", '"paper"'])
def test_a_library_file_that_holds_no_library(content: str, tmp_path: Path,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    library = tmp_path / "lib.json"
    library.write_text(content + "\n")
    text = DEFAULT_CONFIG.read_text().replace('"../', f'"{PROJECT_ROOT}/')
    text = text.replace(f'library = "{PROJECT_ROOT}/maneuver_library/paper.json"', f'library = "{library}"')
    config = tmp_path / "c.toml"
    config.write_text(text)
    for argv in (["maneuvers", "check", "--config", str(config)],
                 ["maneuvers", "export", str(tmp_path / "out"), "--config", str(config)]):
        line = _error_line(argv, capsys)
        assert f"{library}: holds {content}, not a maneuver library" in line


def test_replay_of_a_file_that_is_not_a_recording(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    fake = tmp_path / "fake.rrd"
    fake.write_text("hello\n")
    line = _error_line(["replay", str(fake)], capsys)
    assert f"replay: {fake} is not a Rerun recording" in line
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    (run_dir / "recording.rrd").write_bytes(b"")
    line = _error_line(["replay", str(run_dir)], capsys)
    assert f"replay: {run_dir / 'recording.rrd'} is not a Rerun recording" in line


@pytest.mark.parametrize("flag", [["--record"], ["--spawn"], ["--connect", "rerun+http://127.0.0.1:9876/proxy"]])
def test_a_recording_of_the_sumo_baseline(flag: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    assert "policy sumo (SUMO's own parking) has no recording" in _error_line(["run", "--policy", "sumo", *flag],
                                                                               capsys)


def test_record_and_report_into_a_file_or_a_read_only_folder(tmp_path: Path, a_file: Path, read_only_dir: Path,
                                                              capsys: pytest.CaptureFixture[str]) -> None:
    cfg = load_config(DEFAULT_CONFIG)
    run_dir = write_run_folder(synthetic_run(cfg, build_lot(cfg.lot), 2, 50, seed=1), cfg, tmp_path / "run")
    line = _error_line(["record", str(run_dir), "--out", str(read_only_dir / "r.rrd")], capsys)
    assert f"--out: cannot write to {read_only_dir} (" in line
    with ResultsStore(tmp_path / "sweep"):
        pass  # an empty results table is enough: the folder is checked first
    for out, needle in ((a_file, f"--out: {a_file} is a file"), (read_only_dir / "rep", "--out: cannot write to")):
        assert needle in _error_line(["report", str(tmp_path / "sweep"), "--out", str(out)], capsys)


def test_a_recording_of_a_baseline_run_folder(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    run_dir = tmp_path / "sumo"
    run_dir.mkdir()
    for name in ("vehicles.csv", "spots.csv", "trajectories.parquet", "events.csv"):
        (run_dir / name).write_text("")
    (run_dir / "summary.json").write_text('{"settings": {"policy": "sumo"}, "results": {}}')
    for command in ("record", "replay"):
        line = _error_line([command, str(run_dir)], capsys)
        assert f"{run_dir}: a run of policy sumo (SUMO's own parking) has no grid layers" in line


def _day_config(tmp_path: Path, old: str, new: str) -> Path:
    """configs/day.toml with one setting replaced (paths made absolute), in tmp_path."""
    text = (CONFIG_DIR / "day.toml").read_text().replace('"../', f'"{PROJECT_ROOT}/')
    assert old in text
    path = tmp_path / "day.toml"
    path.write_text(text.replace(old, new))
    return path


@pytest.mark.parametrize("old, new, message", [
    ("times_s = [0.0, 3600.0, 7200.0, 10800.0]", "times_s = [0.0, 3600.0, 3600.0, 10800.0]",
     "demand.times_s[2]: 3600 s is not after 3600 s (times must increase)"),
    ("times_s = [0.0, 3600.0, 7200.0, 10800.0]", "times_s = [-600.0, 3600.0, 7200.0, 10800.0]",
     "demand.times_s[0]: the first piece must start at 0, got -600"),
    ("rates_per_h = [40.0, 70.0, 40.0, 30.0]", "rates_per_h = [40.0, -70.0, 40.0, 30.0]",
     "demand.rates_per_h[1]: must be >= 0, got -70"),
    ("stay_sigma = 0.5", "stay_sigma = -0.5", "demand.stay_sigma: must be positive, got -0.5"),
    ('stay = "lognormal"', 'stay = "weibull"', "demand.stay: 'weibull' is not one of"),
])
def test_a_bad_day_setting_is_one_line(tmp_path: Path, old: str, new: str, message: str,
                                      capsys: pytest.CaptureFixture[str]) -> None:
    line = _error_line(["run", "--config", str(_day_config(tmp_path, old, new)), "--out", str(tmp_path / "o")], capsys)
    assert message in line


@pytest.mark.parametrize("stays, message", [
    ("vehicle_id,stay_s\nv000,60\nv001,abc\n", "line 3: stay_s 'abc' is not a number"),
    ("vehicle_id,stay_s\nv000,60\nv001,-1\n", "line 3: stay_s '-1' must be a finite number >= 0"),
    ("vehicle_id,stay_s\nv000,60\n", "has no stay for vehicle v001 and 46 more"),
])
def test_a_bad_stays_csv_is_one_line(tmp_path: Path, stays: str, message: str,
                                     capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "stays.csv").write_text(stays)
    config = _day_config(tmp_path, 'profile = "piecewise"', 'profile = "constant"')
    text = config.read_text()
    for line in ("times_s = [0.0, 3600.0, 7200.0, 10800.0]\n", "rates_per_h = [40.0, 70.0, 40.0, 30.0]\n"):
        text = text.replace(line, "")
    config.write_text(text.replace('stay = "lognormal"', f'stay = "csv"\nstay_csv = "{tmp_path / "stays.csv"}"'))
    line = _error_line(["run", "--config", str(config), "--out", str(tmp_path / "o")], capsys)
    assert f"demand.stay_csv: {tmp_path / 'stays.csv'}" in line and message in line


def test_the_sumo_baseline_refuses_a_day(capsys: pytest.CaptureFixture[str]) -> None:
    line = _error_line(["run", "--config", str(CONFIG_DIR / "day.toml"), "--policy", "sumo"], capsys)
    assert "policy.name: 'sumo' (SUMO's own parking, the baseline) models arrivals at a constant rate only" in line


def test_bench_refuses_a_day(capsys: pytest.CaptureFixture[str]) -> None:
    line = _error_line(["bench", "--config", str(CONFIG_DIR / "day.toml")], capsys)
    assert "is a day (a rate profile or vehicles that leave)" in line and "benchmarks/bench_day.py" in line
