"""Detection: one object seen in one image, in the world frame."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Detection:
    """An object seen in one image: its identity (or unknown), pose, size and confidence."""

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
    rotation: np.ndarray | None = None  # full 3-D orientation (world), from the tag's solvePnP
    lying: bool = False       # a round object on its side (its axis along ``yaw``)
    partial: bool = False     # cut by the image's border: seen in part

    def orientation(self) -> np.ndarray | None:
        """The object's rotation: the tag's full pose where seen, else the yaw about z."""
        if self.rotation is not None:
            return self.rotation
        if self.yaw is None:
            return None
        c, s = np.cos(self.yaw), np.sin(self.yaw)
        return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])

    @property
    def known(self) -> bool:
        return self.name != "unknown"
