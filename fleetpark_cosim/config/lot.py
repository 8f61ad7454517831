"""The [lot] section: aisles joined by U-turns, their spots, and the roads before and after the lot."""

from __future__ import annotations

from dataclasses import dataclass

from .errors import ConfigError, check_positive

# Bounds that keep a lot from hanging a run or filling the memory (docs/layouts.md, "Limits"):
MAX_ROAD_M = 10_000.0     # lot.approach_length_m, lot.exit_length_m: SUMO's straight roads before and after the lot
MAX_COLUMNS = 1_000       # spot columns per aisle (a 3 km aisle of 3 m spots)

ROW_SIDES = ("left", "right")  # a row's side in its aisle's driving direction; its index is the row Y


@dataclass(frozen=True)
class SpotRef:
    """A spot address: section ("near" / "far"), column X, row Y."""

    section: str
    X: int
    Y: int


@dataclass(frozen=True)
class AisleConfig:
    """One aisle (a section of the lot): a straight two-lane corridor with a row of spots on either side.

    Aisles are listed in driving order. The first one drives +x from `lot.x_start_m`; each next one
    begins where the previous one ends and drives the other way, joined to it by a U-turn (docs/layouts.md).
    """

    name: str = "near"                   # the section's name in spot addresses and outputs
    center_y_m: float = 0.0              # y of the aisle's centre line (between its two lanes)
    columns: int = 22                    # spot columns per row (N_X of this section)
    rows: tuple[str, ...] = ("left", "right")  # the sides (in the driving direction) with a row of spots


@dataclass(frozen=True)
class TurnConfig:
    """The U-turn that joins an aisle to the next one (the i-th turn joins aisles i and i + 1)."""

    inner_radius_m: float = 4.0          # centre-line radius of the lane on the inside of the turn
    outer_radius_m: float = 7.0          # ... and of the lane on the outside
    area_width_m: float = 9.0            # the turning area beyond the aisles' end, up to the wall


PAPER_AISLES = (AisleConfig("near", 0.0), AisleConfig("far", 16.0))


@dataclass(frozen=True)
class LotConfig:
    """A lot: aisles joined by U-turns into one driving path per lane (docs/layouts.md).

    Lanes are named by their side in the driving direction, the same along the whole path (lanes
    never cross in a turn): the left lane and the right lane.
    """

    x_start_m: float = -33.0             # world x of the entrance gate (the first aisle's start)
    aisles: tuple[AisleConfig, ...] = PAPER_AISLES
    turns: tuple[TurnConfig, ...] = (TurnConfig(),)  # one fewer than aisles
    spot_width_m: float = 3.0            # along the aisle
    spot_depth_m: float = 5.0            # across the aisle
    lane_width_m: float = 3.0
    lane_names: tuple[str, ...] = ("left", "right")  # how outputs and policy.one_lane name the left
                                         # and the right lane (the paper's lot: inner, outer)
    grid_margin_before_gate_m: float = 12.0   # the grid also covers this much of the approach (and of
                                              # the exit road after the outlet)
    takeover_before_gate_m: float = 7.0       # the controller takes a vehicle over when its front
                                              # bumper is this far before the entrance gate: behind every
                                              # maneuver's footprint (checked when the lot is loaded)
    approach_length_m: float = 400.0     # SUMO road before the gate where the outside queue forms
    exit_length_m: float = 60.0          # SUMO road after the outlet gate
    initially_free: int = 48             # spots free at the start of a run (the others are parked)
    always_occupied: tuple[SpotRef, ...] = ()  # spots that are never free
    search_order: tuple[str, ...] = ("far", "near")  # sections in the order SpotSearch fills them

    @property
    def n_spots(self) -> int:
        return sum(a.columns * len(a.rows) for a in self.aisles)

    @property
    def max_columns(self) -> int:
        return max(a.columns for a in self.aisles)

    def check(self) -> None:
        """Spots, lanes and roads of a size a run can take, aisles that join into one path, and the
        spots' settings (free at the start, always occupied, search order, lane names, the takeover
        line). Whether the vehicle fits is checked across sections (cross.py)."""
        for name in ("spot_width_m", "spot_depth_m", "lane_width_m", "approach_length_m", "exit_length_m"):
            check_positive(f"lot.{name}", getattr(self, name))
        for name in ("approach_length_m", "exit_length_m"):
            if getattr(self, name) > MAX_ROAD_M:
                raise ConfigError(f"lot.{name}: {getattr(self, name):g} m is longer than the {MAX_ROAD_M:g} m a "
                                  f"straight road of the lot's network may have")
        _check_aisles(self)
        n_spots = self.n_spots
        if n_spots == 0:
            raise ConfigError("lot.aisles: no aisle has a row of spots (rows = []): the entrance leads to no spot")
        if not 0 < self.initially_free <= n_spots - len(self.always_occupied):
            spots = " + ".join(f"{a.columns * len(a.rows)} ({a.name!r}{', rows = []' if not a.rows else ''})"
                               for a in self.aisles)
            raise ConfigError(f"lot.initially_free: {self.initially_free} is not in "
                              f"[1, {n_spots - len(self.always_occupied)}]: the aisles have {spots} spots, "
                              f"{len(self.always_occupied)} of them always occupied")
        names = [a.name for a in self.aisles]
        for i, ref in enumerate(self.always_occupied):
            aisle = next((a for a in self.aisles if a.name == ref.section), None)
            if aisle is None or not 0 <= ref.X < aisle.columns or ref.Y not in (0, 1) \
                    or ROW_SIDES[ref.Y] not in aisle.rows:
                raise ConfigError(f"lot.always_occupied[{i}]: no spot {ref.section} X={ref.X} Y={ref.Y}")
        if sorted(self.search_order) != sorted(names):
            raise ConfigError(f"lot.search_order: must name every aisle once ({', '.join(names)}), "
                              f"got {list(self.search_order)}")
        if len(self.lane_names) != 2 or len(set(self.lane_names)) != 2 or not all(self.lane_names):
            raise ConfigError(f"lot.lane_names: must be two different names (left lane, right lane), "
                              f"got {list(self.lane_names)}")
        if self.takeover_before_gate_m < 0 or self.takeover_before_gate_m > self.grid_margin_before_gate_m:
            raise ConfigError(f"lot.takeover_before_gate_m: {self.takeover_before_gate_m} must be in "
                              f"[0, lot.grid_margin_before_gate_m]")


def aisle_direction(index: int) -> int:
    """+1 if the index-th aisle drives +x (the first does, from the gate), -1 if it drives back."""
    return 1 if index % 2 == 0 else -1


def _check_aisles(lot: LotConfig) -> None:
    """Aisles and turns that join into one driving path, with rows that do not overlap."""
    if not lot.aisles:
        raise ConfigError("lot.aisles: a lot needs at least one aisle")
    if len(lot.turns) != len(lot.aisles) - 1:
        raise ConfigError(f"lot.turns: {len(lot.turns)} turns for {len(lot.aisles)} aisles (a U-turn joins each "
                          f"aisle to the next: need {len(lot.aisles) - 1}; the default is the paper's one turn)")
    names = [a.name for a in lot.aisles]
    w, depth = lot.lane_width_m, lot.spot_depth_m
    for i, a in enumerate(lot.aisles):
        key = f"lot.aisles[{i}]"
        if not a.name or names.count(a.name) > 1:
            raise ConfigError(f"{key}.name: {a.name!r} must be a unique, non-empty name")
        if a.columns < 1:
            raise ConfigError(f"{key}.columns: must be at least 1, got {a.columns}")
        if a.columns > MAX_COLUMNS:
            raise ConfigError(f"{key}.columns: {a.columns} is more than the {MAX_COLUMNS} columns an aisle "
                              f"may have")
        if len(set(a.rows)) != len(a.rows) or not set(a.rows) <= set(ROW_SIDES):
            raise ConfigError(f"{key}.rows: {list(a.rows)} must list 'left' and/or 'right' at most once each")
    for i, (a, b, turn) in enumerate(zip(lot.aisles, lot.aisles[1:], lot.turns)):
        key = f"lot.turns[{i}]"
        for name in ("inner_radius_m", "outer_radius_m", "area_width_m"):
            check_positive(f"{key}.{name}", getattr(turn, name))
        gap = abs(b.center_y_m - a.center_y_m)
        # the rows facing each other across the gap between the two aisles' centre lines
        up = b.center_y_m > a.center_y_m
        direction = aisle_direction(i)
        # the side of each aisle that faces the other: the same side, as b drives the other way
        side = "left" if up == (direction > 0) else "right"
        need = 2 * w + depth * ((side in a.rows) + (side in b.rows))
        if gap < need - 1e-9:
            raise ConfigError(f"lot.aisles[{i + 1}].center_y_m: {b.center_y_m} m puts aisle {b.name!r} "
                              f"{gap:g} m from aisle {a.name!r}: their lanes and rows overlap (need {need:g} m)")
        if turn.outer_radius_m - turn.inner_radius_m < w - 1e-9:
            raise ConfigError(f"{key}.outer_radius_m: {turn.outer_radius_m} m puts the turn's lanes closer than "
                              f"the lane width (inner radius {turn.inner_radius_m} m + {w} m)")
        if 2 * turn.inner_radius_m > gap - w + 1e-9 or 2 * turn.outer_radius_m > gap + w + 1e-9:
            raise ConfigError(f"{key}: radii {turn.inner_radius_m} / {turn.outer_radius_m} m cannot join "
                              f"aisles {a.name!r} and {b.name!r}, {gap:g} m apart")
