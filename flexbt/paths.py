"""Where flexbt's built-in assets live (installed wheel or source checkout)."""

from __future__ import annotations

from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent


def robots_dir() -> Path:
    """The built-in ``robots/`` folder (robot descriptions and ``scenes/``)."""
    installed = _PACKAGE / "_data" / "robots"
    return installed if installed.is_dir() else _PACKAGE.parent / "robots"


def scenes_dir() -> Path:
    return robots_dir() / "scenes"
