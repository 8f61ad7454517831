"""The [maneuvers] section: the offline maneuver library, its optimization, and online re-plans
(docs/maneuvers.md)."""

from __future__ import annotations

from dataclasses import dataclass

from .errors import ConfigError, check_positive


@dataclass(frozen=True)
class ManeuverConfig:
    """The offline library, the optimization that builds it, and the budget of online re-plans."""

    library: str = "@project/maneuver_library/paper.json"  # the offline library (a config path, below),
                                         # or "auto": the one of cache_dir built for this geometry, built
                                         # on first use
    cache_dir: str = "@project/maneuver_library/cache"  # libraries of library = "auto", one per geometry hash
    start_offset_m: float = 6.0          # maneuver start: rear axle this far before the spot centre
    forward_inset_m: float = 1.0         # forward parking: rear axle this far inside the spot opening
    safety_distance_m: float = 0.05      # d_min of the optimization
    replan_max_iter: int = 300           # IPOPT iterations of an online re-plan (deadlock resolution): a
                                         # fixed budget, not a wall-clock one, so that a run's outcome does
                                         # not depend on the machine or its load (successful re-plans of the
                                         # results sweep took up to 282, docs/maneuvers.md)
    replan_max_hessian_perturbation: float = 1e20  # IPOPT's largest Hessian regularization in a re-plan
                                         # (its default); an iteration that needs more goes to the
                                         # restoration phase. 1e10 ends the rare diverging solves sooner,
                                         # but changes some re-plans' outcomes (docs/maneuvers.md)
    replan_max_multiplier: float = 1e9   # a re-plan's IPOPT solve whose largest constraint multiplier passes
                                         # this is diverging and fails at once (no successful re-plan of the
                                         # two measured grids passed 4.5e7; docs/maneuvers.md)
    replan_max_resto_iter: int = 40      # a re-plan's IPOPT solve that stays this many successive iterations
                                         # in the restoration phase fails (the successful ones of those grids
                                         # stayed at most 23; docs/maneuvers.md)
    corridor_half_length_m: float = 10.0  # a maneuver's body stays within this distance (m) along the
                                          # aisle of the target spot's centre
    min_samples: int = 50                # samples per maneuver are chosen from the warm start's duration,
    max_samples: int = 66                # clamped to [min_samples, max_samples] (the authors' 50-66)
    warm_start_sample_s: float = 0.3     # s of warm-start time per sample when choosing the sample count
    time_weight: float = 1.0             # objective: weight (1/s) of the maneuver duration
    effort_weight: float = 1.0           # objective: weight of the integral of accel^2 + steer_rate^2
    build_processes: int = 2             # parallel processes for `fleetpark maneuvers build`

    def check(self) -> None:
        """The [maneuvers] values themselves, before any library is compared with them (the forward
        inset against the spot's depth: cross.py)."""
        check_positive("maneuvers.start_offset_m", self.start_offset_m)
        if self.safety_distance_m < 0:
            raise ConfigError(f"maneuvers.safety_distance_m: must be >= 0, got {self.safety_distance_m:g}")
        check_positive("maneuvers.corridor_half_length_m", self.corridor_half_length_m)
        if self.min_samples < 2:
            raise ConfigError(f"maneuvers.min_samples: must be at least 2, got {self.min_samples}")
        if self.max_samples < self.min_samples:
            raise ConfigError(f"maneuvers.min_samples: {self.min_samples} is more than maneuvers.max_samples "
                              f"({self.max_samples})")
        check_positive("maneuvers.warm_start_sample_s", self.warm_start_sample_s)
        for name in ("time_weight", "effort_weight"):
            if getattr(self, name) < 0:
                raise ConfigError(f"maneuvers.{name}: must be >= 0, got {getattr(self, name):g}")
        if self.build_processes < 1:
            raise ConfigError(f"maneuvers.build_processes: must be at least 1, got {self.build_processes}")
        if self.replan_max_iter < 1:
            raise ConfigError(f"maneuvers.replan_max_iter: must be at least 1, got {self.replan_max_iter}")
        check_positive("maneuvers.replan_max_hessian_perturbation", self.replan_max_hessian_perturbation)
        check_positive("maneuvers.replan_max_multiplier", self.replan_max_multiplier)
        if self.replan_max_resto_iter < 1:
            raise ConfigError(f"maneuvers.replan_max_resto_iter: must be at least 1, "
                              f"got {self.replan_max_resto_iter}")
