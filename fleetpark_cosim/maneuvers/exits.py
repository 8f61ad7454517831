"""Exit maneuvers: from a parked pose in a spot out onto a lane, optimised and checked like the parking ones.

An exit case is a parking case read the other way: `ManeuverCase(lane, row, pose)` names the lane the
vehicle drives out onto, the row of its spot seen from that lane, and how it stands in the spot (a
forward-parked car reverses out, a reverse-parked one drives out forward). In the maneuver frame
(cases.py) the exit starts at the case's parked pose and ends on the lane's centre line at the lane's
heading, `exit_offset_m` past the spot centre in the driving direction, standing.

Each case is solved from scratch as the parking cases are (Hybrid A* warm start, the OBCA problem
with IPOPT, the same checks: bounds, clearance between samples, start and end pose), and the eight
exits are stored as a library file of their own (the same format as the parking library), so the
parking library and its runs stay as they are. Its geometry hash adds the exit setting to the parking
library's.
"""

from __future__ import annotations

from pathlib import Path

from ..config import ScenarioConfig
from ..geometry import Pose2D
from ..layout import LaneId, geometry_hash
from .cases import FrameGeometry, ManeuverCase
from .checks import CheckReport, run_checks
from .library import (AUTO, LibraryError, Maneuver, ManeuverLibrary, _geometry_payload, _metadata,
                      build_all_cases, build_if_missing, check_built, solve_case)

EXIT_KIND = "exit"


def exit_start_pose(geo: FrameGeometry, case: ManeuverCase) -> Pose2D:
    """Where an exit starts: the case's parked pose in its spot."""
    return geo.end_pose_of_case(case)


def exit_end_pose(geo: FrameGeometry, case: ManeuverCase, exit_offset_m: float) -> Pose2D:
    """Where an exit ends: on the lane centre line, exit_offset_m past the spot centre, at the lane heading."""
    return exit_end_pose_on(geo, case.lane, exit_offset_m)


def exit_end_pose_on(geo: FrameGeometry, lane: LaneId, exit_offset_m: float) -> Pose2D:
    """Where every exit onto `lane` ends, whatever the row and pose it leaves from."""
    return Pose2D(exit_offset_m, geo.lane_y(lane), 0.0)


def exit_geometry_hash(cfg: ScenarioConfig) -> str:
    """Hash of every setting an exit maneuver depends on."""
    return geometry_hash({**_geometry_payload(cfg), "kind": EXIT_KIND,
                          "exit_offset_m": cfg.departures.exit_offset_m})


def build_exit_case(cfg: ScenarioConfig, case: ManeuverCase) -> Maneuver:
    """Solve one exit case (warm-start search, optimization, checks); raises LibraryError."""
    geo = FrameGeometry.from_config(cfg)
    return solve_case(cfg, geo, case, exit_start_pose(geo, case),
                      exit_end_pose(geo, case, cfg.departures.exit_offset_m), "exit maneuver")


def check_exit(cfg: ScenarioConfig, m: Maneuver) -> CheckReport:
    """Re-run every check on a stored exit maneuver's samples."""
    from .problem import Limits  # CasADi: only when a maneuver is checked

    geo = FrameGeometry.from_config(cfg)
    return run_checks(m.states, m.controls, m.sample_time_s, exit_start_pose(geo, m.case),
                      exit_end_pose(geo, m.case, cfg.departures.exit_offset_m), m.case.row_sign, geo,
                      Limits.from_vehicle(cfg.vehicle), m.info.solver_success)


def _worker(args: tuple[ScenarioConfig, str]) -> Maneuver:
    cfg, name = args
    return build_exit_case(cfg, ManeuverCase.from_name(name))


def build_exits(cfg: ScenarioConfig, processes: int | None = None) -> ManeuverLibrary:
    """Solve the 8 exit cases (in parallel processes) into a library of exits."""
    built = build_all_cases(cfg, _worker, processes)
    meta = _metadata(cfg)
    meta["kind"] = EXIT_KIND
    meta["exit_offset_m"] = cfg.departures.exit_offset_m
    meta["frame"] = ("maneuver frame of the spot the vehicle leaves (docs/maneuvers.md); an exit starts at the "
                     "case's parked pose and ends on the lane centre line at exit_offset_m, heading 0")
    return ManeuverLibrary({m.case: m for m in built}, exit_geometry_hash(cfg), meta)


def exit_library_path(cfg: ScenarioConfig) -> Path:
    """The exit library a config uses: departures.exit_library, or with "auto" the cache's file."""
    if cfg.departures.exit_library == AUTO:
        return cfg.resolve_path(cfg.maneuvers.cache_dir) / f"exits_{exit_geometry_hash(cfg)}.json"
    return cfg.resolve_path(cfg.departures.exit_library)


def load_exits(cfg: ScenarioConfig, build: bool = True) -> ManeuverLibrary:
    """The exit library of cfg, refused unless built for its geometry ("auto": built on first use,
    unless build=False: a check, which writes nothing, refuses a missing one)."""
    path = exit_library_path(cfg)
    if cfg.departures.exit_library == AUTO and build:
        build_if_missing(path, lambda: build_exits(cfg), "the exit maneuvers", exit_geometry_hash(cfg),
                         "exit maneuver")
    lib = ManeuverLibrary.read(path, "build-exits", "exit maneuver library")
    if lib.metadata.get("kind") != EXIT_KIND:
        raise LibraryError(f"{path}: not an exit maneuver library; run `fleetpark maneuvers build-exits`")
    check_built(lib, path, exit_geometry_hash(cfg), "build-exits", "exit cases")
    return lib


__all__ = ["build_exit_case", "build_exits", "check_exit", "exit_end_pose", "exit_end_pose_on",
           "exit_geometry_hash", "exit_library_path", "exit_start_pose", "load_exits"]
