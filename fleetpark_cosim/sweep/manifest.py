"""The sweep folder's record of what it holds: DIR/sweep.json.

It saves the resolved sweep (the config file's grid with any flag overrides, the base
scenario's full settings, and the run function), so that running the same command again
resumes, and a different sweep into the same folder is refused before any run starts.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from ..config import ScenarioConfig, to_dict
from .errors import SweepError
from .sweepfile import SweepConfig

MANIFEST = "sweep.json"
FORMAT = 2  # 2: results rows count deadlocks by resolution


def identity(config: SweepConfig, base: ScenarioConfig, execute_name: str) -> dict[str, Any]:
    """What makes two sweeps the same sweep: grid, scenario settings, run function."""
    scenario = to_dict(base)
    scenario.pop("base_dir", None)  # where the file lives does not change the runs
    ident = {"format": FORMAT, "grid": config.grid.to_dict(), "scenario": scenario, "execute": execute_name}
    return json.loads(json.dumps(ident))  # tuples as lists: the form read back from the file


def check_or_save(out_dir: Path, config: SweepConfig, base: ScenarioConfig, execute_name: str,
                  command: list[str] | None = None) -> bool:
    """Save the manifest, or check it against an existing one. Returns True when resuming."""
    path = out_dir / MANIFEST
    ident = identity(config, base, execute_name)
    record = {
        **ident,
        "base_config": str(config.base_config),
        "options": {"run_timeout_s": config.options.run_timeout_s,
                    "compact_every": config.options.compact_every},
        "command": command,
    }
    if path.exists():
        try:
            old = json.loads(path.read_text())
        except json.JSONDecodeError:
            raise SweepError(f"{path}: not a sweep manifest (invalid JSON)") from None
        old_ident = {k: old.get(k) for k in ident}
        if old_ident != ident:
            raise SweepError(f"{out_dir} holds a different sweep ({_first_difference(old_ident, ident)}); "
                             f"use another --out folder")
        return True
    out_dir.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(record, indent=2))
    os.replace(tmp, path)
    return False


def load_manifest(out_dir: Path) -> dict[str, Any]:
    path = out_dir / MANIFEST
    if not path.is_file():
        raise SweepError(f"{out_dir}: not a sweep folder (no {MANIFEST})")
    return json.loads(path.read_text())


def _first_difference(old: Any, new: Any, where: str = "") -> str:
    if isinstance(old, dict) and isinstance(new, dict):
        for key in sorted(set(old) | set(new)):
            if old.get(key) != new.get(key):
                return _first_difference(old.get(key), new.get(key), f"{where}.{key}" if where else key)
    return f"{where or 'manifest'}: saved {_short(old)}, now {_short(new)}"


def _short(value: Any) -> str:
    text = json.dumps(value)
    return text if len(text) <= 60 else text[:57] + "..."
