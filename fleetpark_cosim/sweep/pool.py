"""Local worker processes, one simulation each (libsumo runs one simulation per process).

A small pool of our own rather than `concurrent.futures`, because a sweep needs what that
pool cannot do: kill one run that exceeds its wall-clock limit, and survive a worker that
dies (kill -9, a crash inside SUMO) without losing the other workers' runs. Each worker is a
long-lived 'spawn' process that runs one spec at a time and keeps its SUMO between runs.

A run whose worker dies is given once more to a fresh worker; if that one dies too, the run
is recorded as failed. Workers ignore SIGINT so that Ctrl-C reaches only the main process,
and exit on their own when the main process is gone (their pipe closes).
"""

from __future__ import annotations

import multiprocessing as mp
import signal
import time
from collections import deque
from dataclasses import dataclass
from multiprocessing.connection import Connection, wait
from typing import Any, Callable, Iterable

from .rows import failed_row
from .runner import ExecuteFn, run_one
from .spec import RunSpec, RunStatus

RowSink = Callable[[dict[str, Any]], None]
_READY = "ready"
MAX_START_FAILURES = 3  # workers dying before they are ready: the run function cannot be loaded
MAX_ATTEMPTS = 2        # a run is retried once when its worker dies under it
_POLL_S = 0.5           # how often deadlines are checked while waiting (s)


def _worker_main(conn: Connection, execute_fn: ExecuteFn) -> None:
    """Worker loop: receive a spec, send back its row; stop on None or when the main process is gone."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        conn.send(_READY)  # start-up (imports) is over: run time limits count from here
    except (BrokenPipeError, OSError):
        return
    while True:
        try:
            spec = conn.recv()
        except (EOFError, OSError):
            return
        if spec is None:
            return
        row = run_one(execute_fn, spec)
        try:
            conn.send(row)
        except (BrokenPipeError, OSError):
            return


@dataclass
class _Worker:
    process: Any
    conn: Connection
    ready: bool = False
    spec: RunSpec | None = None
    attempts: int = 0
    started: float = 0.0


class LocalPool:
    """Runs specs on `workers` local processes and hands each finished row to a sink, as it arrives."""

    def __init__(self, workers: int, execute_fn: ExecuteFn, run_timeout_s: float = 0.0,
                 start_method: str = "spawn") -> None:
        if workers < 1:
            raise ValueError(f"workers must be at least 1, got {workers}")
        self.workers = workers
        self.execute_fn = execute_fn
        self.run_timeout_s = run_timeout_s
        self._ctx = mp.get_context(start_method)

    def close(self) -> None:
        """Nothing to release: the workers live only while `run` runs."""

    def run(self, specs: Iterable[RunSpec], on_row: RowSink) -> None:
        queue: deque[tuple[RunSpec, int]] = deque((s, 1) for s in specs)
        pool: list[_Worker] = []
        start_failures = 0
        try:
            pool = [self._spawn() for _ in range(min(self.workers, len(queue)))]
            while queue or any(w.spec is not None for w in pool):
                for i, w in enumerate(pool):
                    if w.ready and w.spec is None and queue:
                        spec, attempts = queue.popleft()
                        try:
                            w.conn.send(spec)
                        except OSError:  # the idle worker died: replace it, the run waits
                            queue.appendleft((spec, attempts))
                            pool[i] = self._replace(w)
                            continue
                        w.spec, w.attempts, w.started = spec, attempts, time.monotonic()
                watched = [w for w in pool if w.spec is not None or not w.ready]
                ready = wait([w.conn for w in watched] + [w.process.sentinel for w in watched],
                             timeout=self._wait_timeout([w for w in watched if w.spec is not None]))
                for i, w in enumerate(pool):
                    if not w.ready and (w.conn in ready or w.process.sentinel in ready):
                        if self._receive(w) == _READY:
                            w.ready, start_failures = True, 0
                            continue
                        start_failures += 1
                        if start_failures > MAX_START_FAILURES:
                            raise RuntimeError(f"sweep worker processes die before they start "
                                               f"(exit code {w.process.exitcode}); is the run function importable?")
                        pool[i] = self._replace(w)
                        continue
                    if w.spec is None:
                        continue
                    if w.conn in ready or w.process.sentinel in ready:
                        row = self._receive(w)
                        if row is not None:
                            row["attempts"] = w.attempts
                            w.spec = None
                            on_row(row)
                            continue
                        spec, attempts = w.spec, w.attempts
                        code = w.process.exitcode
                        pool[i] = self._replace(w)
                        if attempts < MAX_ATTEMPTS:
                            queue.appendleft((spec, attempts + 1))
                        else:
                            row = failed_row(spec, f"worker process died under the run "
                                                   f"{attempts} times (exit code {code})")
                            row["attempts"] = attempts
                            on_row(row)
                    elif self.run_timeout_s > 0 and time.monotonic() - w.started > self.run_timeout_s:
                        spec, attempts = w.spec, w.attempts
                        pool[i] = self._replace(w)
                        row = failed_row(spec, f"exceeded the run time limit of {self.run_timeout_s:g} s "
                                               f"(sweep.run_timeout_s)", RunStatus.TIMEOUT)
                        row["attempts"] = attempts
                        row["worker_wall_s"] = self.run_timeout_s
                        on_row(row)
        finally:
            self._shutdown(pool)

    # ------------------------------------------------------------------ helpers
    def _spawn(self) -> _Worker:
        parent, child = self._ctx.Pipe(duplex=True)
        proc = self._ctx.Process(target=_worker_main, args=(child, self.execute_fn), daemon=True)
        proc.start()
        child.close()  # only the worker holds its end: the worker sees EOF when the main process dies
        return _Worker(proc, parent)

    def _replace(self, w: _Worker) -> _Worker:
        self._kill(w)
        return self._spawn()

    @staticmethod
    def _receive(w: _Worker) -> Any:
        try:
            if w.conn.poll():
                return w.conn.recv()
        except (EOFError, OSError):
            pass
        return None

    def _wait_timeout(self, busy: list[_Worker]) -> float:
        if self.run_timeout_s <= 0 or not busy:
            return _POLL_S
        now = time.monotonic()
        left = min(w.started + self.run_timeout_s - now for w in busy)
        return max(0.0, min(_POLL_S, left))

    @staticmethod
    def _kill(w: _Worker) -> None:
        if w.process.is_alive():
            w.process.kill()
        w.process.join(timeout=5)
        w.conn.close()

    def _shutdown(self, pool: list[_Worker]) -> None:
        for w in pool:
            if w.spec is None and w.process.is_alive():
                try:
                    w.conn.send(None)
                except OSError:
                    pass
        deadline = time.monotonic() + 5.0
        for w in pool:
            if w.spec is None:
                w.process.join(timeout=max(0.0, deadline - time.monotonic()))
            self._kill(w)
