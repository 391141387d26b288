"""Schedules of a set of steps on identical robots, with the dispatcher's duration estimates:
the dispatcher's own (an event simulation of its decisions: it plans at every event and the
robots do what it decides, driving ahead included) and the exact optimum (OR-Tools CP-SAT), so
the two compare on the same terms.

A step takes its type's estimate, plus travel from where the robot's last step ended to where
this one starts, plus a tool change where the robot's tool is not the one the step needs (the
changes a robot makes on the way: the setup times depend on the order of the steps). Steps of an
order run in seq order; an order waits for the orders it depends on.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from ortools.sat.python import cp_model

from flexbt.orders.dispatcher import Dispatcher, DispatchOptions, FreeRobot, Waiting
from flexbt.orders.order import OrderStep


@dataclass(frozen=True)
class Job:
    """A step to schedule: its order, seq, priority, places, tool and base duration."""

    order: str
    seq: int
    priority: int
    start_place: str
    end_place: str
    tool: str | None
    duration: float
    after: tuple[str, ...] = ()  # orders that must complete first

    @property
    def key(self) -> tuple[str, int]:
        return self.order, self.seq


Distance = Callable[[str, str], float]  # seconds of driving between two places


def _setup(a: Job | None, b: Job, tool_now: str | None, distance: Distance,
           options: DispatchOptions, home: str) -> float:
    """Seconds between the end of ``a`` (None: the robot's start at ``home``) and the start of
    ``b`` on one robot: a tool change on the way where needed, and the drive."""
    here = home if a is None else a.end_place
    if b.tool is not None and b.tool != tool_now:
        return distance(here, "tool_stand") + options.tool_change_s + \
            distance("tool_stand", b.start_place)
    return distance(here, b.start_place)


def dispatcher_schedule(jobs: list[Job], robots: int, distance: Distance, home: list[str],
                        options: DispatchOptions, tool: str = "gripper") -> dict[str, object]:
    """The dispatcher's rule played out on the estimates: the makespan, when each step began
    (``started``: robot and time) and ended (``ended``)."""
    where = {f"r{k + 1}": home[k] for k in range(robots)}
    tools = dict.fromkeys(where, tool)
    free_at = dict.fromkeys(where, 0.0)
    done: dict[tuple[str, int], float] = {}
    order_steps: dict[str, list[int]] = {}
    for j in jobs:
        order_steps.setdefault(j.order, []).append(j.seq)
    by_key = {j.key: j for j in jobs}
    started: dict[tuple[str, int], tuple[str, float]] = {}
    now = 0.0
    dispatcher = Dispatcher(lambda r, place: distance(where[r], place) * options.speed,
                            lambda a, b: distance(a, b) * options.speed,
                            lambda step: by_key[(step.values["order"], step.seq)].start_place,
                            options,
                            lambda step: by_key[(step.values["order"], step.seq)].end_place,
                            lambda step: by_key[(step.values["order"], step.seq)].duration)
    on: dict[str, tuple[str, int] | None] = dict.fromkeys(where)
    driving: dict[str, tuple[str, int]] = {}   # robots driving ahead, and for which step
    while len(done) < len(jobs):
        idle = [r for r, t in free_at.items() if t <= now + 1e-9]
        ahead = remaining_work({j.order: [s.duration for s in jobs if s.order == j.order and
                                          s.key not in started] for j in jobs},
                               {j.order: j.after for j in jobs})

        def row(j: Job, ahead: dict[str, float] = ahead) -> tuple[dict, OrderStep]:
            return ({"id": j.order, "priority": j.priority, "due_s": None, "submitted": 0.0,
                     "remaining_s": ahead[j.order]},
                    OrderStep(j.seq, "step", {"order": j.order}, j.tool))

        unfinished = {k for k, t in done.items() if t > now + 1e-9}
        rows, waiting = [], []
        for j in jobs:
            if j.key in started:
                continue
            if _is_ready(j, done, order_steps, now):
                rows.append(row(j))
            else:
                needs = {(j.order, s) for s in order_steps[j.order] if s < j.seq}
                needs |= {(d, s) for d in j.after for s in order_steps.get(d, [])}
                waiting.append(Waiting(*row(j), frozenset(
                    k for k in needs if k not in done or k in unfinished)))
        robots_now = [FreeRobot(r, tools[r], busy_s=max(0.0, free_at[r] - now),
                                place=None if free_at[r] <= now + 1e-9 else where[r],
                                step=on[r] if free_at[r] > now + 1e-9 else None,
                                ahead_for=driving.get(r))
                      for r in free_at]
        if not idle:
            robots_now = []
        for a in dispatcher.assign(rows, robots_now, waiting):
            job = by_key[(a.order_id, a.seq)]
            begin = now + _setup(None, job, tools[a.robot], distance, options, where[a.robot])
            if a.ahead:  # there with the tool, the step not begun
                free_at[a.robot], where[a.robot] = begin, job.start_place
                tools[a.robot] = job.tool or tools[a.robot]
                on[a.robot], driving[a.robot] = None, job.key
                continue
            driving.pop(a.robot, None)
            end = begin + job.duration
            started[job.key] = (a.robot, now)
            done[job.key] = end
            free_at[a.robot] = end
            where[a.robot] = job.end_place
            on[a.robot] = job.key
            tools[a.robot] = job.tool or tools[a.robot]
        later = [t for t in list(free_at.values()) + list(done.values()) if t > now + 1e-9]
        if not later:
            break
        now = min(later)
    return {"makespan_s": max(done.values(), default=0.0), "started": started,
            "violations": _violations(jobs, started, done), "ended": done}


def remaining_work(left: dict[str, list[float]], after: dict[str, tuple[str, ...]]
                   ) -> dict[str, float]:
    """Each order's work still ahead: its steps left, and the longest chain of the orders that
    wait on it (seconds)."""
    waiting: dict[str, list[str]] = {o: [] for o in left}
    for o, deps in after.items():
        for d in deps:
            waiting.setdefault(d, []).append(o)
    memo: dict[str, float] = {}

    def chain(o: str, seen: frozenset[str] = frozenset()) -> float:
        if o not in memo:
            later = [chain(w, seen | {o}) for w in waiting.get(o, []) if w not in seen]
            memo[o] = sum(left.get(o, [])) + max(later, default=0.0)
        return memo[o]

    return {o: chain(o) for o in left}


def _is_ready(job: Job, done: dict, order_steps: dict, now: float) -> bool:
    earlier = [s for s in order_steps[job.order] if s < job.seq]
    if any((job.order, s) not in done or done[(job.order, s)] > now + 1e-9 for s in earlier):
        return False
    for dep in job.after:
        keys = [(dep, s) for s in order_steps.get(dep, [])]
        if any(k not in done or done[k] > now + 1e-9 for k in keys):
            return False
    return True


def _needs(job: Job, by_order: dict[str, list[Job]]) -> list[Job]:
    """The steps that must end before ``job`` starts."""
    return [o for o in by_order[job.order] if o.seq < job.seq] + \
        [o for d in job.after for o in by_order.get(d, [])]


def _violations(jobs: list[Job], started: dict, done: dict) -> int:
    bad = 0
    by_order: dict[str, list[Job]] = {}
    for j in jobs:
        by_order.setdefault(j.order, []).append(j)
    for j in jobs:
        begin = started[j.key][1] if j.key in started else math.inf
        needs = [(j.order, s.seq) for s in by_order[j.order] if s.seq < j.seq]
        needs += [(d, s.seq) for d in j.after for s in by_order.get(d, [])]
        bad += sum(1 for k in needs if done.get(k, math.inf) > begin + 1e-6)
    return bad


def optimal_schedule(jobs: list[Job], robots: int, distance: Distance, home: list[str],
                     options: DispatchOptions, tool: str = "gripper",
                     time_limit: float = 30.0, seed: int = 0, ahead: bool = True,
                     priorities: bool = False) -> dict[str, object]:
    """The least makespan (CP-SAT: optional intervals per robot, a circuit per robot for the
    order of its steps with the setups between them); ``optimal`` says whether it was proven.
    ``priorities``: priority first, as the dispatcher ranks: the highest priority's steps end
    as soon as they can, then the next priority's, ..., then the makespan is the least it can
    be with those (one solve each, each ``time_limit``). ``ahead``: a robot may drive (and
    change tools) while a step waits for an earlier one (as the dispatcher does)."""
    scale = 10  # tenths of a second: CP-SAT works in integers
    model = cp_model.CpModel()
    horizon = int(scale * (sum(j.duration for j in jobs) + len(jobs) *
                           (options.tool_change_s + 2 * max(distance(a.end_place, b.start_place)
                                                            for a in jobs for b in jobs) + 60)))
    start = {j.key: model.NewIntVar(0, horizon, f"s{j.key}") for j in jobs}
    end = {j.key: model.NewIntVar(0, horizon, f"e{j.key}") for j in jobs}
    on: dict[tuple[tuple[str, int], int], cp_model.IntVar] = {}
    for j in jobs:
        model.Add(end[j.key] >= start[j.key] + int(scale * j.duration))
        choices = []
        for r in range(robots):
            on[(j.key, r)] = model.NewBoolVar(f"on{j.key}{r}")
            choices.append(on[(j.key, r)])
        model.AddExactlyOne(choices)
    by_order: dict[str, list[Job]] = {}
    for j in jobs:
        by_order.setdefault(j.order, []).append(j)
    for j in jobs:
        for other in by_order[j.order]:
            if other.seq < j.seq:
                model.Add(start[j.key] >= end[other.key])
        for dep in j.after:
            for other in by_order.get(dep, []):
                model.Add(start[j.key] >= end[other.key])
    for r in range(robots):
        arcs = []
        for i, a in enumerate(jobs):
            first = model.NewBoolVar(f"first{i}{r}")
            arcs.append((0, i + 1, first))
            first_setup = int(scale * _setup(None, a, tool, distance, options, home[r]))
            model.Add(start[a.key] >= first_setup).OnlyEnforceIf(first)
            if not ahead:
                for p in _needs(a, by_order):
                    model.Add(start[a.key] >= end[p.key] + first_setup).OnlyEnforceIf(first)
            arcs.append((i + 1, 0, model.NewBoolVar(f"last{i}{r}")))
            arcs.append((i + 1, i + 1, on[(a.key, r)].Not()))
            for k, b in enumerate(jobs):
                if i == k:
                    continue
                lit = model.NewBoolVar(f"arc{i}{k}{r}")
                arcs.append((i + 1, k + 1, lit))
                setup = _setup(a, b, a.tool or tool, distance, options, home[r])
                model.Add(start[b.key] >= end[a.key] + int(scale * setup)).OnlyEnforceIf(lit)
                if not ahead:
                    for p in _needs(b, by_order):
                        model.Add(start[b.key] >= end[p.key] + int(scale * setup)
                                  ).OnlyEnforceIf(lit)
        arcs.append((0, 0, model.NewBoolVar(f"idle{r}")))
        model.AddCircuit(arcs)
    makespan = model.NewIntVar(0, horizon, "makespan")
    model.AddMaxEquality(makespan, list(end.values()))
    levels = sorted({j.priority for j in jobs}, reverse=True)[:-1] if priorities else []
    proven, ends = True, {}
    for p in levels:  # each priority's last end, highest first, then held
        last = model.NewIntVar(0, horizon, f"last{p}")
        model.AddMaxEquality(last, [end[j.key] for j in jobs if j.priority == p])
        value, ok = _solve(model, last, time_limit, seed)
        if value is None:
            return {"makespan_s": math.nan, "optimal": False}
        model.Add(last <= value)
        proven &= ok
        ends[p] = value / scale
    value, ok = _solve(model, makespan, time_limit, seed)
    if value is None:
        return {"makespan_s": math.nan, "optimal": False}
    return {"makespan_s": value / scale, "optimal": proven and ok, "last_end_s": ends}


def _solve(model: cp_model.CpModel, objective: cp_model.IntVar, time_limit: float,
           seed: int) -> tuple[int | None, bool]:
    """The least ``objective`` found, and whether it is proven least."""
    model.Minimize(objective)
    solver = cp_model.CpSolver()
    solver.parameters.max_time_in_seconds = time_limit
    solver.parameters.num_workers = 2
    solver.parameters.random_seed = seed
    status = solver.Solve(model)
    if status not in (cp_model.OPTIMAL, cp_model.FEASIBLE):
        return None, False
    return int(solver.Value(objective)), status == cp_model.OPTIMAL
