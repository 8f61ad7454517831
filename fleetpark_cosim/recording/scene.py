"""The static lot: spot outlines, parked cars, lane centre lines, walls and gates (world frame).

The viewer's 2D views draw y downwards; a y-flip on the LOT entity shows the lot with y up
while every logged value stays in the project's world frame (metres, y up).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import rerun as rr

from ..config import VehicleConfig
from ..geometry import VehicleShape, body_corners
from ..layout import Lot
from . import style

LANE_SAMPLE_M = 0.5  # spacing of the points drawn along lane centre lines


def closed(corners: np.ndarray) -> np.ndarray:
    """Close polygons (..., n, 2) into strips (..., n + 1, 2)."""
    return np.concatenate([corners, corners[..., :1, :]], axis=-2)


def center_shape(vehicle: VehicleConfig) -> VehicleShape:
    """The body rectangle about its centre (the poses in frames and trajectories are body centres)."""
    return VehicleShape(vehicle.length_m / 2.0, vehicle.length_m / 2.0, vehicle.width_m / 2.0)


def spot_states(spots: pd.DataFrame) -> list[style.SpotState]:
    """Spot states at the start of a run, in the table's row order (assignments come with events)."""
    occ = spots["initially_occupied"].astype(str).str.lower().isin(("true", "1"))
    return [style.SpotState.INITIALLY_OCCUPIED if o else style.SpotState.FREE for o in occ]


def spot_colors(states: list[style.SpotState]) -> np.ndarray:
    return np.array([style.SPOT_RGB[s] for s in states], dtype=np.uint8)


def log_scene(rec: rr.RecordingStream, lot: Lot, vehicle: VehicleConfig, spots: pd.DataFrame) -> None:
    """Log everything that does not change during a run (static)."""
    rec.log(style.LOT, rr.Transform3D(mat3x3=np.diag([1.0, -1.0, 1.0])), static=True)
    rect = np.stack([spot_corners(row) for row in spots.itertuples()])
    ids = [str(int(i)) for i in spots["spot_id"]]
    rec.log(style.SPOTS, rr.LineStrips2D(closed(rect), radii=0.06, draw_order=style.ORDER_LOT), static=True)
    rec.log(style.SPOTS, rr.AnyValues(spot_id=ids), static=True)
    occupied = spots[[s is style.SpotState.INITIALLY_OCCUPIED for s in spot_states(spots)]]
    if len(occupied):
        shape = center_shape(vehicle)
        cars = body_corners(occupied["x_center"].to_numpy(float), occupied["y_center"].to_numpy(float),
                            np.full(len(occupied), np.pi / 2), shape)
        rec.log(style.PARKED_CARS, rr.LineStrips2D(closed(cars), radii=0.08, colors=style.PARKED_CAR_RGB,
                                                   draw_order=style.ORDER_LOT), static=True)
    lanes = []
    names = []
    for path in lot.lanes:
        s = np.linspace(0.0, path.length, max(2, int(path.length / LANE_SAMPLE_M) + 1))
        x, y, _ = path.pose_at(s)
        lanes.append(np.stack([x, y], axis=1))
        names.append(f"{lot.lane_name(path.lane)} lane")
    rec.log(style.LANES, rr.LineStrips2D(lanes, radii=0.05, colors=style.LANE_RGB, labels=names,
                                         show_labels=False, draw_order=style.ORDER_LOT), static=True)
    rec.log(style.WALLS, rr.LineStrips2D([list(w) for w in lot.walls], radii=0.15, colors=style.WALL_RGB,
                                         draw_order=style.ORDER_LOT), static=True)
    rec.log(style.GATES, rr.LineStrips2D([list(lot.entrance), list(lot.outlet)], radii=0.25,
                                         colors=[style.ENTRANCE_RGB, style.OUTLET_RGB],
                                         labels=["entrance", "outlet"], show_labels=True,
                                         draw_order=style.ORDER_LOT), static=True)


def log_grid_placement(rec: rr.RecordingStream, origin_x: float, origin_y: float, cell_m: float) -> None:
    """Place the grid image on the lot: pixel (ix, iy) covers world cell origin + cell * (ix, iy).

    Image row iy = 0 is drawn at the lowest y, matching the grid layers' row order.
    """
    rec.log(style.GRID, rr.Transform3D(translation=[origin_x, origin_y, 0.0], scale=[cell_m, cell_m, 1.0]),
            static=True)
    names = {1: "B", 2: "D", 3: "B+D", 4: "B_M", 5: "B+B_M", 6: "D+B_M", 7: "B+D+B_M", 0: "free"}
    rec.log(style.GRID, rr.AnnotationContext([
        rr.ClassDescription(info=rr.AnnotationInfo(id=k, label=names[k], color=rgba))
        for k, rgba in style.GRID_RGBA.items()]), static=True)


def spot_corners(row: object) -> np.ndarray:
    x, y = float(getattr(row, "x_center")), float(getattr(row, "y_center"))
    w, d = float(getattr(row, "width")), float(getattr(row, "depth"))
    return np.array([[x - w / 2, y - d / 2], [x + w / 2, y - d / 2], [x + w / 2, y + d / 2], [x - w / 2, y + d / 2]])
