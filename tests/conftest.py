"""Shared test setup."""

from __future__ import annotations

from fleetpark_cosim.config import load_config
from fleetpark_cosim.paths import DEFAULT_CONFIG

# The paper network's stamp as checked out, read before any test can rebuild the files: a
# committed network built from other settings would otherwise be rebuilt, and so hidden, by
# the first test that runs SUMO.
_cfg = load_config(DEFAULT_CONFIG)
COMMITTED_PAPER_STAMP = (_cfg.resolve_path(_cfg.sumo.net_dir) / "lot.stamp.json").read_text()
