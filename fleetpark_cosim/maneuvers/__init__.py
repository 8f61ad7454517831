"""Parking and exit maneuvers: optimized offline (CasADi + IPOPT, OBCA), stored as data, placed in the lot;
re-planned online for deadlock resolution.

See docs/maneuvers.md for the maneuver frame, the optimization problem, the checks and the file format.
"""

from .cases import ALL_CASES, FrameGeometry, ManeuverCase, ManeuverError
from .checks import CheckReport, CheckTolerances, run_checks
from .library import (LibraryError, Maneuver, ManeuverInfo, ManeuverLibrary, build_case, check_maneuver,
                      library_geometry_hash)
from .placement import place_maneuver
from .replan import ReplanResult, replan, replan_exit

__all__ = [
    "ALL_CASES", "CheckReport", "CheckTolerances", "FrameGeometry", "LibraryError", "Maneuver",
    "ManeuverCase", "ManeuverError", "ManeuverInfo", "ManeuverLibrary", "ReplanResult", "build_case",
    "check_maneuver", "library_geometry_hash", "place_maneuver", "replan", "replan_exit", "run_checks",
]
