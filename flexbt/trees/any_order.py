"""AnyOrder: each child once, the next one chosen where no one is working.

A work cycle whose tasks may run in any order (tend station A, tend the tray) need not wait
for a person standing at one of them: before each child starts, ``any_order`` picks the first
pending child whose place (the location its first ``navigate`` drives to) has no one the
robot's safety scanners see within ``clear`` metres; with none clear, the one whose nearest
person is farthest. The scanners' intrusions are all it knows (a person's pose from the
simulator is never read); without a safety layer, or with no one seen, the children run in
their listed order. A child that fails fails the composite, as in a sequence. A child still
on its way (its first ``navigate`` running) whose robot has been held in a protective stop for
``PATIENCE`` s by someone near its place gives way to a pending child whose place is clear: it
is halted (nothing has been done there yet) and runs again later. Once it has arrived it runs
to its end, its motions slowed or stopped as the monitor decides, unless the children are
declared ``restartable`` (each may be halted anywhere and run again from its start: motions
only, no part left in the hand), when it gives way so wherever it is.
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
PATIENCE = 1.0  # s in a protective stop on the way before going elsewhere (no flapping)


class AnyOrder(py_trees.composites.Composite):
    """Each child once, the first pending one whose place is clear of people first."""

    def __init__(self, name: str, children: list[py_trees.behaviour.Behaviour],
                 clear: float = CLEAR, restartable: bool = False) -> None:
        if clear <= 0:
            raise FlexbtError(f"any_order: clear must be positive (metres), got {clear}")
        super().__init__(name, children)
        self.clear, self.restartable = clear, restartable
        self.ways = [first_navigate(child) for child in children]
        self.places = [_destination(way) for way in self.ways]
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
            other = self._instead(child)
            if other is not None:  # held on its way by someone there: elsewhere first
                child.stop(Status.INVALID)
                child = self.current_child = self.children[other]
                self.chosen.append(child.name)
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

    def _instead(self, child: py_trees.behaviour.Behaviour) -> int | None:
        """A pending child to go to instead of ``child``: it is still on its way (or the
        children are restartable), held in a protective stop for ``PATIENCE`` s, with someone
        near its place, and the other's place is clear."""
        k = self.children.index(child)
        way, monitor = self.ways[k], self._monitor
        on_its_way = way is not None and way.status == Status.RUNNING
        if not (on_its_way or self.restartable) or monitor is None \
                or monitor.zone != "stop" or self.context.time - monitor.zone_since < PATIENCE:
            return None
        if self._nearest_person(self.places[k]) > self.clear:
            return None  # held by someone on the way, not at the place: going elsewhere won't help
        for j in range(len(self.children)):
            if j != k and j not in self.done and self._nearest_person(self.places[j]) > self.clear:
                self.feedback_message = (f"{self.children[j].name} first: someone is near "
                                         f"{self.places[k]}")
                return j
        return None

    @property
    def _monitor(self) -> Any:
        """The robot's safety monitor (None: no safety layer, or not set up)."""
        return self.context.robot.safety if self.context is not None else None

    def _scanned(self) -> bool:
        monitor = self._monitor
        return monitor is None or monitor.has_read

    def _nearest_person(self, place: str | None) -> float:
        monitor = self._monitor
        loc = self.context.scene.locations.get(place) if monitor is not None and place else None
        if loc is None or loc.base_pose is None:
            return math.inf
        return monitor.nearest_person(np.array(loc.base_pose[:2], float))


def first_navigate(node: py_trees.behaviour.Behaviour) -> py_trees.behaviour.Behaviour | None:
    """The first ``navigate`` skill under ``node`` (None: it has none)."""
    return next((n for n in node.iterate() if getattr(n, "NAME", None) == "navigate"), None)


def _destination(way: py_trees.behaviour.Behaviour | None) -> str | None:
    to = getattr(way, "given", {}).get("to") if way is not None else None
    return str(to) if to else None
