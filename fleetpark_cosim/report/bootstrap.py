"""The bootstrap's settings: a module of its own, so that the CLI names their defaults without pandas."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class BootstrapSettings:
    resamples: int = 2000      # bootstrap resamples per confidence interval
    confidence: float = 0.95   # two-sided, percentile interval
    seed: int = 0              # root of every resampling (recorded in report.md)
