"""A run seed as SUMO's --seed: SUMO parses a signed 32-bit int, run seeds go up to 2**63 - 1.

Seeds SUMO takes as they are (0 to 2**31 - 1, every seed a sweep derives) go unchanged, so
results recorded with them stay the same; a larger seed is hashed into that range. SUMO's
seed matters only to SUMO's own random draws (e.g. driver imperfection, sumo.sigma > 0); every
draw of the controller's comes from the run seed itself (arrivals.run_streams).
"""

from __future__ import annotations

import hashlib

SUMO_MAX_SEED = 2**31 - 1


def sumo_seed(run_seed: int) -> int:
    """SUMO's --seed for `run_seed` (>= 0): itself if SUMO takes it, else a hash of it."""
    if run_seed < 0:
        raise ValueError(f"run seed: {run_seed} is negative")
    if run_seed <= SUMO_MAX_SEED:
        return run_seed
    digest = hashlib.sha256(run_seed.to_bytes(32, "little")).digest()
    return int.from_bytes(digest[:4], "little") & SUMO_MAX_SEED
