"""The results table of a sweep folder: a Parquet dataset at DIR/results, one row per run.

Written by one process (the sweep's main process), crash-safe without a database:

- each finished run is written at once as its own small file: to DIR/.staging first, then
  renamed into DIR/results (a rename is atomic, so a reader never sees half a file);
- every `compact_every` runs the small files are merged into one, so a 52,800-run sweep does
  not leave 52,800 files. A merge is a short journal in DIR/.staging: the merged file and a
  list of the files it replaces are written there and committed by renaming the list into
  place; then the replaced files are deleted and the merged file is moved into DIR/results.
  If the process dies in between, opening the store again finishes the merge, so no row is
  ever lost or present twice in DIR/results;
- an exclusive lock on DIR/.lock keeps a second sweep out of the same folder (the operating
  system drops it when the process dies, kill -9 included).
"""

from __future__ import annotations

import json
import os
import uuid
from pathlib import Path
from typing import Any, Iterable, Mapping

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from ..outdir import try_lock
from .errors import SweepError
from .rows import SCHEMA

RESULTS = "results"
STAGING = ".staging"
LOCK = ".lock"
_PART = "part-"      # one run
_MERGED = "merged-"  # many runs


class ResultsStore:
    """Append-only, resumable results of one sweep folder. Use as a context manager."""

    def __init__(self, out_dir: str | Path, compact_every: int = 200) -> None:
        if compact_every < 1:
            raise ValueError(f"compact_every must be at least 1, got {compact_every}")
        self.out_dir = Path(out_dir)
        self.results_dir = self.out_dir / RESULTS
        self.staging_dir = self.out_dir / STAGING
        self.compact_every = compact_every
        self._lock_file: Any = None
        self._parts = 0

    # ------------------------------------------------------------------ lifecycle
    def __enter__(self) -> "ResultsStore":
        self.open()
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def open(self) -> None:
        """Take the folder's lock and finish any merge a killed process left half done."""
        self.results_dir.mkdir(parents=True, exist_ok=True)
        self.staging_dir.mkdir(exist_ok=True)
        lock = try_lock(self.out_dir / LOCK)
        if lock is None:
            raise SweepError(f"{self.out_dir}: another sweep is writing to this folder")
        self._lock_file = lock
        recover(self.out_dir)
        self._parts = len(self._files(_PART))

    def close(self) -> None:
        if self._lock_file is not None:
            self._lock_file.close()
            self._lock_file = None

    # ------------------------------------------------------------------ writing
    def append(self, row: Mapping[str, Any]) -> None:
        """Add one run's row to the table now (atomically); merge small files when due."""
        self._require_open()
        table = pa.Table.from_pylist([dict(row)], schema=SCHEMA)
        name = f"{_PART}{uuid.uuid4().hex}.parquet"
        _write_atomic(table, self.staging_dir / name, self.results_dir / name)
        self._parts += 1
        if self._parts >= self.compact_every:
            self.compact()

    def compact(self) -> None:
        """Merge the single-run files into one file."""
        self._require_open()
        self._merge(self._files(_PART))
        self._parts = 0

    def consolidate(self) -> None:
        """Merge every file of the table into one (at the end of a sweep)."""
        self._require_open()
        self._merge(self._files(""))
        self._parts = 0

    def _merge(self, files: list[Path]) -> None:
        if len(files) < 2:
            return
        table = pa.concat_tables([pq.read_table(f, schema=SCHEMA) for f in files])
        merged = f"{_MERGED}{uuid.uuid4().hex}.parquet"
        _write_atomic(table, self.staging_dir / (merged + ".tmp"), self.staging_dir / merged)
        journal = self.staging_dir / (merged + ".json")
        tmp = journal.with_suffix(".json.tmp")
        tmp.write_text(json.dumps({"merged": merged, "replaces": [f.name for f in files]}))
        os.replace(tmp, journal)  # the commit point of the merge
        _finish_merge(self.out_dir, journal)

    # ------------------------------------------------------------------ reading
    def read(self) -> pd.DataFrame:
        return read_results(self.out_dir)

    def finished_keys(self) -> set[str]:
        files = self._files("")
        if not files:
            return set()
        keys = pa.concat_tables([pq.read_table(f, columns=["run_key"]) for f in files]).column("run_key")
        return set(keys.to_pylist())

    def _files(self, prefix: str) -> list[Path]:
        return sorted(p for p in self.results_dir.glob(f"{prefix}*.parquet")
                      if p.name.startswith((_PART, _MERGED)))

    def _require_open(self) -> None:
        if self._lock_file is None:
            raise RuntimeError("ResultsStore is not open")


def read_results(out_dir: str | Path) -> pd.DataFrame:
    """The results table of a sweep folder (an empty table with every column if no run finished)."""
    results = Path(out_dir) / RESULTS
    if not results.is_dir():
        raise SweepError(f"{out_dir}: no results table (expected {results})")
    if not any(results.glob("*.parquet")):
        return SCHEMA.empty_table().to_pandas()
    return pd.read_parquet(results)


def recover(out_dir: Path) -> None:
    """Finish committed merges, drop uncommitted ones and stray temporary files."""
    staging = out_dir / STAGING
    if not staging.is_dir():
        return
    for journal in sorted(staging.glob(f"{_MERGED}*.json")):
        _finish_merge(out_dir, journal)
    for stray in staging.iterdir():  # uncommitted merges and half-written files: their rows are still in place
        stray.unlink()


def _finish_merge(out_dir: Path, journal: Path) -> None:
    """Delete the files a committed merge replaces, then move the merged file in (idempotent)."""
    info = json.loads(journal.read_text())
    results, staging = out_dir / RESULTS, out_dir / STAGING
    for name in info["replaces"]:
        (results / name).unlink(missing_ok=True)
    merged = staging / info["merged"]
    if merged.exists():
        os.replace(merged, results / info["merged"])
    journal.unlink()


def _write_atomic(table: pa.Table, tmp: Path, final: Path) -> None:
    """Write `table` to `tmp`, flush it to disk, then rename it to `final` (same filesystem)."""
    pq.write_table(table, tmp)
    fd = os.open(tmp, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)
    os.replace(tmp, final)


def rows_to_table(rows: Iterable[Mapping[str, Any]]) -> pa.Table:
    """Rows as an Arrow table with the results schema (for fixtures and tools)."""
    return pa.Table.from_pylist([dict(r) for r in rows], schema=SCHEMA)
