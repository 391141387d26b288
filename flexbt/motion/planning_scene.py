"""PlanningScene: what the arm's plans avoid besides the fixtures, the objects perception found.

As in MoveIt's planning scene monitor: every perceived object stands in the collision scene at
its estimated pose, with its database shape grown by a padding for the estimate's uncertainty.
It is read at each query from what the robot believes now (each look updates it), and leaves out
what the robot holds (that is attached to the hand) and what a skill is allowed to touch (the
object it grasps, between its fingers, or the one it has just set down).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from flexbt.errors import FlexbtError
from flexbt.motion.obstacle import Obstacle
from flexbt.scene.objects import ObjectSpec

PREFIX = "perceived/"  # the obstacles' names: perceived/<object>


@dataclass(frozen=True)
class PlanningSceneOptions:
    """``padding``: m added around each perceived object's shape (its pose's uncertainty)."""

    padding: float = 0.005

    def __post_init__(self) -> None:
        if not 0 <= self.padding <= 0.05:
            raise FlexbtError(f"planning scene padding {self.padding} m: give 0 to 0.05 m")


def estimate_obstacle(spec: ObjectSpec, position: np.ndarray, yaw: float | None,
                      padding: float = 0.0, lying: bool = False) -> Obstacle:
    """An object's database shape at an estimated pose, grown by ``padding``: upright, or, for
    a round object ``lying`` on its side, its axis level along ``yaw`` (the hand passing over
    it meets the cylinder, not the corners of a box round it)."""
    yaw = yaw or 0.0
    quat = (float(np.cos(yaw / 2)), 0.0, 0.0, float(np.sin(yaw / 2)))
    pos = tuple(float(v) for v in position)
    if spec.shape == "box":
        size = tuple(float(s) + 2 * padding for s in spec.size)
        return Obstacle(PREFIX + spec.name, "box", size, pos, quat)
    size = (spec.size[0] / 2 + padding, spec.size[1] + 2 * padding)
    if not lying:
        return Obstacle(PREFIX + spec.name, "cylinder", size, pos)
    q = pin.Quaternion(pin.rpy.rpyToMatrix(0.0, np.pi / 2, yaw))  # z turned level, along yaw
    return Obstacle(PREFIX + spec.name, "cylinder", size, pos, (q.w, q.x, q.y, q.z))


class PlanningScene:
    """The perceived objects as obstacles: ``estimates()`` gives what is believed now (objects
    with ``name``, ``position`` and ``yaw``, and ``lying`` where one may lie on its side),
    ``specs`` the object database."""

    def __init__(self, estimates: Callable[[], Iterable], specs: dict[str, ObjectSpec],
                 options: PlanningSceneOptions = PlanningSceneOptions()) -> None:
        self.estimates = estimates
        self.specs = specs
        self.options = options
        self.allowed: set[str] = set()   # objects a skill may touch now
        self.held: Callable[[], str | None] = lambda: None

    def allow(self, name: str) -> None:
        """Let the hand touch ``name`` (the object being grasped) until :meth:`forbid`."""
        self.allowed.add(name)

    def forbid(self, name: str) -> None:
        self.allowed.discard(name)

    @contextmanager
    def allowing(self, name: str) -> Iterator[None]:
        """``name`` allowed for a moment (a check of the hand closing on it)."""
        before = name in self.allowed
        self.allowed.add(name)
        try:
            yield
        finally:
            if not before:
                self.allowed.discard(name)

    def obstacles(self) -> list[Obstacle]:
        """The perceived objects the arm must keep clear of now."""
        skip = {*self.allowed, self.held()}
        pad = self.options.padding
        return [estimate_obstacle(self.specs[e.name], e.position, e.yaw, pad,
                                  getattr(e, "lying", False))
                for e in self.estimates() if e.name in self.specs and e.name not in skip]
