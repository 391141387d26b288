"""Typed, checked reading of YAML mappings (robot, scene and settings files).

A :class:`Section` reads one mapping: each getter checks the type, unknown keys are errors that list
the valid ones, and every message starts with ``file:line:column``.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

from flexbt.errors import ConfigError, UnknownNameError
from flexbt.yamlio import where

_MISSING = object()


class Section:
    """One YAML mapping, read key by key with type checks."""

    def __init__(self, data: Any, what: str, source: str = "") -> None:
        if data is None:
            data = {}
        self.what = what
        self.source = source
        if not isinstance(data, Mapping):
            raise ConfigError(f"{self._pos(data)}{what} must be a mapping, got {_kind(data)}")
        self.data = data

    def _pos(self, container: Any = None, key: Any = None) -> str:
        pos = where(self.data if container is None else container, key)
        pos = pos or self.source
        return f"{pos}: " if pos else ""

    def error(self, key: str, message: str) -> ConfigError:
        return ConfigError(f"{self._pos(None, key)}{self.what}.{key}: {message}")

    def check_keys(self, allowed: Iterable[str]) -> None:
        allowed = list(allowed)
        for key in self.data:
            if key not in allowed:
                raise ConfigError(
                    self._pos(None, key) + str(UnknownNameError(f"key in {self.what}", str(key),
                                                                allowed)))

    def has(self, key: str) -> bool:
        return key in self.data

    def raw(self, key: str, default: Any = _MISSING) -> Any:
        if key not in self.data:
            if default is _MISSING:
                raise ConfigError(f"{self._pos()}{self.what}: missing required key '{key}'")
            return default
        return self.data[key]

    def str(self, key: str, default: Any = _MISSING) -> str:
        value = self.raw(key, default)
        if not isinstance(value, str):
            raise self.error(key, f"expected a string, got {_kind(value)}")
        return value

    def number(self, key: str, default: Any = _MISSING, positive: bool = False) -> float:
        value = self.raw(key, default)
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.error(key, f"expected a number, got {_kind(value)}")
        if positive and value <= 0:
            raise self.error(key, f"must be positive, got {value}")
        return float(value)

    def int(self, key: str, default: Any = _MISSING) -> int:
        value = self.raw(key, default)
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.error(key, f"expected an integer, got {_kind(value)}")
        return value

    def bool(self, key: str, default: Any = _MISSING) -> bool:
        value = self.raw(key, default)
        if not isinstance(value, bool):
            raise self.error(key, f"expected true or false, got {_kind(value)}")
        return value

    def numbers(self, key: str, length: int | None = None, default: Any = _MISSING,
                positive: bool = False) -> tuple[float, ...]:
        value = self.raw(key, default)
        if not isinstance(value, list | tuple) or any(
                isinstance(v, bool) or not isinstance(v, int | float) for v in value):
            raise self.error(key, f"expected a list of numbers, got {_kind(value)}")
        if length is not None and len(value) != length:
            raise self.error(key, f"expected {length} numbers, got {len(value)}")
        if positive and any(v <= 0 for v in value):
            raise self.error(key, "all values must be positive")
        return tuple(float(v) for v in value)

    def strs(self, key: str, default: Any = _MISSING) -> tuple[str, ...]:
        value = self.raw(key, default)
        if not isinstance(value, list | tuple) or any(not isinstance(v, str) for v in value):
            raise self.error(key, f"expected a list of names, got {_kind(value)}")
        return tuple(value)

    def section(self, key: str, required: bool = True) -> Section | None:
        if key not in self.data:
            if required:
                raise ConfigError(f"{self._pos()}{self.what}: missing required section '{key}'")
            return None
        return Section(self.data[key], f"{self.what}.{key}", self.source)

    def mapping(self, key: str, default: Any = _MISSING) -> Mapping[str, Any]:
        value = self.raw(key, default)
        if not isinstance(value, Mapping):
            raise self.error(key, f"expected a mapping, got {_kind(value)}")
        return value


def _kind(value: Any) -> str:
    if value is None:
        return "nothing"
    if isinstance(value, bool):
        return f"'{str(value).lower()}'"
    if isinstance(value, Mapping):
        return "a mapping"
    if isinstance(value, list | tuple):
        return "a list"
    if isinstance(value, str):
        return f"'{value}'"
    return repr(value)
