"""Dispatcher: ready steps to free robots, highest priority first, each to the robot it costs
least.

A step's cost on a robot is the estimated travel to where the step starts (the navigation
planner's path length at the cell's average speed) plus a tool change where the robot's mounted
tool is not the step's. Priority comes first: a step is never passed over for a lower one, so a
rush order (priority 10) takes the next robot to free up; within a priority the order with the
most work still ahead of it (its remaining steps and the orders waiting on it: the critical path,
as list schedulers rank), then the earlier due date, then the older order. No preemption: a
robot finishes its step (a step stopped mid-way leaves a
part in the gripper or half placed), and a rush order waits at most one step.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from flexbt.errors import FlexbtError
from flexbt.orders.order import OrderStep


@dataclass(frozen=True)
class DispatchOptions:
    """Duration estimates (s) and the retry limit; the same estimates feed the exact schedule."""

    speed: float = 0.5            # m/s: driving with the arm stowed, starts and stops included
    tool_change_s: float = 25.0   # a tool change at the stand, driving there excluded
    step_s: dict[str, float] = field(default_factory=lambda: {
        "pick_and_place": 30.0, "quality_inspection": 10.0, "packaging": 30.0,
        "tool_change": 25.0})
    max_attempts: int = 3         # tries of one step (on different robots where it can be)
    candidates: int = 2           # extra ready steps weighed beyond one per free robot

    def __post_init__(self) -> None:
        if self.speed <= 0 or self.tool_change_s < 0 or self.max_attempts < 1:
            raise FlexbtError("dispatch options: speed > 0, tool_change_s >= 0, "
                              "max_attempts >= 1")


@dataclass(frozen=True)
class FreeRobot:
    """A robot: its tool, the steps it failed, and, busy, how long until it is free and where
    it will be then (its step's end)."""

    name: str
    tool: str | None
    avoid: frozenset[tuple[str, int]] = frozenset()
    busy_s: float = 0.0          # 0: free now
    place: str | None = None     # where it will be when free (None: where it stands)
    taken: frozenset[str] = frozenset()  # tools mounted on other robots: not to be had


@dataclass(frozen=True)
class Assignment:
    """A step given to a robot, with the cost terms that chose it."""

    order_id: str
    seq: int
    step: OrderStep
    robot: str
    priority: int
    travel_s: float
    tool_s: float
    tool_change: str | None   # the tool to mount first (None: none)

    @property
    def cost_s(self) -> float:
        return self.travel_s + self.tool_s

    def to_json(self) -> dict[str, Any]:
        return {"order": self.order_id, "seq": self.seq, "type": self.step.type,
                "robot": self.robot, "priority": self.priority,
                "travel_s": round(self.travel_s, 2), "tool_s": round(self.tool_s, 2),
                "tool_change": self.tool_change, "cost_s": round(self.cost_s, 2)}


class Dispatcher:
    """Assigns with the cell's estimates: ``travel(robot, place)`` and ``between(place,
    place)`` in metres, and ``place_of(step)``, where a step starts."""

    def __init__(self, travel: Callable[[str, str], float], between: Callable[[str, str], float],
                 place_of: Callable[[OrderStep], str],
                 options: DispatchOptions | None = None) -> None:
        self.travel, self.between, self.place_of = travel, between, place_of
        self.options = options or DispatchOptions()

    def assign(self, ready: list[tuple[dict[str, Any], OrderStep]],
               robots: list[FreeRobot]) -> list[Assignment]:
        """Steps for the free robots now. Each ranked step goes to the robot that would finish
        it first, busy ones included (a busy robot with the right tool nearby may be worth the
        wait: the step is then left for it, and its load grows); a rush order only to a free
        robot, so it starts on the first to free up."""
        opts = self.options
        ranked = sorted(ready, key=lambda r: (-r[0]["priority"], -r[0].get("remaining_s", 0.0),
                                              r[0]["due_s"] or math.inf, r[0]["submitted"],
                                              r[0]["id"]))
        load = {r.name: r for r in robots}
        order_of = [r.name for r in robots]
        out: list[Assignment] = []
        for order, step in ranked[:len(robots) + opts.candidates]:
            if not any(r.busy_s == 0.0 for r in load.values()):
                break
            key = (order["id"], step.seq)
            pool = [r for r in load.values() if (order["priority"] < 10 or r.busy_s == 0.0)
                    and self._wanted_tool(step, r) not in r.taken]
            choices = [r for r in pool if key not in r.avoid] or pool
            if not choices:
                continue
            costs = [(r.busy_s + c.cost_s, order_of.index(r.name), c, r)
                     for r in choices for c in [self._cost(order, step, r)]]
            _, _, best, robot = min(costs, key=lambda t: (t[0], t[1]))
            if robot.busy_s == 0.0:
                out.append(best)
                del load[robot.name]
            else:  # left for the busy robot: it is that much further from free
                load[robot.name] = FreeRobot(
                    robot.name, best.tool_change or robot.tool, robot.avoid,
                    robot.busy_s + best.cost_s + opts.step_s.get(step.type, 0.0),
                    self.place_of(step))
        return out

    @staticmethod
    def _wanted_tool(step: OrderStep, robot: FreeRobot) -> str | None:
        """The tool the robot would have to take for the step (None: none)."""
        want = step.end_effector or step.values.get("end_effector")
        return want if want is not None and want != robot.tool else None

    def _cost(self, order: dict[str, Any], step: OrderStep, robot: FreeRobot) -> Assignment:
        opts = self.options
        # a tool_change step is itself the change; any other mounts its tool first
        change = None if step.type == "tool_change" else self._wanted_tool(step, robot)
        place = "tool_stand" if change else self.place_of(step)
        travel = (self.travel(robot.name, place) if robot.place is None else
                  self.between(robot.place, place)) / opts.speed
        tool = opts.tool_change_s if change else 0.0
        if change:  # then from the stand to the step's own start
            travel += self.between("tool_stand", self.place_of(step)) / opts.speed
        return Assignment(order["id"], step.seq, step, robot.name, order["priority"], travel,
                          tool, change)
