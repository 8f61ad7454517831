"""The [sumo] section: the lot's network files, and how SUMO drives the approach (docs/sumo.md)."""

from __future__ import annotations

from dataclasses import dataclass

from .errors import ConfigError, check_positive


@dataclass(frozen=True)
class SumoConfig:
    """The lot's network files, and how SUMO drives the approach."""

    net_dir: str = "@project/sumo_net"   # the lot's network files, used where their stamp matches the lot
    net_cache_dir: str = "@project/build/sumo_net"  # else the lot's network is built here, one folder per
                                         # hash of its inputs (a folder made for other inputs is never rewritten)
    min_gap_m: float = 2.5               # SUMO car-following gap on the approach (SUMO's default)
    accel_mps2: float = 2.6              # approach car-following (SUMO's passenger defaults)
    decel_mps2: float = 4.5
    sigma: float = 0.0                   # Krauss driver imperfection in [0, 1]; 0: deterministic queue
    depart_speed_mps: float = 0.0        # speed of an arrival inserted at the back of the queue
    parking_maneuver: bool = True        # baseline: SUMO's --parking.maneuver entering times
    mirror_lot: bool = True              # every controlled vehicle stays in SUMO until it parks; false:
                                         # it leaves SUMO once no vehicle SUMO drives can meet it (off the
                                         # road, or far enough past the gate): the same results with less
                                         # SUMO work, for sweeps; sumo-gui then shows no lot (docs/sumo.md)

    def check(self) -> None:
        """The [sumo] values SUMO would refuse later with a less clear message, or not at all (the
        depart speed against timing.v_ref_mps: cross.py; the network folders: check_files)."""
        check_positive("sumo.accel_mps2", self.accel_mps2)
        check_positive("sumo.decel_mps2", self.decel_mps2)
        if self.min_gap_m < 0:
            raise ConfigError(f"sumo.min_gap_m: must be >= 0, got {self.min_gap_m}")
        if not 0.0 <= self.sigma <= 1.0:
            raise ConfigError(f"sumo.sigma: must be in [0, 1], got {self.sigma}")
