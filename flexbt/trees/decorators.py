"""Decorators that count simulated time (py_trees' own Timeout reads the wall clock)."""

from __future__ import annotations

from collections.abc import Callable

import py_trees

Status = py_trees.common.Status


class SimTimeout(py_trees.decorators.Decorator):
    """FAILURE if the child runs longer than ``seconds`` of simulated time."""

    def __init__(self, name: str, child: py_trees.behaviour.Behaviour, seconds: float,
                 clock: Callable[[], float] | None = None) -> None:
        super().__init__(name=name, child=child)
        self.seconds = seconds
        self.clock = clock
        self._start = 0.0

    def setup(self, **kwargs: object) -> None:
        context = kwargs.get("context")
        if context is not None:
            self.clock = lambda: context.time  # type: ignore[attr-defined]

    def initialise(self) -> None:
        self._start = self.clock() if self.clock else 0.0

    def update(self) -> Status:
        if self.clock and self.clock() - self._start > self.seconds:
            self.feedback_message = f"timed out after {self.seconds:g} s"
            return Status.FAILURE
        return self.decorated.status
