"""Order: a work order from the MES, its steps, checked field by field before it is accepted.

```json
{"id": "WO-1001", "priority": 7, "due_s": 600, "depends_on": ["WO-1000"],
 "steps": [{"seq": 1, "type": "pick_and_place", "object": "red_cup", "to": "tray",
            "end_effector": "gripper"},
           {"seq": 2, "type": "quality_inspection", "object": "red_cup"}]}
```
Priority 1-10 (10 highest: a rush order). Every error names its field (``steps[1].object``), what
was wrong and what is valid; :func:`check_order` collects them all, as an HTTP 422 lists them.
"""

from __future__ import annotations

import hashlib
import json
import re
from dataclasses import dataclass, field
from typing import Any

from flexbt.errors import FlexbtError
from flexbt.orders.task import GIVEN, TaskType
from flexbt.scene.spec import SceneSpec

RUSH = 10
_ID = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.:-]{0,63}$")
_ORDER_KEYS = ("id", "priority", "due_s", "depends_on", "steps")
_STEP_KEYS = ("seq", "type", "end_effector")


@dataclass(frozen=True)
class FieldError:
    """One wrong field of an order: where (``steps[0].to``) and why."""

    field: str
    message: str

    def __str__(self) -> str:
        return f"{self.field}: {self.message}"


class OrderError(FlexbtError):
    """An order refused: every wrong field, each with the fix."""

    def __init__(self, errors: list[FieldError], where: str = "") -> None:
        self.errors = errors
        prefix = f"{where}: " if where else ""
        super().__init__(prefix + "; ".join(str(e) for e in errors))


@dataclass(frozen=True)
class OrderStep:
    """One step: its place in the order, its type, its values, the tool it needs."""

    seq: int
    type: str
    values: dict[str, str]
    end_effector: str | None = None

    def to_json(self) -> dict[str, Any]:
        return {"seq": self.seq, "type": self.type, **self.values,
                **({"end_effector": self.end_effector} if self.end_effector else {})}


@dataclass(frozen=True)
class Order:
    """An accepted order (its steps in ``seq`` order)."""

    id: str
    priority: int
    steps: tuple[OrderStep, ...]
    due_s: float | None = None
    depends_on: tuple[str, ...] = ()
    body: dict[str, Any] = field(default_factory=dict, compare=False)

    @property
    def rush(self) -> bool:
        return self.priority >= RUSH

    @property
    def digest(self) -> str:
        """The body's hash: the same id with the same body is the same order (idempotent)."""
        return body_digest(self.body)

    def to_json(self) -> dict[str, Any]:
        return {"id": self.id, "priority": self.priority, "due_s": self.due_s,
                "depends_on": list(self.depends_on), "steps": [s.to_json() for s in self.steps]}


def body_digest(body: dict[str, Any]) -> str:
    return hashlib.sha256(json.dumps(body, sort_keys=True, default=str).encode()).hexdigest()[:16]


class OrderChecker:
    """Checks orders against one cell: its objects, places, tools and step types."""

    def __init__(self, scene: SceneSpec, tasks: dict[str, TaskType]) -> None:
        self.scene, self.tasks = scene, tasks
        tools = scene.tools.names if scene.tools else ()
        self.valid = {"object": sorted(scene.spawn),
                      "place": sorted(n for n, loc in scene.locations.items()
                                      if loc.center is not None),
                      "location": sorted(scene.locations), "tool": sorted(tools)}

    def check(self, data: Any) -> Order:
        """The order, or :class:`OrderError` with every wrong field."""
        errors: list[FieldError] = []
        if not isinstance(data, dict):
            raise OrderError([FieldError("(order)", "an order is a JSON object with keys: "
                                         + ", ".join(_ORDER_KEYS))])
        for key in data:
            if key not in _ORDER_KEYS:
                errors.append(FieldError(str(key), f"unknown field; fields are: "
                                         f"{', '.join(_ORDER_KEYS)}"))
        oid = data.get("id")
        if not isinstance(oid, str) or not _ID.match(oid):
            errors.append(FieldError("id", "required: 1-64 letters, digits and _ . : - "
                                     "(WO-1001)"))
        priority = data.get("priority", 5)
        if isinstance(priority, bool) or not isinstance(priority, int) or not 1 <= priority <= 10:
            errors.append(FieldError("priority", f"a whole number 1-10 (10: rush), got "
                                     f"{priority!r}"))
        due = data.get("due_s")
        if due is not None and (isinstance(due, bool) or not isinstance(due, int | float)
                                or due <= 0):
            errors.append(FieldError("due_s", f"seconds from submission, > 0, got {due!r}"))
        deps = data.get("depends_on", [])
        if not isinstance(deps, list) or any(not isinstance(d, str) for d in deps):
            errors.append(FieldError("depends_on", "a list of order ids"))
            deps = []
        elif oid in deps:
            errors.append(FieldError("depends_on", f"order '{oid}' cannot depend on itself"))
        steps = self._steps(data.get("steps"), errors)
        if errors:
            raise OrderError(errors)
        return Order(oid, priority, tuple(steps), None if due is None else float(due),
                     tuple(deps), dict(data))

    def _steps(self, items: Any, errors: list[FieldError]) -> list[OrderStep]:
        if not isinstance(items, list) or not items:
            errors.append(FieldError("steps", "required: a non-empty list of steps"))
            return []
        steps, seqs = [], set()
        for i, item in enumerate(items):
            step = self._step(item, f"steps[{i}]", errors)
            if step is None:
                continue
            if step.seq in seqs:
                errors.append(FieldError(f"steps[{i}].seq", f"seq {step.seq} is used twice"))
            seqs.add(step.seq)
            steps.append(step)
        return sorted(steps, key=lambda s: s.seq)

    def _step(self, item: Any, at: str, errors: list[FieldError]) -> OrderStep | None:
        if not isinstance(item, dict):
            errors.append(FieldError(at, "a step is an object with seq, type and its values"))
            return None
        seq, kind = item.get("seq"), item.get("type")
        if isinstance(seq, bool) or not isinstance(seq, int) or seq < 1:
            errors.append(FieldError(f"{at}.seq", f"a whole number >= 1, got {seq!r}"))
        if kind not in self.tasks:
            errors.append(FieldError(f"{at}.type", f"unknown step type {kind!r}; types are: "
                                     f"{', '.join(sorted(self.tasks))} (trees/tasks/)"))
            return None
        task = self.tasks[kind]
        allowed = (*_STEP_KEYS, *task.params)
        values: dict[str, str] = {}
        for key, value in item.items():
            if key not in allowed:
                errors.append(FieldError(f"{at}.{key}", f"unknown field for {kind}; fields "
                                         f"are: {', '.join(allowed)}"))
            elif key in task.params:
                values[key] = self._name(task.params[key].names, value, f"{at}.{key}", errors)
        for name, param in task.params.items():
            if name not in values:
                if param.default is not None:  # a default must name something here too
                    values[name] = self._name(param.names, param.default, f"{at}.{name}",
                                              errors)
                else:
                    listed = ", ".join(self.valid[param.names])
                    errors.append(FieldError(f"{at}.{name}", f"required for {kind} (a "
                                             f"{param.names}: {listed})"))
        tool = item.get("end_effector")
        if tool is not None:
            self._name("tool", tool, f"{at}.end_effector", errors)
            if task.end_effectors and tool not in task.end_effectors:
                errors.append(FieldError(f"{at}.end_effector", f"{kind} works with: "
                                         f"{', '.join(task.end_effectors)}"))
        values = {k: v for k, v in values.items() if k not in GIVEN}
        return OrderStep(seq if isinstance(seq, int) else 0, kind, values, tool)

    def _name(self, kind: str, value: Any, at: str, errors: list[FieldError]) -> str:
        valid = self.valid[kind]
        if not isinstance(value, str) or value not in valid:
            errors.append(FieldError(at, f"unknown {kind} {value!r}; {kind}s are: "
                                     f"{', '.join(valid)}"))
            return str(value)
        return value


def dependency_cycle(depends_on: dict[str, tuple[str, ...] | list[str]]) -> list[str] | None:
    """A cycle in ``{order id: the ids it depends on}`` (ids in order), or None."""
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(oid: str) -> list[str] | None:
        state[oid] = 1
        stack.append(oid)
        for dep in depends_on[oid]:
            if dep not in depends_on:
                continue
            if state.get(dep) == 1:
                return [*stack[stack.index(dep):], dep]
            if dep not in state:
                found = visit(dep)
                if found:
                    return found
        stack.pop()
        state[oid] = 2
        return None

    for oid in depends_on:
        if oid not in state:
            found = visit(oid)
            if found:
                return found
    return None
