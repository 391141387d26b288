"""Skill and Param: the py_trees behaviour lifecycle as the skill contract, with typed parameters.

``__init__`` only configures (so a tree renders with no robot); ``setup(context=...)`` attaches
the robot, motion and perception; ``initialise()`` starts; ``update()`` never blocks and returns a
status; ``terminate()`` cancels cleanly. A skill that fails returns FAILURE and says why in its
``feedback_message``; exceptions are for bugs and bad configuration.

A skill sees the robot only through its :class:`~flexbt.skill.context.SkillContext` (its robot's
handle, the scene description, events, time, perception and motion), never the simulator, and
reads and writes the blackboard through its own client (keys registered at ``setup()``).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any, ClassVar

import py_trees

from flexbt.errors import FlexbtError
from flexbt.events import SkillEvent
from flexbt.skill.context import SkillContext

REQUIRED = object()
Status = py_trees.common.Status
_REF = re.compile(r"^\{([A-Za-z_][A-Za-z0-9_]*)\}$")  # "{key}": read from the blackboard


def blackboard_key(value: Any) -> str | None:
    """The key of a blackboard reference ("{target}"), else None."""
    m = _REF.match(value) if isinstance(value, str) else None
    return m.group(1) if m else None


@dataclass(frozen=True)
class Param:
    """One typed parameter of a skill: its name, type, default (required when none), doc and,
    for a string, the values it may take."""

    name: str
    type: type
    default: Any = REQUIRED
    doc: str = ""
    choices: tuple[str, ...] = ()
    names: str = ""   # what the value names, checked against the scene and robot at load:
    #                   location, place, destination, object, tool, pose, camera, colour, class

    @property
    def required(self) -> bool:
        return self.default is REQUIRED

    def check(self, value: Any, skill: str) -> Any:
        if blackboard_key(value) is not None:
            return value  # checked when the skill starts and reads it
        if self.type is float and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        if not isinstance(value, self.type) or (self.type is not bool and isinstance(value,
                                                                                      bool)):
            raise FlexbtError(f"skill '{skill}': parameter '{self.name}' must be a "
                              f"{self.type.__name__}, got {value!r}")
        if self.choices and value not in self.choices:
            raise FlexbtError(f"skill '{skill}': unknown {self.name} '{value}'; choices are: "
                              f"{', '.join(self.choices)}")
        return value


class Skill(py_trees.behaviour.Behaviour):
    """Base of every skill. Subclasses set NAME, DOC and PARAMS, and implement ``start`` and
    ``step`` (the non-blocking body of ``update``)."""

    NAME: ClassVar[str] = ""
    DOC: ClassVar[str] = ""
    PARAMS: ClassVar[tuple[Param, ...]] = ()
    TIME_LIMIT: ClassVar[float] = 120.0  # s of simulated time: every skill is bounded
    WRITES: ClassVar[tuple[str, ...]] = ()  # parameters whose values are blackboard keys it writes

    def __init__(self, name: str | None = None, **params: Any) -> None:
        super().__init__(name or self.NAME)
        self.given = self.check_params(params)  # as configured ("{key}" references unread)
        self.params = dict(self.given)           # as this execution uses them
        self.context: SkillContext | None = None
        self._started = 0.0
        self.waited = 0.0
        self._bad_ref = ""

    @classmethod
    def check_params(cls, params: dict[str, Any]) -> dict[str, Any]:
        known = {p.name: p for p in cls.PARAMS}
        for key in params:
            if key not in known:
                listed = ", ".join(known) or "(none)"
                raise FlexbtError(f"skill '{cls.NAME}': unknown parameter '{key}'; parameters "
                                  f"are: {listed}")
        out = {}
        for p in cls.PARAMS:
            if p.name in params:
                out[p.name] = p.check(params[p.name], cls.NAME)
            elif p.required:
                raise FlexbtError(f"skill '{cls.NAME}': missing parameter '{p.name}' "
                                  f"({p.doc or p.type.__name__})")
            else:
                out[p.name] = p.default
        return out

    # --- lifecycle ------------------------------------------------------------------------------
    def setup(self, **kwargs: Any) -> None:
        context = kwargs.get("context")
        if not isinstance(context, SkillContext):
            raise FlexbtError(f"skill '{self.name}' needs a SkillContext at setup()")
        self.context = context
        self.blackboard = self.attach_blackboard_client(self.name, context.namespace)
        for value in self.given.values():  # "{key}" references: read when the skill starts
            key = blackboard_key(value)
            if key is not None:
                self.blackboard.register_key(key, py_trees.common.Access.READ)
        for param in self.WRITES:
            if self.given.get(param) and blackboard_key(self.given[param]) is None:
                self.blackboard.register_key(self.given[param], py_trees.common.Access.WRITE)

    def initialise(self) -> None:
        self._started = self.ctx.time
        self.waited = 0.0  # s spent waiting (other robots, safety stops): outside the time limit
        self._last_update = self._started
        self.feedback_message = ""
        self.params, self._bad_ref = self._resolve(self.given)
        self._emit("start")
        if not self._bad_ref:
            self.start()

    def _resolve(self, given: dict[str, Any]) -> tuple[dict[str, Any], str]:
        """Blackboard references ("{key}") replaced by their values, checked like literals."""
        out, known = dict(given), {p.name: p for p in self.PARAMS}
        for name, value in given.items():
            key = blackboard_key(value)
            if key is None:
                continue
            try:
                found = self.blackboard.get(key)
            except KeyError:
                return out, (f"parameter '{name}' reads '{{{key}}}' from the blackboard, but "
                             f"nothing has written '{key}' yet")
            try:
                out[name] = known[name].check(found, self.NAME)
            except FlexbtError as exc:
                return out, f"blackboard '{key}': {exc}"
        return out, ""

    def update(self) -> Status:
        if self._bad_ref:
            return self.fail(self._bad_ref)
        now, override = self.ctx.time, self.ctx.robot.override
        if override is not None:  # slowed or stopped for a person: the skill's clock slows too
            self.waited += (now - self._last_update) * (1.0 - override.target)
        self._last_update = now
        if now - self._started - self.waited > self.TIME_LIMIT:
            return self.fail(f"took longer than {self.TIME_LIMIT:g} s")
        return self.step()

    def terminate(self, new_status: Status) -> None:
        if new_status == Status.INVALID:
            self.cancel()
            if self.status == Status.RUNNING:
                self._emit("halted")
        elif new_status == Status.SUCCESS:
            self._emit("success")
        elif new_status == Status.FAILURE:
            self._emit("failure")

    def _emit(self, event: str) -> None:
        if self.context is not None:
            self.context.events.emit(SkillEvent(self.name, self.NAME, event,
                                                self.feedback_message, self.params))

    # --- for subclasses -----------------------------------------------------------------------
    @property
    def ctx(self) -> SkillContext:
        if self.context is None:
            raise FlexbtError(f"skill '{self.name}' was not set up (call setup(context=...))")
        return self.context

    def start(self) -> None:
        """Begin (plan, send the first command); must not block for long."""

    def step(self) -> Status:
        raise NotImplementedError

    def cancel(self) -> None:
        """Stop whatever is moving (halt a trajectory, stop the base)."""

    def fail(self, reason: str) -> Status:
        self.feedback_message = reason
        return Status.FAILURE

    def write(self, key: str, value: Any) -> None:
        """Write a blackboard key named by one of the ``WRITES`` parameters."""
        self.blackboard.set(key, value)

    def elapsed(self) -> float:
        return self.ctx.time - self._started
