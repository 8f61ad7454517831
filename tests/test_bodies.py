"""The independent overlap check of run folders (tests/bodies.py) finds what it is there to find."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from bodies import overlaps_in_run


def _folder(tmp_path: Path, rows: list[tuple[float, str, float, float, float, str]]) -> Path:
    """A run folder with one initially occupied spot at (0, 0) and the given trajectory rows."""
    pd.DataFrame(rows, columns=["t_s", "vehicle_id", "x", "y", "heading", "mode"]).to_parquet(
        tmp_path / "trajectories.parquet")
    pd.DataFrame({"spot_id": [0, 1], "x_center": [0.0, 30.0], "y_center": [0.0, 0.0],
                  "initially_occupied": [True, False]}).to_csv(tmp_path / "spots.csv", index=False)
    ids = sorted({r[1] for r in rows})
    parked_s = [min((r[0] for r in rows if r[1] == v and r[5] == "parked"), default=np.nan) for v in ids]
    pd.DataFrame({"vehicle_id": ids, "parked_s": parked_s}).to_csv(tmp_path / "vehicles.csv", index=False)
    return tmp_path


def test_two_bodies_side_by_side_pass_and_a_planted_overlap_is_named(tmp_path: Path) -> None:
    # a and b drive side by side 2.2 m apart (bodies 2.0 m wide): close, not overlapping
    rows = [(t, "a", 10.0 + t, 0.0, 0.0, "queuing") for t in (0.0, 0.1, 0.2)]
    rows += [(t, "b", 10.0 + t, 2.2, 0.0, "queuing") for t in (0.0, 0.1, 0.2)]
    (tmp_path / "ok").mkdir()
    found, checked = overlaps_in_run(_folder(tmp_path / "ok", rows))
    assert found == [] and checked == 3
    # at t = 0.2 b swerves into a: only that step is named
    rows[-1] = (0.2, "b", 10.2, 1.5, 0.0, "queuing")
    (tmp_path / "bad").mkdir()
    found, _ = overlaps_in_run(_folder(tmp_path / "bad", rows))
    assert found == ["a and b overlap at t=0.2"]


def test_a_moving_body_over_a_parked_car_is_named_while_the_car_stands(tmp_path: Path) -> None:
    # c rolls across the initially occupied spot at (0, 0), then parks at (30, 0) and stands there
    rows = [(0.0, "c", -6.0, 0.0, np.pi / 2, "maneuvering"), (0.1, "c", 0.5, 0.0, np.pi / 2, "maneuvering"),
            (0.2, "c", 30.0, 0.0, np.pi / 2, "parked")]
    rows += [(t, "d", 30.5, 0.0, np.pi / 2, "maneuvering") for t in (0.1, 0.3)]  # over c once it stands
    found, _ = overlaps_in_run(_folder(tmp_path, rows))
    assert found == ["c overlaps a parked car at t=0.1", "d overlaps a parked car at t=0.3"]
