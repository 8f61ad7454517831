"""Runs on a Dask distributed cluster (optional: needs `pip install "fleetpark-cosim[cluster]"`).

Start the workers with one thread each, since libsumo runs one simulation per process:
`dask worker ADDRESS --nworkers N --nthreads 1`. The per-run wall-clock limit is not enforced
here (Dask cannot stop a running task).

A row is what a run itself produced (a run that raised is a failed row, see `run_one`); what
the cluster loses is not a result and is never stored:
- Dask gives a run whose worker died to another worker. Each try announces its start as an
  event on the scheduler, so a row's `attempts` counts the tries the sweep heard of.
- A run that does not come back as a row (Dask gave up on it after its workers died:
  KilledWorker; it was cancelled; the workers could not load it) is left out: the other runs go
  on, then `run` raises a ClusterError naming it, and the same command runs it again.
- A lost scheduler ends `run` at once with a ClusterError; every row handed in before is kept.
"""

from __future__ import annotations

import asyncio
import logging
import socket
import sys
import threading
import time
import uuid
from collections import Counter
from contextlib import contextmanager, nullcontext
from functools import partial
from itertools import islice
from typing import Any, Iterable, Iterator

from .errors import ClusterError, SweepError
from .pool import RowSink
from .runner import ExecuteFn, run_one
from .spec import RunSpec

CONNECT_TIMEOUT_S = 5.0    # to reach the scheduler at the start (and Dask's own reconnect attempt)
_IN_FLIGHT_PER_WORKER = 4  # tasks queued per cluster thread: enough to keep workers busy, bounded memory
_FETCH_TRIES = 3           # fetches of a finished run's row (its worker may die first: Dask recomputes it)
_SETTLE_S = 1.0            # after a failed fetch, how long the client may take to notice a lost scheduler
_SOCKET_SCHEMES = ("tcp", "tls", "ws", "wss")  # addresses with a host and port to probe first


def run_on_worker(execute_fn: ExecuteFn, topic: str, spec: RunSpec) -> dict[str, Any]:
    """The task on a Dask worker: announce this try of the run on `topic`, then run it."""
    from distributed import get_worker

    get_worker().log_event(topic, spec.key)
    return run_one(execute_fn, spec)


class DaskPool:
    """Same interface as `LocalPool`: `run(specs, on_row)`, then `close()`. Connects at once, so an
    address with no scheduler is a SweepError before the sweep writes anything."""

    def __init__(self, address: str, execute_fn: ExecuteFn) -> None:
        try:
            import dask.distributed  # noqa: F401  (only needed with --scheduler)
        except ImportError:
            raise SweepError(f"--scheduler {address}: dask.distributed is not installed "
                             f"(pip install 'dask[distributed]')") from None
        self.address = address
        self.execute_fn = execute_fn
        self.client = connect(address)

    def close(self) -> None:
        # Closing a client whose scheduler is gone stops its reconnect attempt, which Dask logs as
        # an error with a traceback: the sweep has said what happened in its own one line.
        with _logging_off() if self.client.status != "running" else nullcontext():
            try:
                self.client.close(timeout=CONNECT_TIMEOUT_S)
            except Exception:  # nothing left to release where the scheduler is gone
                pass

    def run(self, specs: Iterable[RunSpec], on_row: RowSink) -> None:
        from dask.distributed import as_completed

        client = self.client
        topic = f"fleetpark-sweep-{uuid.uuid4().hex}"  # this call's runs only
        starts = _TryCounter()
        try:
            client.subscribe_topic(topic, starts.record)  # sent before the tasks: no start is missed
            threads = sum(client.nthreads().values())
        except Exception as exc:
            raise self._scheduler_lost(exc) from None
        if threads == 0:  # not an error (workers may be starting), but a sweep that waits should say why
            print(f"sweep: no workers at {self.address} yet; the runs wait for them "
                  f"(dask worker {self.address} --nthreads 1)", file=sys.stderr)
        threads = max(1, threads)
        task = partial(run_on_worker, self.execute_fn, topic)
        pending = iter(specs)
        by_future: dict[Any, RunSpec] = {}
        fetches: Counter[str] = Counter()
        lost: list[tuple[str, str]] = []

        def submit(n: int) -> list[Any]:
            out = []
            for spec in islice(pending, n):
                try:
                    fut = client.submit(task, spec, pure=False)
                except Exception as exc:  # the client closed: its scheduler is gone
                    raise self._scheduler_lost(exc) from None
                by_future[fut] = spec
                out.append(fut)
            return out

        completed = as_completed(submit(threads * _IN_FLIGHT_PER_WORKER), loop=client.loop)
        for fut in completed:
            spec = by_future[fut]
            try:
                row = fut.result()
            except Exception as exc:
                if self._scheduler_gone(exc):
                    raise self._scheduler_lost(exc) from None
                fetches[spec.key] += 1
                if fut.status not in ("error", "cancelled") and fetches[spec.key] < _FETCH_TRIES:
                    completed.add(fut)  # the fetch failed, not the task: Dask recomputes a row whose worker died
                    continue
                lost.append((spec.key, _one_line(exc)))  # KilledWorker, cancelled, not loadable on the workers
            else:
                row["attempts"] = starts.take(spec.key)
                on_row(row)
            del by_future[fut]
            completed.update(submit(1))
        if lost:
            key, why = lost[0]
            runs = "1 run" if len(lost) == 1 else f"{len(lost)} runs"
            raise ClusterError(f"--scheduler {self.address}: {runs} did not come back from the cluster "
                               f"(first {key}: {why})")

    def _scheduler_gone(self, exc: BaseException) -> bool:
        """Whether `exc` (from fetching a row) means the scheduler is lost. A broken connection can
        be seen here a moment before the client marks itself disconnected: wait for that."""
        if getattr(exc, "reason", None) == "scheduler-connection-lost":
            return True
        deadline = time.monotonic() + (_SETTLE_S if isinstance(exc, OSError) else 0.0)
        while self.client.status == "running":
            if time.monotonic() >= deadline:
                return False
            time.sleep(0.05)
        return True

    def _scheduler_lost(self, exc: BaseException) -> ClusterError:
        return ClusterError(f"--scheduler {self.address}: lost the scheduler ({type(exc).__name__})")


class _TryCounter:
    """The tries of each run, counted from the events they send as they start (`run_on_worker`).
    The client hands an event over before the row of the same try, both coming from the scheduler
    in the order the worker sent them, so a row's count is complete when the row arrives."""

    def __init__(self) -> None:
        self._tries: Counter[str] = Counter()
        self._lock = threading.Lock()  # record() runs on the client's event loop thread

    def record(self, event: tuple[float, Any]) -> None:
        with self._lock:
            self._tries[str(event[1])] += 1

    def take(self, key: str) -> int:
        with self._lock:
            return max(1, self._tries.pop(key, 0))


def connect(address: str) -> Any:
    """A client of the scheduler at `address`, or a SweepError within a few seconds: an address that
    is not one, a host that does not resolve, a port nobody listens on, or no Dask scheduler there."""
    from dask.distributed import Client
    from distributed.comm.addressing import get_address_host_port, parse_address

    try:
        scheme, _ = parse_address(address)
        host_port = get_address_host_port(address) if scheme in _SOCKET_SCHEMES else None
    except ValueError as exc:
        raise SweepError(f"--scheduler {address}: not a scheduler address ({exc})") from None
    if host_port is not None:  # a refused port or an unknown host is known at once (Dask retries until its timeout)
        try:
            socket.create_connection(host_port, timeout=CONNECT_TIMEOUT_S).close()
        except OSError as exc:
            raise SweepError(f"--scheduler {address}: cannot connect ({exc.strerror or exc})") from None
    try:  # Dask's handshake alone first: a Client that fails to start hangs in its own clean-up
        asyncio.run(asyncio.wait_for(_handshake(address), CONNECT_TIMEOUT_S))
        return Client(address, timeout=f"{CONNECT_TIMEOUT_S}s", set_as_default=False)
    except Exception as exc:  # something else listens there (the dashboard's HTTP, say), or nothing answers
        raise SweepError(f"--scheduler {address}: no Dask scheduler answers there "
                         f"({_one_line(exc)[:100]})") from None


async def _handshake(address: str) -> None:
    from distributed.comm import connect as open_comm

    comm = await open_comm(address, timeout=CONNECT_TIMEOUT_S)
    await comm.close()


@contextmanager
def _logging_off() -> Iterator[None]:
    previous = logging.root.manager.disable
    logging.disable(logging.CRITICAL)
    try:
        yield
    finally:
        logging.disable(previous)


def _one_line(exc: BaseException) -> str:
    text = " ".join(str(exc).split())
    text = f"{type(exc).__name__}: {text}" if text else type(exc).__name__
    return text if len(text) <= 200 else text[:197] + "..."
