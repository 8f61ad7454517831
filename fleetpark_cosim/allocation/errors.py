"""The one error type of spot allocation."""

from __future__ import annotations


class AllocationError(ValueError):
    """A bad allocation input or request; the message is one line naming the bad value."""
