"""Body regions and their force limits (ISO/TS 15066 Annex A, ``body_regions.yaml``)."""

from __future__ import annotations

from functools import cache
from pathlib import Path

from flexbt import yamlio

_FILE = Path(__file__).resolve().parent / "body_regions.yaml"


@cache
def body_region_limits() -> dict[str, dict[str, float]]:
    """Each body region's quasi-static and transient force limits (N)."""
    return yamlio.plain(yamlio.load(_FILE))["regions"]
