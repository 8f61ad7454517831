"""Run seeds in [0, 2**63 - 1] reach SUMO as seeds it accepts; those it accepted before are unchanged."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from fleetpark_cosim.cli import main
from fleetpark_cosim.config import MAX_SEED, load_config
from fleetpark_cosim.layout import build_lot
from fleetpark_cosim.paths import DEFAULT_CONFIG
from fleetpark_cosim.sumo.bridge import sumo_command
from fleetpark_cosim.sumo.network import ensure_network
from fleetpark_cosim.sumo.seed import SUMO_MAX_SEED, sumo_seed


def test_seeds_sumo_accepts_are_passed_unchanged() -> None:
    for seed in (0, 1, 1013, 2**31 - 2, SUMO_MAX_SEED):
        assert sumo_seed(seed) == seed


def test_larger_seeds_are_hashed_into_sumos_range_deterministically() -> None:
    big = [SUMO_MAX_SEED + 1, SUMO_MAX_SEED + 2, 2**32, 2**40 + 7, MAX_SEED - 1, MAX_SEED]
    mapped = [sumo_seed(s) for s in big]
    assert all(0 <= m <= SUMO_MAX_SEED for m in mapped)
    assert len(set(mapped)) == len(big)             # neighbouring seeds do not collide
    assert mapped != [s & SUMO_MAX_SEED for s in big]  # a hash, not the low bits
    assert mapped == [sumo_seed(s) for s in big]
    with pytest.raises(ValueError, match="-1 is negative"):
        sumo_seed(-1)


def test_the_sumo_command_carries_the_mapped_seed() -> None:
    cfg = load_config(DEFAULT_CONFIG)
    net = ensure_network(cfg, build_lot(cfg.lot))
    for seed in (7, MAX_SEED):
        cmd = sumo_command(cfg, net, seed)
        assert cmd[cmd.index("--seed") + 1] == str(sumo_seed(seed))


@pytest.mark.sumo
@pytest.mark.parametrize("seed", [SUMO_MAX_SEED + 1, MAX_SEED])
def test_a_run_with_a_seed_past_sumos_range_completes(seed: int, tmp_path: Path,
                                                      capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "run"
    assert main(["run", "--seed", str(seed), "--vehicles", "6", "--out", str(out)]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["settings"]["seed"] == seed
    assert summary["results"]["status"] == "completed" and summary["results"]["n_parked"] == 6
    assert capsys.readouterr().err == ""
