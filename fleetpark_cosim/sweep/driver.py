"""Run a sweep into a folder: check the folder, skip finished runs, run the rest, record each row."""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tqdm import tqdm

from ..config import ConfigError
from ..outdir import ensure_writable_dir
from .dask_backend import DaskPool
from .errors import SweepError
from .manifest import check_or_save
from .pool import LocalPool
from .runner import ExecuteFn, execute
from .spec import Playback, Policy, RunSpec, RunStatus
from .store import ResultsStore
from .sweepfile import SweepConfig


@dataclass(frozen=True)
class SweepOutcome:
    """Counts after `run_sweep` returns (it raises KeyboardInterrupt when interrupted)."""

    total: int        # runs in the grid
    skipped: int      # already in the results when the sweep started (resume)
    ran: int          # finished in this call
    failed: int       # of those: failed or timed out
    stalled: int      # of those: ended before every vehicle parked


def longest_first(specs: list[RunSpec]) -> list[RunSpec]:
    """The runs in the order they start: by run index (a partial sweep covers every setting), and
    within one run index those likely to take longest first, so that the sweep ends on short runs
    that keep every worker busy (a long run started last leaves the other workers idle): physical
    playback and SUMO's parking before per-step playback, then 2L before 1L, then shorter mean
    headways first (more vehicles queue, and more 2L runs stall); the grid order within that.
    Results do not depend on the order."""
    def expected_cost(spec: RunSpec) -> tuple[int, int, int, float]:
        s = spec.setting
        slow_playback = s.policy is Policy.SUMO or s.playback is Playback.PHYSICAL
        return (spec.run_index, 0 if slow_playback else 1, -s.lanes, s.mean_headway_s)
    return sorted(specs, key=expected_cost)


def default_workers() -> int:
    """All cores this process may use."""
    return len(os.sched_getaffinity(0))


def run_sweep(config: SweepConfig, out_dir: str | Path, *, workers: int | None = None,
              scheduler: str | None = None, execute_fn: ExecuteFn = execute, progress: bool = True,
              command: list[str] | None = None) -> SweepOutcome:
    """Run every run of `config`'s grid not yet in `out_dir`/results.

    `execute_fn` must be picklable (a module-level function); the real one runs the
    co-simulation. Runs are recorded as they finish, so an interrupted sweep resumes where
    it stopped when called again with the same config and folder.
    """
    out_dir = Path(out_dir)
    if workers is not None and workers < 1:
        raise SweepError(f"--workers: must be at least 1, got {workers}")
    base = config.load_base()
    specs = config.grid.run_specs(base)
    check_settings(specs)
    ensure_writable_dir(out_dir)
    backend: LocalPool | DaskPool
    if scheduler is not None:
        backend = DaskPool(scheduler, execute_fn)
    else:
        backend = LocalPool(workers or default_workers(), execute_fn, config.options.run_timeout_s)
    check_or_save(out_dir, config, base, _name(execute_fn), command)
    counts = {"ran": 0, "failed": 0, "stalled": 0}
    with ResultsStore(out_dir, config.options.compact_every) as store:
        done = store.finished_keys()
        pending = longest_first([s for s in specs if s.key not in done])
        skipped = len(specs) - len(pending)
        bar = tqdm(total=len(specs), initial=skipped, unit="run", desc="sweep", disable=not progress,
                   dynamic_ncols=True, smoothing=0.05)

        def on_row(row: dict[str, Any]) -> None:
            if row["run_key"] in done:  # defensive: a backend must never hand in a run twice
                return
            store.append(row)
            done.add(row["run_key"])
            counts["ran"] += 1
            if row["status"] in (RunStatus.FAILED.value, RunStatus.TIMEOUT.value):
                counts["failed"] += 1
            elif row["status"] == RunStatus.STALLED.value:
                counts["stalled"] += 1
            bar.set_postfix(failed=counts["failed"], stalled=counts["stalled"], refresh=False)
            bar.update(1)

        try:
            backend.run(pending, on_row)
        finally:
            bar.close()
            store.compact()
        store.consolidate()
    return SweepOutcome(len(specs), skipped, counts["ran"], counts["failed"], counts["stalled"])


def check_settings(specs: list[RunSpec]) -> None:
    """Validate the first run of every setting: a setting the scenario refuses (a headway past
    timing.max_sim_time_s, say) is one error now, not a failed row for each of its runs."""
    seen: set[str] = set()
    for spec in specs:
        if spec.setting.key in seen:
            continue
        seen.add(spec.setting.key)
        try:
            spec.config()
        except ConfigError as exc:
            raise SweepError(f"setting {spec.setting.key}: {exc}") from None


def _name(fn: ExecuteFn) -> str:
    return f"{getattr(fn, '__module__', '?')}:{getattr(fn, '__qualname__', repr(fn))}"
