"""The lot's frame in the network: the one transform between the controller's coordinates (the
lot's own frame, SPEC "World frame") and the SUMO network's.

A lot-frame point p lies at R(rotation) p + offset in the network. SUMO's angles are compass
degrees (0 = north, clockwise), so turning the lot counter-clockwise by `rotation` lowers a
vehicle's SUMO angle by as many degrees.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class LotFrame:
    """Where the lot's origin lies in the network (m) and how far its x axis is turned (degrees CCW)."""

    x_m: float = 0.0
    y_m: float = 0.0
    rotation_deg: float = 0.0

    @property
    def is_identity(self) -> bool:
        return self.x_m == 0.0 and self.y_m == 0.0 and self.rotation_deg == 0.0

    def _cs(self) -> tuple[float, float]:
        r = math.radians(self.rotation_deg)
        return math.cos(r), math.sin(r)

    def point_to_net(self, x: float, y: float) -> tuple[float, float]:
        c, s = self._cs()
        return self.x_m + c * x - s * y, self.y_m + s * x + c * y

    def point_to_lot(self, x: float, y: float) -> tuple[float, float]:
        c, s = self._cs()
        dx, dy = x - self.x_m, y - self.y_m
        return c * dx + s * dy, -s * dx + c * dy

    def heading_to_net(self, heading_rad: float) -> float:
        return heading_rad + math.radians(self.rotation_deg)

    def sumo_to_net(self, x: float, y: float, angle_deg: float) -> tuple[float, float, float]:
        """A SUMO placement (front bumper, compass angle) of the lot frame in the network's."""
        nx, ny = self.point_to_net(x, y)
        return nx, ny, (angle_deg - self.rotation_deg) % 360.0

    def sumo_to_lot(self, x: float, y: float, angle_deg: float) -> tuple[float, float, float]:
        """A SUMO position and angle of the network in the lot's frame."""
        lx, ly = self.point_to_lot(x, y)
        return lx, ly, (angle_deg + self.rotation_deg) % 360.0
