"""SkillContext: what a skill's ``setup()`` attaches to: the robot, its motion and perception."""

from __future__ import annotations

from dataclasses import dataclass, field

from flexbt.motion.obstacle import Obstacle
from flexbt.motion.pipeline import MotionPipeline
from flexbt.perception.session import PerceptionSession
from flexbt.sim.robot_handle import RobotHandle
from flexbt.sim.world import World


@dataclass
class SkillContext:
    world: World
    robot: RobotHandle
    motion: MotionPipeline
    perception: PerceptionSession | None
    log: list[tuple[float, str]] = field(default_factory=list)
    held: str | None = None          # the object in the gripper
    held_drop: float = 0.0           # TCP height above the held object's bottom (m)
    tool: str | None = None          # the quick-change tool mounted on the flange

    @classmethod
    def for_world(cls, world: World) -> SkillContext:
        robot = world.robot
        motion = MotionPipeline(world, robot)
        perception = PerceptionSession(world, robot, motion.model) if world.scene.objects else None
        if perception is not None:  # at setup, not at a skill's first look
            for camera in robot.spec.cameras:
                world.prepare_camera(camera)
        tools = world.scene.tools
        for name in (tools.slots if tools else ()):
            motion.checker.add_obstacle(docked_tool(world, name))
        return cls(world, robot, motion, perception, tool=tools.mounted if tools else None)

    @property
    def time(self) -> float:
        """Simulated time: every skill's clock."""
        return self.world.time

    def say(self, text: str) -> None:
        self.log.append((self.time, text))
        self.world.events.emit("log", text=text, level="info")


DOCKED_RADIUS = 0.045  # m: a tool standing in its slot, with room for where it was set down


def docked_tool(world: World, tool: str) -> Obstacle:
    """A tool standing in its slot on the stand: the cell's layout tells where, not perception."""
    stand = world.scene.tools
    slot = stand.slots[tool]
    surface = float(world.scene.locations[stand.location].center[2])
    return Obstacle(slot.body, "cylinder", (DOCKED_RADIUS, slot.handle_top),
                    (slot.at[0], slot.at[1], surface + slot.handle_top / 2))
