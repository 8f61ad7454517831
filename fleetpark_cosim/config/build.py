"""TOML tables to config dataclasses and back: unknown keys, wrong types and non-finite numbers are
refused here, with a ConfigError naming the key; the values themselves are checked by the sections."""

from __future__ import annotations

import dataclasses
import functools
import math
import types
import typing
from dataclasses import fields
from typing import Any, Literal, get_args, get_origin

from .errors import ConfigError


def to_dict(cfg: Any) -> dict[str, Any]:
    """A plain dict of a config (tuples of SpotRef as dicts), JSON/TOML-able; no [scenario] for a lot alone."""
    data = dataclasses.asdict(cfg)
    if "scenario" in data and data["scenario"] is None:
        del data["scenario"]
    return data


@functools.cache
def _field_types(cls: type) -> dict[str, Any]:
    """A config dataclass's field names and their resolved types, in field order (resolving the
    string annotations is most of a config's build time, and a sweep builds one per run)."""
    hints = typing.get_type_hints(cls)
    return {f.name: hints[f.name] for f in fields(cls)}


def build(cls: type, data: Any, prefix: str = "") -> Any:
    """An instance of the dataclass `cls` from a table; `prefix` is its key ("lot.") in messages."""
    if not isinstance(data, dict):
        raise ConfigError(f"{prefix or 'config'}: expected a table, got {data!r}")
    types_of = _field_types(cls)
    for key in data:
        if key not in types_of:
            raise ConfigError(f"unknown key '{prefix}{key}'")
    kwargs = {}
    for name, tp in types_of.items():
        if name in data:
            kwargs[name] = _coerce(tp, data[name], f"{prefix}{name}")
    return cls(**kwargs)


def _coerce(tp: Any, value: Any, key: str) -> Any:
    origin = get_origin(tp)
    if dataclasses.is_dataclass(tp):
        return build(tp, value, key + ".")
    if origin is Literal:
        choices = get_args(tp)
        if value not in choices:
            raise ConfigError(f"{key}: {value!r} is not one of {', '.join(map(str, choices))}")
        return value
    if origin is tuple:
        item_tp = get_args(tp)[0]
        if not isinstance(value, (list, tuple)):
            raise ConfigError(f"{key}: expected a list, got {value!r}")
        return tuple(_coerce(item_tp, v, f"{key}[{i}]") for i, v in enumerate(value))
    if origin in (typing.Union, types.UnionType):
        options = [a for a in get_args(tp) if a is not type(None)]
        if len(options) == 1 and len(get_args(tp)) == 2:  # an optional section
            return None if value is None else _coerce(options[0], value, key)
        # a value of one of several kinds (e.g. a list of numbers or a keyword): the first that fits
        for option in options:
            try:
                return _coerce(option, value, key)
            except ConfigError:
                continue
        raise ConfigError(f"{key}: {value!r} is none of the expected kinds")
    if tp is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"{key}: expected true or false, got {value!r}")
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{key}: expected an integer, got {value!r}")
        return value
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(f"{key}: expected a number, got {value!r}")
        if not math.isfinite(value):
            raise ConfigError(f"{key}: expected a finite number, got {value!r}")
        return float(value)
    if tp is str:
        if not isinstance(value, str):
            raise ConfigError(f"{key}: expected a string, got {value!r}")
        return value
    raise ConfigError(f"{key}: unsupported type {tp}")
