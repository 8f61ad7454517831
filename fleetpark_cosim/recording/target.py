"""Where a recording goes: an .rrd file, a viewer spawned for it, a running viewer, or several."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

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


def open_stream(target: RecordingTarget, recording_id: str, blueprint: rrb.Blueprint) -> rr.RecordingStream:
    """A recording stream (not the global one) attached to every sink of `target`."""
    rec = rr.RecordingStream(APPLICATION_ID, recording_id=recording_id)
    sinks: list[rr.FileSink | rr.GrpcSink] = []
    if target.path is not None:
        path = Path(target.path)
        if not path.parent.is_dir():
            raise RecordingError(f"recording file: folder {path.parent} does not exist")
        sinks.append(rr.FileSink(path))
    urls: list[str] = []
    if target.spawn:
        rr.spawn(port=DEFAULT_VIEWER_PORT, connect=False, recording=rec)
        urls.append(viewer_url())
    if target.connect is not None and target.connect not in urls:
        urls.append(target.connect)
    sinks += [rr.GrpcSink(url) for url in urls]
    rec.set_sinks(*sinks, default_blueprint=blueprint)
    return rec
