"""RobotCameras: a robot's cameras as perception sees them: images rendered in the simulation and
each camera's mounting in the robot description, with nothing else of the world behind them."""

from __future__ import annotations

import mujoco

from flexbt.sim.robot_handle import RobotHandle
from flexbt.sim.state import CameraImage
from flexbt.sim.world import World


class RobotCameras:
    """The camera source of a :class:`~flexbt.perception.session.PerceptionSession`."""

    def __init__(self, world: World, robot: RobotHandle | None = None) -> None:
        self._world = world
        self.robot = robot or world.robot

    @property
    def description(self) -> mujoco.MjModel:
        """The compiled description (camera mountings and fields of view; no state)."""
        return self._world.model

    @property
    def prefix(self) -> str:
        return self.robot.prefix

    def mj_name(self, role: str) -> str:
        """The description's name of the robot's camera ``role`` (head, wrist)."""
        return self.robot.mj_name(self.robot.spec.camera(role).name)

    def render(self, role: str, width: int | None = None, height: int | None = None,
               depth: bool | None = None) -> CameraImage:
        return self._world.render(role, width, height, depth=depth, robot=self.robot)
