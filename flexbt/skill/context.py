"""SkillContext: all that a skill's ``setup()`` attaches to: its robot, the scene description,
the run's events and clock, perception and motion. Never the simulator: ground truth cannot reach
a skill, because nothing passed to it holds it."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from flexbt.events import EventBus, LogEvent
from flexbt.fleet.coordinator import FleetCoordinator
from flexbt.motion.obstacle import Obstacle
from flexbt.motion.pipeline import MotionPipeline
from flexbt.perception.session import PerceptionSession
from flexbt.scene.spec import SceneSpec
from flexbt.sim.robot_handle import RobotHandle


@dataclass
class SkillContext:
    """One robot's view of a run, and what its skills remember between them (what is held,
    which tool is mounted)."""

    robot: RobotHandle                 # its joints, actuators and readings
    scene: SceneSpec                   # the cell as described: locations, object database
    events: EventBus
    clock: Callable[[], float]         # simulated time
    motion: MotionPipeline
    perception: PerceptionSession | None
    log: list[tuple[float, str]] = field(default_factory=list)
    held: str | None = None          # the object in the gripper
    held_drop: float = 0.0           # TCP height above the held object's bottom (m)
    held_width: float = 0.0          # the jaws' opening about it, measured when taken (m)
    tool: str | None = None          # the quick-change tool mounted on the flange
    fleet: FleetCoordinator | None = None  # the cell's resources and traffic, in a fleet

    @property
    def namespace(self) -> str | None:
        """The robot's blackboard namespace in a fleet (``/r1``); none alone."""
        return None if self.fleet is None else f"/{self.robot.instance}"

    @property
    def time(self) -> float:
        """Simulated time: every skill's clock."""
        return self.clock()

    def say(self, text: str) -> None:
        self.log.append((self.time, text))
        self.events.emit(LogEvent(text, "info"))


DOCKED_RADIUS = 0.045  # m: a tool standing in its slot, with room for where it was set down


def docked_tool(scene: SceneSpec, tool: str) -> Obstacle:
    """A tool standing in its slot on the stand: the cell's layout tells where, not perception."""
    stand = scene.tools
    slot = stand.slots[tool]
    surface = float(scene.locations[stand.location].center[2])
    return Obstacle(slot.body, "cylinder", (DOCKED_RADIUS, slot.handle_top),
                    (slot.at[0], slot.at[1], surface + slot.handle_top / 2))
