"""Output folders are checked before any work: a run or a sweep that could not write its results
should say so at once, not after simulating."""

from __future__ import annotations

import tempfile
from pathlib import Path


class OutputDirError(ValueError):
    """An output folder that cannot be written; the message names it (the CLI prints it, exit code 2)."""


def ensure_writable_dir(path: Path, flag: str = "--out") -> Path:
    """Create `path` (and its parents) if missing and check a file can be written in it; returns it.

    A probe file is the only test that holds for every case (a read-only mount, ACLs, root on a
    read-only file system), where permission bits or os.access can say yes wrongly.
    """
    path = Path(path).expanduser()
    if path.exists() and not path.is_dir():
        raise OutputDirError(f"{flag}: {path} is a file, not a folder")
    try:
        path.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=path, prefix=".fleetpark-write-check-"):
            pass
    except OSError as exc:
        raise OutputDirError(f"{flag}: cannot write to {path} ({exc.strerror or exc})") from None
    return path
