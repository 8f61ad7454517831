"""SUMO's warnings of one simulation: through a log file, so that known ones can be told apart.

SUMO writes its warnings to stderr as they happen. One of them is expected in every
co-simulated run and says nothing about it: the placed type's action step (docs/sumo.md,
"Take-over") makes SUMO warn that an action step with Euler integration "may cause collisions",
which concerns SUMO's own car following, and SUMO never drives a placed vehicle. The adapter
therefore runs SUMO with `--no-warnings --error-log FILE` (errors still reach stderr at once,
and raise) and, when the simulation is closed and the file complete, passes every other warning
on to stderr unchanged and keeps the list.
"""

from __future__ import annotations

import os
import re
import sys
import tempfile
from pathlib import Path



def expected_warnings(placed_type: str) -> tuple[re.Pattern[str], ...]:
    """The warnings that are expected and explained (full lines of SUMO 1.28's wording)."""
    # every lot's placed type (a further lot's carries its name as prefix: "<name>_fleet_placed")
    return (re.compile(r"Warning: Action step length '[^']*' is used for vehicle type "
                       rf"'(?:[^']*_)?{re.escape(placed_type)}' but step-method\.ballistic was not set\. "
                       r"This may cause collisions\."),)


class SumoWarnings:
    """The warnings log of one SUMO simulation (a temporary file until `collect`).

    placed_type: the vehicle type of placed vehicles, whose action-step warning is expected."""

    def __init__(self, placed_type: str) -> None:
        self._expected = expected_warnings(placed_type)
        fd, name = tempfile.mkstemp(prefix="fleetpark-sumo-", suffix=".log")
        os.close(fd)
        self.path = Path(name)
        self.unexpected: list[str] = []

    def options(self) -> list[str]:
        """SUMO options that send warnings (and a copy of errors) to the log instead of stderr."""
        return ["--no-warnings", "true", "--error-log", str(self.path)]

    def collect(self) -> list[str]:
        """After SUMO closed (which completes the file): pass the unexpected warnings on to
        stderr, delete the file, and return them. Errors are not repeated: SUMO printed them."""
        try:
            lines = self.path.read_text(errors="replace").splitlines()
        except FileNotFoundError:
            lines = []
        finally:
            self.path.unlink(missing_ok=True)
        self.unexpected = [line for line in lines if line and not line.startswith("Error:")
                           and not any(p.fullmatch(line) for p in self._expected)]
        for line in self.unexpected:
            print(line, file=sys.stderr)
        return self.unexpected
