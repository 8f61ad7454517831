"""Spot policies (paper Sec. IV-A): Random Search, Interval-first Search, Farthest-first Search.

A policy is anything with a `name` and `assign(request, view) -> Spot`; `make_policy` builds
the paper's three from a `PolicyConfig`, or a user's own from "package.module:attribute".
"""

from __future__ import annotations

import importlib
import inspect
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np

from ..config import PolicyConfig
from ..layout import LaneId, Lot, Spot
from .errors import AllocationError
from .lanes import preferred_row
from .search import spot_search
from .state import LotView


@dataclass(frozen=True)
class AssignmentRequest:
    """One vehicle asking for a spot as it enters the lot."""

    vehicle_id: str
    arrival_index: int        # 0-based arrival order
    lane: LaneId              # the vehicle's driving lane (chosen at arrival, see choose_lane)


@runtime_checkable
class SpotPolicy(Protocol):
    """A spot assignment policy: picks a free spot for a request; does not mark it taken."""

    name: str

    def assign(self, request: AssignmentRequest, view: LotView) -> Spot:
        ...


def search_sections(view: LotView, dp: int, x0: int, y0: int) -> Spot | None:
    """SpotSearch over the sections in `lot.search_order`: the first section with a free spot wins.

    Every section is searched with the same X_0 and Y_0. None when the whole lot is taken.
    """
    lot = view.lot
    for section in lot.search_order:
        # a row the aisle does not have counts as taken
        def taken(X: int, Y: int, section=section) -> bool:
            return not lot.has_spot(section, X, Y) or view.is_taken(lot.spot_at(section, X, Y).spot_id)

        found = spot_search(dp, x0, y0, lot.section_columns(section), taken)
        if found is not None:
            return lot.spot_at(section, *found)
    return None


def _no_free_spot(request: AssignmentRequest) -> AllocationError:
    return AllocationError(f"no free spot left for vehicle {request.vehicle_id!r} "
                           f"(arrival {request.arrival_index})")


@dataclass(frozen=True)
class FarthestSearch:
    """FS(dp): SpotSearch from X_0 = 0, the farthest column, every time."""

    dp: int
    name: str = "fs"

    def assign(self, request: AssignmentRequest, view: LotView) -> Spot:
        spot = search_sections(view, self.dp, 0, preferred_row(request.lane))
        if spot is None:
            raise _no_free_spot(request)
        return spot


@dataclass(frozen=True)
class IntervalSearch:
    """IS(dp): SpotSearch from X_0 = x^{i-1} + 1 + dp, x^{i-1} the X of the last assigned spot (any section).

    The first vehicle (no spot assigned yet) starts at X_0 = 0.
    """

    dp: int
    name: str = "is"

    def assign(self, request: AssignmentRequest, view: LotView) -> Spot:
        last = view.last_assigned
        x0 = 0 if last is None else last.X + 1 + self.dp
        spot = search_sections(view, self.dp, x0, preferred_row(request.lane))
        if spot is None:
            raise _no_free_spot(request)
        return spot


@dataclass(frozen=True, eq=False)
class RandomSearch:
    """RS: a free spot drawn uniformly at random over the whole lot (one draw of `rng` per vehicle)."""

    rng: np.random.Generator = field(repr=False)
    name: str = "rs"

    def assign(self, request: AssignmentRequest, view: LotView) -> Spot:
        free = view.free_spot_ids()
        if not free:
            raise _no_free_spot(request)
        return view.lot.spots[free[int(self.rng.integers(len(free)))]]


def make_policy(cfg: PolicyConfig, lot: Lot, rng: np.random.Generator) -> SpotPolicy:
    """The policy named by cfg.name: "rs", "is" (with cfg.dp), "fs" (with cfg.dp), or "package.module:attribute".

    A user attribute is called as attribute(cfg, lot, rng) and must return an object with
    `name` and a callable `assign`. Raises AllocationError (one line naming the value) otherwise.
    """
    name = cfg.name
    if name in ("is", "fs"):
        dp = cfg.dp
        if isinstance(dp, bool) or not isinstance(dp, (int, np.integer)) or not 0 <= dp < lot.columns:
            raise AllocationError(f"policy.dp: {dp!r} is not in [0, {lot.columns - 1}]")
        return IntervalSearch(int(dp)) if name == "is" else FarthestSearch(int(dp))
    if name == "rs":
        return RandomSearch(rng)
    if ":" in name:
        return _user_policy(cfg, lot, rng)
    raise AllocationError(f"policy.name: {name!r} is not rs, is, fs or 'package.module:attribute'")


def _user_policy(cfg: PolicyConfig, lot: Lot, rng: np.random.Generator) -> SpotPolicy:
    name = cfg.name
    module_name, _, attr_path = name.partition(":")
    if not module_name or not attr_path:
        raise AllocationError(f"policy.name: {name!r} is not of the form 'package.module:attribute'")
    try:
        target: object = importlib.import_module(module_name)
    except Exception as exc:  # any failure while importing user code is a bad setting
        raise AllocationError(f"policy.name: cannot import {module_name!r} for {name!r}: "
                              f"{_first_line(exc)}") from None
    for part in attr_path.split("."):
        if not hasattr(target, part):
            raise AllocationError(f"policy.name: {module_name!r} has no attribute {attr_path!r} ({name!r})")
        target = getattr(target, part)
    if not callable(target):
        raise AllocationError(f"policy.name: {name!r} is not callable")
    try:
        inspect.signature(target).bind(cfg, lot, rng)
    except TypeError:
        raise AllocationError(f"policy.name: {name!r} cannot be called as {attr_path}(cfg, lot, rng)") from None
    except ValueError:
        pass  # no signature to inspect (some builtins): let the call decide
    policy = target(cfg, lot, rng)
    if not callable(getattr(policy, "assign", None)):
        raise AllocationError(f"policy.name: {name!r} returned {type(policy).__name__}, which has no assign()")
    if not isinstance(getattr(policy, "name", None), str):
        raise AllocationError(f"policy.name: {name!r} returned {type(policy).__name__}, which has no str name")
    return policy


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip()
    return f"{type(exc).__name__}: {text.splitlines()[0] if text else ''}".rstrip(": ")
