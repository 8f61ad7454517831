"""A bounded fuzz test: real co-simulated runs over random settings (tests/fuzz_runs.py).

Few examples, derandomized, so the suite stays short and every run of it draws the same cases;
`benchmarks/bench_fuzz.py` runs many more.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings

from fuzz_runs import cases, check_run, run_case

pytestmark = [pytest.mark.sumo, pytest.mark.slow]


@settings(max_examples=8, derandomize=True, deadline=None, database=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(case=cases)
def test_random_runs_complete_park_everyone_and_never_overlap(case):
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp)
        check_run(run_case(case, out), out)
