"""What every run on one lot shares: geometry, grid, footprint tables, maneuvers, SUMO network.

Built once per process and lot (a sweep worker reuses it for all its runs), so a run only
indexes precomputed tables.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field, replace

import numpy as np

from .agents import Replanned, queue_reference_offset
from .controller import maneuver_start_s, queue_shape
from .config import (ArrivalConfig, ConfigError, DeadlockConfig, DemandConfig, PolicyConfig, RunConfig,
                     ScenarioConfig)
from .geometry import Pose2D
from .footprint_cache import cache_key, cached
from .grid import Grid, ManeuverFootprints, PathFootprints
from .layout import LaneId, Lot, ParkPose, Spot, build_lot
from .maneuvers import ManeuverCase, ManeuverLibrary, place_maneuver
from .playback import PER_STEP, PER_STEP_S, playback_poses
from .departures import ExitManeuvers, check_exitable_spots, leaving_tail_m
from .maneuvers.exits import load_exits


@dataclass
class LibraryManeuvers:
    """The controller's ManeuverSource: library maneuvers placed at spots, and online re-plans."""

    cfg: ScenarioConfig
    lot: Lot
    grid: Grid
    library: ManeuverLibrary
    _cache: dict[tuple[int, LaneId, ParkPose], tuple[np.ndarray, ManeuverFootprints]] = field(default_factory=dict)

    def placed(self, spot: Spot, lane: LaneId, pose: ParkPose) -> tuple[np.ndarray, ManeuverFootprints]:
        key = (spot.spot_id, lane, pose)
        hit = self._cache.get(key)
        if hit is None:
            maneuver = self.library.get(ManeuverCase(lane=lane, row=spot.row_side(lane), pose=pose))
            world = place_maneuver(maneuver, self.lot, spot)
            hit = self._with_footprints(world, np.asarray(maneuver.t_s))
            self._cache[key] = hit
        return hit

    def replan(self, start: Pose2D, spot: Spot, pose: ParkPose, obstacles: list[np.ndarray]) -> Replanned:
        from .maneuvers.replanning import replan  # CasADi: only when a re-plan runs

        result = replan(self.cfg, self.lot, start, spot, pose, obstacles,
                        self.cfg.maneuvers.replan_max_iter)
        if not result.ok or result.poses is None or result.t_s is None:
            return Replanned(None, None, result.reason)
        poses, fps = self._with_footprints(result.poses, result.t_s)
        return Replanned(poses, fps)

    def _with_footprints(self, world: np.ndarray, t_s: np.ndarray) -> tuple[np.ndarray, ManeuverFootprints]:
        poses = playback_poses(world, t_s, self.cfg.timing.playback, self.cfg.timing.dt_s)
        return poses, ManeuverFootprints(self.grid, poses, self.cfg.vehicle.shape)


@dataclass
class LotContext:
    lot: Lot
    grid: Grid
    paths: dict[LaneId, PathFootprints]
    maneuvers: LibraryManeuvers
    exits: ExitManeuvers | None = None   # only in scenarios where vehicles leave (departures.py)

    @property
    def library_id(self) -> str:
        return self.maneuvers.library.library_id


def context_for(cfg: ScenarioConfig) -> LotContext:
    """The shared context of cfg's lot, built on first use in this process."""
    return _cached_context(lot_settings(cfg))


def lot_settings(cfg: ScenarioConfig) -> ScenarioConfig:
    """cfg with only its lot-level settings: runs differing in policy, arrivals or seed share a context."""
    return replace(cfg, run=RunConfig(), arrivals=ArrivalConfig(), policy=PolicyConfig(),
                   deadlock=DeadlockConfig(),
                   demand=DemandConfig(stay="fixed") if cfg.has_departures else DemandConfig())


@functools.lru_cache(maxsize=4)
def _cached_context(cfg: ScenarioConfig) -> LotContext:
    return build_context(cfg)


def build_context(cfg: ScenarioConfig) -> LotContext:
    lot = build_lot(cfg.lot)
    grid = Grid.for_lot(lot, cfg.grid.cell_m)
    shape = queue_shape(cfg)
    takeover_s = -(cfg.lot.takeover_before_gate_m + shape.front_m)
    if cfg.grid.footprint_s_min_m > takeover_s:
        raise ConfigError(f"grid.footprint_s_min_m: {cfg.grid.footprint_s_min_m} m starts after the takeover "
                          f"pose (rear axle at s = {takeover_s:.2f} m)")
    # leaving vehicles drive on past the outlet until their rear has left the lot
    tail = leaving_tail_m(cfg) if cfg.has_departures else 0.0
    check_table_size(cfg, lot, grid, tail)
    cache_dir = cfg.resolve_path(cfg.maneuvers.cache_dir)
    lot_key = repr(lot_settings(cfg))
    path_args = {lane: (grid, lot.lane(lane), shape, cfg.grid.footprint_s_min_m, lot.lane(lane).length + tail,
                        cfg.grid.footprint_ds_m) for lane in LaneId}
    bodies = cached(cache_dir, "lanes", cache_key(lot_key),
                    lambda: {lane: PathFootprints(*args)._bodies for lane, args in path_args.items()})
    paths = {lane: PathFootprints(*args, bodies=bodies[lane]) for lane, args in path_args.items()}
    check_reachable_spots(cfg, lot)
    library = ManeuverLibrary.load(cfg)
    check_step_against_samples(cfg, library, "maneuver library")
    maneuvers = LibraryManeuvers(cfg, lot, grid, library)
    placed = cached(cache_dir, "maneuvers", cache_key(lot_key, library.geometry_hash, library.library_id),
                    lambda: _every_placed(lot, maneuvers))
    for key, (poses, body) in placed.items():
        maneuvers._cache[key] = (poses, ManeuverFootprints.from_bodies(body))
    check_takeover_line(cfg, lot, grid, maneuvers)
    exits = None
    if cfg.has_departures:
        check_exitable_spots(cfg, lot)
        exit_library = load_exits(cfg)
        check_step_against_samples(cfg, exit_library, "exit library")
        exits = ExitManeuvers(cfg, lot, grid, exit_library)
    return LotContext(lot, grid, paths, maneuvers, exits)


def _every_placed(lot: Lot, maneuvers: LibraryManeuvers) -> dict[tuple[int, LaneId, ParkPose],
                                                                 tuple[np.ndarray, list[int]]]:
    """Every spot's maneuvers from both lanes in both poses, placed: their poses and per-sample bodies."""
    out = {}
    for spot in lot.spots:
        for lane in LaneId:
            for pose in ParkPose:
                poses, fps = maneuvers.placed(spot, lane, pose)
                out[(spot.spot_id, lane, pose)] = (poses, fps.body)
    return out


# The lane footprint tables hold one bitset over the grid's cells per entry (both lanes) and level of
# their sparse table: their size grows with cells x entries. The paper's lot: 2,784 cells x 3,388
# entries = 9.4e6; at grid.cell_m = 0.1 m 9.4e8, and its context takes 1.5 GB and 4 s (measured).
MAX_TABLE_CELLS = 1_000_000_000


def check_table_size(cfg: ScenarioConfig, lot: Lot, grid: Grid, tail_m: float) -> None:
    """Refuse a lot and grid whose lane footprint tables would not fit in memory, before building them."""
    ds = cfg.grid.footprint_ds_m
    entries = sum(math.ceil((lot.lane(lane).length + tail_m - cfg.grid.footprint_s_min_m) / ds) + 1
                  for lane in LaneId)
    size = entries * grid.n_cells
    if size > MAX_TABLE_CELLS:
        raise ConfigError(f"grid.cell_m: a {grid.nx} x {grid.ny} grid of {grid.cell_m:g} m cells and "
                          f"{entries:,} lane footprints at grid.footprint_ds_m = {ds:g} m make tables of "
                          f"{size:.3g} cells, more than the {MAX_TABLE_CELLS:.0e} (about 1.5 GB) a run may hold: "
                          f"a coarser grid.cell_m, a longer grid.footprint_ds_m or a smaller lot")


def check_step_against_samples(cfg: ScenarioConfig, library: ManeuverLibrary, what: str) -> None:
    """A step no longer than the time between two samples as they are played: a step that passed
    over a sample would leave the body's pose there out of the grid. Per-step playback plays one
    stored sample per 0.1 s (playback.PER_STEP_S, the paper's step), physical playback at the
    library's own sample times (about 0.3 s)."""
    if cfg.timing.playback == PER_STEP:
        if cfg.timing.dt_s > PER_STEP_S + 1e-9:
            raise ConfigError(f"timing.dt_s: {cfg.timing.dt_s:g} s is longer than the {PER_STEP_S:g} s per sample of "
                              f"timing.playback = \"per_step\" (the paper's pace): a step may not pass over a "
                              f"maneuver's samples; use timing.playback = \"physical\" or a shorter step")
        return
    sample_s = min(float(np.diff(m.t_s).min()) for m in library)
    if cfg.timing.dt_s > sample_s + 1e-9:
        raise ConfigError(f"timing.dt_s: {cfg.timing.dt_s:g} s is longer than the {what}'s shortest sample "
                          f"time ({sample_s:.3f} s): a step may not pass over a maneuver's samples")


def check_reachable_spots(cfg: ScenarioConfig, lot: Lot) -> None:
    """Every spot that may be free must be reachable: its maneuver, from either lane, starts on
    the straight part of its aisle. Right after a U-turn the start would lie in the turn, where
    the library's start pose (on the lane, heading along the aisle) is not the queuing pose; the
    paper keeps such spots occupied, and a config must list them in lot.always_occupied."""
    ref = queue_reference_offset(cfg)
    bad = []
    for spot in lot.spots:
        if spot.spot_id in lot.always_occupied or spot.section == lot.aisles[0].section:
            continue  # before the first aisle lies the straight approach
        for lane in LaneId:
            s0, _ = lot.lane(lane).aisle_span(spot.section)
            if maneuver_start_s(lot, lane, spot, cfg.maneuvers.start_offset_m, ref) < s0 - 1e-9:
                bad.append(f"{{ section = \"{spot.section}\", X = {spot.X}, Y = {spot.Y} }}")
                break
    if bad:
        raise ConfigError(f"lot.always_occupied: {len(bad)} spots cannot be reached (their maneuvers would start "
                          f"in a U-turn); list them there: {', '.join(bad)}")


def check_takeover_line(cfg: ScenarioConfig, lot: Lot, grid: Grid, maneuvers: LibraryManeuvers) -> None:
    """Vehicles SUMO drives up to the takeover line must stay clear of every maneuver's grid cells.

    SUMO's car following knows nothing of reserved maneuvers, so the line where the controller
    takes vehicles over must lie behind the footprint of every maneuver (the one into the spot
    next to the entrance starts before the gate). Also warms the placed-maneuver cache.
    """
    gate_x = lot.entrance[0][0]
    # the grid rows of the approach road: only there can a vehicle SUMO drives meet a maneuver
    (_, y_low), (_, y_high) = lot.entrance
    rows = slice(max(0, math.floor((y_low - grid.origin_y) / grid.cell_m)),
                 math.ceil((y_high - grid.origin_y) / grid.cell_m))
    leftmost = math.inf
    worst = None
    for spot in lot.spots:
        for lane in LaneId:
            for pose in ParkPose:
                _, fps = maneuvers.placed(spot, lane, pose)
                cols = np.nonzero(grid.to_mask(fps.remaining[0])[rows].any(axis=0))[0]
                if not len(cols):
                    continue
                edge = grid.origin_x + cols.min() * grid.cell_m
                if edge < leftmost:
                    leftmost, worst = edge, spot
    # A vehicle is taken over within one step past the line; its table body reaches ds/2 further.
    front_x = gate_x - cfg.lot.takeover_before_gate_m + cfg.grid.footprint_ds_m / 2
    if front_x > leftmost + 1e-9:
        need = gate_x - leftmost + cfg.grid.footprint_ds_m / 2
        raise ConfigError(f"lot.takeover_before_gate_m: {cfg.lot.takeover_before_gate_m} m lets vehicles wait "
                          f"inside the maneuver area of spot {worst.spot_id} ({worst.section} X={worst.X} "
                          f"Y={worst.Y}), which reaches x = {leftmost:g} m; need at least {need:.2f} m")
