"""Argument types and the parser class of every ``flexbt`` command: a bad value is one line
naming the flag and what it may be (exit 2), never a traceback or a usage dump."""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable
from typing import Any, NoReturn


class Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line: ``error: flexbt run: --rate ...``."""

    def error(self, message: str) -> NoReturn:
        if "expected one argument" in message:
            message += " (a value that starts with '-' is written --flag=VALUE)"
        message = " ".join(message.split())  # one line, whatever was typed
        sys.stderr.write(f"error: {self.prog}: {message}; see {self.prog} --help\n")
        sys.exit(2)


def _number(kind: Callable[[str], float], text: str, what: str) -> float:
    try:
        value = kind(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not {what}") from None
    if isinstance(value, float) and not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"{text!r} is not {what}")
    return value


def _bounded(kind: Callable[[str], float], what: str, ok: Callable[[float], bool],
             refusal: str = "") -> Callable[[str], Any]:
    """An argument type: a number of ``kind`` for which ``ok`` holds, else ``refusal``
    (default 'give WHAT')."""

    def parse(text: str) -> Any:
        value = kind(_number(kind, text, what))
        if not ok(value):
            raise argparse.ArgumentTypeError(f"{text!r}: {refusal or 'give ' + what}")
        return value

    return parse


seed = _bounded(int, "a seed (a whole number >= 0)", lambda v: v >= 0,
                "a seed is a whole number >= 0")
positive_int = _bounded(int, "a whole number > 0", lambda v: v > 0)
non_negative_int = _bounded(int, "a whole number >= 0", lambda v: v >= 0)  # 0: as many as cores
positive_float = _bounded(float, "a number > 0", lambda v: v > 0)
non_negative_float = _bounded(float, "a number >= 0", lambda v: v >= 0)
finite_float = _bounded(float, "a number", lambda v: True)
fraction = _bounded(float, "a number from 0 to 1", lambda v: 0 <= v <= 1)  # a rate
port = _bounded(int, "a port number", lambda v: 0 <= v <= 65535,
                "a port is 0 to 65535 (0: any free one)")


def image_size(text: str) -> tuple[int, int]:
    """'640x480' -> (640, 480)."""
    parts = text.lower().split("x")
    if len(parts) != 2 or not all(p.isdigit() and int(p) > 0 for p in parts):
        raise argparse.ArgumentTypeError(f"{text!r}: give the size as WIDTHxHEIGHT, e.g. 640x480")
    return int(parts[0]), int(parts[1])

