"""Run a sweep into a folder: check the folder, skip finished runs, run the rest, record each row."""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

from tqdm import tqdm

from ..config import ScenarioConfig
from ..outdir import ensure_writable_dir
from .dask_backend import DaskPool
from .errors import ClusterError, SweepError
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
    it stopped when called again with the same config and folder. Every input (the folder, the
    scenario of every setting, the scheduler) is checked before anything is written: a bad one
    is a SweepError. A ClusterError means the cluster lost runs: the finished ones are stored and
    the same call runs the others.
    """
    if isinstance(out_dir, str) and not out_dir.strip():
        raise SweepError("--out: an empty path names no folder (the sweep would write into the current one)")
    out_dir = Path(out_dir)
    if workers is not None and workers < 1:
        raise SweepError(f"--workers: must be at least 1, got {workers}")
    base = config.load_base()
    specs = config.grid.run_specs(base)
    check_runs(base, specs)
    backend: LocalPool | DaskPool
    if scheduler is not None:
        backend = DaskPool(scheduler, execute_fn)  # connects: no scheduler there is an error now
    else:
        backend = LocalPool(workers or default_workers(), execute_fn, config.options.run_timeout_s)
    try:
        ensure_writable_dir(out_dir)
        check_or_save(out_dir, config, base, _name(execute_fn), command)
        return _run_pending(config, out_dir, specs, backend, progress)
    finally:
        backend.close()


def _run_pending(config: SweepConfig, out_dir: Path, specs: list[RunSpec], backend: LocalPool | DaskPool,
                 progress: bool) -> SweepOutcome:
    """Run the specs not in the folder's results yet, storing each row as it arrives."""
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
        except ClusterError as exc:
            raise ClusterError(f"{exc}; {len(done)} of {len(specs)} runs are stored in {store.results_dir} "
                               f"({counts['ran']} by this call); run the same command again to run the "
                               f"other {len(specs) - len(done)}") from None
        finally:
            bar.close()
            store.compact()
        store.consolidate()
    return SweepOutcome(len(specs), skipped, counts["ran"], counts["failed"], counts["stalled"])


def check_runs(base: ScenarioConfig, specs: list[RunSpec]) -> None:
    """Check the base scenario and the first run of every setting as `fleetpark run` checks a
    config before it simulates (preflight.check_runnable): a setting the scenario refuses (a
    headway past timing.max_sim_time_s, SUMO settings out of range, ...) is one error now, not a
    failed row for each of its runs."""
    _check_runnable("base scenario", lambda: base)
    first_runs: dict[str, RunSpec] = {}
    for spec in specs:
        first_runs.setdefault(spec.setting.key, spec)
    for key, spec in first_runs.items():
        _check_runnable(f"setting {key}", spec.config)


def _check_runnable(what: str, config: Callable[[], ScenarioConfig]) -> None:
    from ..preflight import check_runnable  # the run's own modules: loaded only when a sweep starts

    try:
        check_runnable(config())
    except ValueError as exc:
        if type(exc) is ValueError:  # a plain ValueError names no setting: a bug, shown as one
            raise
        raise SweepError(f"{what}: {exc}") from None


def _name(fn: ExecuteFn) -> str:
    return f"{getattr(fn, '__module__', '?')}:{getattr(fn, '__qualname__', repr(fn))}"
