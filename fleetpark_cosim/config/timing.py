"""The [timing] section: the step, the queuing speed, how maneuvers are played, the time limit."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from .errors import ConfigError, check_positive

MAX_STEPS = 1_000_000     # steps per run: timing.max_sim_time_s / timing.dt_s (27.8 h at the paper's 0.1 s)
# SUMO's default driver reaction time tau (s): its car following needs steps no longer than tau (SUMO
# warns that a longer step may cause collisions); no vehicle type of the lot's network sets another.
SUMO_DEFAULT_TAU_S = 1.0


@dataclass(frozen=True)
class TimingConfig:
    """The step, the queuing speed, how maneuvers are played, and the time limit."""

    dt_s: float = 0.1                    # sampling time, also SUMO's step length
    v_ref_mps: float = 4.0               # queuing speed when not yielding (eq. 1)
    playback: Literal["per_step", "physical"] = "per_step"  # per_step: one stored sample per 0.1 s (the
                                         # paper's step); physical: at the optimizer's own times
    max_sim_time_s: float = 3600.0       # a run still going then ends as stalled

    def check(self) -> None:
        """A step SUMO's car following can take, and a run of at most MAX_STEPS steps."""
        check_positive("timing.dt_s", self.dt_s)
        if self.dt_s > SUMO_DEFAULT_TAU_S:
            raise ConfigError(f"timing.dt_s: {self.dt_s:g} s is longer than SUMO's driver reaction time tau "
                              f"({SUMO_DEFAULT_TAU_S:g} s), the longest step its car following takes without "
                              f"collisions (the paper's step: 0.1 s)")
        check_positive("timing.v_ref_mps", self.v_ref_mps)
        check_positive("timing.max_sim_time_s", self.max_sim_time_s)
        if self.max_sim_time_s / self.dt_s > MAX_STEPS:
            raise ConfigError(f"timing.max_sim_time_s: {self.max_sim_time_s:g} s is more than {MAX_STEPS:,} "
                              f"steps of timing.dt_s = {self.dt_s:g} s (at most "
                              f"{MAX_STEPS * self.dt_s:g} s)")
