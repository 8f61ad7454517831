"""Reading a config file: its text (files.py's messages), its TOML, then the checked config."""

from __future__ import annotations

import tomllib
from pathlib import Path

from .errors import ConfigError
from .files import read_text
from .scenario_config import ScenarioConfig, from_dict


def load_config(path: str | Path) -> ScenarioConfig:
    """Read and validate a scenario TOML file; relative paths in it resolve against its folder."""
    path = Path(path)
    text = read_text(path, noun="config file")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{path}: not valid TOML: {exc}") from None
    return from_dict(data, base_dir=str(path.resolve().parent))
