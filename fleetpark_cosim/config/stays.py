"""The stays CSV a config may name (demand.stay = "csv"): read and checked, one line per problem.

The file is read when the config is loaded (scenario_config.check_files), so that a bad file is
refused before a run folder is made, and again where the stays are drawn (demand.arrival_stays).
"""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path

from .errors import ConfigError
from .files import read_text


def read_stays_csv(path: Path, vehicle_ids: list[str]) -> dict[str, float]:
    """Stays (s) by vehicle from a CSV with columns vehicle_id, stay_s; every vehicle must be there."""
    stays: dict[str, float] = {}
    reader = csv.DictReader(io.StringIO(read_text(path, "demand.stay_csv", "CSV file"), newline=""))
    if reader.fieldnames is None or not {"vehicle_id", "stay_s"} <= set(reader.fieldnames):
        raise ConfigError(f"demand.stay_csv: {path} needs the columns vehicle_id and stay_s, "
                          f"has {reader.fieldnames}")
    for line, row in enumerate(reader, start=2):
        text = (row["stay_s"] or "").strip()
        try:
            value = float(text)
        except ValueError:
            raise ConfigError(f"demand.stay_csv: {path} line {line}: stay_s {text!r} is not a number") from None
        if not math.isfinite(value) or value < 0:
            raise ConfigError(f"demand.stay_csv: {path} line {line}: stay_s {text!r} must be a finite "
                              f"number >= 0")
        stays[row["vehicle_id"].strip()] = value
    if not stays:  # a rate profile's vehicles are known only when drawn: say it here, not in the run
        raise ConfigError(f"demand.stay_csv: {path} has no stays (its header alone)")
    missing = [v for v in vehicle_ids if v not in stays]
    if missing:
        more = f" and {len(missing) - 1} more" if len(missing) > 1 else ""
        raise ConfigError(f"demand.stay_csv: {path} has no stay for vehicle {missing[0]}{more}")
    return stays
