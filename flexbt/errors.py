"""One exception root for everything a user can get wrong.

Every message names what was wrong and, where there is a closed set, the valid choices.
The CLI turns a :class:`FlexbtError` into a one-line message and exit code 2.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable

_ESCAPES = {c: repr(chr(c))[1:-1] for c in range(32)}  # "\n" -> "\\n": what was typed, visibly


class FlexbtError(Exception):
    """Root of flexbt's user-facing errors (bad input or configuration). Its message is one
    line: control characters of what the user typed are shown escaped."""

    def __init__(self, message: object = "", *args: object) -> None:
        super().__init__(str(message).translate(_ESCAPES), *args)


class ConfigError(FlexbtError):
    """A robot, scene or settings file is missing, malformed or inconsistent."""


class ModelError(FlexbtError):
    """A model file (MJCF or URDF) that MuJoCo or Pinocchio could not load."""


class InvalidValueError(FlexbtError, ValueError):
    """A value outside what it may be (a seed range, an option's bounds); the message says what
    it may be. Also a ``ValueError``, for callers that validate numbers."""


class UnknownNameError(FlexbtError):
    """A name (robot, scene, camera, joint, location, ...) that is not defined."""

    def __init__(self, kind: str, name: str, valid: Iterable[str], where: str = "") -> None:
        self.kind = kind
        self.name = name
        self.valid = sorted(valid)
        prefix = f"{where}: " if where else ""
        listed = ", ".join(self.valid) if self.valid else "(none)"
        close = difflib.get_close_matches(str(name), self.valid, n=3, cutoff=0.6)
        hint = f"; did you mean {' or '.join(repr(c) for c in close)}?" if close else ""
        super().__init__(f"{prefix}unknown {kind} '{name}'; {kind}s are: {listed}{hint}")


def check_name(kind: str, name: str, valid: Iterable[str], where: str = "") -> str:
    """Return ``name`` if it is in ``valid``, else raise :class:`UnknownNameError`."""
    valid = list(valid)
    if name not in valid:
        raise UnknownNameError(kind, name, valid, where)
    return name
