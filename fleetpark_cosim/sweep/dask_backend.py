"""Runs on a Dask distributed cluster (optional: needs `pip install "fleetpark-cosim[cluster]"`).

Start the workers with one thread each, since libsumo runs one simulation per process:
`dask worker ADDRESS --nworkers N --nthreads 1`. Dask itself retries a task whose worker
died; a task that kills its workers repeatedly ends as a failed row. The per-run wall-clock
limit is not enforced here (Dask cannot stop a running task).
"""

from __future__ import annotations

from functools import partial
from typing import Any, Iterable

from .errors import SweepError
from .pool import RowSink
from .rows import failed_row
from .runner import ExecuteFn, describe_error, run_one
from .spec import RunSpec

_IN_FLIGHT_PER_WORKER = 4  # tasks queued per cluster thread: enough to keep workers busy, bounded memory


class DaskPool:
    """Same interface as `LocalPool`: `run(specs, on_row)`."""

    def __init__(self, address: str, execute_fn: ExecuteFn) -> None:
        try:
            import dask.distributed  # noqa: F401  (only needed with --scheduler)
        except ImportError:
            raise SweepError(f"--scheduler {address}: dask.distributed is not installed "
                             f"(pip install 'dask[distributed]')") from None
        self.address = address
        self.execute_fn = execute_fn

    def run(self, specs: Iterable[RunSpec], on_row: RowSink) -> None:
        from dask.distributed import Client, as_completed

        try:
            client = Client(self.address, timeout="30s")
        except (OSError, TimeoutError) as exc:
            raise SweepError(f"--scheduler {self.address}: cannot connect ({exc})") from None
        try:
            threads = max(1, sum(client.nthreads().values()))
            task = partial(run_one, self.execute_fn)
            pending = iter(specs)
            by_future: dict[Any, RunSpec] = {}

            def submit(n: int) -> list[Any]:
                out = []
                for spec in pending:
                    fut = client.submit(task, spec, pure=False)
                    by_future[fut] = spec
                    out.append(fut)
                    if len(out) >= n:
                        break
                return out

            completed = as_completed(submit(threads * _IN_FLIGHT_PER_WORKER))
            for fut in completed:
                spec = by_future.pop(fut)
                try:
                    row = fut.result()
                except Exception as exc:  # e.g. KilledWorker: the task took its workers down
                    row = failed_row(spec, describe_error(exc))
                on_row(row)
                for new in submit(1):
                    completed.add(new)
        finally:
            client.close()
