"""Maneuver frame <-> world frame for a spot of the lot: the only place that rotates maneuvers.

The maneuver frame is the spot's aisle frame shifted along the aisle by the spot centre's local x;
`layout.Aisle` maps the aisle frame to the world (the far aisle is rotated by 180 degrees). The
cases store both rows explicitly, so no mirroring is needed.
"""

from __future__ import annotations

import numpy as np

from ..geometry import Pose2D
from ..layout import Lot, Spot
from .cases import ManeuverError
from .library import Maneuver


def to_world(lot: Lot, spot: Spot, x: np.ndarray, y: np.ndarray,
             heading: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Maneuver-frame poses of `spot` to world poses (m, rad; headings stay continuous)."""
    aisle = lot.aisle(spot.section)
    return aisle.to_world(np.asarray(x, dtype=float) + lot.spot_local_x(spot), y, heading)


def to_maneuver_frame(lot: Lot, spot: Spot, x: np.ndarray, y: np.ndarray,
                      heading: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """World poses to the maneuver frame of `spot`."""
    lx, ly, lh = lot.aisle(spot.section).to_local(x, y, heading)
    return lx - lot.spot_local_x(spot), ly, lh


def points_to_maneuver_frame(lot: Lot, spot: Spot, points: np.ndarray) -> np.ndarray:
    """World points (k, 2) to the maneuver frame of `spot` (a rotation keeps polygons counter-clockwise)."""
    p = np.asarray(points, dtype=float)
    lx, ly, _ = to_maneuver_frame(lot, spot, p[:, 0], p[:, 1], np.zeros(len(p)))
    return np.stack([lx, ly], axis=1)


def pose_to_maneuver_frame(lot: Lot, spot: Spot, pose: Pose2D) -> Pose2D:
    x, y, h = to_maneuver_frame(lot, spot, pose.x, pose.y, pose.heading)
    return Pose2D(float(x), float(y), float(h))


def place_maneuver(maneuver: Maneuver, lot: Lot, spot: Spot) -> np.ndarray:
    """World rear-axle poses (N, 3) of a maneuver into `spot`: x, y (m), continuous heading (rad).

    Raises ManeuverError if the maneuver's row side does not fit the spot for its lane.
    """
    case = maneuver.case
    if spot.row_side(case.lane) is not case.row:
        raise ManeuverError(f"maneuver {case.name} does not lead into spot {spot.spot_id} "
                            f"(row {spot.row_side(case.lane).value} for the {case.lane.value} lane)")
    wx, wy, wh = to_world(lot, spot, maneuver.x, maneuver.y, maneuver.heading)
    return np.stack([wx, wy, wh], axis=1)
