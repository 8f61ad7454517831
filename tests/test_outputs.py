"""The run folder's grid buffer: batches of any size, including none, give one complete occupancy.npz."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from fleetpark_cosim.capture import LAYERS, StepCapture
from fleetpark_cosim.config import load_config
from fleetpark_cosim.grid import Grid
from fleetpark_cosim.layout import LaneId, build_lot
from fleetpark_cosim.outputs import OccupancyBuffer
from fleetpark_cosim.paths import DEFAULT_CONFIG


def _capture_and_buffer() -> tuple[StepCapture, OccupancyBuffer, Grid]:
    cfg = load_config(DEFAULT_CONFIG)
    lot = build_lot(cfg.lot)
    grid = Grid.for_lot(lot, cfg.grid.cell_m)
    cap = StepCapture(grid, cfg.vehicle.shape, {lane: lot.lane(lane) for lane in LaneId}, 0.0)
    return cap, OccupancyBuffer(grid.origin_x, grid.origin_y, grid.cell_m, grid.nx, grid.ny), grid


def test_empty_batches_add_nothing_and_the_file_holds_the_other_steps(tmp_path: Path) -> None:
    cap, buf, grid = _capture_and_buffer()
    buf.add(cap.take())                       # a run that ended on a batch boundary: zero steps
    cap.step(0.1, (0b101, 0b110, 0b1), 0, 0, 0)
    buf.add(cap.take())
    cap.step(0.2, (0, 0, 0), 0, 0, 1, loop_step=False)  # only the t + dt entry of a parked vehicle
    buf.add(cap.take())
    buf.add(cap.take())
    buf.write(tmp_path / "occupancy.npz")
    z = np.load(tmp_path / "occupancy.npz")
    assert z["t_s"].tolist() == [0.1]
    n_cells = grid.nx * grid.ny
    unpacked = {name: np.unpackbits(z[name], axis=-1, count=n_cells) for name in LAYERS}
    assert np.flatnonzero(unpacked["bodies"][0]).tolist() == [0, 2]
    assert np.flatnonzero(unpacked["reach"][0]).tolist() == [1, 2]
    assert np.flatnonzero(unpacked["reserved"][0]).tolist() == [0]


def test_a_buffer_given_only_empty_batches_writes_zero_steps(tmp_path: Path) -> None:
    cap, buf, grid = _capture_and_buffer()
    buf.add(cap.take())
    buf.write(tmp_path / "occupancy.npz")
    z = np.load(tmp_path / "occupancy.npz")
    assert z["t_s"].shape == (0,)
    assert z["bodies"].shape == (0, (grid.nx * grid.ny + 7) // 8)
