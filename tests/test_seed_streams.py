"""The run seed's streams (seed_streams.py): each the SeedSequence child or entropy it names, so
that every run draws what its recorded results were drawn from."""

from __future__ import annotations

import numpy as np
import pytest

from fleetpark_cosim import seed_streams
from fleetpark_cosim.arrivals import STREAMS, run_streams
from fleetpark_cosim.config import MAX_SEED
from fleetpark_cosim.demand import DEMAND_STREAMS, demand_streams
from fleetpark_cosim.scenario import leaving
from fleetpark_cosim.scenario.cosim import origin_stream
from fleetpark_cosim.scenario.lots import lot_seed

SEEDS = [0, 1, 7, 2**31 - 1, 2**31, MAX_SEED]


def _draws(rng: np.random.Generator) -> list[float]:
    return rng.random(16).tolist()


def _child(seed: int, index: int) -> np.random.Generator:
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(index,)))


@pytest.mark.parametrize("seed", SEEDS)
def test_the_papers_and_the_demands_streams_are_the_seeds_first_children(seed: int) -> None:
    spawned = np.random.SeedSequence(seed).spawn(len(STREAMS))
    assert {k: _draws(g) for k, g in run_streams(seed).items()} == \
        {name: _draws(np.random.default_rng(c)) for name, c in zip(STREAMS, spawned)}
    assert {k: _draws(g) for k, g in demand_streams(seed).items()} == \
        {name: _draws(_child(seed, len(STREAMS) + i)) for i, name in enumerate(DEMAND_STREAMS)}


@pytest.mark.parametrize("seed", SEEDS)
def test_the_streets_streams_keep_their_children_and_entropy(seed: int) -> None:
    assert _draws(origin_stream(seed)) == \
        _draws(np.random.default_rng(np.random.SeedSequence(seed).spawn(len(STREAMS) + 1)[-1]))
    assert _draws(origin_stream(seed, piecewise=True)) == _draws(_child(seed, 9))
    for child in (leaving.DESTINATIONS_CHILD, leaving.START_DESTINATIONS_CHILD):
        assert _draws(leaving.child_stream(seed, child)) == _draws(_child(seed, child))
    for i in (0, 1, 47):
        assert _draws(seed_streams.street_vehicle(seed, i)) == \
            _draws(np.random.default_rng(np.random.SeedSequence([seed, i])))
    for k in (1, 2, 5):
        state = np.random.SeedSequence([seed, k]).generate_state(2, np.uint32)
        assert lot_seed(seed, k) == int((int(state[0]) << 32 | int(state[1])) & MAX_SEED)
    assert lot_seed(seed, 0) == seed


def test_one_layout_of_children() -> None:
    assert (STREAMS, DEMAND_STREAMS) == (seed_streams.PAPER_STREAMS, seed_streams.DEMAND_STREAMS)
    assert (leaving.FIRST_FREE_CHILD, leaving.ORIGINS_WITH_PIECEWISE_CHILD, leaving.DESTINATIONS_CHILD,
            leaving.START_DESTINATIONS_CHILD) == (seed_streams.FIRST_FREE_CHILD,
                                                 seed_streams.ORIGINS_WITH_PIECEWISE_CHILD,
                                                 seed_streams.DESTINATIONS_CHILD,
                                                 seed_streams.START_DESTINATIONS_CHILD) == (9, 9, 10, 11)
    assert seed_streams.ORIGINS_CHILD == 5
