"""`replay` and `record` subcommands, run through an argparse parser as the CLI builds it."""

from __future__ import annotations

import argparse
from pathlib import Path

import pytest

from fleetpark_cosim.config import load_config
from fleetpark_cosim.layout import build_lot
from fleetpark_cosim.paths import DEFAULT_CONFIG
from fleetpark_cosim.recording import RecordingError, commands, readback
from fleetpark_cosim.recording.synthetic import synthetic_run, write_run_folder


def parse(argv: list[str]) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="fleetpark")
    commands.register(parser.add_subparsers(dest="command", required=True))
    return parser.parse_args(argv)


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory) -> Path:
    cfg = load_config(DEFAULT_CONFIG)
    run = synthetic_run(cfg, build_lot(cfg.lot), 2, 200, seed=1)
    return write_run_folder(run, cfg, tmp_path_factory.mktemp("cli") / "run")


def test_record_writes_the_given_file(run_dir, tmp_path, capsys):
    out = tmp_path / "r.rrd"
    args = parse(["record", str(run_dir), "--out", str(out)])
    assert args.func(args) == 0
    assert capsys.readouterr().out.strip() == str(out)
    assert set(readback.vehicle_poses(out)["vehicle_id"]) == {"v0", "v1"}


def test_replay_without_display_says_how_to_open(run_dir, monkeypatch, capsys):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    args = parse(["replay", str(run_dir)])
    assert args.func(args) == 0
    rrd = run_dir / "recording.rrd"
    assert rrd.is_file()  # built from the run folder because it had none
    assert f"rerun {rrd}" in capsys.readouterr().out


def test_replay_rejects_other_paths(tmp_path):
    bad = tmp_path / "notes.txt"
    bad.write_text("x")
    args = parse(["replay", str(bad)])
    with pytest.raises(RecordingError, match="notes.txt is neither"):
        args.func(args)
