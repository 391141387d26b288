"""Obstacle: a fixed primitive in the world, for the collision model."""

from __future__ import annotations

from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin

from flexbt.errors import FlexbtError

SHAPES = ("box", "cylinder", "sphere", "capsule")


@dataclass(frozen=True)
class Obstacle:
    """``size``: box full extents (x, y, z); cylinder or capsule (radius, height); sphere (r,)."""

    name: str
    shape: str
    size: tuple[float, ...]
    position: tuple[float, float, float]
    quaternion: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)  # w, x, y, z

    def __post_init__(self) -> None:
        if self.shape not in SHAPES:
            raise FlexbtError(f"obstacle '{self.name}': unknown shape '{self.shape}'; shapes are: "
                              f"{', '.join(SHAPES)}")
        need = {"box": 3, "cylinder": 2, "capsule": 2, "sphere": 1}[self.shape]
        if len(self.size) != need or min(self.size) <= 0:
            raise FlexbtError(f"obstacle '{self.name}': a {self.shape} needs {need} positive "
                              f"size values, got {list(self.size)}")

    def geometry(self) -> coal.CollisionGeometry:
        s = self.size
        if self.shape == "box":
            return coal.Box(*s)
        if self.shape == "cylinder":
            return coal.Cylinder(s[0], s[1])
        if self.shape == "capsule":
            return coal.Capsule(s[0], s[1])
        return coal.Sphere(s[0])

    def placement(self) -> pin.SE3:
        w, x, y, z = self.quaternion
        return pin.SE3(pin.Quaternion(w, x, y, z).normalized().matrix(), np.array(self.position))
