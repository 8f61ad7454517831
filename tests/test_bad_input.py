"""Every bad input through the real command line: one line on stderr naming the value, exit code 2,
and nothing simulated or written first."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator
from pathlib import Path

import pytest
from paper_config import paper_config

from fleetpark_cosim import run as run_module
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
    monkeypatch.setattr(run_module, "run_scenario", refuse)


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


def _sweep_file(folder: Path, base: Path, axes: str = "") -> Path:
    """A sweep of four short runs (IS and SUMO's parking) of `base`, in folder."""
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "sweep.toml"
    path.write_text(f'[sweep]\nbase_config = "{base}"\n\n[grid]\npolicies = ["is", "sumo"]\nheadways_s = [2.0]\n'
                    f'lanes = [1]\ndp = [4]\nruns = 2\n{axes}')
    return path


def test_a_sweep_refuses_the_base_scenario_a_run_refuses_with_the_same_line(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    base = paper_config(tmp_path, ("sigma = 0.0", "sigma = 5"))
    run_line = _error_line(["run", "--config", str(base), "--out", str(tmp_path / "run")], capsys)
    assert run_line == "fleetpark: error: sumo.sigma: must be in [0, 1], got 5.0"
    line = _error_line(["sweep", "--config", str(_sweep_file(tmp_path, base)), "--out", str(tmp_path / "s")],
                       capsys)
    assert line == "fleetpark: error: base_config: sumo.sigma: must be in [0, 1], got 5.0"
    assert not (tmp_path / "run").exists() and not (tmp_path / "s").exists()


def test_a_sweep_refuses_a_setting_a_run_refuses(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    sweep = _sweep_file(tmp_path, DEFAULT_CONFIG, '\n[grid.axes]\n"sumo.sigma" = [0.5, 5.0]\n')
    line = _error_line(["sweep", "--config", str(sweep), "--out", str(tmp_path / "s")], capsys)
    assert line == "fleetpark: error: axes: sumo.sigma: must be in [0, 1], got 5.0"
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


# --------------------------------------------------------------------------- caught before anything is written

def _refused(argv: list[str], tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> str:
    """The one line of a run refused with code 2 that left nothing in its --out folder's place."""
    out = tmp_path / "out"
    line = _error_line([*argv, "--out", str(out)], capsys)
    assert not out.exists() and not list(tmp_path.glob(".out*")), sorted(p.name for p in tmp_path.iterdir())
    return line


LIBRARY = f'library = "{PROJECT_ROOT}/maneuver_library/paper.json"'


@pytest.mark.parametrize("old, new, message", [
    # a lot, a grid, a demand or a run length that cannot be simulated in reasonable memory and time
    ("columns = 22", "columns = 10000000", "lot.aisles[0].columns: 10000000 is more than the 1000 columns"),
    ("cell_m = 1.0", "cell_m = 1e-6", "grid.cell_m: a 87000000 x 32000000 grid of 1e-06 m cells"),
    ("footprint_ds_m = 0.1", "footprint_ds_m = 1e-7", "more than the 1e+09 (about 1.5 GB) a run may hold"),
    ("max_sim_time_s = 3600.0", "max_sim_time_s = 1e9",
     "timing.max_sim_time_s: 1e+09 s is more than 1,000,000 steps of timing.dt_s = 0.1 s"),
    # values that cannot make sense
    ("approach_length_m = 400.0", "approach_length_m = 1e30",
     "lot.approach_length_m: 1e+30 m is longer than the 10000 m a straight road"),
    ("exit_length_m = 60.0", "exit_length_m = 20000.0", "lot.exit_length_m: 20000 m is longer than the 10000 m"),
    ("dt_s = 0.1", "dt_s = 1e6", "timing.dt_s: 1e+06 s is longer than SUMO's driver reaction time tau (1 s)"),
    ("dt_s = 0.1", "dt_s = 0.2",
     "timing.dt_s: 0.2 s is longer than the 0.1 s per sample of timing.playback = \"per_step\""),
    ('dt_s = 0.1\nv_ref_mps = 4.0\nplayback = "per_step"', 'dt_s = 0.5\nv_ref_mps = 4.0\nplayback = "physical"',
     "timing.dt_s: 0.5 s is longer than the maneuver library's shortest sample time (0.292 s)"),
    ("build_processes = 2", "build_processes = 0", "maneuvers.build_processes: must be at least 1, got 0"),
    # the values themselves, not a library that does not match them
    ("safety_distance_m = 0.05", "safety_distance_m = -1", "maneuvers.safety_distance_m: must be >= 0, got -1"),
    ("min_samples = 50", "min_samples = 100", "maneuvers.min_samples: 100 is more than maneuvers.max_samples (66)"),
    ("sigma = 0.0", "sigma = 2", "sumo.sigma: must be in [0, 1], got 2.0"),
    ('name = "is"', 'name = "no_such_module:factory"', "policy.name: cannot import 'no_such_module'"),
    ('rows = ["left", "right"]', "rows = []",
     "lot.initially_free: 48 is not in [1, 40]: the aisles have 0 ('near', rows = []) + 44 ('far') spots"),
])
def test_a_bad_setting_is_refused_before_the_run_folder(tmp_path: Path, old: str, new: str, message: str,
                                                        capsys: pytest.CaptureFixture[str]) -> None:
    line = _refused(["run", "--config", str(paper_config(tmp_path, (old, new)))], tmp_path, capsys)
    assert message in line


@pytest.mark.parametrize("content, message", [
    (None, "maneuver library not found: {lib}; run `fleetpark maneuvers build`"),
    ("folder", "{lib} is a folder, not a maneuver library"),
    ("[]", "{lib}: holds [], not a maneuver library"),
    (b"\xff\xfe{}", "{lib} is not UTF-8 text (byte 0xff at offset 0)"),
    ("exits", "{lib}: built for geometry"),
])
def test_every_library_problem_is_refused_before_the_run_folder(tmp_path: Path, content, message: str,
                                                                 capsys: pytest.CaptureFixture[str]) -> None:
    lib = tmp_path / "lib.json"
    if content == "folder":
        lib.mkdir()
    elif content == "exits":  # a library of other maneuvers
        lib.write_bytes((PROJECT_ROOT / "maneuver_library" / "paper_exits.json").read_bytes())
    elif isinstance(content, bytes):
        lib.write_bytes(content)
    elif content is not None:
        lib.write_text(content)
    config = paper_config(tmp_path, (LIBRARY, f'library = "{lib}"'))
    assert message.format(lib=lib) in _refused(["run", "--config", str(config)], tmp_path, capsys)


def test_a_net_dir_that_is_a_file(tmp_path: Path, a_file: Path, capsys: pytest.CaptureFixture[str]) -> None:
    config = paper_config(tmp_path, (f'net_dir = "{PROJECT_ROOT}/sumo_net"', f'net_dir = "{a_file}"'))
    line = _refused(["run", "--config", str(config)], tmp_path, capsys)
    assert f"sumo.net_dir: {a_file} is a file, not a folder" in line
    config = paper_config(tmp_path, (f'net_dir = "{PROJECT_ROOT}/sumo_net"', f'net_dir = "{a_file}/net"'))
    line = _refused(["run", "--config", str(config)], tmp_path, capsys)
    assert f"sumo.net_dir: {a_file}/net is below the file {a_file}, not a folder" in line


@pytest.mark.parametrize("make, message", [
    (lambda p: p.mkdir(), "{p} is a folder, not a config file"),
    (lambda p: p.write_bytes(b'[run]\nseed = 1 # \xe9t\xe9\n'), "{p} is not UTF-8 text (byte 0xe9 at offset 17)"),
    (lambda p: None, "config file not found: {p}"),
])
def test_a_config_that_cannot_be_read(tmp_path: Path, make, message: str, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "c.toml"
    make(path)
    assert message.format(p=path) in _refused(["run", "--config", str(path)], tmp_path, capsys)


def test_a_base_config_that_is_a_folder(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "base.toml").mkdir()
    sweep = tmp_path / "sweep.toml"
    sweep.write_text('[sweep]\nbase_config = "base.toml"\n')
    out = tmp_path / "s"
    line = _error_line(["sweep", "--config", str(sweep), "--out", str(out)], capsys)
    assert f"base_config: {tmp_path / 'base.toml'} is a folder, not a config file" in line and not out.exists()


@pytest.mark.skipif(os.geteuid() == 0, reason="root reads a file whatever its permission bits (chmod 000): "
                                              "the folder and UTF-8 cases above stand for it")
def test_unreadable_config_stays_and_library(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    lib = tmp_path / "lib.json"
    lib.write_bytes((PROJECT_ROOT / "maneuver_library" / "paper.json").read_bytes())
    config = paper_config(tmp_path, (LIBRARY, f'library = "{lib}"'))
    for path, needle in ((lib, f"cannot read {lib} (Permission denied)"),
                         (config, f"cannot read {config} (Permission denied)")):
        path.chmod(0)
        try:
            assert needle in _refused(["run", "--config", str(config)], tmp_path, capsys)
        finally:
            path.chmod(0o644)
    stays = tmp_path / "stays.csv"
    stays.write_text("vehicle_id,stay_s\nv000,60\n")
    stays.chmod(0)
    day = _day_config(tmp_path, 'stay = "lognormal"', f'stay = "csv"\nstay_csv = "{stays}"')
    assert f"demand.stay_csv: cannot read {stays} (Permission denied)" in _refused(["run", "--config", str(day)],
                                                                                   tmp_path, capsys)


@pytest.mark.parametrize("stays, message", [
    (None, "demand.stay_csv: {p} is a folder, not a CSV file"),
    ("vehicle_id,stay_s\n", "demand.stay_csv: {p} has no stays (its header alone)"),
    (b"vehicle_id,stay_s\nv000,6\xb00\n", "demand.stay_csv: {p} is not UTF-8 text (byte 0xb0 at offset 24)"),
])
def test_a_stays_csv_of_a_day_is_refused_before_the_run_folder(tmp_path: Path, stays, message: str,
                                                               capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "stays.csv"
    if stays is None:
        path.mkdir()
    elif isinstance(stays, bytes):
        path.write_bytes(stays)
    else:
        path.write_text(stays)
    # the day's rate profile: how many vehicles arrive is known only when they are drawn
    config = _day_config(tmp_path, 'stay = "lognormal"', f'stay = "csv"\nstay_csv = "{path}"')
    assert message.format(p=path) in _refused(["run", "--config", str(config)], tmp_path, capsys)


def test_a_day_with_demand_beyond_any_run(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    config = _day_config(tmp_path, "rates_per_h = [40.0, 70.0", "rates_per_h = [1e12, 70.0")
    line = _refused(["run", "--config", str(config)], tmp_path, capsys)
    assert "demand.rates_per_h: 1e+12 arrivals expected up to demand.end_s (14400 s), more than the 10000" in line


@pytest.mark.parametrize("exits, message", [
    ("none.json", "exit maneuver library not found: {p}; run `fleetpark maneuvers build-exits`"),
    ("folder", "{p} is a folder, not an exit maneuver library"),
    ("paper.json", "{p}: not an exit maneuver library; run `fleetpark maneuvers build-exits`"),
])
def test_a_bad_exit_library_is_refused_before_the_run_folder(tmp_path: Path, exits: str, message: str,
                                                             capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "exits.json"
    if exits == "folder":
        path.mkdir()
    elif exits == "paper.json":
        path.write_bytes((PROJECT_ROOT / "maneuver_library" / "paper.json").read_bytes())
    config = _day_config(tmp_path, f'exit_library = "{PROJECT_ROOT}/maneuver_library/paper_exits.json"',
                         f'exit_library = "{path}"')
    assert message.format(p=path) in _refused(["run", "--config", str(config)], tmp_path, capsys)


def _closed_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_connect_to_no_viewer_or_to_no_address(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    port = _closed_port()
    url = f"rerun+http://127.0.0.1:{port}/proxy"
    line = _refused(["run", "--connect", url], tmp_path, capsys)
    assert f"--connect: no Rerun viewer at {url} (127.0.0.1:{port}: Connection refused)" in line
    line = _refused(["run", "--connect", "http://127.0.0.1:9876"], tmp_path, capsys)
    assert "--connect: 'http://127.0.0.1:9876' is not a Rerun address" in line


def test_spawn_without_a_display_or_a_viewer(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    from fleetpark_cosim.recording import target

    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    monkeypatch.setattr(target.sys, "platform", "linux")
    assert "--spawn: no display to open the Rerun viewer on" in _refused(["run", "--spawn"], tmp_path, capsys)
    monkeypatch.setattr(target, "rerun_executable", lambda: None)
    assert "--spawn: no Rerun viewer installed" in _refused(["run", "--spawn"], tmp_path, capsys)


def test_run_out_empty(capsys: pytest.CaptureFixture[str]) -> None:
    assert "--out: '' names no folder" in _error_line(["run", "--out", ""], capsys)


def test_run_out_holding_other_files_is_not_replaced(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep me\n")
    line = _error_line(["run", "--out", str(mine)], capsys)
    assert f"--out: {mine} holds files but no run (summary.json)" in line
    assert [p.name for p in mine.iterdir()] == ["notes.txt"] and len(list(tmp_path.iterdir())) == 1


@pytest.mark.parametrize("command, kind", [("check", "maneuver library"), ("check-exits", "exit maneuver library")])
def test_a_check_of_a_missing_auto_library_builds_nothing(tmp_path: Path, command: str, kind: str,
                                                          capsys: pytest.CaptureFixture[str]) -> None:
    cache = tmp_path / "cache"
    library = 'library = "auto"' if command == "check" else LIBRARY
    config = _day_config(tmp_path, LIBRARY, f'{library}\ncache_dir = "{cache}"')
    if command == "check-exits":
        exits = f'exit_library = "{PROJECT_ROOT}/maneuver_library/paper_exits.json"'
        config.write_text(config.read_text().replace(exits, 'exit_library = "auto"'))
    line = _error_line(["maneuvers", command, "--config", str(config)], capsys)
    build = command.replace("check", "build")
    assert f"{kind} not found: {cache}/" in line and f"`fleetpark maneuvers {build}`" in line
    assert not cache.exists()
