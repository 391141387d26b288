"""ViewCheck: would this image have shown an object where it is believed to be? The evidence a
look gives of absence (MoveIt's occupancy map clears what the depth camera sees through; here an
object is dropped from the beliefs when a look should have shown it and did not).

An object counts as in view when all of it projects inside the image with a margin, it is within
the range where the perceiver finds every object (``flexbt bench perceive``: 1-1.5 m from the
head), and the depth image at its centre is not nearer than the object (nothing in front of it:
the arm, another object, a shelf's edge)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from flexbt.errors import InvalidValueError
from flexbt.sim.state import CameraImage


@dataclass(frozen=True)
class ViewCheckOptions:
    """How sure a look must be that an object would have been seen."""

    max_range: float = 2.0   # m from the camera: farther, a small object may go unfound
    margin: float = 0.1      # of the image's size, kept clear on every side
    occluded: float = 0.03   # m: depth this much nearer than the object's near side hides it

    def __post_init__(self) -> None:
        if not self.max_range > 0:
            raise InvalidValueError(f"max_range must be > 0 m, got {self.max_range}")
        if not 0 <= self.margin < 0.5:
            raise InvalidValueError(f"margin must be in [0, 0.5), got {self.margin}")
        if self.occluded < 0:
            raise InvalidValueError(f"occluded must be >= 0 m, got {self.occluded}")


class ViewCheck:
    """``in_view(position, radius)`` for one image taken from ``camera_pose`` (OpenCV axes)."""

    def __init__(self, image: CameraImage, camera_pose: pin.SE3,
                 options: ViewCheckOptions | None = None) -> None:
        self.image, self.options = image, options or ViewCheckOptions()
        self._rot, self._pos = camera_pose.rotation, camera_pose.translation

    def in_view(self, position: np.ndarray, radius: float) -> bool:
        """Would an object of bounding ``radius`` centred at ``position`` (world) be seen?"""
        o, k, depth = self.options, self.image.intrinsics, self.image.depth
        x, y, z = (self._rot.T @ (np.asarray(position, float) - self._pos)).tolist()
        if depth is None or z - radius <= 0.05 or z > o.max_range:
            return False
        u, v = k.fx * x / z + k.cx, k.fy * y / z + k.cy
        du, dv = k.fx * radius / (z - radius), k.fy * radius / (z - radius)
        mu, mv = o.margin * k.width, o.margin * k.height
        if u - du < mu or u + du > k.width - 1 - mu or v - dv < mv or v + dv > k.height - 1 - mv:
            return False
        seen = float(depth[round(v), round(u)])
        return seen >= z - radius - o.occluded
