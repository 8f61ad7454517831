"""The sweep's user-facing error: one line naming the bad value (the CLI prints it, exit code 2)."""

from __future__ import annotations


class SweepError(ValueError):
    """A bad sweep setting, flag or output folder; the message names the bad value."""
