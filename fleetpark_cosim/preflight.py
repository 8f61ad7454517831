"""A run's config checked without simulating: every check a run makes before its first step.

`fleetpark run` and a sweep (for its base scenario and once per setting) call `check_runnable`
before they write anything, so a config a run would refuse is refused at once, with the run's
own one-line error, and never becomes a run folder, a rebuilt network or a sweep of failed
rows. It costs what a run's set-up costs: the lot's shared context once per process (about
0.3 s; the runs reuse it), then about a millisecond per config.
"""

from __future__ import annotations

from .config import ScenarioConfig


def check_runnable(cfg: ScenarioConfig) -> None:
    """Raise the error (a ValueError subclass naming the value) that a run of `cfg` would raise
    before its first step: SUMO's settings, the baseline's limits (policy sumo), the lot and its
    maneuver library, a [scenario]'s files and routes, and the run's set-up from its seed
    (arrivals, initial occupancy, policy, controller)."""
    from .sumo.bridge import check_sumo_settings

    check_sumo_settings(cfg)  # first: the checks below may build a network or a library
    if cfg.policy.name == "sumo":
        from .baseline_run import check_baseline_config

        check_baseline_config(cfg)
        return
    from .context import context_for

    ctx = context_for(cfg)
    if cfg.scenario is not None:
        from .scenario.prepare import prepare_scenario

        prepare_scenario(cfg, ctx.lot)
        return
    from .cosim import CoSimulation

    CoSimulation(cfg, ctx, detailed=False)  # the run's set-up: SUMO starts only in its run()
