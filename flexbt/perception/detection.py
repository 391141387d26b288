"""Detection: one object seen in one image, in the world frame."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Detection:
    name: str                 # the object database entry, or "unknown"
    cls: str                  # class (cup, box, ...) or "unknown"
    colour: str
    position: np.ndarray      # world, the object's centre
    yaw: float | None         # about world z; None where the object is symmetric and untagged
    size: np.ndarray          # measured extents x, y, z (m)
    confidence: float
    camera: str
    time: float
    tag: int | None = None
    pixel: tuple[int, int, int, int] = (0, 0, 0, 0)  # bounding box x, y, w, h

    @property
    def known(self) -> bool:
        return self.name != "unknown"
