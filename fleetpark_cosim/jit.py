"""numba's compilation as every compiled kernel of the package uses it.

A kernel is written on scalars with the same operations in the same order as the numpy it stands
for, without fused multiply-adds (numba's default), so its answers are those of the numpy to the
last bit. Importing this module imports numba (about 0.3 s): kernels' modules are imported where
a kernel is first needed, never by a run that needs none.
"""

from __future__ import annotations

from typing import Callable, TypeVar

from numba import njit

F = TypeVar("F", bound=Callable)


def compiled(fn: F) -> F:
    """`fn` compiled by numba (no Python objects, the GIL released), its machine code cached on
    disk when numba has a writable place for it (it raises at decoration time when it has none)."""
    try:
        return njit(cache=True, nogil=True)(fn)
    except RuntimeError:
        return njit(nogil=True)(fn)
