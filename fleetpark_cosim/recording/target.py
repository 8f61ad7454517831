"""Where a recording goes: an .rrd file, a viewer spawned for it, a running viewer, or several."""

from __future__ import annotations

import os
import shutil
import socket
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING
from urllib.parse import urlsplit

if TYPE_CHECKING:  # Rerun is imported where a stream is opened: the checks below run without it
    import rerun as rr
    import rerun.blueprint as rrb

APPLICATION_ID = "fleetpark-cosim"
DEFAULT_VIEWER_PORT = 9876  # the port `rerun` listens on by default
_URL_SCHEMES = ("rerun://", "rerun+http://", "rerun+https://")


class RecordingError(ValueError):
    """Bad recording input (a target, a run folder, a file); the message names the bad value."""


@dataclass(frozen=True)
class RecordingTarget:
    """Sinks of one recording; any combination, at least one.

    path: write an .rrd file there. spawn: start a Rerun viewer and stream to it.
    connect: stream to a running viewer at this gRPC URL, e.g. rerun+http://127.0.0.1:9876/proxy.
    """

    path: Path | None = None
    spawn: bool = False
    connect: str | None = None
    name: str | None = None              # the recording's name (the run folder's); None: the caller's

    def __post_init__(self) -> None:
        if self.path is None and not self.spawn and self.connect is None:
            raise RecordingError("recording target: give a file, --spawn or --connect ADDRESS")
        if self.connect is not None and not self.connect.startswith(_URL_SCHEMES):
            raise RecordingError(f"--connect: {self.connect!r} is not a Rerun address "
                                 f"(expected rerun+http://HOST:PORT/proxy)")
        if self.path is not None and Path(self.path).suffix != ".rrd":
            raise RecordingError(f"recording file: {self.path} does not end in .rrd")


def viewer_url(port: int = DEFAULT_VIEWER_PORT) -> str:
    """The gRPC URL of a local viewer on `port`."""
    return f"rerun+http://127.0.0.1:{port}/proxy"


def rerun_executable() -> str | None:
    """The viewer shipped with rerun-sdk (next to the interpreter), else one on PATH."""
    here = Path(sys.executable).parent / "rerun"
    return str(here) if here.is_file() else shutil.which("rerun")


def has_display() -> bool:
    return sys.platform in ("darwin", "win32") or bool(os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))


CONNECT_TIMEOUT_S = 3.0


def _host_port(url: str) -> tuple[str, int]:
    """Host and port of a Rerun URL (rerun+http://HOST:PORT/proxy; rerun://HOST:PORT)."""
    parts = urlsplit(url.removeprefix("rerun+"))
    try:
        port = parts.port
    except ValueError:
        raise RecordingError(f"--connect: {url!r} has no valid port") from None
    if port is None:
        port = {"https": 443, "http": 80}.get(parts.scheme, DEFAULT_VIEWER_PORT)
    if not parts.hostname:
        raise RecordingError(f"--connect: {url!r} names no host")
    return parts.hostname, port


def _listening(host: str, port: int) -> OSError | None:
    """None if something accepts connections at host:port, else why not."""
    try:
        socket.create_connection((host, port), timeout=CONNECT_TIMEOUT_S).close()
    except OSError as exc:
        return exc
    return None


def check_target(target: RecordingTarget) -> None:
    """Refuse a target that cannot be reached, before any run starts: a viewer to spawn needs its
    executable and a display; a viewer to connect to must accept connections now (else Rerun
    tries for the whole run and fails only at its end)."""
    if target.spawn:
        if rerun_executable() is None:
            raise RecordingError("--spawn: no Rerun viewer installed (no `rerun` next to Python or on PATH); "
                                 "write the recording with --record and open it where there is one")
        if not has_display():
            raise RecordingError("--spawn: no display to open the Rerun viewer on (DISPLAY and WAYLAND_DISPLAY "
                                 "are unset); write the recording with --record and open it with `fleetpark "
                                 "replay` where there is one")
    if target.connect is not None:
        host, port = _host_port(target.connect)
        problem = _listening(host, port)
        if problem is not None:
            raise RecordingError(f"--connect: no Rerun viewer at {target.connect} ({host}:{port}: "
                                 f"{problem.strerror or problem}); start one with `rerun` first")


def open_stream(target: RecordingTarget, recording_id: str, blueprint: rrb.Blueprint) -> rr.RecordingStream:
    """A recording stream (not the global one) attached to every sink of `target`."""
    import rerun as rr

    rec = rr.RecordingStream(APPLICATION_ID, recording_id=recording_id)
    sinks: list[rr.FileSink | rr.GrpcSink] = []
    if target.path is not None:
        path = Path(target.path)
        if not path.parent.is_dir():
            raise RecordingError(f"recording file: folder {path.parent} does not exist")
        sinks.append(rr.FileSink(path))
    urls: list[str] = []
    if target.spawn:
        try:
            rr.spawn(port=DEFAULT_VIEWER_PORT, connect=False, recording=rec, executable_path=rerun_executable())
        except RuntimeError as exc:  # no viewer executable
            raise RecordingError(f"--spawn: the Rerun viewer did not start ({str(exc).splitlines()[0]})") from None
        if _listening("127.0.0.1", DEFAULT_VIEWER_PORT) is not None:  # it started and died (e.g. no display)
            raise RecordingError(f"--spawn: the Rerun viewer did not start (nothing listens on port "
                                 f"{DEFAULT_VIEWER_PORT}); write the recording with --record instead")
        urls.append(viewer_url())
    if target.connect is not None and target.connect not in urls:
        urls.append(target.connect)
    sinks += [rr.GrpcSink(url) for url in urls]
    rec.set_sinks(*sinks, default_blueprint=blueprint)
    return rec
