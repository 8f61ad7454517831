"""Several lots in one network (scenario.more_lots): each lot's own config, and the fleet split
among them by share.

The fleet of `[arrivals]` (n vehicles, mean headway h) is split by the lots' shares w_k (summing
to 1): lot k gets round(n w_k) vehicles (largest remainders) with mean headway h / w_k. Splitting a
Poisson stream at random by fixed shares gives independent Poisson streams of those rates, so this
is the fleet assigned to lots by weight. Each further lot's draws come from a seed of its own,
derived from the run seed and its index (recorded in summary.json).
"""

from __future__ import annotations

import numpy as np

from .. import seed_streams
from ..config import MAX_SEED, ConfigError, ScenarioConfig, load_config, to_dict
from ..layout import build_lot
from .errors import ScenarioError
from .merge import Site


def split_vehicles(n: int, shares: list[float]) -> list[int]:
    """n vehicles split by shares, rounded by largest remainders (the counts sum to n)."""
    w = np.array(shares, dtype=float) / sum(shares)
    raw = n * w
    counts = np.floor(raw).astype(int)
    for i in np.argsort(-(raw - counts), kind="stable")[: n - counts.sum()]:
        counts[i] += 1
    return [int(c) for c in counts]


def lot_seed(run_seed: int, index: int) -> int:
    """The seed of lot `index` (0: the run seed itself)."""
    if index == 0:
        return run_seed
    state = seed_streams.lot_seed_words(run_seed, index)
    return int((int(state[0]) << 32 | int(state[1])) & MAX_SEED)


def lot_configs(cfg: ScenarioConfig, shares: list[float] | None = None) -> list[ScenarioConfig]:
    """The config of every lot: cfg itself for a single lot; else cfg and each more_lots config, with
    its part of the fleet, its seed, the run's step and time limit, and cfg's [scenario].
    shares: the lots' shares of the fleet (default: scenario.share and each more_lots share)."""
    sc = cfg.scenario
    assert sc is not None
    if not sc.more_lots:
        return [cfg]
    shares = shares or [sc.share, *(m.share for m in sc.more_lots)]
    counts = split_vehicles(cfg.arrivals.vehicles, shares)
    total = sum(shares)
    out = []
    for k, n in enumerate(counts):
        key = "scenario" if k == 0 else f"scenario.more_lots[{k - 1}]"
        if n < 1:
            why = "no origin is nearer to it than to another lot" if sc.assign == "nearest" else \
                "raise its share or the vehicles"
            raise ScenarioError(f"{key}.share: the lot gets no vehicle of {cfg.arrivals.vehicles} "
                                f"(arrivals.vehicles): {why}")
        base = cfg
        if k > 0:
            path = cfg.resolve_path(sc.more_lots[k - 1].config)
            try:
                base = load_config(path)
            except ConfigError as exc:
                raise ScenarioError(f"{key}.config: {exc}") from None
        arrivals = {**to_dict(base)["arrivals"], "vehicles": n,
                    "mean_headway_s": cfg.arrivals.mean_headway_s * total / shares[k]}
        scenario = {**to_dict(sc), "more_lots": [] if k > 0 else to_dict(sc)["more_lots"]}
        try:
            run = {**to_dict(cfg.run), "seed": lot_seed(cfg.run.seed, k)}
            out.append(base.with_overrides(arrivals=arrivals, run=run,
                                           timing={"dt_s": cfg.timing.dt_s,
                                                   "max_sim_time_s": cfg.timing.max_sim_time_s},
                                           scenario=scenario))
        except ConfigError as exc:
            raise ScenarioError(f"{key}: {exc}") from None
    return out


def more_sites(cfg: ScenarioConfig) -> list[Site]:
    """The further lots as merge sites (their lots built from their configs)."""
    sc = cfg.scenario
    assert sc is not None
    configs = lot_configs(cfg)[1:]
    return [Site(c, build_lot(c.lot), m.junction, m.placement, f"{m.name}_", f"scenario.more_lots[{i}]")
            for i, (c, m) in enumerate(zip(configs, sc.more_lots))]


def lot_names(cfg: ScenarioConfig) -> list[str]:
    sc = cfg.scenario
    return ["lot", *(m.name for m in sc.more_lots)] if sc is not None else ["lot"]


__all__ = ["lot_configs", "lot_names", "lot_seed", "more_sites", "split_vehicles"]


def nearest_lots(origins: list[tuple[str, float]], accesses: list[str], net,
                 vclass: str | None = None) -> list[list[tuple[str, float]]]:
    """Each lot's origins under assign = "nearest": an origin goes to the lot whose access road its
    shortest route (metres, over the merged network) reaches first; ties to the earlier lot."""
    per_lot: list[list[tuple[str, float]]] = [[] for _ in accesses]
    for edge, weight in origins:
        lengths = [net.route_length(edge, access, vclass) for access in accesses]
        per_lot[lengths.index(min(lengths))].append((edge, weight))
    return per_lot
