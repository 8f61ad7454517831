"""A run folder's tables written without pandas, byte for byte as pandas writes them.

Importing pandas costs a `fleetpark run` more than its whole set-up, and the run folder needs
only to_csv and to_parquet of small tables of plain values. A Table keeps its columns as lists
(or numpy arrays) and infers each column's kind as pandas does from the same values; a column it
cannot classify (values pandas would hold in an object column of mixed types) makes it hand the
table to pandas, so the files are pandas' own in every case (tests/test_tables.py compares them).

    Table.from_records(rows, columns, nullable_int=("X",)).to_csv(path, float_format="%.6f")
"""

from __future__ import annotations

import csv
import functools
import json
import math
import numbers
from pathlib import Path
from typing import Any, Sequence

import numpy as np

# a column's kind as pandas infers it from a list of Python values
FLOAT, INT, NULLABLE_INT, BOOL, STR, OBJECT, EMPTY = "float", "int", "Int64", "bool", "str", "object", "empty"


def _is_null(v: Any) -> bool:
    return v is None or (isinstance(v, float) and math.isnan(v))


# a column of one plain type and no missing values: its kind at once, without a pass per test
_ONE_TYPE = {float: FLOAT, np.float64: FLOAT, int: INT, bool: BOOL, np.bool_: BOOL, str: STR}


def column_kind(values: Sequence[Any]) -> str | None:
    """What pandas makes of these values (None: a mixture this module leaves to pandas)."""
    types = set(map(type, values))
    if len(types) == 1:
        kind = _ONE_TYPE.get(next(iter(types)))
        if kind == FLOAT and any(v != v for v in values):
            return FLOAT  # NaN: missing, and the column stays float
        if kind is not None:
            return kind
    present = [v for v in values if not _is_null(v)]
    if not present:
        return EMPTY
    nulls = len(present) < len(values)
    if all(isinstance(v, (bool, np.bool_)) for v in present):
        return OBJECT if nulls else BOOL
    if all(isinstance(v, numbers.Integral) and not isinstance(v, (bool, np.bool_)) for v in present):
        return FLOAT if nulls else INT
    if all(isinstance(v, numbers.Real) and not isinstance(v, (bool, np.bool_)) for v in present):
        return FLOAT
    if all(isinstance(v, str) for v in present):
        return STR
    return None


def _cells(values: Sequence[Any], kind: str, float_format: str) -> list[str]:
    """The column's CSV fields as pandas' to_csv writes them (missing values: na_rep "")."""
    if kind == FLOAT:
        return ["" if _is_null(v) else float_format % v for v in values]
    if kind == NULLABLE_INT:
        return ["" if _is_null(v) else str(int(v)) for v in values]
    return ["" if _is_null(v) else str(v) for v in values]


class Table:
    """Named columns of equal length, in order; written by to_csv / to_parquet (index=False)."""

    def __init__(self, columns: dict[str, Sequence[Any]], nullable_int: Sequence[str] = ()) -> None:
        self.columns = columns
        self.nullable_int = frozenset(nullable_int)   # columns pandas casts to Int64

    @staticmethod
    def from_records(rows: list[dict[str, Any]], columns: Sequence[str], nullable_int: Sequence[str] = ()) -> "Table":
        """As pd.DataFrame(rows, columns=columns) (a key missing from a row: a missing value)."""
        return Table({c: [r.get(c) for r in rows] for c in columns}, nullable_int)

    def __len__(self) -> int:
        return len(next(iter(self.columns.values()))) if self.columns else 0

    def kinds(self) -> dict[str, str] | None:
        """Each column's kind, or None where pandas must write the table."""
        out = {}
        for name, values in self.columns.items():
            kind = _array_kind(values) if isinstance(values, np.ndarray) else column_kind(values)
            if kind is None:
                return None
            if name in self.nullable_int:
                if kind not in (INT, FLOAT, EMPTY) or not _integral(values):
                    return None
                kind = NULLABLE_INT
            out[name] = kind
        if len({len(v) for v in self.columns.values()}) > 1:
            return None
        return out

    def to_frame(self):
        """The pandas DataFrame of these columns (pandas imported here)."""
        import pandas as pd

        df = pd.DataFrame({name: list(values) if not isinstance(values, np.ndarray) else values
                           for name, values in self.columns.items()}, columns=list(self.columns))
        for col in self.nullable_int:
            df[col] = df[col].astype("Int64")
        return df

    def to_csv(self, path: Path, index: bool = False, float_format: str | None = None) -> None:
        """The bytes of DataFrame.to_csv(path, index=False, float_format=float_format)."""
        kinds = self.kinds()
        if kinds is None or index or float_format is None or not _pandas_3():
            self.to_frame().to_csv(path, index=index, float_format=float_format)
            return
        fields = [_cells(values, kinds[name], float_format) for name, values in self.columns.items()]
        with open(path, "w", newline="", encoding="utf-8") as f:
            writer = csv.writer(f, lineterminator="\n")
            writer.writerow(list(self.columns))
            writer.writerows(zip(*fields))

    def to_parquet(self, path: Path, index: bool = False) -> None:
        """The bytes of DataFrame.to_parquet(path, index=False): pyarrow, snappy, pandas' schema metadata."""
        kinds = self.kinds()
        if (kinds is None or index or len(self) == 0 or not set(kinds.values()) <= {FLOAT, BOOL, STR}
                or not _pandas_3() or self._has_nan(kinds)):  # pyarrow writes a NaN of pandas as null
            self.to_frame().to_parquet(path, index=index)
            return
        import pyarrow as pa
        import pyarrow.parquet as pq

        arrays = [_arrow_array(pa, values, kinds[name]) for name, values in self.columns.items()]
        meta = _pandas_metadata(list(self.columns), [kinds[name] for name in self.columns], pa.__version__)
        table = pa.Table.from_arrays(arrays, names=list(self.columns)).replace_schema_metadata({b"pandas": meta})
        pq.write_table(table, path, compression="snappy")


    def _has_nan(self, kinds: dict[str, str]) -> bool:
        return any(np.isnan(np.asarray(self.columns[name], dtype=float)).any()
                   for name, kind in kinds.items() if kind == FLOAT)


def _arrow_array(pa, values: Sequence[Any], kind: str):
    """The Arrow array pyarrow makes of a pandas column of this kind (no missing values), built from
    its buffers: pa.array would import pandas to ask whether the values are a pandas object."""
    n = len(values)
    if kind == FLOAT:
        return pa.Array.from_buffers(pa.float64(), n, [None, pa.py_buffer(np.ascontiguousarray(values, dtype=float))])
    if kind == BOOL:
        bits = np.packbits(np.asarray(values, dtype=bool), bitorder="little")
        return pa.Array.from_buffers(pa.bool_(), n, [None, pa.py_buffer(bits)])
    texts = [str(v) for v in values]
    joined = "".join(texts)
    if joined.isascii():  # one byte a character: the lengths are the strings'
        data, lengths = joined.encode("ascii"), list(map(len, texts))
    else:
        encoded = [t.encode("utf-8") for t in texts]
        data, lengths = b"".join(encoded), list(map(len, encoded))
    offsets = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(lengths, out=offsets[1:])
    return pa.Array.from_buffers(pa.large_string(), n, [None, pa.py_buffer(offsets), pa.py_buffer(data)])


def _array_kind(values: np.ndarray) -> str | None:
    if values.dtype == bool:
        return BOOL
    if values.dtype.kind == "f":
        return FLOAT if values.dtype == np.float64 else None
    if values.dtype.kind == "i":
        return INT if values.dtype == np.int64 else None
    if values.dtype.kind == "U":
        return STR
    return column_kind(values.tolist()) if values.dtype == object else None


def _integral(values: Sequence[Any]) -> bool:
    return all(_is_null(v) or float(v).is_integer() for v in values)


# pandas' type names in its Parquet schema metadata: (pandas_type, numpy_type)
_PANDAS_TYPES = {FLOAT: ("float64", "float64"), BOOL: ("bool", "bool"), STR: ("object", "str")}


def _pandas_metadata(names: list[str], kinds: list[str], pyarrow_version: str) -> bytes:
    """The b"pandas" schema metadata pyarrow's Table.from_pandas writes for a DataFrame of these
    columns (a RangeIndex not kept, no attrs), for the installed pandas."""
    columns = [{"name": n, "field_name": n, "pandas_type": _PANDAS_TYPES[k][0], "numpy_type": _PANDAS_TYPES[k][1],
                "metadata": None} for n, k in zip(names, kinds)]
    meta = {"index_columns": [], "column_indexes": [], "columns": columns, "attributes": {},
            "creator": {"library": "pyarrow", "version": pyarrow_version}, "pandas_version": _pandas_version()}
    return json.dumps(meta).encode("utf8")


@functools.cache
def _pandas_version() -> str:
    """The installed pandas' version, read from its distribution's metadata (pandas not imported)."""
    from importlib.metadata import version

    return version("pandas")


def _pandas_3() -> bool:
    """The column kinds and the metadata above are pandas 3's (its str dtype); another pandas writes itself."""
    return _pandas_version().split(".")[0] == "3"
