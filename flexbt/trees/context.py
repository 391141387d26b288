"""SkillContext: what a skill's ``setup()`` attaches to: the robot, its motion and perception."""

from __future__ import annotations

from dataclasses import dataclass, field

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
        tools = world.scene.tools
        return cls(world, robot, motion, perception, tool=tools.mounted if tools else None)

    @property
    def time(self) -> float:
        """Simulated time: every skill's clock."""
        return self.world.time

    def say(self, text: str) -> None:
        self.log.append((self.time, text))
        self.world.events.emit("log", text=text, level="info")
