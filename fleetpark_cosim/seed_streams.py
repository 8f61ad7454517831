"""Every random stream of a run, derived from its one seed (run.seed) with numpy's SeedSequence.

Each stream is a child of the run seed's SeedSequence with an index of its own, or (the few that
are one per vehicle or per lot) a SeedSequence of the run seed and that index. A child depends only
on its index, so a stream added at a new index never shifts the others: runs keep their draws.

| child | stream | drawn in |
| --- | --- | --- |
| 0-4 | the paper's: occupancy, arrivals, lanes, poses, policy | arrivals.py, allocation/ |
| 5-8 | the demand's: piecewise_arrivals, stays, initial_stays, initial_poses | demand.py |
| 5 | the origins of a fleet in the streets, where the demand is not piecewise (its child 5 is then unused) | scenario/cosim.py |
| 9 | the origins where the demand is piecewise | scenario/cosim.py |
| 10 | leaving vehicles' destinations | scenario/leaving.py |
| 11 | destinations of the vehicles parked at the start | scenario/leaving.py |
| [seed, i] | lane and pose of the i-th fleet vehicle of the user's route files | scenario/cosim.py |
| [seed, k] | the seed of lot k of scenario.more_lots (k >= 1) | scenario/lots.py |
"""

from __future__ import annotations

import numpy as np

PAPER_STREAMS = ("occupancy", "arrivals", "lanes", "poses", "policy")  # children 0-4 (arrivals.STREAMS)
DEMAND_STREAMS = ("piecewise_arrivals", "stays", "initial_stays", "initial_poses")  # the next children

ORIGINS_CHILD = len(PAPER_STREAMS)                       # 5: the first child after the paper's streams
FIRST_FREE_CHILD = len(PAPER_STREAMS) + len(DEMAND_STREAMS)
ORIGINS_WITH_PIECEWISE_CHILD = FIRST_FREE_CHILD          # 9: a piecewise demand draws its times from 5
DESTINATIONS_CHILD = FIRST_FREE_CHILD + 1                # 10
START_DESTINATIONS_CHILD = FIRST_FREE_CHILD + 2          # 11


def child(seed: int, index: int) -> np.random.Generator:
    """The generator of child `index` of the run seed's SeedSequence."""
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(index,)))


def paper_streams(seed: int) -> dict[str, np.random.Generator]:
    """The paper's streams (children 0-4), by name."""
    children = np.random.SeedSequence(seed).spawn(len(PAPER_STREAMS))
    return {name: np.random.default_rng(c) for name, c in zip(PAPER_STREAMS, children)}


def demand_streams(seed: int) -> dict[str, np.random.Generator]:
    """The demand's streams (the children after the paper's), by name."""
    return {name: child(seed, len(PAPER_STREAMS) + i) for i, name in enumerate(DEMAND_STREAMS)}


def origins(seed: int, piecewise: bool = False) -> np.random.Generator:
    """The origins of a fleet in the streets: child 5, or 9 where a piecewise demand takes child 5."""
    return child(seed, ORIGINS_WITH_PIECEWISE_CHILD if piecewise else ORIGINS_CHILD)


def street_vehicle(seed: int, index: int) -> np.random.Generator:
    """The stream of the index-th fleet vehicle of the user's route files (its lane and pose)."""
    return np.random.default_rng(np.random.SeedSequence([seed, index]))


def lot_seed_words(seed: int, index: int) -> np.ndarray:
    """Two 32-bit words from the run seed and a lot's index, from which that lot's seed is made."""
    return np.random.SeedSequence([seed, index]).generate_state(2, np.uint32)
