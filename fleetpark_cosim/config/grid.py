"""The [grid] section: the occupancy grid and the lane footprint tables (docs/grid.md)."""

from __future__ import annotations

from dataclasses import dataclass

from .errors import ConfigError, check_positive


@dataclass(frozen=True)
class GridConfig:
    """The occupancy grid of the lot and the lane footprint tables."""

    cell_m: float = 1.0                  # occupancy grid cell size
    preview_steps: int = 15              # Delta K: steps of the forward reachable set D
    footprint_ds_m: float = 0.1          # spacing (m) of the lane footprint tables along s
    footprint_s_min_m: float = -15.0     # lane footprint tables start at this s (m, on the approach)

    def check(self) -> None:
        """Positive cells and footprint spacing, a preview of no negative length (the tables' size
        against the lot is checked where they are built, context.py)."""
        check_positive("grid.cell_m", self.cell_m)
        if self.preview_steps < 0:
            raise ConfigError(f"grid.preview_steps: must be >= 0, got {self.preview_steps}")
        check_positive("grid.footprint_ds_m", self.footprint_ds_m)
