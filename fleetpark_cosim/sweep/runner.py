"""What a worker does with one run: build its config, run it, turn the outcome into a row.

`execute` is the real run function (the co-simulation, or SUMO's own parking for the
baseline). Sweeps take any picklable `Callable[[RunSpec], dict]` in its place, so tests and
benchmarks can run the sweep machinery without the simulation.
"""

from __future__ import annotations

import os
import socket
import time
import traceback
from typing import Any, Callable

from .rows import failed_row, row_from_summary
from .spec import Policy, RunSpec

ExecuteFn = Callable[[RunSpec], dict]


def execute(spec: RunSpec) -> dict:
    """Run one co-simulation (RS/IS/FS) or one SUMO-parking baseline run; returns its summary dict."""
    cfg = spec.config()
    if spec.setting.policy is Policy.SUMO:
        from ..baseline_run import run_baseline  # imported here: the baseline pulls in SUMO's parking setup

        return run_baseline(cfg)
    from ..run import run_scenario

    return run_scenario(cfg, None)


def run_one(execute_fn: ExecuteFn, spec: RunSpec) -> dict[str, Any]:
    """Run `spec` with `execute_fn` and return its results row; an exception becomes a failed row."""
    start = time.perf_counter()
    try:
        summary = execute_fn(spec)
        row = row_from_summary(spec, summary)
    except Exception as exc:  # a broken run is a result: record it and let the sweep go on
        row = failed_row(spec, describe_error(exc))
    row["worker_wall_s"] = time.perf_counter() - start
    row["worker"] = worker_name()
    return row


def describe_error(exc: BaseException) -> str:
    """'Type: message (at file:line in function)' from the innermost frame."""
    text = f"{type(exc).__name__}: {exc}"
    frames = traceback.extract_tb(exc.__traceback__)
    if frames:
        last = frames[-1]
        text += f" (at {os.path.basename(last.filename)}:{last.lineno} in {last.name})"
    return text


def worker_name() -> str:
    return f"{socket.gethostname()}:{os.getpid()}"
