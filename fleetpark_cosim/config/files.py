"""Files a config names: input files a user names (configs, stays CSVs, maneuver libraries, scenario
files) read or checked here, so that every way a file can be wrong is one line naming it and the key
that names it; and the folders a config names for what it writes.

A missing file, a folder where a file is expected, a file that cannot be read (permissions) and one
that is not UTF-8 text each get their own message; nothing here knows about a file's content (the
modules that use a file parse it: stays.py the stays CSV, maneuvers/library.py a library, ...).
"""

from __future__ import annotations

import stat
from pathlib import Path

from .errors import ConfigError


class InputFileError(ConfigError):
    """An input file that is missing or cannot be read as text; the message names it."""


def _prefix(key: str | None) -> str:
    return f"{key}: " if key else ""


def _a(noun: str) -> str:
    return f"{'an' if noun[:1] in 'aeiou' else 'a'} {noun}"


def existing_file(path: Path, key: str | None = None, noun: str = "file") -> Path:
    """`path` if it is a file; else an InputFileError saying what it is instead.

    key: the config key or flag that names the file (None: the message starts with the noun);
    noun: what the file is ("config file", "maneuver library").
    """
    path = Path(path)
    try:
        mode = path.stat().st_mode
    except FileNotFoundError:
        if path.is_symlink():
            raise InputFileError(f"{_prefix(key)}{path} is a broken link, not {_a(noun)}") from None
        raise InputFileError(f"{_prefix(key)}{noun} not found: {path}") from None
    except OSError as exc:  # a folder on the way that cannot be searched, a loop of links, ...
        raise InputFileError(f"{_prefix(key)}cannot read {path} ({exc.strerror or exc})") from None
    if stat.S_ISDIR(mode):
        raise InputFileError(f"{_prefix(key)}{path} is a folder, not {_a(noun)}")
    if not stat.S_ISREG(mode):
        raise InputFileError(f"{_prefix(key)}{path} is not a regular file ({_a(noun)} expected)")
    return path


def read_text(path: Path, key: str | None = None, noun: str = "file") -> str:
    """The UTF-8 text of an input file, or an InputFileError naming it (see `existing_file`)."""
    path = existing_file(path, key, noun)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise InputFileError(f"{_prefix(key)}cannot read {path} ({exc.strerror or exc})") from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputFileError(f"{_prefix(key)}{path} is not UTF-8 text (byte 0x{data[exc.start]:02x} at "
                             f"offset {exc.start})") from None


def check_output_folder(path: Path, key: str) -> None:
    """A folder the config names for files it writes (networks, merged scenarios): neither a file nor
    below one, so that it can be made when it is needed."""
    for p in (path, *path.parents):
        if p.exists():
            if not p.is_dir():
                where = "is a file" if p == path else f"is below the file {p}"
                raise ConfigError(f"{key}: {path} {where}, not a folder")
            return
