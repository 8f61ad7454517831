"""Footprint tables kept on disk: a run's process loads its lot's tables in place of computing them.

The lane tables and the placed maneuvers' footprints (context.py) are the same for every run on
one lot, and computing them is most of a run's set-up. They are stored beside the maneuver
libraries' cache (maneuvers.cache_dir/footprints), one file per table and key; the key is a hash
of everything they are computed from: the lot-level settings (context.context_for's key), the
maneuver library's content, this package's source code, and the numpy and Python that computed
them. A file is written to a temporary name and renamed into place, so two processes that write
it at once each leave a whole file; one that cannot be read or written is computed again. The
KEEP files of each table used last are kept, the others removed when a new one is written.
"""

from __future__ import annotations

import functools
import hashlib
import os
import pickle
import platform
import sys
import tempfile
from pathlib import Path
from typing import Callable, TypeVar

import numpy as np

from .paths import PACKAGE_DIR

T = TypeVar("T")
FOLDER = "footprints"
KEEP = 16   # files kept per table name, the most recently used: an edit of the code makes new ones


@functools.cache
def code_hash() -> str:
    """A hash of this package's Python sources, numpy's version and the interpreter's: a table
    computed by other code is another table."""
    h = hashlib.sha256(f"{np.__version__} {sys.version} {platform.machine()}".encode())
    for path in sorted(PACKAGE_DIR.rglob("*.py")):
        h.update(str(path.relative_to(PACKAGE_DIR)).encode())
        h.update(path.read_bytes())
    return h.hexdigest()


def cache_key(*parts: str) -> str:
    h = hashlib.sha256(code_hash().encode())
    for part in parts:
        h.update(b"\0" + part.encode())
    return h.hexdigest()[:32]


def cached(folder: Path, name: str, key: str, build: Callable[[], T]) -> T:
    """The value stored in folder/FOLDER under name and key, or build()'s, stored there for the next process."""
    path = folder / FOLDER / f"{name}-{key}.pickle"
    try:
        with open(path, "rb") as f:
            value = pickle.load(f)
        os.utime(path)  # used: the last to be pruned
        return value
    except Exception:  # none yet, or one left unreadable (a full disk): computed again
        pass
    value = build()
    _store(path, value)
    _prune(path.parent, name)
    return value


def _prune(folder: Path, name: str) -> None:
    """Remove all but the KEEP most recently used files of `name` (another process may remove them too)."""
    try:
        files = sorted(folder.glob(f"{name}-*.pickle"), key=lambda p: p.stat().st_mtime, reverse=True)
        for old in files[KEEP:]:
            old.unlink(missing_ok=True)
    except OSError:
        return


def _store(path: Path, value: object) -> None:
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    except OSError:
        return  # a read-only cache folder: the tables stay this process's own
    try:
        with os.fdopen(fd, "wb") as f:
            pickle.dump(value, f, protocol=pickle.HIGHEST_PROTOCOL)
        os.chmod(tmp, 0o644)  # mkstemp's file is its owner's alone; the cache is read like the libraries beside it
        os.replace(tmp, path)
    except OSError:
        try:
            os.unlink(tmp)
        except OSError:
            pass
