"""Per-run seeds from one root seed (numpy SeedSequence), with common random numbers.

The seed of run r depends only on (root seed, r), never on the setting: run r of every
setting sees the same lot occupancy, arrivals, lane and pose draws, so settings are compared
on paired samples. The value is a 31-bit integer because it goes to SUMO's --seed as well.
"""

from __future__ import annotations

import numpy as np

_SEED_BITS_MASK = 0x7FFF_FFFF  # SUMO's --seed is a signed 32-bit int


def run_seed(root_seed: int, run_index: int) -> int:
    """The seed of run `run_index` under `root_seed` (both >= 0)."""
    if root_seed < 0 or run_index < 0:
        raise ValueError(f"seeds need root_seed >= 0 and run_index >= 0, got {root_seed}, {run_index}")
    state = np.random.SeedSequence(entropy=root_seed, spawn_key=(run_index,)).generate_state(1, np.uint32)
    return int(state[0]) & _SEED_BITS_MASK
