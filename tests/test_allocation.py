"""Spot allocation: Algorithm 1 "SpotSearch", the RS / IS / FS policies, lane choice, initial occupancy.

The worked sequences below are derived by hand from Algorithm 1 as printed in the paper
(Sec. IV-A); the comments show the first steps of each derivation. Addresses are
(section, X, Y) with X = 0 the column farthest along the driving path and Y = 0 the row next
to the inner lane; the lot has N_X = 22 columns per section and the far section is searched first.
"""

from __future__ import annotations

import doctest
import itertools
import textwrap
from collections import Counter
from collections.abc import Callable, Sequence

import numpy as np
import pytest

import fleetpark_cosim.allocation as allocation
from fleetpark_cosim.allocation import (AllocationError, AssignmentRequest, FarthestSearch, IntervalSearch,
                                        LotState, RandomSearch, choose_lane, initial_occupancy, make_policy,
                                        spot_search)
from fleetpark_cosim.config import LotConfig, PolicyConfig, load_config
from fleetpark_cosim.layout import LaneId, Lot, build_lot
from fleetpark_cosim.paths import DEFAULT_CONFIG

I, O = LaneId.LEFT, LaneId.RIGHT
N_X = 22
Addr = tuple[str, int, int]


@pytest.fixture(scope="module")
def lot() -> Lot:
    """The paper's geometry with no always-occupied spots (an empty lot is possible)."""
    return build_lot(LotConfig())


@pytest.fixture(scope="module")
def paper_lot() -> Lot:
    return build_lot(load_config(DEFAULT_CONFIG).lot)


def ids(lot: Lot, addrs: Sequence[Addr]) -> frozenset[int]:
    return frozenset(lot.spot_at(s, X, Y).spot_id for s, X, Y in addrs)


def assign_all(lot: Lot, name: str, dp: int, lanes: Sequence[LaneId],
               occupied: Sequence[Addr] = ()) -> list[Addr]:
    """Assign one vehicle per lane entry, in order; the (section, X, Y) each one gets."""
    policy = make_policy(PolicyConfig(name=name, dp=dp), lot, np.random.default_rng(0))
    state = LotState(lot, ids(lot, occupied))
    out = []
    for i, lane in enumerate(lanes):
        spot = policy.assign(AssignmentRequest(f"v{i}", i, lane), state)
        state.assign(f"v{i}", spot)
        out.append((spot.section, spot.X, spot.Y))
    return out


def far(*xy: tuple[int, int]) -> list[Addr]:
    return [("far", X, Y) for X, Y in xy]


# --------------------------------------------------------------------------- the printed algorithm

NO_END = "does not terminate"


def printed_spot_search(dp: int, x0: int, y0: int, n_x: int,
                        taken: Callable[[int, int], bool]) -> tuple[int, int] | None | str:
    """Algorithm 1 line by line, with no termination guard.

    Its state at the top of the loop (after lines 4-8) is a column in [0, n_x) and it is
    deterministic, so if it has not returned after n_x + 1 passes it repeats a column and
    cycles forever: NO_END. If every spot is taken it also cycles; that is reported as None.
    """
    x, y = x0, y0
    for _ in range(n_x + 1):
        if x >= n_x:
            if n_x % (dp + 1) == 0:
                x = (x + 1) % n_x
            else:
                x = x % n_x
        if taken(x, y):
            x, y = x, 1 - y
        else:
            return x, y
        if taken(x, y):
            x, y = x + 1 + dp, y0
        else:
            return x, y
    all_taken = all(taken(c, r) for c in range(n_x) for r in (0, 1))
    return None if all_taken else NO_END


def taken_from(mask: np.ndarray) -> Callable[[int, int], bool]:
    """mask[X, Y] True = taken."""
    return lambda X, Y: bool(mask[X, Y])


# --------------------------------------------------------------------------- spot_search

def test_search_checks_preferred_row_then_other_row_then_steps() -> None:
    taken = {(0, 0)}
    assert spot_search(4, 0, 0, N_X, lambda X, Y: (X, Y) in taken) == (0, 1)
    taken = {(0, 0), (0, 1)}
    assert spot_search(4, 0, 0, N_X, lambda X, Y: (X, Y) in taken) == (5, 0)
    taken = {(0, 0), (0, 1), (5, 0)}
    assert spot_search(4, 0, 0, N_X, lambda X, Y: (X, Y) in taken) == (5, 1)
    # Y0 = 1 checks row 1 first; after a full column it returns to row Y0.
    taken = {(0, 1), (0, 0)}
    assert spot_search(4, 0, 1, N_X, lambda X, Y: (X, Y) in taken) == (5, 1)


def test_loop_back_rule_of_lines_4_to_8() -> None:
    def free_only(*cols: int) -> Callable[[int, int], bool]:
        return lambda X, Y: X not in cols
    # N_X mod (dp+1) != 0 (dp = 3: 22 mod 4 = 2): x <- x mod N_X, 24 -> 2.
    assert spot_search(3, 24, 0, N_X, free_only(*range(N_X))) == (2, 0)
    # N_X mod (dp+1) == 0 (dp = 1: 22 mod 2 = 0): x <- (x+1) mod N_X, 22 -> 1.
    assert spot_search(1, 22, 0, N_X, free_only(*range(N_X))) == (1, 0)
    # dp = 10 (22 mod 11 = 0): 0 -> 11 -> 22 -> 1.
    assert spot_search(10, 0, 0, N_X, free_only(1, 2)) == (1, 0)
    # dp = 21 (22 mod 22 = 0): 0 -> 22 -> 1 -> 23 -> 2.
    assert spot_search(21, 0, 0, N_X, free_only(2, 3)) == (2, 0)


def test_full_section_gives_none() -> None:
    for dp in range(N_X):
        assert spot_search(dp, 5, 1, N_X, lambda X, Y: True) is None


def test_bad_search_arguments_raise_one_line_errors() -> None:
    for kwargs, word in ((dict(dp=-1), "dp"), (dict(x0=-2), "x0"), (dict(y0=2), "y0"), (dict(n_x=0), "n_x"),
                         (dict(dp=1.5), "dp")):
        args = dict(dp=1, x0=0, y0=0, n_x=N_X, taken=lambda X, Y: False) | kwargs
        with pytest.raises(AllocationError, match=word) as err:
            spot_search(**args)
        assert "\n" not in str(err.value)


def test_guard_terminates_where_the_printed_rule_cycles() -> None:
    # dp = 3, N_X = 22: the printed rule visits 0, 4, ..., 20, 2, 6, ..., 18, 0, ... only.
    only_odd_free = lambda X, Y: (X, Y) != (7, 1)  # noqa: E731  only (7, 1) is free
    assert printed_spot_search(3, 0, 0, N_X, only_odd_free) == NO_END
    assert spot_search(3, 0, 0, N_X, only_odd_free) == (7, 1)
    # Guard order: after 18 the wrap gives 0 (checked), advance to 1; then 1, 5, 9, 13, 17, 21, 3, 7.
    order: list[int] = []
    def record(X: int, Y: int) -> bool:
        if Y == 0:
            order.append(X)
        return True
    assert spot_search(3, 0, 0, N_X, record) is None
    assert order == [0, 4, 8, 12, 16, 20, 2, 6, 10, 14, 18, 1, 5, 9, 13, 17, 21, 3, 7, 11, 15, 19]


@pytest.mark.parametrize("n_x", [1, 2, 3, 4, 5])
def test_guard_equals_printed_rule_wherever_it_terminates_exhaustive(n_x: int) -> None:
    """Every occupancy of a small section, every dp, X0 and Y0."""
    disagreements, cycles = 0, 0
    for bits in itertools.product((False, True), repeat=2 * n_x):
        mask = np.array(bits).reshape(n_x, 2)
        taken = taken_from(mask)
        for dp in range(n_x + 1):
            for x0 in range(2 * n_x):
                for y0 in (0, 1):
                    printed = printed_spot_search(dp, x0, y0, n_x, taken)
                    ours = spot_search(dp, x0, y0, n_x, taken)
                    if printed == NO_END:
                        cycles += 1
                        assert ours is not None and not mask[ours]
                    elif printed != ours:
                        disagreements += 1
    assert disagreements == 0
    if n_x >= 4:
        assert cycles > 0  # the guard matters on these sizes


def test_guard_equals_printed_rule_and_terminates_on_random_occupancy() -> None:
    """N_X = 22, every dp in 0..21: if any spot is free a free spot is returned; same as printed when it ends."""
    rng = np.random.default_rng(20240501)
    cycles = 0
    for dp in range(N_X):
        for _ in range(300):
            # Sparse free sets are the adversarial ones: free probability from 0 to 0.2.
            mask = rng.random((N_X, 2)) >= rng.uniform(0.0, 0.2)
            x0, y0 = int(rng.integers(0, N_X + dp + 1)), int(rng.integers(0, 2))
            taken = taken_from(mask)
            ours = spot_search(dp, x0, y0, N_X, taken)
            if mask.all():
                assert ours is None
            else:
                assert ours is not None and not mask[ours]
            printed = printed_spot_search(dp, x0, y0, N_X, taken)
            if printed == NO_END:
                cycles += 1
            else:
                assert printed == ours
    assert cycles > 0


def test_single_free_spot_is_always_found() -> None:
    """Adversarial occupancy: exactly one free spot, every dp, column, row and X0 an IS search can start at."""
    for dp in range(N_X):
        for col in range(N_X):
            for row in (0, 1):
                taken = lambda X, Y, c=col, r=row: (X, Y) != (c, r)  # noqa: E731
                for x0 in range(0, N_X + dp + 1):
                    assert spot_search(dp, x0, 0, N_X, taken) == (col, row)


# --------------------------------------------------------------------------- FS and IS on an empty lot

# FS, 1L inner lane (Y0 = 0), 12 vehicles. Every search starts at X0 = 0 and fills a column's
# two rows, (x, 0) then (x, 1), before stepping x + 1 + dp.
FS_EMPTY = {
    # 0, 1, 2, ...
    0: far((0, 0), (0, 1), (1, 0), (1, 1), (2, 0), (2, 1), (3, 0), (3, 1), (4, 0), (4, 1), (5, 0), (5, 1)),
    # 0, 2, 4, ...
    1: far((0, 0), (0, 1), (2, 0), (2, 1), (4, 0), (4, 1), (6, 0), (6, 1), (8, 0), (8, 1), (10, 0), (10, 1)),
    # 0, 4, 8, ... 20
    3: far((0, 0), (0, 1), (4, 0), (4, 1), (8, 0), (8, 1), (12, 0), (12, 1), (16, 0), (16, 1), (20, 0), (20, 1)),
    # 0, 5, 10, 15, 20, then 25 >= 22 and 22 mod 5 = 2 != 0: x <- 25 mod 22 = 3.
    4: far((0, 0), (0, 1), (5, 0), (5, 1), (10, 0), (10, 1), (15, 0), (15, 1), (20, 0), (20, 1), (3, 0), (3, 1)),
    # 0, 11, then 22 and 22 mod 11 = 0: x <- 23 mod 22 = 1; 12; 23 -> 24 mod 22 = 2; 13.
    10: far((0, 0), (0, 1), (11, 0), (11, 1), (1, 0), (1, 1), (12, 0), (12, 1), (2, 0), (2, 1), (13, 0), (13, 1)),
    # 0, then 22 and 22 mod 22 = 0: x <- 23 mod 22 = 1; 23 -> 2; ...
    21: far((0, 0), (0, 1), (1, 0), (1, 1), (2, 0), (2, 1), (3, 0), (3, 1), (4, 0), (4, 1), (5, 0), (5, 1)),
}

# IS, 1L inner lane, 12 vehicles. The first starts at X0 = 0, each next at X0 = x^{i-1} + 1 + dp.
IS_EMPTY = {
    # X0 = 0, 1, 2, ...
    0: far(*((x, 0) for x in (0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11))),
    # 0, 2, ..., 20; then X0 = 22, 22 mod 2 = 0: x <- 23 mod 22 = 1.
    1: far(*((x, 0) for x in (0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 1))),
    # 0, 4, ..., 20; X0 = 24, 22 mod 4 = 2: x <- 24 mod 22 = 2; 6, 10, 14, 18;
    # X0 = 22 -> 0: (0, 0) is taken, so (0, 1).
    3: far((0, 0), (4, 0), (8, 0), (12, 0), (16, 0), (20, 0), (2, 0), (6, 0), (10, 0), (14, 0), (18, 0), (0, 1)),
    # 0, 5, 10, 15, 20; X0 = 25 -> 3; 8, 13, 18; X0 = 23 -> 1; 6, 11.
    4: far(*((x, 0) for x in (0, 5, 10, 15, 20, 3, 8, 13, 18, 1, 6, 11))),
    # 0, 11; X0 = 22, 22 mod 11 = 0: x <- 1; 12; X0 = 23 -> 24 mod 22 = 2; 13; 3; 14; ...
    10: far(*((x, 0) for x in (0, 11, 1, 12, 2, 13, 3, 14, 4, 15, 5, 16))),
    # 0; X0 = 22 -> 23 mod 22 = 1; X0 = 23 -> 2; ...
    21: far(*((x, 0) for x in (0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11))),
}


@pytest.mark.parametrize("dp", sorted(FS_EMPTY))
def test_fs_sequence_on_empty_lot(lot: Lot, dp: int) -> None:
    assert assign_all(lot, "fs", dp, [I] * 12) == FS_EMPTY[dp]


@pytest.mark.parametrize("dp", sorted(IS_EMPTY))
def test_is_sequence_on_empty_lot(lot: Lot, dp: int) -> None:
    assert assign_all(lot, "is", dp, [I] * 12) == IS_EMPTY[dp]


def test_two_lanes_use_each_lanes_row_first(lot: Lot) -> None:
    lanes = [I, O, O, I, I, O, I, O]
    # FS dp = 4: v1 inner (0,0); v2 outer Y0 = 1: (0,1); v3 outer: column 0 full -> (5,1);
    # v4 inner: (5,0); v5 inner: (10,0); v6 outer: (10,1); ...
    assert assign_all(lot, "fs", 4, lanes) == far((0, 0), (0, 1), (5, 1), (5, 0), (10, 0), (10, 1), (15, 0),
                                                  (15, 1))
    # IS dp = 4: X0 = 0, 5, 10, 15, 20, 25 -> 3, 8, 13 with each vehicle's own Y0.
    assert assign_all(lot, "is", 4, lanes) == far((0, 0), (5, 1), (10, 1), (15, 0), (20, 0), (3, 1), (8, 0),
                                                  (13, 1))


def test_is_dp1_fills_far_section_then_near_with_the_guard(lot: Lot) -> None:
    """IS dp = 1, 1L inner, 45 vehicles on an empty lot: vehicle 44 needs the termination guard."""
    got = assign_all(lot, "is", 1, [I] * 45)
    expected = (
        # v1-v11: X0 = 0, 2, ..., 20 in row 0.
        far((0, 0), (2, 0), (4, 0), (6, 0), (8, 0), (10, 0), (12, 0), (14, 0), (16, 0), (18, 0), (20, 0))
        # v12-v22: X0 = 22 -> 23 mod 22 = 1; 3, ..., 21 in row 0.
        + far((1, 0), (3, 0), (5, 0), (7, 0), (9, 0), (11, 0), (13, 0), (15, 0), (17, 0), (19, 0), (21, 0))
        # v23-v32: X0 = 23 -> 24 mod 22 = 2: (2,0) taken, (2,1); 4, ..., 20 in row 1.
        + far((2, 1), (4, 1), (6, 1), (8, 1), (10, 1), (12, 1), (14, 1), (16, 1), (18, 1), (20, 1))
        # v33-v43: X0 = 22 -> 1: (1,0) taken, (1,1); 3, ..., 21 in row 1.
        + far((1, 1), (3, 1), (5, 1), (7, 1), (9, 1), (11, 1), (13, 1), (15, 1), (17, 1), (19, 1), (21, 1))
        # v44: X0 = 23 -> 2; 2, 4, ..., 20, 1, 3, ..., 21 are full; the wrap gives 2 again: the printed
        # rule cycles here, the guard advances 3, 4, ..., 21, 0 to the unchecked column 0: (0,1).
        + far((0, 1))
        # v45: X0 = 0 + 1 + 1 = 2; the far section is full, so the near section with the same X0.
        + [("near", 2, 0)]
    )
    assert got == expected
    # The printed rule indeed never ends for vehicle 44.
    state = LotState(lot, ids(lot, got[:43]))
    taken = lambda X, Y: state.is_taken(lot.spot_at("far", X, Y).spot_id)  # noqa: E731
    assert printed_spot_search(1, 21 + 1 + 1, 0, N_X, taken) == NO_END


# --------------------------------------------------------------------------- FS and IS on a partly occupied lot

# Far section, taken spots (X, Y):      column: row0 row1
PARTLY = far((0, 0), (0, 1), (1, 0), (2, 1), (4, 0), (4, 1), (5, 0), (6, 0), (6, 1), (8, 1), (10, 0),
             (11, 0), (11, 1), (12, 0), (12, 1), (13, 0), (20, 0), (20, 1), (21, 0), (21, 1))
# Full columns: 0, 4, 6, 11, 12, 20, 21. Row 0 free: 2, 3, 7, 8, 9, 14-19. Row 1 only: 1, 5, 10, 13.

# 1L inner lane, 6 vehicles.
FS_PARTLY = {
    # v1: 0 full, (1,0) taken -> (1,1); v2: 0, 1 full -> (2,0); v3: (3,0); v4: (3,1); v5: 4 full -> (5,1).
    0: far((1, 1), (2, 0), (3, 0), (3, 1), (5, 1), (7, 0)),
    # v1: 0 full -> (2,0); v2: 0, 2, 4, 6 full -> (8,0); v3: (10,0) taken -> (10,1); v4: 12 full -> (14,0).
    1: far((2, 0), (8, 0), (10, 1), (14, 0), (14, 1), (16, 0)),
    # v1: 0, 4 full -> (8,0); v2: 12 full -> (16,0); v3: (16,1); v4: 20 full, 24 -> 2: (2,0).
    3: far((8, 0), (16, 0), (16, 1), (2, 0), (10, 1), (14, 0)),
    # v1: 0 full, (5,0) taken -> (5,1); v2: (10,1); v3: (15,0); v4: (15,1); v5: 20 full, 25 -> 3: (3,0).
    4: far((5, 1), (10, 1), (15, 0), (15, 1), (3, 0), (3, 1)),
    # Order 0, 11, 1, 12, 2, 13, 3, ...: v1: 0, 11 full -> (1,1); v2: 12 full -> (2,0); v3: (13,1).
    10: far((1, 1), (2, 0), (13, 1), (3, 0), (3, 1), (14, 0)),
    # Order 0, 1, 2, ... as for dp = 0.
    21: far((1, 1), (2, 0), (3, 0), (3, 1), (5, 1), (7, 0)),
}

IS_PARTLY = {
    # X0 = 0: 0 full -> (1,1); X0 = 2: (2,0); X0 = 3: (3,0); X0 = 4: full -> (5,1); X0 = 6: full -> (7,0).
    0: far((1, 1), (2, 0), (3, 0), (5, 1), (7, 0), (8, 0)),
    # X0 = 0 -> (2,0); X0 = 4: 4, 6 full -> (8,0); X0 = 10: (10,1); X0 = 12: full -> (14,0); (16,0).
    1: far((2, 0), (8, 0), (10, 1), (14, 0), (16, 0), (18, 0)),
    # X0 = 0: 0, 4 full -> (8,0); X0 = 12: full -> (16,0); X0 = 20: full, 24 -> 2: (2,0); X0 = 6 -> (10,1).
    3: far((8, 0), (16, 0), (2, 0), (10, 1), (14, 0), (18, 0)),
    # X0 = 0 -> (5,1); X0 = 10 -> (10,1); X0 = 15 -> (15,0); X0 = 20: full, 25 -> 3: (3,0); X0 = 8: (8,0).
    4: far((5, 1), (10, 1), (15, 0), (3, 0), (8, 0), (13, 1)),
    # X0 = 0: 0, 11 full, 22 -> 1: (1,1); X0 = 12: full, 23 -> 2: (2,0); X0 = 13: (13,1);
    # X0 = 24 -> 25 mod 22 = 3: (3,0); X0 = 14: (14,0); X0 = 25 -> 4: full -> 15: (15,0).
    10: far((1, 1), (2, 0), (13, 1), (3, 0), (14, 0), (15, 0)),
    # X0 = 0: full, 22 -> 1: (1,1); X0 = 23 -> 2: (2,0); X0 = 24 -> 3; X0 = 25 -> 4: full, 26 -> 5: (5,1).
    21: far((1, 1), (2, 0), (3, 0), (5, 1), (7, 0), (8, 0)),
}


@pytest.mark.parametrize("dp", sorted(FS_PARTLY))
def test_fs_sequence_on_partly_occupied_lot(lot: Lot, dp: int) -> None:
    assert assign_all(lot, "fs", dp, [I] * 6, PARTLY) == FS_PARTLY[dp]


@pytest.mark.parametrize("dp", sorted(IS_PARTLY))
def test_is_sequence_on_partly_occupied_lot(lot: Lot, dp: int) -> None:
    assert assign_all(lot, "is", dp, [I] * 6, PARTLY) == IS_PARTLY[dp]


def test_sections_in_search_order_with_the_same_x0(lot: Lot) -> None:
    far_full_but_3_1 = [a for a in far(*itertools.product(range(N_X), (0, 1))) if a != ("far", 3, 1)]
    # IS dp = 4: v1 finds (far, 3, 1) after 0, 5, 10, 15, 20, 3; v2: X0 = 3 + 5 = 8, far full, near from 8.
    assert assign_all(lot, "is", 4, [I, I, O], far_full_but_3_1) == [("far", 3, 1), ("near", 8, 0),
                                                                     ("near", 13, 1)]
    # FS dp = 4 with near (0,0) also taken: near from X0 = 0: (0,1), then (5,0).
    assert assign_all(lot, "fs", 4, [I, I], far_full_but_3_1 + [("near", 0, 0)]) == [
        ("far", 3, 1), ("near", 0, 1)]
    # A lot that searches the near section first.
    near_first = build_lot(LotConfig(search_order=("near", "far")))
    assert assign_all(near_first, "fs", 4, [I, I, I]) == [("near", 0, 0), ("near", 0, 1), ("near", 5, 0)]


def test_search_policies_raise_when_the_lot_is_full(lot: Lot) -> None:
    everything = [(s.section, s.X, s.Y) for s in lot.spots]
    for name in ("is", "fs", "rs"):
        with pytest.raises(AllocationError, match="no free spot left for vehicle 'v0'"):
            assign_all(lot, name, 2, [I], everything)


def test_search_x_within_the_spot_geometry(lot: Lot) -> None:
    """X = 0 of the far section is at the outlet end, of the near section at the U-turn end (SPEC)."""
    first_far = assign_all(lot, "fs", 0, [I])
    spot = lot.spot_at("far", *first_far[0][1:])
    assert spot.x_center == pytest.approx(-31.5) and spot.y_center == pytest.approx(10.5)  # inner-side row
    near0 = lot.spot_at("near", 0, 0)
    assert near0.x_center == pytest.approx(31.5) and near0.y_center == pytest.approx(5.5)


# --------------------------------------------------------------------------- RS

def test_rs_returns_free_spots_only_and_every_one_of_them(paper_lot: Lot) -> None:
    occupied = initial_occupancy(paper_lot, 48, np.random.default_rng(3))
    state = LotState(paper_lot, occupied)
    policy = RandomSearch(np.random.default_rng(11))
    got = []
    for i in range(48):
        spot = policy.assign(AssignmentRequest(f"v{i}", i, I), state)
        assert not state.is_taken(spot.spot_id)
        state.assign(f"v{i}", spot)
        got.append(spot.spot_id)
    assert sorted(got) == sorted(set(range(len(paper_lot.spots))) - occupied)
    assert state.free_spot_ids() == []


def test_rs_is_uniform_over_free_spots(lot: Lot) -> None:
    free = [3, 17, 40, 41, 60, 87]
    state = LotState(lot, frozenset(range(len(lot.spots))) - frozenset(free))
    policy = RandomSearch(np.random.default_rng(5))
    counts = Counter(policy.assign(AssignmentRequest("v", 0, O), state).spot_id for _ in range(6000))
    assert set(counts) == set(free)
    for spot_id in free:  # binomial(6000, 1/6): mean 1000, sd 29
        assert abs(counts[spot_id] - 1000) < 150


def test_rs_is_reproducible_with_its_seed(paper_lot: Lot) -> None:
    occupied = initial_occupancy(paper_lot, 48, np.random.default_rng(0))

    def run(seed: int) -> list[int]:
        policy = make_policy(PolicyConfig(name="rs"), paper_lot, np.random.default_rng(seed))
        state = LotState(paper_lot, occupied)
        out = []
        for i in range(20):
            spot = policy.assign(AssignmentRequest(f"v{i}", i, I), state)
            state.assign(f"v{i}", spot)
            out.append(spot.spot_id)
        return out

    assert run(7) == run(7)
    assert run(7) != run(8)


# --------------------------------------------------------------------------- lanes

def test_one_lane_is_the_configured_lane_and_draws_nothing() -> None:
    rng = np.random.default_rng(1)
    assert {choose_lane(PolicyConfig(lanes=1, one_lane="left"), 0.0, rng) for _ in range(20)} == {I}
    assert {choose_lane(PolicyConfig(lanes=1, one_lane="right"), 1.0, rng) for _ in range(20)} == {O}
    assert rng.random() == np.random.default_rng(1).random()


def test_two_lanes_pick_inner_with_the_given_probability() -> None:
    cfg = PolicyConfig(lanes=2)
    rng = np.random.default_rng(2)
    lanes = [choose_lane(cfg, 0.5, rng) for _ in range(4000)]
    assert abs(lanes.count(I) / 4000 - 0.5) < 0.04  # sd 0.008
    assert {choose_lane(cfg, 0.0, rng) for _ in range(50)} == {O}
    assert {choose_lane(cfg, 1.0, rng) for _ in range(50)} == {I}
    lanes_3 = [choose_lane(cfg, 0.3, rng) for _ in range(4000)]
    assert abs(lanes_3.count(I) / 4000 - 0.3) < 0.04
    def draws(seed: int) -> list[LaneId]:
        rng = np.random.default_rng(seed)
        return [choose_lane(cfg, 0.5, rng) for _ in range(30)]
    assert draws(9) == draws(9) and draws(9) != draws(10)


def test_bad_lane_settings_raise() -> None:
    rng = np.random.default_rng(0)
    with pytest.raises(AllocationError, match="policy.lanes: .* got 3"):
        choose_lane(PolicyConfig(lanes=3), 0.5, rng)
    with pytest.raises(AllocationError, match="left_lane_probability: .* 1.5"):
        choose_lane(PolicyConfig(lanes=2), 1.5, rng)


# --------------------------------------------------------------------------- initial occupancy

def test_initial_occupancy_count_always_occupied_and_seed(paper_lot: Lot) -> None:
    n = len(paper_lot.spots)
    assert len(paper_lot.always_occupied) == 4
    ever_free: set[int] = set()
    for seed in range(200):
        occupied = initial_occupancy(paper_lot, 48, np.random.default_rng(seed))
        assert len(occupied) == n - 48
        assert paper_lot.always_occupied <= occupied
        ever_free |= set(range(n)) - occupied
    # Every spot that may be free is free in some run (the choice is not biased to a subset).
    assert ever_free == set(range(n)) - paper_lot.always_occupied
    assert initial_occupancy(paper_lot, 48, np.random.default_rng(4)) == \
        initial_occupancy(paper_lot, 48, np.random.default_rng(4))
    assert initial_occupancy(paper_lot, 48, np.random.default_rng(4)) != \
        initial_occupancy(paper_lot, 48, np.random.default_rng(5))
    assert initial_occupancy(paper_lot, 84, np.random.default_rng(0)) == paper_lot.always_occupied


def test_initial_occupancy_rejects_impossible_counts(paper_lot: Lot) -> None:
    for bad in (85, -1):
        with pytest.raises(AllocationError, match=f"lot.initially_free: {bad} is not in \\[0, 84\\]"):
            initial_occupancy(paper_lot, bad, np.random.default_rng(0))


# --------------------------------------------------------------------------- LotState

def test_lot_state_records_assignments(paper_lot: Lot) -> None:
    state = LotState(paper_lot, frozenset({0, 1}))
    assert state.is_taken(0) and state.is_taken(1)
    assert all(state.is_taken(i) for i in paper_lot.always_occupied)  # never free, even if not passed
    free = state.free_spot_ids()
    assert free == sorted(free) and 0 not in free and len(free) == len(paper_lot.spots) - 6
    assert state.last_assigned is None
    spot = paper_lot.spots[free[0]]
    state.assign("a", spot)
    assert state.is_taken(spot.spot_id) and state.last_assigned == spot
    assert state.assigned_to == {spot.spot_id: "a"}
    assert spot.spot_id not in state.free_spot_ids()
    with pytest.raises(AllocationError, match=f"spot {spot.spot_id} .* 'b' is already taken"):
        state.assign("b", spot)
    with pytest.raises(AllocationError, match="spot 0 .* already taken \\(initially occupied\\)"):
        state.assign("b", paper_lot.spots[0])
    with pytest.raises(AllocationError, match="vehicle 'a' already has a spot"):
        state.assign("a", paper_lot.spots[free[1]])
    with pytest.raises(AllocationError, match="no spot with id 88"):
        LotState(paper_lot, frozenset({88}))


# --------------------------------------------------------------------------- make_policy

def test_make_policy_builds_the_papers_policies(lot: Lot) -> None:
    rng = np.random.default_rng(0)
    assert make_policy(PolicyConfig(name="is", dp=3), lot, rng) == IntervalSearch(3)
    assert make_policy(PolicyConfig(name="fs", dp=21), lot, rng) == FarthestSearch(21)
    rs = make_policy(PolicyConfig(name="rs"), lot, rng)
    assert isinstance(rs, RandomSearch) and rs.rng is rng
    assert [make_policy(PolicyConfig(name=n), lot, rng).name for n in ("rs", "is", "fs")] == ["rs", "is", "fs"]


@pytest.mark.parametrize("cfg, message", [
    (PolicyConfig(name="xs"), "policy.name: 'xs' is not rs, is, fs"),
    (PolicyConfig(name="is", dp=22), "policy.dp: 22 is not in \\[0, 21\\]"),
    (PolicyConfig(name="fs", dp=-1), "policy.dp: -1 is not in"),
    (PolicyConfig(name="no_such_module_fp:f"), "cannot import 'no_such_module_fp' for 'no_such_module_fp:f'"),
    (PolicyConfig(name="math:no_such"), "'math' has no attribute 'no_such'"),
    (PolicyConfig(name="math:pi"), "'math:pi' is not callable"),
    (PolicyConfig(name="json:dumps"), "'json:dumps' cannot be called as dumps\\(cfg, lot, rng\\)"),
    (PolicyConfig(name=":f"), "not of the form"),
])
def test_make_policy_rejects_bad_names_in_one_line(lot: Lot, cfg: PolicyConfig, message: str) -> None:
    with pytest.raises(AllocationError, match=message) as err:
        make_policy(cfg, lot, np.random.default_rng(0))
    assert "\n" not in str(err.value)


def test_user_policy_from_module_attribute(lot: Lot, tmp_path, monkeypatch) -> None:
    (tmp_path / "my_fleet_policy.py").write_text(textwrap.dedent("""
        class NearestGate:
            name = "nearest_gate"
            def __init__(self, cfg, lot, rng):
                self.lot = lot
            def assign(self, request, view):
                # The last free spot by id: the near section's column next to the gate.
                return self.lot.spots[view.free_spot_ids()[-1]]

        def make(cfg, lot, rng):
            return NearestGate(cfg, lot, rng)

        def make_nothing(cfg, lot, rng):
            return {"assign": None}
    """))
    monkeypatch.syspath_prepend(str(tmp_path))
    for name in ("my_fleet_policy:make", "my_fleet_policy:NearestGate"):
        policy = make_policy(PolicyConfig(name=name), lot, np.random.default_rng(0))
        assert policy.name == "nearest_gate"
        state = LotState(lot, frozenset())
        spot = policy.assign(AssignmentRequest("v0", 0, I), state)
        assert spot.spot_id == len(lot.spots) - 1
    with pytest.raises(AllocationError, match="'my_fleet_policy:make_nothing' returned dict, which has no assign"):
        make_policy(PolicyConfig(name="my_fleet_policy:make_nothing"), lot, np.random.default_rng(0))


def test_package_docstring_example() -> None:
    result = doctest.testmod(allocation, raise_on_error=False)
    assert result.attempted >= 8 and result.failed == 0
