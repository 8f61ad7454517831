"""Output folders are checked before any work: a run or a sweep that could not write its results
should say so at once, not after simulating.

A run folder is written whole (`RunFolder`): into a hidden sibling folder, renamed to its name at
the end, under a lock that keeps a second run out of it. A reader never sees half a run folder, two
runs never mix their files in one, and a run killed on the way leaves nothing under the name.
"""

from __future__ import annotations

import fcntl
import os
import shutil
import tempfile
from pathlib import Path
from typing import IO


class OutputDirError(ValueError):
    """An output folder that cannot be written; the message names it (the CLI prints it, exit code 2)."""


def output_path(value: str, flag: str = "--out") -> Path:
    """The path a flag names; the empty string names no folder (Path("") would be the working directory)."""
    if not value.strip():
        raise OutputDirError(f"{flag}: {value!r} names no folder")
    return Path(value).expanduser()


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
        _probe(path)
    except OSError as exc:
        raise OutputDirError(f"{flag}: cannot write to {path} ({exc.strerror or exc})") from None
    return path


def _probe(folder: Path) -> None:
    with tempfile.NamedTemporaryFile(dir=folder, prefix=".fleetpark-write-check-"):
        pass


# --------------------------------------------------------------------------- locks

def try_lock(path: Path) -> IO | None:
    """An exclusive lock on the file at `path` (created if missing), held while the returned file is
    open; None if another process holds it. The operating system drops it when its process dies
    (kill -9 included). A lock file its holder deleted on release (`release_lock`) is not taken:
    the lock is that of the file at `path` now."""
    while True:
        fh = open(path, "a+")
        try:
            fcntl.flock(fh, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            fh.close()
            return None
        try:
            current = os.stat(path).st_ino == os.fstat(fh.fileno()).st_ino
        except FileNotFoundError:
            current = False
        if current:
            return fh
        fh.close()  # its holder deleted it between our open and our lock: try the file there now


def release_lock(fh: IO, path: Path | None = None) -> None:
    """Release a lock of `try_lock`; with `path`, delete its file first (no lock file is left)."""
    if path is not None:
        path.unlink(missing_ok=True)
    fh.close()


# --------------------------------------------------------------------------- run folders

RUN_SUMMARY = "summary.json"   # written last into a run folder: a folder with it holds a finished run


class RunFolder:
    """A run folder written whole: `check()` before any work, `open()` (returns the folder to write
    into), `commit()` when every file is written, `close()` always (a context manager does it).

    The files go to `.NAME.partial` beside the folder and are renamed to NAME by commit; a finished
    run folder already there is replaced (commit says so). `.NAME.lock`, flock'd while the run
    writes, keeps a second run out; both hidden entries are gone once the run has ended, and a run
    killed on the way leaves them for the next run into NAME to clear.
    """

    def __init__(self, path: Path, flag: str = "--out") -> None:
        self.shown = Path(path).expanduser()     # as the user named it, for messages
        self.path = self.shown.resolve()
        self.flag = flag
        self.partial = self.path.with_name(f".{self.path.name}.partial")
        self.lock_path = self.path.with_name(f".{self.path.name}.lock")
        self._lock: IO | None = None
        self._keep = False

    def _error(self, exc: OSError) -> OutputDirError:
        return OutputDirError(f"{self.flag}: cannot write to {self.shown} ({exc.strerror or exc})")

    def check(self) -> None:
        """Refuse a folder that cannot be written or holds something that is not a run; writes nothing
        but probe files that are gone at once."""
        path = self.path
        if path.exists() and not path.is_dir():
            raise OutputDirError(f"{self.flag}: {self.shown} is a file, not a folder")
        # the folder itself where it exists, and the nearest existing folder above it (its hidden
        # siblings go into its parent)
        above = next(p for p in path.parents if p.exists() or p == p.parent)
        try:
            if path.is_dir():
                _probe(path)
            if not above.is_dir():
                raise NotADirectoryError(20, "Not a directory")
            _probe(above)
        except OSError as exc:
            raise self._error(exc) from None
        if path.is_dir() and not self._replaceable():
            raise OutputDirError(f"{self.flag}: {self.shown} holds files but no run ({RUN_SUMMARY}): a run "
                                 f"replaces only a run folder; give a new or an empty folder")

    def _replaceable(self) -> bool:
        """Whether the folder at the name may be replaced: empty, or a finished run's."""
        return not any(self.path.iterdir()) or (self.path / RUN_SUMMARY).is_file()

    def open(self) -> Path:
        """Take the folder's lock and make the empty folder the run writes into (clearing what a killed
        run left there); returns it."""
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._lock = try_lock(self.lock_path)
        except OSError as exc:
            raise self._error(exc) from None
        if self._lock is None:
            raise OutputDirError(f"{self.flag}: {self.shown}: another run is writing this folder")
        try:
            shutil.rmtree(self.partial, ignore_errors=True)
            self.partial.mkdir()
        except OSError as exc:
            self.close()
            raise self._error(exc) from None
        return self.partial

    def commit(self) -> bool:
        """Rename the written folder to its name; True if it replaced a finished run folder there."""
        if not self.path.exists():
            os.rename(self.partial, self.path)
            return False
        if not self.path.is_dir() or not self._replaceable():  # filled with something else meanwhile
            self._keep = True
            raise OutputDirError(f"{self.flag}: {self.shown} was filled with other files during the run; "
                                 f"the run's folder is {self.partial}")
        replaced = (self.path / RUN_SUMMARY).is_file()
        old = self.path.with_name(f".{self.path.name}.replaced")
        shutil.rmtree(old, ignore_errors=True)
        os.rename(self.path, old)
        os.rename(self.partial, self.path)
        shutil.rmtree(old, ignore_errors=True)
        return replaced

    def clear(self) -> None:
        """Clear what a run that ended on the way (its process killed) left: its partial folder and
        lock, unless another run holds the lock now."""
        lock = try_lock(self.lock_path)
        if lock is not None:
            shutil.rmtree(self.partial, ignore_errors=True)
            release_lock(lock, self.lock_path)

    def close(self) -> None:
        """Drop an uncommitted folder and release the lock."""
        if self._lock is None:
            return
        if not self._keep:
            shutil.rmtree(self.partial, ignore_errors=True)
        release_lock(self._lock, self.lock_path)
        self._lock = None

    def __enter__(self) -> Path:
        return self.open()

    def __exit__(self, *exc: object) -> None:
        self.close()
