"""The README picture: drawn from a run folder at its busiest moment."""

from __future__ import annotations

import matplotlib.image as mpimg
import pandas as pd
import pytest

from fleetpark_cosim.config import load_config
from fleetpark_cosim.layout import build_lot
from fleetpark_cosim.paths import DEFAULT_CONFIG
from fleetpark_cosim.recording import RecordingError
from fleetpark_cosim.recording.from_run import load_run_folder
from fleetpark_cosim.recording.snapshot import busiest_time, draw_snapshot
from fleetpark_cosim.recording.synthetic import synthetic_run, write_run_folder


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    cfg = load_config(DEFAULT_CONFIG)
    run = synthetic_run(cfg, build_lot(cfg.lot), 5, 300, seed=2, headway_s=1.5)
    return write_run_folder(run, cfg, tmp_path_factory.mktemp("snap") / "run")


def test_busiest_time_has_the_most_vehicles_in_the_lot(run_dir):
    traj = pd.read_parquet(run_dir / "trajectories.parquet")
    in_lot = traj[traj["mode"].isin(["queuing", "maneuvering"])].groupby("t_s").size()
    t = busiest_time(load_run_folder(run_dir))
    assert in_lot[t] == in_lot.max()


def test_draw_snapshot_writes_a_png(run_dir, tmp_path):
    out = draw_snapshot(run_dir, None, tmp_path / "lot.png")
    img = mpimg.imread(out)
    assert img.shape[0] > 300 and img.shape[1] > 600
    with pytest.raises(RecordingError, match="9999"):
        draw_snapshot(run_dir, 9999.0, tmp_path / "late.png")
