"""`fleetpark maneuvers build | check | export` handlers, called through a tiny argparse."""

import argparse

import numpy as np
import pandas as pd
import pytest

from fleetpark_cosim.config import load_config
from fleetpark_cosim.maneuvers import ALL_CASES, LibraryError, ManeuverLibrary
from fleetpark_cosim.maneuvers.commands import register
from fleetpark_cosim.paths import DEFAULT_CONFIG


def _parse(*argv):
    parser = argparse.ArgumentParser()
    register(parser.add_subparsers(dest="command"))
    return parser.parse_args(list(argv))


def test_check_prints_one_row_per_maneuver(capsys):
    args = _parse("maneuvers", "check")
    assert args.func(args) == 0
    out = capsys.readouterr().out.splitlines()
    rows = [line for line in out if line.split() and line.split()[0] in {c.name for c in ALL_CASES}]
    assert len(rows) == 8
    for row in rows:
        name, samples, duration, length, gears, clearance, status = row.split()[:7]
        assert 50 <= int(samples) <= 66 and float(duration) > 0 and float(length) > 0
        assert float(clearance) >= 0 and status == "ok"


def test_export_writes_the_maneuver_frame_samples(tmp_path):
    args = _parse("maneuvers", "export", str(tmp_path / "out"))
    assert args.func(args) == 0
    lib = ManeuverLibrary.load(load_config(DEFAULT_CONFIG))
    for m in lib:
        df = pd.read_csv(tmp_path / "out" / f"{m.case.name}.csv")
        assert list(df.columns) == ["t_s", "x", "y", "heading", "v", "steer", "accel"]
        assert len(df) == m.n_samples
        assert np.allclose(df["x"], m.x, atol=1e-8) and np.allclose(df["heading"], m.heading, atol=1e-8)
        assert df["x"].iloc[0] == pytest.approx(-6.0) and df["x"].iloc[-1] == pytest.approx(0.0, abs=1e-6)


def test_check_without_a_library_is_a_one_line_error(tmp_path):
    text = DEFAULT_CONFIG.read_text().replace('library = "../maneuver_library/paper.json"',
                                              'library = "missing.json"')
    (tmp_path / "c.toml").write_text(text)
    args = _parse("maneuvers", "check", "--config", str(tmp_path / "c.toml"))
    with pytest.raises(LibraryError, match="fleetpark maneuvers build"):
        args.func(args)


@pytest.mark.slow
def test_build_writes_a_library_that_check_accepts(tmp_path, capsys):
    text = DEFAULT_CONFIG.read_text().replace('library = "../maneuver_library/paper.json"',
                                              'library = "built.json"')
    (tmp_path / "c.toml").write_text(text)
    args = _parse("maneuvers", "build", "--config", str(tmp_path / "c.toml"))
    assert args.func(args) == 0
    assert (tmp_path / "built.json").is_file()
    args = _parse("maneuvers", "check", "--config", str(tmp_path / "c.toml"))
    assert args.func(args) == 0
    assert "all checks passed" in capsys.readouterr().out
