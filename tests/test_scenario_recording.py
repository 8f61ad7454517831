"""A recording of a run inside the town shows the town's streets and its own traffic, in the lot's frame."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from rerun.chunk import RrdReader

from fleetpark_cosim.config import load_config
from fleetpark_cosim.run import run_scenario
from fleetpark_cosim.paths import CONFIG_DIR
from fleetpark_cosim.recording import RecordingTarget

pytestmark = pytest.mark.sumo


def _distance_to_polylines(points: np.ndarray, lines: list[np.ndarray]) -> np.ndarray:
    best = np.full(len(points), np.inf)
    for line in lines:
        a, b = line[:-1], line[1:]
        d = b - a
        n = np.maximum((d * d).sum(1), 1e-12)
        t = np.clip(((points[:, None, :] - a[None]) * d[None]).sum(-1) / n[None], 0.0, 1.0)
        near = a[None] + t[..., None] * d[None]
        best = np.minimum(best, np.linalg.norm(points[:, None, :] - near, axis=-1).min(1))
    return best


def test_the_recording_shows_the_streets_and_the_background_where_they_are(tmp_path: Path) -> None:
    cfg = load_config(CONFIG_DIR / "town.toml").with_overrides(arrivals={"vehicles": 12},
                                                               scenario={"compare_no_fleet": False})
    rrd = tmp_path / "run" / "recording.rrd"
    summary = run_scenario(cfg, tmp_path / "run", record=RecordingTarget(path=rrd))
    assert summary["results"]["n_parked"] == 12
    streets, background = [], []
    for chunk in RrdReader(rrd).stream():
        batch = chunk.to_record_batch()
        if chunk.entity_path == "/lot/streets" and chunk.is_static:
            streets = [np.array(s, dtype=float) for s in batch.column("LineStrips2D:strips")[0].as_py()]
        elif chunk.entity_path == "/lot/background" and "Points2D:positions" in batch.schema.names:
            for row in batch.column("Points2D:positions").to_pylist():
                background.extend(row or [])
    assert len(streets) > 40                  # every lane of the town's 48 streets and the access roads
    points = np.array(background, dtype=float)
    assert len(points) > 10000               # the town's vehicles over the run
    # in the lot's frame: the town's junction A0 at (0, 0) of the network lies at -placement
    frame = summary["settings"]["scenario"]["placement"]
    corner = np.array([-frame[0], -frame[1]])
    assert _distance_to_polylines(corner[None], streets)[0] < 5.0
    # every vehicle shown is on a street: on a lane's centre line, or crossing a junction (its
    # lanes end at the junction's edge, 7.2 m from its centre)
    sample = points[:: max(1, len(points) // 2000)]
    off = _distance_to_polylines(sample, streets)
    assert np.median(off) < 0.01 and off.max() < 12.0


def test_a_recording_rebuilt_from_the_run_folder_shows_the_same_streets(tmp_path: Path) -> None:
    from fleetpark_cosim.recording.from_run import record_run_dir

    cfg = load_config(CONFIG_DIR / "town.toml").with_overrides(arrivals={"vehicles": 6},
                                                               scenario={"compare_no_fleet": False})
    live = tmp_path / "run" / "recording.rrd"
    run_scenario(cfg, tmp_path / "run", record=RecordingTarget(path=live))
    rebuilt = record_run_dir(tmp_path / "run", tmp_path / "rebuilt.rrd")

    def streets(path: Path) -> list:
        return [chunk.to_record_batch().column("LineStrips2D:strips")[0].as_py()
                for chunk in RrdReader(path).stream() if chunk.entity_path == "/lot/streets" and chunk.is_static]

    assert len(streets(live)) == 1 and streets(rebuilt) == streets(live)


def test_the_recording_of_two_lots_shows_each_lot_where_it_lies(tmp_path: Path) -> None:
    """configs/town_two_lots.toml recorded: each lot's vehicles, grid, spots and series under its own
    paths, the further lot placed in the first lot's frame where the network has it; the streets
    and the background once, without either lot's fleet."""
    import pandas as pd

    from fleetpark_cosim.recording import readback, style

    cfg = load_config(CONFIG_DIR / "town_two_lots.toml").with_overrides(arrivals={"vehicles": 12},
                                                                        scenario={"compare_no_fleet": False})
    out = tmp_path / "run"
    rrd = out / "recording.rrd"
    summary = run_scenario(cfg, out, record=RecordingTarget(path=rrd))
    east = style.EntityPaths.of_lot("east")
    for paths, folder in ((style.MAIN_LOT, out), (east, out / "lots" / "east")):
        vehicles = pd.read_csv(folder / "vehicles.csv")
        shown = readback.vehicle_poses(rrd, paths)
        assert sorted(shown["vehicle_id"].unique()) == sorted(vehicles["vehicle_id"]), folder
        t, parked = readback.series(rrd, paths.stat_parked)
        assert parked[-1] == vehicles["parked_s"].notna().sum() == 6, folder
        # the vehicles in their own lot's frame: inside that lot's bounds or on its approach
        traj = pd.read_parquet(folder / "trajectories.parquet")
        inside = shown.merge(traj[traj["mode"] != "outside"][["t_s", "vehicle_id"]].drop_duplicates(),
                             on=["t_s", "vehicle_id"])
        assert len(inside) > 100 and inside["y"].between(-5.0, 60.0).all(), folder
    static = readback.entity_paths(rrd, static=True)
    assert {"/lot/streets", "/lot/background", "/lot/lots/east/spots", "/lot/lots/east/walls"} <= static
    assert not any(p.startswith("/lot/lots/east/streets") or p.startswith("/lot/lots/east/background")
                   for p in static | readback.entity_paths(rrd, static=False))
    # the further lot's frame in the first's: its placement in the network seen from the first lot
    x0, y0, r0 = summary["settings"]["scenario"]["placement"]
    x1, y1, r1 = json.loads((out / "lots" / "east" / "summary.json").read_text())["settings"]["scenario"]["placement"]
    assert r0 == r1 == 0.0
    translation = None
    for chunk in RrdReader(rrd).stream():
        if chunk.entity_path == "/lot/lots/east" and chunk.is_static:
            translation = chunk.to_record_batch().column("Transform3D:translation").to_pylist()[0][0]
    assert translation == pytest.approx([x1 - x0, y1 - y0, 0.0])
    background = []
    for chunk in RrdReader(rrd).stream():
        batch = chunk.to_record_batch()
        if chunk.entity_path == "/lot/background" and "Points2D:positions" in batch.schema.names:
            for row in batch.column("Points2D:positions").to_pylist():
                background.extend(row or [])
    points = np.array(background, dtype=float)
    # no vehicle of either fleet among the background points: none inside either lot's bounds
    for dx, dy in ((0.0, 0.0), (x1 - x0, y1 - y0)):
        b = _lot_bounds(cfg)
        inside = ((points[:, 0] > b[0] + dx) & (points[:, 0] < b[1] + dx) & (points[:, 1] > b[2] + dy)
                  & (points[:, 1] < b[3] + dy))
        assert not inside.any()
    assert len(points) > 1000


def _lot_bounds(cfg) -> tuple[float, float, float, float]:
    from fleetpark_cosim.context import context_for

    b = context_for(cfg).lot.bounds
    return b.x_min, b.x_max, b.y_min, b.y_max
