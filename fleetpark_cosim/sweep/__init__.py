"""Sweeps: a grid of settings x seeds, run on local processes or a Dask cluster, into a
resumable Parquet results table (see docs/sweeps.md)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..lazy import lazy_exports

# name -> the submodule that defines it, imported on first use: the CLI's start (which registers
# `fleetpark sweep`) imports neither pandas nor the runner unless a sweep runs.
_EXPORTS = {"SweepOutcome": "driver", "default_workers": "driver", "run_sweep": "driver",
            "ClusterError": "errors", "SweepError": "errors", "SweepGrid": "grid",
            "execute": "runner", "run_one": "runner", "run_seed": "seeds",
            "Playback": "spec", "Policy": "spec", "RunSpec": "spec", "RunStatus": "spec", "Setting": "spec",
            "ResultsStore": "store", "read_results": "store",
            "SweepConfig": "sweepfile", "SweepOptions": "sweepfile", "load_sweep_config": "sweepfile"}
__all__ = [
    "ClusterError", "Playback", "Policy", "ResultsStore", "RunSpec", "RunStatus", "Setting", "SweepConfig", "SweepError",
    "SweepGrid", "SweepOptions", "SweepOutcome", "default_workers", "execute", "load_sweep_config",
    "read_results", "run_one", "run_seed", "run_sweep",
]

if TYPE_CHECKING:
    from .driver import SweepOutcome, default_workers, run_sweep
    from .errors import ClusterError, SweepError
    from .grid import SweepGrid
    from .runner import execute, run_one
    from .seeds import run_seed
    from .spec import Playback, Policy, RunSpec, RunStatus, Setting
    from .store import ResultsStore, read_results
    from .sweepfile import SweepConfig, SweepOptions, load_sweep_config

__getattr__ = lazy_exports(__name__, _EXPORTS)
