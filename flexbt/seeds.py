"""Seed ranges as written on command lines and in missions: ``N``, ``N..M`` (inclusive) or
``N,M,...``."""

from __future__ import annotations

from typing import Any

from flexbt.errors import ConfigError


def parse_seeds(text: str) -> list[int]:
    """'0..49', '3' or '1,4,9' -> seeds; a ValueError names what was wrong."""
    text = str(text).strip()
    try:
        if ".." in text:
            lo, hi = (int(v) for v in text.split("..", 1))
            if hi < lo:
                raise ValueError(f"'{text}': the range ends before it starts")
            return list(range(lo, hi + 1))
        seeds = [int(s) for s in text.split(",") if s.strip()]
    except ValueError as exc:
        if "range ends" in str(exc):
            raise
        raise ValueError(f"'{text}': give N, N..M or N,M,...") from None
    if not seeds or any(s < 0 for s in seeds):
        raise ValueError(f"'{text}': seeds are whole numbers >= 0")
    return seeds


def read_seeds(value: Any, where: str) -> list[int]:
    """A mission's ``seeds:`` (a range string, one number or a list of numbers)."""
    if isinstance(value, bool):
        raise ConfigError(f"{where}: seeds: give N, 'N..M' or a list of numbers")
    if isinstance(value, int):
        value = str(value)
    if isinstance(value, list):
        if not all(isinstance(v, int) and not isinstance(v, bool) and v >= 0 for v in value):
            raise ConfigError(f"{where}: seeds: every item must be a whole number >= 0")
        return list(value)
    try:
        return parse_seeds(str(value))
    except ValueError as exc:
        raise ConfigError(f"{where}: seeds {exc}") from None
