"""Parking and exit maneuvers: optimized offline (CasADi + IPOPT, OBCA), stored as data, placed in the lot;
re-planned online for deadlock resolution.

See docs/maneuvers.md for the maneuver frame, the optimization problem, the checks and the file format.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ..lazy import lazy_exports

# name -> the submodule that defines it, imported on first use: a run that places library maneuvers
# and never re-plans loads neither the problem nor the search.
_EXPORTS = {
    "ALL_CASES": "cases", "FrameGeometry": "cases", "ManeuverCase": "cases", "ManeuverError": "cases",
    "CheckReport": "checks", "CheckTolerances": "checks", "run_checks": "checks",
    "LibraryError": "library", "Maneuver": "library", "ManeuverInfo": "library", "ManeuverLibrary": "library",
    "build_case": "library", "check_maneuver": "library", "library_geometry_hash": "library",
    "place_maneuver": "placement",
    "ReplanResult": "replanning", "replan": "replanning", "replan_exit": "replanning",
}
__all__ = [
    "ALL_CASES", "CheckReport", "CheckTolerances", "FrameGeometry", "LibraryError", "Maneuver",
    "ManeuverCase", "ManeuverError", "ManeuverInfo", "ManeuverLibrary", "ReplanResult", "build_case",
    "check_maneuver", "library_geometry_hash", "place_maneuver", "replan", "replan_exit", "run_checks",
]

if TYPE_CHECKING:
    from .cases import ALL_CASES, FrameGeometry, ManeuverCase, ManeuverError
    from .checks import CheckReport, CheckTolerances, run_checks
    from .library import (LibraryError, Maneuver, ManeuverInfo, ManeuverLibrary, build_case, check_maneuver,
                          library_geometry_hash)
    from .placement import place_maneuver
    from .replanning import ReplanResult, replan, replan_exit

__getattr__ = lazy_exports(__name__, _EXPORTS)
