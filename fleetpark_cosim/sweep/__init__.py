"""Sweeps: a grid of settings x seeds, run on local processes or a Dask cluster, into a
resumable Parquet results table (see docs/sweeps.md)."""

from .driver import SweepOutcome, default_workers, run_sweep
from .errors import ClusterError, SweepError
from .grid import SweepGrid
from .runner import execute, run_one
from .seeds import run_seed
from .spec import Playback, Policy, RunSpec, RunStatus, Setting
from .store import ResultsStore, read_results
from .sweepfile import SweepConfig, SweepOptions, load_sweep_config

__all__ = [
    "ClusterError", "Playback", "Policy", "ResultsStore", "RunSpec", "RunStatus", "Setting", "SweepConfig", "SweepError",
    "SweepGrid", "SweepOptions", "SweepOutcome", "default_workers", "execute", "load_sweep_config",
    "read_results", "run_one", "run_seed", "run_sweep",
]
