"""configs/paper.toml as a test's own file: its relative paths made absolute, settings replaced."""

from __future__ import annotations

from pathlib import Path

from fleetpark_cosim.paths import DEFAULT_CONFIG, PROJECT_ROOT


def paper_config(tmp_path: Path, *changes: tuple[str, str], name: str = "paper.toml") -> Path:
    """configs/paper.toml with each (old, new) replaced once, written to tmp_path/name."""
    text = DEFAULT_CONFIG.read_text().replace('"../', f'"{PROJECT_ROOT}/')
    for old, new in changes:
        assert old in text, old
        text = text.replace(old, new, 1)
    path = tmp_path / name
    path.write_text(text)
    return path
