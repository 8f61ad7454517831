"""SUMO alone: the same arrivals through the same network with nobody taking over.

Vehicles drive approach -> lot -> exit under SUMO's car following until all have left. This
is the reference of the co-simulation benchmark: what SUMO itself costs for the run's demand.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Sequence

from ..config import ScenarioConfig
from ..layout import Lot
from .bridge import ArrivalLike, open_lot_sumo
from .network import NetworkFiles


class SumoAloneTimeout(RuntimeError):
    """SUMO alone did not empty the network within timing.max_sim_time_s."""


@dataclass(frozen=True)
class SumoAloneResult:
    sim_time_s: float      # simulated time until the last vehicle left (s)
    steps: int             # simulation steps
    wall_time_s: float     # wall time from starting SUMO to closing it (s)
    start_wall_s: float    # of which starting (or loading) SUMO and adding the arrivals (s)
    n_vehicles: int


def run_sumo_alone(cfg: ScenarioConfig, lot: Lot, net: NetworkFiles, arrivals: Sequence[ArrivalLike],
                   seed: int) -> SumoAloneResult:
    """Step SUMO with the run's arrivals until every vehicle has left the exit road."""
    t0 = time.perf_counter()
    bridge = open_lot_sumo(cfg, lot, net, arrivals, seed)
    t_started = time.perf_counter()
    steps = 0
    max_steps = int(round(cfg.timing.max_sim_time_s / cfg.timing.dt_s))
    try:
        while bridge.expected_vehicles() > 0:
            if steps >= max_steps:
                raise SumoAloneTimeout(f"SUMO alone: {bridge.expected_vehicles()} vehicles still on the road "
                                       f"after timing.max_sim_time_s = {cfg.timing.max_sim_time_s} s")
            bridge.step()
            steps += 1
        sim_time = bridge.time_s
    finally:
        bridge.close()
    return SumoAloneResult(round(sim_time, 9), steps, time.perf_counter() - t0, t_started - t0, len(arrivals))
