"""Dispatcher: ready steps to free robots, highest priority first, from a plan of all the work
known.

A step's cost on a robot is the estimated travel to where the step starts (the navigation
planner's path length at the cell's average speed) plus a tool change where the robot's mounted
tool is not the step's. At each decision the dispatcher plans every step it knows (the ready
ones and those waiting on earlier steps or orders) on every robot (the busy ones from when and
where they will be free) by list scheduling: steps in a list order, highest priority first, each
to the robot that would finish it first, after what it waits for. It tries several orders of the
list within a priority (the critical-path rank of list schedulers, the last decision's best,
seeded random ones, then swaps of the best) and keeps the plan that ends soonest; a free robot
starts the first step of its own in that plan if the step is ready, and waits otherwise (a
robot with the right tool nearby may be worth waiting for). Priority comes first: a rush order
(priority 10) goes to the robot that frees up first. No preemption: a robot finishes its step
(a step stopped mid-way leaves a part in the gripper or half placed), and a rush order waits at
most one step. The plan is a value (:meth:`Dispatcher.plan`) that can be printed and checked.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from flexbt.errors import FlexbtError
from flexbt.orders.order import OrderStep

Key = tuple[str, int]  # a step: its order's id and its seq


@dataclass(frozen=True)
class DispatchOptions:
    """Duration estimates (s), the retry limit and the planning effort; the same estimates feed
    the exact schedule."""

    speed: float = 0.5            # m/s: driving with the arm stowed, starts and stops included
    tool_change_s: float = 25.0   # a tool change at the stand, driving there excluded
    step_s: dict[str, float] = field(default_factory=lambda: {
        "pick_and_place": 30.0, "quality_inspection": 10.0, "packaging": 30.0,
        "tool_change": 25.0})
    max_attempts: int = 3         # tries of one step (on different robots where it can be)
    orderings: int = 120          # list orders tried per decision, at most
    effort: int = 4000            # step-on-robot trials per decision, at most (big queues)
    seed: int = 0                 # the random list orders'
    drive_ahead: bool = True      # a robot whose next step waits drives (and changes tool) ahead
    exclusive_places: bool = False  # one robot at a place (the cell's): none waits where
    #                                 another's planned work comes first

    def __post_init__(self) -> None:
        if self.speed <= 0 or self.tool_change_s < 0 or self.max_attempts < 1:
            raise FlexbtError("dispatch options: speed > 0, tool_change_s >= 0, "
                              "max_attempts >= 1")
        if self.orderings < 1 or self.effort < 1:
            raise FlexbtError("dispatch options: orderings >= 1, effort >= 1")


@dataclass(frozen=True)
class FreeRobot:
    """A robot: its tool, the steps it failed, and, busy, how long until it is free, where it
    will be then (its step's end) and the step it is on."""

    name: str
    tool: str | None
    avoid: frozenset[Key] = frozenset()
    busy_s: float = 0.0          # 0: free now
    place: str | None = None     # where it will be when free (None: where it stands)
    taken: frozenset[str] = frozenset()  # tools mounted on other robots: not to be had
    step: Key | None = None      # the step it is busy with (what others may wait for)
    ahead_for: Key | None = None  # the step it is driving ahead for (it has begun that step)


@dataclass(frozen=True)
class Waiting:
    """A step not ready yet, and the steps it waits for (its order's earlier ones, those of the
    orders it depends on)."""

    order: dict[str, Any]
    step: OrderStep
    needs: frozenset[Key]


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
    ahead: bool = False       # only the drive (and tool change) ahead: the step waits still

    @property
    def cost_s(self) -> float:
        return self.travel_s + self.tool_s

    def to_json(self) -> dict[str, Any]:
        return {"order": self.order_id, "seq": self.seq, "type": self.step.type,
                "robot": self.robot, "priority": self.priority,
                "travel_s": round(self.travel_s, 2), "tool_s": round(self.tool_s, 2),
                "tool_change": self.tool_change, "cost_s": round(self.cost_s, 2),
                "ahead": self.ahead}


@dataclass(frozen=True)
class Planned:
    """A step in a plan: its assignment and when (s from now) its own work begins and ends."""

    assignment: Assignment
    begin_s: float
    end_s: float
    ready: bool               # it may start now (else it waits for earlier steps)


@dataclass(frozen=True)
class Plan:
    """Every known step on a robot, and when the last ends."""

    steps: tuple[Planned, ...]
    makespan_s: float
    orderings: int            # list orders tried

    def first(self, robot: str) -> Planned | None:
        """The robot's next step in the plan."""
        return next((p for p in self.steps if p.assignment.robot == robot), None)

    def describe(self) -> str:
        return "\n".join(f"{p.assignment.robot} {p.assignment.order_id}/{p.assignment.seq} "
                         f"{p.begin_s:7.1f}-{p.end_s:7.1f} s" for p in self.steps)


@dataclass
class _Item:
    order: dict[str, Any]
    step: OrderStep
    needs: frozenset[Key]
    ready: bool

    @property
    def key(self) -> Key:
        return self.order["id"], self.step.seq


@dataclass(frozen=True)
class _Slot:
    item: _Item
    begin_s: float
    end_s: float
    tool: str | None          # the robot's tool after it


class Dispatcher:
    """Assigns with the cell's estimates: ``travel(robot, place)`` and ``between(place,
    place)`` in metres, ``place_of(step)``, where a step starts, ``end_of(step)``, where it
    ends (its start by default), ``duration_of(step)`` (s; its type's estimate by default);
    ``single_tools``: the tools the cell has one of (one robot takes each in a plan)."""

    def __init__(self, travel: Callable[[str, str], float], between: Callable[[str, str], float],
                 place_of: Callable[[OrderStep], str],
                 options: DispatchOptions | None = None,
                 end_of: Callable[[OrderStep], str] | None = None,
                 duration_of: Callable[[OrderStep], float] | None = None,
                 single_tools: frozenset[str] = frozenset()) -> None:
        self.travel, self.between, self.place_of = travel, between, place_of
        self.end_of = end_of or place_of
        self.options = options or DispatchOptions()
        self.duration_of = duration_of or (lambda step: self.options.step_s.get(step.type, 0.0))
        self.single_tools = single_tools  # tools the cell has one of
        self._best: list[Key] = []  # the last decision's list order: tried first next time
        self._memo: dict[tuple[str, str, bool], float] = {}
        self.last_plan: Plan | None = None

    def assign(self, ready: list[tuple[dict[str, Any], OrderStep]], robots: list[FreeRobot],
               waiting: Sequence[Waiting] = ()) -> list[Assignment]:
        """Steps for the free robots now: each free robot's first step in the best plan, where
        that step is ready; where it waits, the drive to it (and its tool change) ahead."""
        plan = self.plan(ready, robots, waiting)
        free = {r.name for r in robots if r.busy_s == 0.0}
        out = []
        for name in free:
            first = plan.first(name)
            if first is None:
                continue
            if first.ready:
                out.append(first.assignment)
            elif self.options.drive_ahead and first.assignment.cost_s > 0.0 and (
                    not self.options.exclusive_places or self._free_to_wait_at(first, plan)):
                out.append(replace(first.assignment, ahead=True))
        names = [r.name for r in robots]
        return sorted(out, key=lambda a: (a.ahead, -a.priority, names.index(a.robot)))

    def _free_to_wait_at(self, first: Planned, plan: Plan) -> bool:
        """Whether a robot may wait where ``first`` begins: no other robot's planned step
        works there before it begins (a robot waiting at a station holds it: the step it waits
        for may need that very place)."""
        place = self.place_of(first.assignment.step)
        for p in plan.steps:
            if p.assignment.robot == first.assignment.robot or p.begin_s >= first.begin_s:
                continue
            if place in (self.place_of(p.assignment.step), self.end_of(p.assignment.step)) or (
                    place == "tool_stand" and p.assignment.tool_change):
                return False
        return True

    def plan(self, ready: list[tuple[dict[str, Any], OrderStep]], robots: list[FreeRobot],
             waiting: Sequence[Waiting] = ()) -> Plan:
        """The best plan found of every step given on ``robots``."""
        self._memo.clear()
        items = [_Item(o, s, frozenset(), True) for o, s in ready]
        items += [_Item(w.order, w.step, w.needs, False) for w in waiting]
        if not items or not robots:
            self.last_plan = Plan((), 0.0, 0)
            return self.last_plan
        by_key = {it.key: it for it in items}
        running = {r.step: r.busy_s for r in robots if r.step is not None}
        tries = max(2, min(self.options.orderings,
                           self.options.effort // (len(items) * len(robots))))
        rng = np.random.default_rng(self.options.seed)
        rank_of = self._inherited(items)
        rank = self._rank(items)
        lists = [rank, [k for k in self._best if k in by_key] +
                 [k for k in rank if k not in set(self._best)]]
        best: tuple[tuple[float, ...], list[Key], dict[str, list[_Slot]]] | None = None
        n = 0
        while n < tries:
            if lists:
                keys = lists.pop(0)
            elif n < tries // 2 or best is None:   # random orders, then swaps of the best
                noise = rng.normal(0, 2.0, len(rank)) if rng.random() < 0.5 else \
                    rng.uniform(0, 1e3, len(rank))   # the rank shaken, or any order
                keys = [rank[i] for i in np.argsort(np.arange(len(rank)) + noise)]
            else:
                keys = list(best[1])
                i, j = rng.integers(0, len(keys), 2)
                keys[i], keys[j] = keys[j], keys[i]
            keys = sorted(keys, key=lambda k: -rank_of[k])  # stable: priority first
            score, line = self._decode(keys, by_key, robots, running)
            n += 1
            if best is None or score < best[0]:
                best = (score, keys, line)
        assert best is not None
        self._best = best[1]
        planned = self._planned(robots, best[2])
        self.last_plan = Plan(tuple(sorted(planned, key=lambda p: p.begin_s)), best[0][-1], n)
        return self.last_plan

    @staticmethod
    def _inherited(items: list[_Item]) -> dict[Key, int]:
        """Each step's priority, raised to that of any step waiting on it (a routine order a
        rush order depends on is as urgent as the rush order)."""
        prio = {it.key: int(it.order["priority"]) for it in items}
        changed = True
        while changed:
            changed = False
            for it in items:
                for n in it.needs:
                    if n in prio and prio[n] < prio[it.key]:
                        prio[n], changed = prio[it.key], True
        return prio

    @staticmethod
    def _rank(items: list[_Item]) -> list[Key]:
        """The list schedulers' rank: the most work still ahead (critical path), the earlier
        due date, the older order."""
        return [it.key for it in sorted(items, key=lambda it: (
            -it.order.get("remaining_s", 0.0), it.order["due_s"] or math.inf,
            it.order["submitted"], it.order["id"], it.step.seq))]

    def _decode(self, keys: list[Key], by_key: dict[Key, _Item], robots: list[FreeRobot],
                running: dict[Key, float]) -> tuple[float, dict[str, list[_Slot]]]:
        """List scheduling with insertion: each step in turn (the first whose needs are
        planned) to the robot and the place in its timeline where it would end first, without
        delaying what is there already (a later, lower-priority step fills a wait); a rush
        order that is ready goes first on the robot that frees up first."""
        line: dict[str, list[_Slot]] = {r.name: [] for r in robots}
        end: dict[Key, float] = {}
        # a tool the cell has one of goes to one robot in a plan: the one that has it, or the
        # first planned to take it
        claims = {r.tool: r.name for r in robots if r.tool in self.single_tools}
        claims.update({t: "" for r in robots for t in r.taken if t in self.single_tools
                       and t not in claims})
        left = list(keys)
        while left:
            i = next((i for i, k in enumerate(left) if all(
                n in end or n not in by_key for n in by_key[k].needs)), None)
            if i is None:
                break  # what is left waits on what is not given (or a cycle)
            item = by_key[left.pop(i)]
            after = max((end.get(n, running.get(n, 0.0)) for n in item.needs), default=0.0)
            slot = self._slot_for(item, robots, line, after, claims)
            if slot is not None:
                if slot[2].tool in self.single_tools:
                    claims.setdefault(slot[2].tool, slot[0])
                tl = line[slot[0]]
                tl.insert(slot[1], slot[2])
                for k in range(slot[1] + 1, len(tl)):  # a step without a tool keeps the one before
                    if tl[k].item.step.type != "tool_change" and not self._wanted_tool(
                            tl[k].item.step, None):
                        tl[k] = replace(tl[k], tool=tl[k - 1].tool)
                end[item.key] = slot[2].end_s
        return self._score(line), line

    @staticmethod
    def _score(line: dict[str, list[_Slot]]) -> tuple[float, ...]:
        """Priority first: when each priority's last step ends, highest first, then the
        makespan (compared in that order)."""
        last: dict[int, float] = {}
        for sl in (sl for tl in line.values() for sl in tl):
            p = sl.item.order["priority"]
            last[p] = max(last.get(p, 0.0), sl.end_s)
        levels = sorted(last, reverse=True)
        return (*(round(last[p], 6) for p in levels[:-1]),
                round(max(last.values(), default=0.0), 6))

    def _slot_for(self, item: _Item, robots: list[FreeRobot], line: dict[str, list[_Slot]],
                  after: float, claims: dict[str | None, str]) -> tuple[str, int, _Slot] | None:
        want = self._wanted_tool(item.step, None)
        pool = [r for r in robots if self._wanted_tool(item.step, r.tool) not in r.taken
                and claims.get(want, r.name) == r.name]
        pool = [r for r in pool if item.key not in r.avoid] or pool
        rush = item.order["priority"] >= 10 and item.ready
        if rush and pool:  # a rush order: the first robot to free up
            soonest = min(r.busy_s for r in pool)
            pool = [r for r in pool if r.ahead_for == item.key] or \
                [r for r in pool if r.busy_s <= soonest + 1e-9]  # (driving ahead: begun)
        dur = self.duration_of(item.step)
        best: tuple[float, str, int, _Slot] | None = None
        for r in pool:
            tl = line[r.name]
            for pos in range(len(tl) + 1):
                prev_end = r.busy_s if pos == 0 else tl[pos - 1].end_s
                if pos < len(tl) and tl[pos].begin_s - prev_end < dur - 1e-9:
                    continue  # no room before the next
                tool = r.tool if pos == 0 else tl[pos - 1].tool
                place = r.place if pos == 0 else self.end_of(tl[pos - 1].item.step)
                travel, tool_s, change = self._setup(item.step, r.name, tool, place)
                cost = travel + tool_s
                begin = max(prev_end + cost, after) if self.options.drive_ahead else \
                    max(prev_end, after) + cost
                finish = begin + dur
                if best is not None and finish >= best[0] - 1e-9:
                    continue
                if pos < len(tl):  # the next step must still begin when it was to
                    nxt = tl[pos]
                    t2, s2, _ = self._setup(nxt.item.step, r.name,
                                            self._tool_after(item.step, tool, change),
                                            self.end_of(item.step))
                    if finish + t2 + s2 > nxt.begin_s + 1e-9:
                        continue
                best = (finish, r.name, pos, _Slot(item, begin, finish,
                                                   self._tool_after(item.step, tool, change)))
        return None if best is None else (best[1], best[2], best[3])

    def _tool_after(self, step: OrderStep, tool: str | None, change: str | None) -> str | None:
        if step.type == "tool_change":
            return self._wanted_tool(step, None) or tool
        return change or tool

    def _planned(self, robots: list[FreeRobot], line: dict[str, list[_Slot]]) -> list[Planned]:
        """The timelines as assignments, each step's cost from what comes before it."""
        out = []
        for r in robots:
            tool, place = r.tool, r.place
            for k, sl in enumerate(line[r.name]):
                a = self._cost(sl.item.order, sl.item.step, r.name, tool, place)
                out.append(Planned(a, sl.begin_s, sl.end_s,
                                   sl.item.ready and k == 0 and r.busy_s == 0.0))
                tool = self._tool_after(sl.item.step, tool, a.tool_change)
                place = self.end_of(sl.item.step)
        return out

    def _setup(self, step: OrderStep, robot: str, tool: str | None, place_now: str | None
               ) -> tuple[float, float, str | None]:
        """Travel (s), tool change (s) and the tool to mount before ``step``."""
        opts = self.options
        # a tool_change step is itself the change; any other mounts its tool first
        change = None if step.type == "tool_change" else self._wanted_tool(step, tool)
        place = "tool_stand" if change else self.place_of(step)
        travel = (self._metres(robot, place, True) if place_now is None else
                  self._metres(place_now, place, False)) / opts.speed
        if change:  # then from the stand to the step's own start
            travel += self._metres("tool_stand", self.place_of(step), False) / opts.speed
        return travel, (opts.tool_change_s if change else 0.0), change

    def _metres(self, a: str, b: str, from_robot: bool) -> float:
        """The estimate asked once a decision (a plan asks the same ones many times)."""
        key = (a, b, from_robot)
        if key not in self._memo:
            self._memo[key] = self.travel(a, b) if from_robot else self.between(a, b)
        return self._memo[key]

    @staticmethod
    def _wanted_tool(step: OrderStep, tool: str | None) -> str | None:
        """The tool the robot would have to take for the step (None: none)."""
        want = step.end_effector or step.values.get("end_effector")
        return want if want is not None and want != tool else None

    def _cost(self, order: dict[str, Any], step: OrderStep, robot: str, tool: str | None,
              place_now: str | None) -> Assignment:
        travel, tool_s, change = self._setup(step, robot, tool, place_now)
        return Assignment(order["id"], step.seq, step, robot, order["priority"], travel,
                          tool_s, change)
