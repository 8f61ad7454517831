"""A run whose crash cannot go unreported: the simulation runs in a forked child process.

libsumo runs SUMO inside this process, so a crash in SUMO (a segmentation fault on a network it
cannot handle) would end `fleetpark run` with a bare exit code 139 and no word. The run's work is
done by a child forked after every input was checked; the parent passes on what the child prints
(its stdout and stderr, SUMO's own lines among them) and, where a signal ended it, prints one line
naming the run (config and seed) and the signal and exits with EXIT_CRASHED. Its run folder is not
written (the child wrote only its hidden partial folder). Where there is no fork (not POSIX) the
work runs in this process.
"""

from __future__ import annotations

import io
import os
import selectors
import signal
import sys
from typing import Callable

EXIT_CRASHED = 6
PR_SET_PDEATHSIG = 1   # Linux prctl option
_CHUNK = 65536


def run_guarded(work: Callable[[], int], what: str, on_crash: Callable[[], None] = lambda: None) -> int:
    """The exit code of `work()` run in a child process; EXIT_CRASHED (and one line on stderr
    naming `what`, after `on_crash()`) if a signal ended the child. The child ends with this
    process (Linux: its parent-death signal), so killing the run kills its simulation."""
    if not hasattr(os, "fork"):
        return work()
    sys.stdout.flush()
    sys.stderr.flush()
    out_r, out_w = os.pipe()
    err_r, err_w = os.pipe()
    parent = os.getpid()
    pid = os.fork()
    if pid == 0:  # the child: never returns into the caller
        _die_with_parent(parent)
        os.close(out_r)
        os.close(err_r)
        os.dup2(out_w, 1)
        os.dup2(err_w, 2)
        sys.stdout = io.TextIOWrapper(os.fdopen(1, "wb", closefd=False), line_buffering=True)
        sys.stderr = io.TextIOWrapper(os.fdopen(2, "wb", closefd=False), line_buffering=True)
        code = 1
        try:
            code = work()
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else 1
        except KeyboardInterrupt:
            code = 130
        except BaseException:
            import traceback

            traceback.print_exc()
        finally:
            sys.stdout.flush()
            sys.stderr.flush()
            os._exit(code)
    os.close(out_w)
    os.close(err_w)
    try:
        _relay({out_r: sys.stdout, err_r: sys.stderr})
        _, status = os.waitpid(pid, 0)
    except KeyboardInterrupt:  # the child got it too: let it end, then end as interrupted
        os.waitpid(pid, 0)
        raise
    if os.WIFSIGNALED(status):
        on_crash()
        sig = os.WTERMSIG(status)
        name = signal.Signals(sig).name if sig in signal.Signals._value2member_map_ else str(sig)
        print(f"fleetpark: error: the simulation crashed ({name}, inside SUMO or another native library) in "
              f"{what}; no run folder was written", file=sys.stderr)
        return EXIT_CRASHED
    return os.waitstatus_to_exitcode(status)


def _die_with_parent(parent: int) -> None:
    """Linux: this process gets SIGKILL when its parent ends (prctl PR_SET_PDEATHSIG)."""
    if not sys.platform.startswith("linux"):
        return
    import ctypes

    try:
        ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, signal.SIGKILL)
    except (OSError, AttributeError):
        return
    if os.getppid() != parent:  # the parent ended before the signal was set
        os._exit(1)


def _relay(streams: dict[int, io.TextIOBase]) -> None:
    """Copy what arrives on the pipes to their streams until every pipe is closed."""
    sel = selectors.DefaultSelector()
    pending = {fd: b"" for fd in streams}
    for fd in streams:
        sel.register(fd, selectors.EVENT_READ)
    while pending:
        for key, _ in sel.select():
            fd = key.fd
            data = os.read(fd, _CHUNK)
            if not data:
                sel.unregister(fd)
                os.close(fd)
                if pending[fd]:
                    streams[fd].write(pending.pop(fd).decode(errors="replace"))
                else:
                    pending.pop(fd)
                streams[fd].flush()
                continue
            # whole lines at once, so that a stream's lines stay whole when two streams interleave
            text, _, rest = (pending[fd] + data).rpartition(b"\n")
            pending[fd] = rest
            if text:
                streams[fd].write(text.decode(errors="replace") + "\n")
                streams[fd].flush()
    sel.close()
