"""Sweep reports: per-setting statistics, best dp, improvement over RS with bootstrap intervals,
figures (PNG + CSV) and report.md (see docs/sweeps.md)."""

from .build import Report, ReportError, make_report, report_from_table
from .stats import BootstrapSettings, best_dp, improvement_over_rs, setting_stats

__all__ = ["BootstrapSettings", "Report", "ReportError", "best_dp", "improvement_over_rs", "make_report",
           "report_from_table", "setting_stats"]
