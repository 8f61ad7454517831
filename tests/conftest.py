"""Shared test setup."""

from __future__ import annotations

import pytest

from fleetpark_cosim.config import load_config
from fleetpark_cosim.paths import DEFAULT_CONFIG

# The paper network's stamp as checked out, read before any test can rebuild the files: a
# committed network built from other settings would otherwise be rebuilt, and so hidden, by
# the first test that runs SUMO.
_cfg = load_config(DEFAULT_CONFIG)
COMMITTED_PAPER_STAMP = (_cfg.resolve_path(_cfg.sumo.net_dir) / "lot.stamp.json").read_text()


# --------------------------------------------------------------------------- markers say what a test needs

@pytest.fixture(autouse=True)
def _sumo_needs_the_marker(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> None:
    """A test without the `sumo` marker that starts a libsumo simulation in this process fails,
    naming itself (runs in subprocesses and sweep workers are not seen; mark those by hand)."""
    if request.node.get_closest_marker("sumo") is not None:
        return
    try:
        import libsumo
    except ImportError:
        return

    def refuse(*args, **kwargs):
        raise AssertionError(f"{request.node.nodeid} starts SUMO: mark it @pytest.mark.sumo")

    monkeypatch.setattr(libsumo, "start", refuse)
    monkeypatch.setattr(libsumo, "load", refuse)
