"""Rerun recordings of runs: streamed live from the co-simulation or rebuilt from a run folder.

    rec = RunRecorder(cfg, lot, grid_origin_x, grid_origin_y, cell_m, nx, ny, target, run_name)
    rec.log_static(spots)                  # once, before the first step
    rec.log_plan(t_s, vehicle_id, path_xy)  # when a vehicle's plan is made or changes
    rec.log_batch(batch)                   # consecutive steps (capture.StepBatch), or log_step(frame)
    rec.close()

`record_run_dir(run_dir)` drives the same recorder from a run folder's files, so a run looks
the same whether it was recorded live or afterwards. See docs/recording.md.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..lazy import lazy_exports

# name -> the submodule that defines it, imported on first use: a command that does not record
# (`fleetpark run` without --record, the CLI's start) never imports Rerun.
_EXPORTS = {"record_run_dir": "from_run", "RunRecorder": "stream", "RecordingError": "target",
            "RecordingTarget": "target"}
__all__ = ["RecordingError", "RecordingTarget", "RunRecorder", "record_run_dir"]

if TYPE_CHECKING:
    from .from_run import record_run_dir
    from .stream import RunRecorder
    from .target import RecordingError, RecordingTarget

__getattr__ = lazy_exports(__name__, _EXPORTS)
