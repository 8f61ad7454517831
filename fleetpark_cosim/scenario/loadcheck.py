"""A new merged scenario is loaded in SUMO (a process of its own, a few steps) before it is used: a
network or demand SUMO refuses, or on which it crashes, becomes one line naming the file and
SUMO's own message at build time, not a crash of a run."""

from __future__ import annotations

import re
import signal
import subprocess
from pathlib import Path

from ..sumo.binaries import sumo_binary
from .errors import ScenarioError
from .netfile import UserScenario

CHECK_STEPS = 10
INCOMPATIBLE = re.compile(r"Program '[^']*' at tlLogic '[^']*' is incompatible")
CHECK_TIMEOUT_S = 600.0


def check_loads(sumocfg: Path, user: UserScenario, dt_s: float) -> None:
    """Run the merged scenario for CHECK_STEPS steps from its begin; a ScenarioError if SUMO fails."""
    begin = user.begin_s
    cmd = [str(sumo_binary("sumo")), "-c", str(sumocfg), "--begin", repr(begin),
           "--end", repr(begin + CHECK_STEPS * dt_s), "--no-step-log", "true", "--duration-log.disable", "true",
           "--step-method.ballistic", user.options.get("step-method.ballistic", "false")]
    try:
        result = subprocess.run(cmd, capture_output=True, text=True, cwd=sumocfg.parent, timeout=CHECK_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        raise ScenarioError(f"scenario: SUMO did not finish loading the merged scenario {sumocfg} in "
                            f"{CHECK_TIMEOUT_S:g} s") from None
    if result.returncode == 0:
        incompatible = [line for line in result.stderr.splitlines() if INCOMPATIBLE.search(line)]
        if incompatible:
            raise ScenarioError(f"scenario: SUMO finds a signal program unsafe on the merged network "
                                f"{sumocfg.parent / 'merged.net.xml'}: {incompatible[0].removeprefix('Warning: ')[:300]}")
        return
    if result.returncode < 0:
        name = signal.Signals(-result.returncode).name
        raise ScenarioError(f"scenario: SUMO crashed ({name}) loading the merged scenario {sumocfg}: "
                            f"{_first_error(result.stderr) or 'no message'}")
    raise ScenarioError(f"scenario: SUMO cannot load the merged scenario {sumocfg}: "
                        f"{_first_error(result.stderr) or result.stderr.strip()[-300:]}")


def _first_error(stderr: str) -> str:
    """SUMO's first error line (without its 'Error: '), or ''."""
    for line in stderr.splitlines():
        if line.startswith("Error:"):
            return line[len("Error:"):].strip()[:300]
    return ""
