"""The static lot: spot outlines, parked cars, lane centre lines, walls and gates (world frame).

The viewer's 2D views draw y downwards; a y-flip on the LOT entity shows the lot with y up
while every logged value stays in the project's world frame (metres, y up). With several lots in
one network, each further lot's entities lie under LOTS/<name>, whose transform places that lot's
frame in the main lot's.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pyarrow as pa
import rerun as rr

from ..config import VehicleConfig
from ..geometry import VehicleShape, body_corners
from ..layout import Lot
from . import arrow, style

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


def log_scene(rec: rr.RecordingStream, lot: Lot, vehicle: VehicleConfig, spots: pd.DataFrame,
              grid_placement: tuple[float, float, float], paths: style.EntityPaths = style.MAIN_LOT,
              placement: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> None:
    """Log everything that does not change during a run (static): the lot's parts, the same for every
    run on it, go out as component batches built once per lot; the spots and parked cars of this run.
    A further lot (`paths` not the main lot's) is drawn at `placement` (x, y, rotation in degrees)
    in the main lot's frame."""
    for path, batches in _lot_batches(lot, grid_placement, paths, placement):
        rec.log(path, batches, static=True)
    x, y = spots["x_center"].to_numpy(float), spots["y_center"].to_numpy(float)
    w, d = spots["width"].to_numpy(float) / 2, spots["depth"].to_numpy(float) / 2
    rect = np.stack([np.stack([x - w, y - d], 1), np.stack([x + w, y - d], 1), np.stack([x + w, y + d], 1),
                     np.stack([x - w, y + d], 1)], axis=1)  # (n, 4, 2) as spot_corners
    ids = pa.array([str(int(i)) for i in spots["spot_id"]], type=pa.utf8())
    rec.log(paths.spots, [arrow.batch(_STRIPS, arrow.strips2d(closed(rect))), *_SPOT_STYLE,
                          *rr.AnyValues(spot_id=ids).as_component_batches()], static=True)
    occupied = np.array([s is style.SpotState.INITIALLY_OCCUPIED for s in spot_states(spots)], dtype=bool)
    if occupied.any():
        cars = body_corners(x[occupied], y[occupied], np.full(int(occupied.sum()), np.pi / 2), center_shape(vehicle))
        rec.log(paths.parked_cars, [arrow.batch(_STRIPS, arrow.strips2d(closed(cars))), *_PARKED_CAR_STYLE],
                static=True)


_STRIPS = rr.LineStrips2D.descriptor_strips()
_SPOT_STYLE = rr.LineStrips2D.from_fields(radii=0.06, draw_order=style.ORDER_LOT).as_component_batches()
_PARKED_CAR_STYLE = rr.LineStrips2D.from_fields(radii=0.08, colors=style.PARKED_CAR_RGB,
                                                draw_order=style.ORDER_LOT).as_component_batches()
_LOT_CACHE: dict[int, tuple[Lot, tuple[float, float, float], list]] = {}


def _lot_batches(lot: Lot, grid_placement: tuple[float, float, float], paths: style.EntityPaths,
                 placement: tuple[float, float, float]) -> list[tuple[str, list]]:
    """(entity path, component batches) of the lot's static parts, built once per lot and grid."""
    key = (grid_placement, paths, placement)
    cached = _LOT_CACHE.get(id(lot))
    if cached is not None and cached[0] is lot and cached[1] == key:
        return cached[2]
    lanes, names = [], []
    for path in lot.lanes:
        s = np.linspace(0.0, path.length, max(2, int(path.length / LANE_SAMPLE_M) + 1))
        x, y, _ = path.pose_at(s)
        lanes.append(np.stack([x, y], axis=1))
        names.append(f"{lot.lane_name(path.lane)} lane")
    parts = [
        (paths.lot, root_transform(paths, placement)),
        (paths.lanes, rr.LineStrips2D(lanes, radii=0.05, colors=style.LANE_RGB, labels=names, show_labels=False,
                                      draw_order=style.ORDER_LOT)),
        (paths.walls, rr.LineStrips2D([list(w) for w in lot.walls], radii=0.15, colors=style.WALL_RGB,
                                      draw_order=style.ORDER_LOT)),
        (paths.gates, rr.LineStrips2D([list(lot.entrance), list(lot.outlet)], radii=0.25,
                                      colors=[style.ENTRANCE_RGB, style.OUTLET_RGB], labels=["entrance", "outlet"],
                                      show_labels=True, draw_order=style.ORDER_LOT)),
    ]
    out = [(path, list(archetype.as_component_batches())) for path, archetype in parts]
    out.append((paths.grid, [b for a in _grid_placement(*grid_placement) for b in a.as_component_batches()]))
    _LOT_CACHE.clear()  # one lot at a time is what a process records
    _LOT_CACHE[id(lot)] = (lot, key, out)
    return out


def root_transform(paths: style.EntityPaths, placement: tuple[float, float, float]) -> rr.Transform3D:
    """The main lot's root shows the world with y up (the viewer's 2D y points down); a further
    lot's root places it in the main lot's frame: turned by placement[2] degrees, then moved."""
    if paths.is_main:
        return rr.Transform3D(mat3x3=np.diag([1.0, -1.0, 1.0]))
    x, y, rotation_deg = placement
    c, s = math.cos(math.radians(rotation_deg)), math.sin(math.radians(rotation_deg))
    return rr.Transform3D(translation=[x, y, 0.0], mat3x3=np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]))


def _grid_placement(origin_x: float, origin_y: float, cell_m: float) -> list:
    """Place the grid image on the lot: pixel (ix, iy) covers world cell origin + cell * (ix, iy).

    Image row iy = 0 is drawn at the lowest y, matching the grid layers' row order.
    """
    names = {1: "B", 2: "D", 3: "B+D", 4: "B_M", 5: "B+B_M", 6: "D+B_M", 7: "B+D+B_M", 0: "free"}
    return [rr.Transform3D(translation=[origin_x, origin_y, 0.0], scale=[cell_m, cell_m, 1.0]),
            rr.AnnotationContext([rr.ClassDescription(info=rr.AnnotationInfo(id=k, label=names[k], color=rgba))
                                  for k, rgba in style.GRID_RGBA.items()])]


def spot_corners(row: object) -> np.ndarray:
    x, y = float(getattr(row, "x_center")), float(getattr(row, "y_center"))
    w, d = float(getattr(row, "width")), float(getattr(row, "depth"))
    return np.array([[x - w / 2, y - d / 2], [x + w / 2, y - d / 2], [x + w / 2, y + d / 2], [x - w / 2, y + d / 2]])
