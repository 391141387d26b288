"""RobotWorld: a fleet's world as one robot's run sees it (its robot, its own event bus).

Everything else is the world's own: stepping, time, the model and its state. A one-robot
executive, recorder or command session runs on it unchanged, among the fleet's other robots.
"""

from __future__ import annotations

from typing import Any

from flexbt.events import EventBus
from flexbt.sim.robot_handle import RobotHandle


class RobotWorld:
    """``world`` with ``robot`` as its robot and ``events`` as its bus."""

    def __init__(self, world: Any, robot: RobotHandle, events: EventBus) -> None:
        self.world, self.robot, self.events = world, robot, events

    def __getattr__(self, name: str) -> Any:  # only what is not set above
        return getattr(self.world, name)
