"""The user-mistake error of the command line (the others are the config's, the subsystems' own)."""

from __future__ import annotations


class UsageError(ValueError):
    """A bad command-line value; the message names it (the CLI prints it, exit code 2)."""
