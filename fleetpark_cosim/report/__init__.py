"""Sweep reports: per-setting statistics, best dp, improvement over RS with bootstrap intervals,
figures (PNG + CSV) and report.md (see docs/sweeps.md)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..lazy import lazy_exports

# name -> the submodule that defines it, imported on first use: the CLI's start does not import
# matplotlib unless a report is made.
_EXPORTS = {"Report": "build", "ReportError": "build", "make_report": "build", "report_from_table": "build",
            "BootstrapSettings": "stats", "best_dp": "stats", "improvement_over_rs": "stats",
            "setting_stats": "stats"}
__all__ = ["BootstrapSettings", "Report", "ReportError", "best_dp", "improvement_over_rs", "make_report",
           "report_from_table", "setting_stats"]

if TYPE_CHECKING:
    from .build import Report, ReportError, make_report, report_from_table
    from .stats import BootstrapSettings, best_dp, improvement_over_rs, setting_stats

__getattr__ = lazy_exports(__name__, _EXPORTS)
