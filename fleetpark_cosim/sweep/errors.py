"""The sweep's errors, each printed by the CLI as one line.

A `SweepError` is a user mistake (exit code 2): a bad value, flag or folder, found before anything
is written. A `ClusterError` is the cluster failing under a sweep (exit code 3): the runs it lost
are not stored, every finished run is, and the same command runs the lost ones again.
"""

from __future__ import annotations

EXIT_CLUSTER = 3  # the exit code of `fleetpark sweep` when the cluster failed under it


class SweepError(ValueError):
    """A bad sweep setting, flag or output folder; the message names the bad value."""


class ClusterError(RuntimeError):
    """The Dask cluster lost runs (its scheduler, or runs that did not come back from the workers);
    the message names the scheduler and says how to resume."""
