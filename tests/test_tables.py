"""A Table writes the bytes pandas writes for the same values (CSV and Parquet), without importing pandas."""

from __future__ import annotations

import math
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from fleetpark_cosim.tables import Table

FLOAT_FORMAT = "%.6f"

COLUMNS = {
    "floats": [1.5, 2.0, -0.25, 1e-7],
    "floats_and_none": [1.5, None, 3.0, None],
    "ints_and_floats": [1, 2.5, 3, 4],
    "ints": [1, 2, 3, 4],
    "ints_and_none": [1, None, 3, None],
    "strs": ["a", "b,c", 'say "x"', "line\nbreak"],
    "strs_and_none": ["a", None, "c", None],
    "unicode": ["ä", "b", "", "ß"],
    "bools": [True, False, True, True],
    "bools_and_none": [True, None, False, None],
    "none": [None, None, None, None],
    "nan": [math.nan, 1.0, 2.0, math.nan],
}


def _csv_of_pandas(rows: list[dict], columns: list[str], tmp_path, nullable=()) -> bytes:
    df = pd.DataFrame(rows, columns=columns)
    for col in nullable:
        df[col] = df[col].astype("Int64")
    path = tmp_path / "pandas.csv"
    df.to_csv(path, index=False, float_format=FLOAT_FORMAT)
    return path.read_bytes()


@pytest.mark.parametrize("name", sorted(COLUMNS))
def test_each_kind_of_column_is_written_as_pandas_writes_it(name, tmp_path):
    values = COLUMNS[name]
    rows = [{"id": i, name: v} for i, v in enumerate(values)]
    nullable = ("ints_and_none",) if name == "ints_and_none" else ()
    ours = tmp_path / "ours.csv"
    Table.from_records(rows, ["id", name], nullable_int=nullable).to_csv(ours, index=False, float_format=FLOAT_FORMAT)
    assert ours.read_bytes() == _csv_of_pandas(rows, ["id", name], tmp_path, nullable)


def test_a_table_of_every_kind_at_once_and_an_empty_one(tmp_path):
    rows = [{k: v[i] for k, v in COLUMNS.items()} for i in range(4)]
    for table_rows in (rows, []):
        ours = tmp_path / "ours.csv"
        Table.from_records(table_rows, list(COLUMNS)).to_csv(ours, index=False, float_format=FLOAT_FORMAT)
        assert ours.read_bytes() == _csv_of_pandas(table_rows, list(COLUMNS), tmp_path)


def test_parquet_is_the_bytes_of_pandas_to_parquet(tmp_path):
    rng = np.random.default_rng(0)
    n = 500
    columns = {"t_s": np.round(np.arange(n) * 0.1, 9), "vehicle_id": np.array([f"v{i % 7:03d}" for i in range(n)]),
               "x": rng.normal(size=n), "mode": [("queue", "maneuver", "parkéd")[i % 3] for i in range(n)],
               "yielding": rng.random(n) < 0.3}
    ours, theirs = tmp_path / "ours.parquet", tmp_path / "pandas.parquet"
    Table(columns).to_parquet(ours, index=False)
    pd.DataFrame(columns).to_parquet(theirs, index=False)
    assert ours.read_bytes() == theirs.read_bytes()


def test_a_mixed_column_is_left_to_pandas(tmp_path):
    rows = [{"a": 1.5}, {"a": "x"}]
    ours = tmp_path / "ours.csv"
    Table.from_records(rows, ["a"]).to_csv(ours, index=False, float_format=FLOAT_FORMAT)
    assert ours.read_bytes() == _csv_of_pandas(rows, ["a"], tmp_path)


def test_writing_a_table_does_not_import_pandas(tmp_path):
    code = ("import sys, numpy as np; from fleetpark_cosim.tables import Table; "
            f"t = Table({{'a': np.arange(3.0), 'b': ['x', 'y', 'z'], 'c': np.array([True, False, True])}}); "
            f"t.to_csv({str(tmp_path / 'a.csv')!r}, index=False, float_format='%.6f'); "
            f"t.to_parquet({str(tmp_path / 'a.parquet')!r}, index=False); print('pandas' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"
