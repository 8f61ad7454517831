"""Algorithm 1 of the paper ("SpotSearch") within one section, on (X, Y) spot addresses.

X = 0 is the column farthest along the driving path, Y = 0 the row next to the inner lane
(SPEC "Spot address"). The search checks (x, Y0), then (x, 1 - Y0), then steps to
(x + 1 + dp, Y0); past the last column it loops back by lines 4-8 of the algorithm.

The one deviation from the printed algorithm: as printed, the loop-back can bring the search
back to a column it has already checked, after which it cycles forever over the same columns
(e.g. dp = 3, N_X = 22 only ever visits the even columns). Here, when x (after the loop-back)
is a column already checked in this search, it advances one column at a time to the first
unchecked one, and when every column has been checked the section is full. The printed
algorithm can only find a spot before its first repeat, so wherever it terminates the two
give the same spot (see docs/allocation.md and tests/test_allocation.py).
"""

from __future__ import annotations

import numbers
from collections.abc import Callable

from .errors import AllocationError

Address = tuple[int, int]
"""A spot address within one section: (X, Y)."""


def spot_search(dp: int, x0: int, y0: int, n_x: int,
                taken: Callable[[int, int], bool]) -> Address | None:
    """Algorithm 1 within one section: the (X, Y) of the spot to assign, or None when the section is full.

    dp: search interval Delta p (columns skipped between checks, >= 0); x0: initial column X_0 (>= 0,
    may be >= n_x: it loops back like any other x); y0: preferred row Y_0 (0 or 1); n_x: columns N_X;
    taken(X, Y): whether that spot is occupied or already assigned.
    """
    dp, x0, y0, n_x = _check(dp, x0, y0, n_x)
    checked = [False] * n_x
    n_checked = 0
    x = x0
    while True:
        # Lines 4-8: loop back past the last column.
        if x >= n_x:
            x = (x + 1) % n_x if n_x % (dp + 1) == 0 else x % n_x
        # The termination guard (the one deviation): never check a column twice.
        while checked[x]:
            if n_checked == n_x:
                return None
            x = (x + 1) % n_x
        checked[x] = True
        n_checked += 1
        if not taken(x, y0):
            return x, y0
        if not taken(x, 1 - y0):
            return x, 1 - y0
        x = x + 1 + dp


def _check(dp: int, x0: int, y0: int, n_x: int) -> tuple[int, int, int, int]:
    for name, value in (("dp", dp), ("x0", x0), ("y0", y0), ("n_x", n_x)):
        if isinstance(value, bool) or not isinstance(value, numbers.Integral):
            raise AllocationError(f"spot_search: {name} must be an integer, got {value!r}")
    dp, x0, y0, n_x = int(dp), int(x0), int(y0), int(n_x)
    if dp < 0:
        raise AllocationError(f"spot_search: dp must be >= 0, got {dp}")
    if x0 < 0:
        raise AllocationError(f"spot_search: x0 must be >= 0, got {x0}")
    if y0 not in (0, 1):
        raise AllocationError(f"spot_search: y0 must be 0 or 1, got {y0}")
    if n_x < 1:
        raise AllocationError(f"spot_search: n_x must be at least 1, got {n_x}")
    return dp, x0, y0, n_x
