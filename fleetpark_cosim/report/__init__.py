"""Sweep reports: per-setting statistics, best dp, improvement over RS with bootstrap intervals,
figures (PNG + CSV) and report.md (see docs/sweeps.md)."""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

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


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(importlib.import_module(f".{module}", __name__), name)
