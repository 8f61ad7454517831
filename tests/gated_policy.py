"""A spot policy for the run-folder tests (`policy.name = "gated_policy:factory"`, tests/ on the
path): the paper's IS(4), which waits at its first assignment until the file named by
FLEETPARK_TEST_GATE exists. A test holds a run in the middle of writing its folder for as long as
it needs, with no guess at how long a run takes on a loaded machine."""

from __future__ import annotations

import os
import time
from pathlib import Path

from fleetpark_cosim.allocation.policies import IntervalSearch

GATE_ENV = "FLEETPARK_TEST_GATE"
WAIT_AT_MOST_S = 120.0   # a test that never opens the gate still ends


class GatedSearch:
    name = "gated"

    def __init__(self, gate: Path) -> None:
        self.gate = gate
        self.search = IntervalSearch(4)

    def assign(self, request, view):
        deadline = time.monotonic() + WAIT_AT_MOST_S
        while not self.gate.exists() and time.monotonic() < deadline:
            time.sleep(0.02)
        return self.search.assign(request, view)


def factory(cfg, lot, rng) -> GatedSearch:
    return GatedSearch(Path(os.environ[GATE_ENV]))
