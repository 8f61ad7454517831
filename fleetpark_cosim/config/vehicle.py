"""The [vehicle] section: the fleet vehicle's body and kinematic limits."""

from __future__ import annotations

from dataclasses import dataclass

from ..geometry import VehicleShape
from .errors import ConfigError, check_positive


@dataclass(frozen=True)
class VehicleConfig:
    """Body and kinematic limits (rear-axle reference point)."""

    length_m: float = 4.7
    width_m: float = 2.0
    rear_overhang_m: float = 1.0         # body behind the rear axle
    wheelbase_m: float = 2.7
    max_steer_rad: float = 0.6
    max_accel_mps2: float = 0.4
    min_speed_mps: float = -1.0
    max_speed_mps: float = 2.0
    max_steer_rate_radps: float = 0.6

    @property
    def shape(self) -> VehicleShape:
        return VehicleShape(self.length_m - self.rear_overhang_m, self.rear_overhang_m, self.width_m / 2.0)

    def check(self) -> None:
        """A body of positive size with its rear axle on it, positive limits, and a reverse gear."""
        for name in ("length_m", "width_m", "wheelbase_m", "max_steer_rad", "max_accel_mps2",
                     "max_speed_mps", "max_steer_rate_radps"):
            check_positive(f"vehicle.{name}", getattr(self, name))
        if not 0 <= self.rear_overhang_m < self.length_m:
            raise ConfigError(f"vehicle.rear_overhang_m: must be in [0, length_m), got {self.rear_overhang_m}")
        if self.min_speed_mps >= 0:
            raise ConfigError(f"vehicle.min_speed_mps: must be negative (reverse gear), got {self.min_speed_mps}")
