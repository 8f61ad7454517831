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
    """Build (or find) and check everything a run of cfg reads before its first step, without running
    it: the lot's context with its maneuver libraries, the SUMO network or the merged scenario, the
    policy, the arrivals and their stays; raise the error (a ValueError subclass naming the value)
    the run would raise. The run then finds it all built (cached)."""
    from .context import context_for
    from .cosim import CoSimulation
    from .layout import build_lot
    from .sumo.network import ensure_network

    if cfg.policy.name == "sumo":
        ensure_network(cfg, build_lot(cfg.lot))
        return
    ctx = context_for(cfg)
    configs: list[ScenarioConfig] = [cfg]
    if cfg.scenario is None:
        ensure_network(cfg, ctx.lot)
    else:
        from .scenario.prepare import prepare_scenario

        configs = list(prepare_scenario(cfg, ctx.lot).configs)
    for c in configs:  # a further lot's config (scenario.more_lots) has its own policy and arrivals
        CoSimulation(c, context_for(c), detailed=False)  # the run's set-up: SUMO starts only in its run()
