"""Events: what happens inside a run (plans, images, skill transitions, faults, log lines), one
frozen dataclass each, for observers such as the recorder, which dispatch on the type.

Emitting costs nothing when nobody listens. A new kind of event is one dataclass here and one
handler in each observer that wants it (the recorder's table, ``Recorder.HANDLERS``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Event:
    """Base of every event."""


@dataclass(frozen=True)
class SkillEvent(Event):
    """A skill started, succeeded, failed or was halted."""

    node: str
    skill: str
    event: str          # "start", "success", "failure", "halted"
    reason: str
    params: dict[str, Any]


@dataclass(frozen=True)
class LogEvent(Event):
    """A line for the run's log."""

    text: str
    level: str = "info"


@dataclass(frozen=True)
class FaultEvent(Event):
    """A declared fault was injected."""

    fault: str
    kind: str
    params: dict[str, Any]


@dataclass(frozen=True)
class SafetyEvent(Event):
    """The safety layer: a zone change, a protective stop or resume, a periodic status, or a
    measured contact with a person."""

    time: float
    robot: str
    kind: str            # "zone", "status", "contact", "violation"
    zone: str            # "clear", "full", "reduced", "stop"
    override: float      # the speed override's target
    separation_m: float  # nearest intrusion to the robot (scanner), inf: none
    protective_m: float  # S_p at the robot's speed now
    link_speed_mps: float
    detail: str = ""
    scan: Any = None    # on status events: (x, y, yaw, first angle, last angle, ranges)


@dataclass(frozen=True)
class ArmMotionEvent(Event):
    """An arm motion starts executing (its plan and timed trajectory)."""

    motion: Any         # motion.pipeline.ArmMotion
    robot: str
    model: Any          # robot.model.RobotModel
    state: Any          # sim.state.RobotState where it starts
    scene: tuple = ()   # motion.obstacle.Obstacle: what it avoids besides the fixtures


@dataclass(frozen=True)
class BasePathEvent(Event):
    """A base path starts being followed."""

    plan: Any           # motion.navigation.BasePlan
    robot: str


@dataclass(frozen=True)
class WorldModelEvent(Event):
    """What the robot believes changed (a placed object, say)."""

    world_model: Any    # perception.world_model.WorldModel
    changed: list[str]


@dataclass(frozen=True)
class LookEvent(Event):
    """A camera image was taken and its detections fused into the world model."""

    look: Any           # perception.session.Look
    changed: list[str]
    world_model: Any


Listener = Callable[[Event], None]


class EventBus:
    """Listeners called, in order, with every event emitted."""

    def __init__(self) -> None:
        self._listeners: list[Listener] = []

    def subscribe(self, listener: Listener) -> None:
        self._listeners.append(listener)

    def unsubscribe(self, listener: Listener) -> None:
        if listener in self._listeners:
            self._listeners.remove(listener)

    @property
    def active(self) -> bool:
        return bool(self._listeners)

    def emit(self, event: Event) -> None:
        for listener in self._listeners:
            listener(event)
