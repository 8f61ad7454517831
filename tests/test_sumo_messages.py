"""SUMO's warnings through the log file: the expected one dropped, the rest passed on."""

from __future__ import annotations

import dataclasses
import tempfile

import libsumo
import pytest

from fleetpark_cosim.config import load_config
from fleetpark_cosim.layout import LaneId, build_lot
from fleetpark_cosim.paths import DEFAULT_CONFIG
from fleetpark_cosim.sumo.bridge import Arrival, open_lot_sumo
from fleetpark_cosim.sumo.messages import SumoWarnings
from fleetpark_cosim.sumo.network import ensure_network

EXPECTED = ("Warning: Action step length '1.00' is used for vehicle type 'fleet_placed' but "
            "step-method.ballistic was not set. This may cause collisions.")


def test_only_unexpected_warnings_are_passed_on(capsys) -> None:
    w = SumoWarnings("fleet_placed")
    other = "Warning: Vehicle 'v001'; collision with vehicle 'v002', lane='lot_near_0', gap=-0.50, time=12.30."
    w.path.write_text("\n".join([EXPECTED, other, "Error: something SUMO printed already",
                                 EXPECTED.replace("fleet_placed", "someone_elses_type")]) + "\n")
    assert w.collect() == [other, EXPECTED.replace("fleet_placed", "someone_elses_type")]
    assert capsys.readouterr().err.splitlines() == w.unexpected
    assert not w.path.exists()


@pytest.mark.sumo
def test_a_real_warning_reaches_stderr_and_the_expected_one_does_not(capfd) -> None:
    """With the real SUMO: a taken-over vehicle (the placed type's action step warning) and a
    collision SUMO warns about, by two placed bodies in one place."""
    cfg = load_config(DEFAULT_CONFIG)
    lot = build_lot(cfg.lot)
    net = ensure_network(cfg, lot)
    bridge = open_lot_sumo(cfg, lot, net, [Arrival("a", 0.1, LaneId.LEFT), Arrival("b", 0.2, LaneId.LEFT)], seed=1)
    try:
        for _ in range(3):
            bridge.step()
        for v in bridge.approaching():
            bridge.take_over(v.vehicle_id)
        pose = bridge.pose_of("a")
        for _ in range(3):
            for vid in ("a", "b"):
                bridge.place(vid, pose, on_lane=True)
            bridge.step()
        assert bridge.counters().collisions > 0
        assert capfd.readouterr().err == ""  # SUMO's warnings wait in the log until it closes
    finally:
        bridge.close()
    err = capfd.readouterr().err
    assert "collision" in err and "Action step length" not in err
    assert bridge.unexpected_warnings and all("collision" in w for w in bridge.unexpected_warnings)
    assert not libsumo.simulation.isLoaded()


@pytest.mark.sumo
def test_a_sumo_that_cannot_start_leaves_no_log_behind(tmp_path, monkeypatch) -> None:
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    cfg = load_config(DEFAULT_CONFIG)
    lot = build_lot(cfg.lot)
    net = dataclasses.replace(ensure_network(cfg, lot), net=tmp_path / "missing.net.xml")
    with pytest.raises(Exception):
        open_lot_sumo(cfg, lot, net, [Arrival("a", 0.1, LaneId.LEFT)], seed=1)
    assert list(tmp_path.glob("fleetpark-sumo-*.log")) == []
