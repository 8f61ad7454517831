"""What a run where vehicles leave measures besides MTT and MQL (docs/model.md, "A day in the lot").

Per vehicle (vehicles.csv): its request time, exit start, outlet time and time to leave (request to
outlet). Over the run (summary.json): the mean and 95th percentile of the time to leave, the lot's
occupancy sampled every OCCUPANCY_SAMPLE_S, and the throughput in (vehicles that entered the lot)
and out (vehicles that passed the outlet) per hour of simulated time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .allocation import LotState
from .demand import ParkedAtStart

OCCUPANCY_SAMPLE_S = 60.0   # the occupancy curve's resolution
HOUR_S = 3600.0


@dataclass
class DayLog:
    """The day's series, collected by the loop."""

    parked_at_start: list[ParkedAtStart]
    dt_s: float
    begin_s: float = 0.0                                      # SUMO's clock at the start of the day
    event_leaving: list[bool] = field(default_factory=list)   # per logged event: its vehicle was leaving
    occupancy_t_s: list[float] = field(default_factory=list)
    occupancy: list[int] = field(default_factory=list)       # spots held (parked, assigned or being left)
    _next_sample_s: float = 0.0

    def __post_init__(self) -> None:
        self._next_sample_s = self.begin_s

    def sample(self, t_s: float, lot_state: LotState, always_occupied: int) -> None:
        """Note the occupancy once every OCCUPANCY_SAMPLE_S (the spots not free, lot.always_occupied aside)."""
        if t_s + 1e-9 >= self._next_sample_s:
            self.occupancy_t_s.append(round(t_s, 6))
            self.occupancy.append(len(lot_state.lot.spots) - len(lot_state.free_spot_ids()) - always_occupied)
            self._next_sample_s += OCCUPANCY_SAMPLE_S

    def results(self, rows: list, sim_time_s: float, schedule) -> dict:
        """The summary's departure results, from the run's vehicles.csv rows."""
        leave = np.array([r.time_to_leave_s for r in rows if r.time_to_leave_s is not None], dtype=float)
        entered = np.array([r.enter_lot_s for r in rows if r.enter_lot_s is not None], dtype=float)
        out = np.array([r.outlet_s for r in rows if r.outlet_s is not None], dtype=float)
        hours = max(1, math.ceil(sim_time_s / HOUR_S - 1e-9))
        bins = self.begin_s + np.arange(hours + 1) * HOUR_S
        return {
            "n_departure_requests": schedule.requested, "n_left": schedule.left,
            "n_parked_at_start_leaving": sum(p.departure_s is not None for p in self.parked_at_start),
            "mean_time_to_leave_s": round(float(leave.mean()), 6) if len(leave) else None,
            "p95_time_to_leave_s": round(float(np.percentile(leave, 95)), 6) if len(leave) else None,
            "max_time_to_leave_s": round(float(leave.max()), 6) if len(leave) else None,
            "throughput_in_per_h": [int(n) for n in np.histogram(entered, bins)[0]],
            "throughput_out_per_h": [int(n) for n in np.histogram(out, bins)[0]],
            "occupancy": {"t_s": self.occupancy_t_s, "spots_held": self.occupancy},
        }
