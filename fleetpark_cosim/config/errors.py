"""The error of a bad config value, and the check every section uses for it."""

from __future__ import annotations


class ConfigError(ValueError):
    """A bad configuration value; the message names the key."""


def check_positive(key: str, value: float) -> None:
    """A ConfigError naming `key` unless `value` > 0."""
    if not value > 0:
        raise ConfigError(f"{key}: must be positive, got {value}")
