"""Ground truth: where things really are. For expectations, benchmarks and tests only.

Skills and perception never import this module; they see the world through the robot's
cameras and joint readings.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from flexbt.errors import UnknownNameError
from flexbt.sim.world import World


@dataclass(frozen=True)
class Pose:
    """Where a body really is (ground truth)."""

    position: np.ndarray
    quaternion: np.ndarray  # w, x, y, z

    @property
    def yaw(self) -> float:
        w, x, y, z = self.quaternion
        return float(np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z)))


class GroundTruth:
    """Where things really are: for expectations, benchmarks and tests, never skills."""
    def __init__(self, world: World) -> None:
        self._world = world

    def object_names(self) -> list[str]:
        return list(self._world.scene.spawn)

    def object_pose(self, name: str) -> Pose:
        m, d = self._world.model, self._world.data
        bid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name)
        tools = self._world.scene.tools
        bodies = [s.body for s in tools.slots.values()] if tools else []
        if bid < 0 or (name not in self._world.scene.spawn and name not in bodies):
            raise UnknownNameError("object", name, self.object_names() + bodies)
        return Pose(d.xpos[bid].copy(), d.xquat[bid].copy())

    def object_poses(self) -> dict[str, Pose]:
        return {name: self.object_pose(name) for name in self.object_names()}
