"""Rerun component columns built straight from numpy arrays as Arrow arrays.

Rerun's archetype `columns()` builders convert their input row by row in Python; a flush sends
thousands of rows per entity, and these helpers build the same Arrow layouts (the types are
taken from Rerun's own component batches) in a few vectorised calls.
"""

from __future__ import annotations

import numpy as np
import pyarrow as pa
import rerun as rr

# Arrow types of Rerun's components, read once from its own batches
_POINT2 = rr.components.Position2DBatch([[0.0, 0.0]]).as_arrow_array().type   # fixed_size_list<float32, 2>
_STRIP2 = rr.components.LineStrip2DBatch([[[0.0, 0.0], [1.0, 1.0]]]).as_arrow_array().type
_BLOB = rr.components.BlobBatch([b"\x00"]).as_arrow_array().type                  # list<uint8 not null>


class ArrowBatch:
    """A ready Arrow array as a Rerun component batch (`rerun.ComponentBatchLike`)."""

    def __init__(self, array: pa.Array) -> None:
        self._array = array

    def as_arrow_array(self) -> pa.Array:
        return self._array


def column(descriptor: rr.ComponentDescriptor, array: pa.Array, lengths=None) -> rr.ComponentColumn:
    """Values of `array` per row of a `send_columns` call: one each, or `lengths[i]` in row i."""
    return rr.ComponentColumn(descriptor, ArrowBatch(array), lengths=lengths)


def batch(descriptor: rr.ComponentDescriptor, array: pa.Array) -> rr.DescribedComponentBatch:
    """`array` as the component of one `log` call."""
    return rr.DescribedComponentBatch(ArrowBatch(array), descriptor)


def points2d(xy: np.ndarray) -> pa.Array:
    """(n, 2) -> n 2D points (positions or vectors)."""
    flat = pa.array(np.ascontiguousarray(xy, dtype=np.float32).reshape(-1))
    return pa.FixedSizeListArray.from_arrays(flat, type=_POINT2)


def strips2d(points: np.ndarray, lengths: np.ndarray | None = None) -> pa.Array:
    """(n, m, 2) -> n strips of m points; or (N, 2) points cut into strips of `lengths`."""
    if lengths is None:
        n, m = points.shape[:2]
        offsets = np.arange(0, n * m + 1, m, dtype=np.int32)
    else:
        offsets = np.concatenate([[0], np.cumsum(lengths)]).astype(np.int32)
    return pa.ListArray.from_arrays(pa.array(offsets), points2d(points.reshape(-1, 2)), type=_STRIP2)


def colors(rgb: np.ndarray) -> pa.Array:
    """(n, 3) or (n, 4) uint8 -> n packed RGBA colours (opaque if no alpha is given)."""
    rgb = np.asarray(rgb, dtype=np.uint32)
    alpha = rgb[:, 3] if rgb.shape[1] == 4 else np.uint32(255)
    return pa.array((rgb[:, 0] << 24) | (rgb[:, 1] << 16) | (rgb[:, 2] << 8) | alpha, type=pa.uint32())


def blobs(rows: np.ndarray) -> pa.Array:
    """(n, m) uint8 -> n blobs of m bytes (an image buffer per row), without copying the bytes."""
    n, m = rows.shape
    offsets = pa.array(np.arange(0, n * m + 1, m, dtype=np.int32))
    return pa.ListArray.from_arrays(offsets, pa.array(np.ascontiguousarray(rows, dtype=np.uint8).reshape(-1)),
                                    type=_BLOB)
