"""Seed ranges as written on command lines and in missions: ``N``, ``N..M`` (inclusive) or
``N,M,...``."""

from __future__ import annotations

from typing import Any

from flexbt.errors import ConfigError, InvalidValueError


def parse_seeds(text: str) -> list[int]:
    """'0..49', '3' or '1,4,9' -> seeds; an InvalidValueError names what was wrong."""
    text = str(text).strip()
    parts = text.split("..", 1) if ".." in text else text.split(",")
    try:
        numbers = [int(p) for p in parts if p.strip()]
    except ValueError:
        raise InvalidValueError(f"'{text}': give N, N..M or N,M,...") from None
    if ".." in text:
        if len(numbers) != 2:
            raise InvalidValueError(f"'{text}': give N, N..M or N,M,...")
        if numbers[1] < numbers[0]:
            raise InvalidValueError(f"'{text}': the range ends before it starts")
        numbers = list(range(numbers[0], numbers[1] + 1))
    if not numbers or any(n < 0 for n in numbers):
        raise InvalidValueError(f"'{text}': seeds are whole numbers >= 0")
    return numbers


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
