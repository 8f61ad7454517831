"""CSV export of a library: one file per maneuver, in the maneuver frame (docs/maneuvers.md)."""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from .library import ManeuverLibrary

COLUMNS = ("t_s", "x", "y", "heading", "v", "steer", "accel")


def export_csv(lib: ManeuverLibrary, out_dir: Path) -> list[Path]:
    """Write <case name>.csv per maneuver into out_dir; returns the paths."""
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    for m in lib:
        path = out_dir / f"{m.case.name}.csv"
        pd.DataFrame({c: getattr(m, c) for c in COLUMNS}).to_csv(path, index=False, float_format="%.10g")
        paths.append(path)
    return paths
