"""Argument types and the parser class of every ``flexbt`` command: a bad value is one line
naming the flag and what it may be (exit 2), never a traceback or a usage dump."""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Callable
from typing import NoReturn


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


def seed(text: str) -> int:
    """A seed: a whole number >= 0."""
    value = int(_number(int, text, "a seed (a whole number >= 0)"))
    if value < 0:
        raise argparse.ArgumentTypeError(f"{text!r}: a seed is a whole number >= 0")
    return value


def positive_int(text: str) -> int:
    value = int(_number(int, text, "a whole number > 0"))
    if value <= 0:
        raise argparse.ArgumentTypeError(f"{text!r}: give a whole number > 0")
    return value


def non_negative_int(text: str) -> int:
    """A whole number >= 0 (0 often means 'as many as there are cores')."""
    value = int(_number(int, text, "a whole number >= 0"))
    if value < 0:
        raise argparse.ArgumentTypeError(f"{text!r}: give a whole number >= 0")
    return value


def positive_float(text: str) -> float:
    value = float(_number(float, text, "a number > 0"))
    if value <= 0:
        raise argparse.ArgumentTypeError(f"{text!r}: give a number > 0")
    return value


def non_negative_float(text: str) -> float:
    value = float(_number(float, text, "a number >= 0"))
    if value < 0:
        raise argparse.ArgumentTypeError(f"{text!r}: give a number >= 0")
    return value


def finite_float(text: str) -> float:
    return float(_number(float, text, "a number"))


def fraction(text: str) -> float:
    """A rate between 0 and 1."""
    value = float(_number(float, text, "a number from 0 to 1"))
    if not 0 <= value <= 1:
        raise argparse.ArgumentTypeError(f"{text!r}: give a number from 0 to 1")
    return value


def image_size(text: str) -> tuple[int, int]:
    """'640x480' -> (640, 480)."""
    parts = text.lower().split("x")
    if len(parts) != 2 or not all(p.isdigit() and int(p) > 0 for p in parts):
        raise argparse.ArgumentTypeError(f"{text!r}: give the size as WIDTHxHEIGHT, e.g. 640x480")
    return int(parts[0]), int(parts[1])


def port(text: str) -> int:
    """A TCP port, 0 (any free one) to 65535."""
    value = int(_number(int, text, "a port number"))
    if not 0 <= value <= 65535:
        raise argparse.ArgumentTypeError(f"{text!r}: a port is 0 to 65535 (0: any free one)")
    return value
