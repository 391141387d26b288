"""AnyOrder: each child once, the next one chosen where no one is working.

A work cycle whose tasks may run in any order (tend station A, tend the tray) need not wait
for a person standing at one of them: before each child starts, ``any_order`` picks the first
pending child whose place (the location its first ``navigate`` drives to) has no one the
robot's safety scanners see within ``clear`` metres; with none clear, the one whose nearest
person is farthest. The scanners' intrusions are all it knows (a person's pose from the
simulator is never read); without a safety layer, or with no one seen, the children run in
their listed order. A child that fails fails the composite, as in a sequence; once started a
child runs to its end (it is not preempted for a person arriving later: its motions slow or
stop as the monitor decides).
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from typing import Any

import numpy as np
import py_trees

from flexbt.errors import FlexbtError

Status = py_trees.common.Status
CLEAR = 2.0  # m: about S_p at the reduced speed (docs/safety.md): a person nearer stops work


class AnyOrder(py_trees.composites.Composite):
    """Each child once, the first pending one whose place is clear of people first."""

    def __init__(self, name: str, children: list[py_trees.behaviour.Behaviour],
                 clear: float = CLEAR) -> None:
        if clear <= 0:
            raise FlexbtError(f"any_order: clear must be positive (metres), got {clear}")
        super().__init__(name, children)
        self.clear = clear
        self.places = [first_destination(child) for child in children]
        self.context: Any = None
        self.done: set[int] = set()
        self.chosen: list[str] = []  # the children's names in the order they ran

    def setup(self, **kwargs: Any) -> None:
        self.context = kwargs.get("context")

    def tick(self) -> Iterator[py_trees.behaviour.Behaviour]:
        if self.status != Status.RUNNING:
            for child in self.children:
                if child.status != Status.INVALID:
                    child.stop(Status.INVALID)
            self.current_child, self.done, self.chosen = None, set(), []
            self.initialise()
        while True:
            if self.current_child is None:
                pending = [k for k in range(len(self.children)) if k not in self.done]
                if not pending:
                    self.stop(Status.SUCCESS)
                    yield self
                    return
                if not self._scanned():  # who is where is known from the first scan on
                    self.status = Status.RUNNING
                    yield self
                    return
                self.current_child = self.children[self._choose(pending)]
                self.chosen.append(self.current_child.name)
            child = self.current_child
            for node in child.tick():
                yield node
                if node is child and node.status != Status.SUCCESS:
                    if node.status == Status.RUNNING:
                        self.status = Status.RUNNING
                    else:
                        self.stop(node.status)
                    yield self
                    return
            self.done.add(self.children.index(child))
            self.current_child = None

    def _choose(self, pending: list[int]) -> int:
        """The first pending child whose place no one is near; else the farthest from anyone."""
        nearest = [self._nearest_person(self.places[k]) for k in pending]
        for k, gap in zip(pending, nearest, strict=True):
            if gap > self.clear:
                if k != pending[0]:
                    self.feedback_message = (
                        f"{self.children[k].name} first: someone is "
                        f"{nearest[0]:.1f} m from {self.places[pending[0]]}")
                return k
        k = pending[int(np.argmax(nearest))]
        self.feedback_message = f"{self.children[k].name}: no place is clear of people"
        return k

    def _scanned(self) -> bool:
        monitor = self.context.robot.safety if self.context is not None else None
        return monitor is None or monitor.has_read

    def _nearest_person(self, place: str | None) -> float:
        ctx = self.context
        if ctx is None or place is None or place not in ctx.scene.locations:
            return math.inf
        pose = ctx.scene.locations[place].base_pose
        monitor = ctx.robot.safety
        if pose is None or monitor is None:
            return math.inf
        return monitor.nearest_person(np.array(pose[:2], float))


def first_destination(node: py_trees.behaviour.Behaviour) -> str | None:
    """Where the first ``navigate`` under ``node`` drives to, as written (None: it has none)."""
    for n in node.iterate():
        if getattr(n, "NAME", None) == "navigate":
            to = getattr(n, "given", {}).get("to")
            return str(to) if to else None
    return None
