"""Where SUMO's programs are: the eclipse-sumo package's own bin folder first, then PATH.

Nothing here runs at import time; each lookup is a call.
"""

from __future__ import annotations

import os
import shutil
from pathlib import Path


class SumoNotFoundError(ValueError):
    """A SUMO program that neither the eclipse-sumo package nor PATH provides."""


def sumo_home() -> Path | None:
    """SUMO_HOME of the installed eclipse-sumo package, else of the environment variable, else None."""
    try:
        import sumo  # the eclipse-sumo wheel; it knows its own SUMO_HOME

        return Path(sumo.SUMO_HOME)
    except (ImportError, AttributeError):
        env = os.environ.get("SUMO_HOME")
        return Path(env) if env else None


def sumo_binary(name: str) -> Path:
    """Absolute path of a SUMO program such as "netconvert", "sumo" or "sumo-gui"."""
    home = sumo_home()
    if home is not None:
        for candidate in (home / "bin" / name, home / "bin" / f"{name}.exe"):
            if candidate.is_file():
                return candidate
    found = shutil.which(name)
    if found:
        return Path(found)
    raise SumoNotFoundError(f"SUMO program '{name}' not found (SUMO_HOME={home}); "
                            f"install eclipse-sumo or put it on PATH")
