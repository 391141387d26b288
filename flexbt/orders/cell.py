"""OrderCell: a shift of orders run by a fleet in the simulated cell.

Every tick, before the robots tick, the cell hands ready steps to the robots that are free (idle,
or driving to their parking spot: a drive home gives way to work); a robot with no work drives to
its parking spot, out of the others' way. A step runs as its type's template (``trees/tasks/``),
with a tool change first where the robot's tool is not the step's. A failed step goes back to
the queue, to another robot where there is one, up to ``max_attempts``; then its order fails with
the reasons, and so do the orders that depend on it. A robot that breaks down gives its step back;
what it takes out of the cell (the one tool of a kind it holds, a place no robot in service can
reach past it) fails the orders that need it, saying so.
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from flexbt.orders.dispatcher import Assignment, Dispatcher, DispatchOptions, FreeRobot, Waiting
from flexbt.orders.order import Order, OrderStep
from flexbt.orders.queue import ENDED, OrderQueue
from flexbt.orders.task import TaskType, load_tasks, tasks_dir
from flexbt.record.replay import RERUNS
from flexbt.trees.fleet_executive import FleetExecutive, FleetRobot
from flexbt.trees.loader import load_mission

_PARK = "park"
# a robot whose steps fail this many times in a row, each within QUICK_FAIL s of its start, is
# stuck (an arm it cannot move, say): it is taken out of service, as if it broke down, rather
# than given every order's next try
STUCK_AFTER = 3
QUICK_FAIL = 2.0


@dataclass
class Job:
    """What a robot is running: a step (with its assignment) or its drive home."""

    # step | park | ahead (driving ahead of a step) | staged | put_down (a failed step's part
    # taken back where it was)
    kind: str
    assignment: Assignment | None = None
    started: float = 0.0


@dataclass
class ShiftLog:
    """What happened, for the shift's figures."""

    assignments: list[dict[str, Any]] = field(default_factory=list)
    busy_s: dict[str, float] = field(default_factory=dict)
    tool_changes: int = 0
    priority_inversions: int = 0
    allocation_ms: list[float] = field(default_factory=list)
    out_of_service: dict[str, str] = field(default_factory=dict)  # robot: why
    # a rush order's first step: when it could start (ready, its part free), the robot that
    # started it, and whether that robot was the first to free up from then on
    rush: dict[str, dict[str, Any]] = field(default_factory=dict)


class OrderCell:
    """A fleet of ``robots`` in ``scene`` working the orders of ``queue``."""

    def __init__(self, queue: OrderQueue, robots: int = 3, scene: str = "fleet_cell",
                 seed: int = 0, options: DispatchOptions | None = None,
                 tasks: dict[str, TaskType] | None = None, time_limit: float = 3600.0) -> None:
        self.queue = queue
        self.tasks = tasks or load_tasks()
        # one robot at a place at a time (the fleet's resources): a robot drives ahead only
        # to a place no other robot's planned work needs first
        self.options = replace(options or DispatchOptions(), exclusive_places=True)
        spots = [f"park_{k + 1}" for k in range(robots)]
        text = json.dumps({"mission": {"name": "shift", "scene": scene, "seed": seed,
                                       "time_limit": time_limit},
                           "robots": {f"r{k + 1}": {"start": spot, "tree": {"wait": {
                               "seconds": 0.02}}} for k, spot in enumerate(spots)}})
        self.ex = FleetExecutive(load_mission(tasks_dir() / "shift.tree", text=text))
        self.scene = self.ex.world.scene
        self.parking = {f"r{k + 1}": spot for k, spot in enumerate(spots)}
        self.object_at = {o: self.scene.spawn_regions[r].location
                          for o, r in self.scene.spawn.items()}
        self.jobs: dict[str, Job] = {}
        self.avoid: dict[str, set[tuple[str, int]]] = {r: set() for r in self.ex.robots}
        self.quick_fails: dict[str, int] = dict.fromkeys(self.ex.robots, 0)
        self.log = ShiftLog(busy_s=dict.fromkeys(self.ex.robots, 0.0))
        self.dispatcher = Dispatcher(self._travel, self._between, self._place_of, self.options,
                                     self._end_of, single_tools=frozenset(
                                         self.scene.tools.slots if self.scene.tools else ()))
        self._travel_cache: dict[tuple[str, tuple[float, float], str], float] = {}
        self.arrivals: list[tuple[float, Order]] = []
        self.recorder: Any = None  # a FleetRecorder: new trees and decisions go into it
        # what the queue said at its last change, and the last dispatch's queue and free robots:
        # the tick loop reads the database only when something changed
        self._read_at, self._pending = -1, True
        self._dispatched: tuple[int, tuple[str, ...]] | None = None
        # the robots broken down or out of service, and what they took with them: a single
        # tool mounted, a place no robot in service can reach (key: "tool:NAME", "place:NAME")
        self._broken: frozenset[str] = frozenset()
        # the robots free for work now, each time one freed up, and a rush step's moment it
        # could start with the robots free then: whether it went to the first robot to free up
        self._free: frozenset[str] = frozenset()
        self._freed: list[tuple[float, str]] = []  # (when, robot)
        self._rush_ready: dict[tuple[str, int], tuple[float, frozenset[str]]] = {}
        self.lost: dict[str, str] = {}
        self.ex.work, self.ex.ended = self._work, self._ended

    # --- estimates -----------------------------------------------------------------------------
    def _place_of(self, step: OrderStep) -> str:
        if step.type == "tool_change":
            return self.scene.tools.location if self.scene.tools else "tool_stand"
        obj = step.values.get("object")
        return self.object_at.get(obj, "") if obj else next(iter(step.values.values()), "")

    def _end_of(self, step: OrderStep) -> str:
        to = step.values.get("to") or step.values.get("into")
        if to in self.scene.locations:
            return str(to)
        return self.object_at.get(str(to), self._place_of(step)) if to else self._place_of(step)

    def _travel(self, robot: str, place: str) -> float:
        """The navigation planner's path length from where the robot is (cached)."""
        handle = self.ex.world.robots[robot]
        here = tuple(np.round(handle.base_pose()[:2], 1))
        key = (robot, here, place)
        if key not in self._travel_cache:
            loc = self.scene.locations.get(place)
            if loc is None or loc.base_pose is None:
                self._travel_cache[key] = 0.0
            else:
                motion = self.ex.robots[robot].context.motion
                plan = motion.plan_base(handle.state(), np.array(loc.base_pose))
                straight = float(np.hypot(*(np.array(loc.base_pose[:2]) - handle.base_pose()[:2])))
                self._travel_cache[key] = plan.length if plan.success else 1.5 * straight
        return self._travel_cache[key]

    def _between(self, a: str, b: str) -> float:
        la, lb = self.scene.locations.get(a), self.scene.locations.get(b)
        pa, pb = (la.base_pose if la else None), (lb.base_pose if lb else None)
        if pa is None or pb is None:  # a step type that works where the robot is
            return 0.0
        return 1.25 * math.hypot(pa[0] - pb[0], pa[1] - pb[1])  # a way round the tables

    # --- the shift ------------------------------------------------------------------------------
    def submit_at(self, when: float, order: Order) -> None:
        """An order that arrives ``when`` seconds into the shift (0: at the start)."""
        self.arrivals.append((when, order))
        self.arrivals.sort(key=lambda a: a[0])

    def run(self, recorder: Any = None) -> dict[str, Any]:
        """The shift to its end (with ``recorder``, a FleetRecorder, recorded)."""
        if recorder is None:
            return {"result": self.ex.run(), "log": self.log}
        from flexbt.running import run_mission

        self.recorder = recorder
        return {"result": run_mission(self.ex, recorder), "log": self.log}

    def _work(self, ex: FleetExecutive) -> bool:
        now = ex.world.time
        while self.arrivals and self.arrivals[0][0] <= now:
            self.queue.submit(self.arrivals.pop(0)[1], now)
        broken = frozenset(n for n, r in ex.robots.items() if r.status == "broken")
        if broken != self._broken:
            self._broken, self.lost = broken, self._lost_to(broken)
            self._read_at = -1  # read the queue again: some orders may be lost with them
        if self.queue.version != self._read_at:
            self._fail_lost(now)
            self._fail_orphans(now)
        free = [r for r in ex.robots.values() if r.status not in ("running", "broken")
                or (r.status == "running" and self._interruptible(r.name))]
        names = frozenset(r.name for r in free)
        self._freed += [(now, n) for n in sorted(names - self._free)]
        self._free = names
        key = (self.queue.version, tuple(r.name for r in free))
        if free and key != self._dispatched:
            self._dispatch(free, now)
            self._dispatched = key
        self._make_way(ex)
        for robot in ex.robots.values():
            if robot.status in ("success", "failure", "idle") and robot.name not in self.jobs:
                self._park(robot)
        if self.queue.version != self._read_at:
            self._pending = any(o["state"] not in ENDED for o in self.queue.orders())
            self._read_at = self.queue.version
        return self._pending or bool(self.arrivals)

    def _make_way(self, ex: FleetExecutive) -> None:
        """A robot waiting at a place for its step gives the place up (drives home) when
        another robot waits for it: the step it waits for may be that robot's."""
        waited = {b for w in ex.coordinator.waits.values() if w.kind == "resource"
                  for b in w.blockers}
        for name in waited:
            job = self.jobs.get(name)
            if job is not None and job.kind == "staged":
                del self.jobs[name]

    def _interruptible(self, robot: str) -> bool:
        """A drive home, or a drive ahead of a step with no tool change in it: work may stop
        it anywhere (a tool change half done may not)."""
        job = self.jobs.get(robot, Job(_PARK))
        return job.kind == _PARK or (job.kind == "ahead" and job.assignment is not None
                                     and job.assignment.tool_change is None)

    def _dispatch(self, free: list[FleetRobot], now: float) -> None:
        # a part one robot is working on is no one else's until that step ends
        in_use = {job.assignment.step.values.get("object") for job in self.jobs.values()
                  if job.assignment is not None and job.kind in ("step", "put_down")} - {None}
        ready = [r for r in self.queue.ready() if r[1].values.get("object") not in in_use]
        for order, step in ready:
            if order["priority"] >= 10 and (order["id"], step.seq) not in self._rush_ready:
                self._rush_ready[(order["id"], step.seq)] = (now, self._free)
        waiting = [Waiting(o, st, frozenset(map(tuple, needs)))  # type: ignore[arg-type]
                   for o, st, needs in self.queue.waiting()]
        if not ready and not waiting:
            return
        t0 = time.perf_counter()
        chosen = self.dispatcher.assign(ready, self._robots(free, now), waiting)
        self.log.allocation_ms.append((time.perf_counter() - t0) * 1000)
        taken = {(a.order_id, a.seq) for a in chosen if not a.ahead}
        left = [o["priority"] for o, s in ready if (o["id"], s.seq) not in taken]
        for a in chosen:  # a step started while one of a higher priority stays waiting
            if not a.ahead:
                self.log.priority_inversions += int(any(p > a.priority for p in left))
            self._start(a, now)
        given = {a.robot for a in chosen}
        for r in free:  # staged for a step the plan now gives elsewhere: home
            job = self.jobs.get(r.name)
            if job is not None and job.kind == "staged" and r.name not in given:
                first = self.dispatcher.last_plan.first(r.name) if \
                    self.dispatcher.last_plan else None
                if first is None or (first.assignment.order_id, first.assignment.seq) != \
                        (job.assignment.order_id, job.assignment.seq):
                    del self.jobs[r.name]

    def _tool_coming(self, robot: FleetRobot) -> str | None:
        """The tool the robot has, or is on its way to mount (a tool taken off the stand is no
        one else's from the moment a robot sets out for it)."""
        job = self.jobs.get(robot.name)
        a = job.assignment if job is not None and job.kind != _PARK else None
        if a is not None and a.step.type == "tool_change":
            return a.step.values.get("end_effector") or a.step.end_effector or robot.context.tool
        if a is not None and a.tool_change:
            return a.tool_change
        return robot.context.tool

    def _robots(self, free: list[FleetRobot], now: float) -> list[FreeRobot]:
        """Every working robot as the dispatcher plans with it: the free ones from where they
        stand, the busy ones from when and where their step should end."""
        own = self.scene.tools.mounted if self.scene.tools else None
        mounted = {r.name: self._tool_coming(r) for r in self.ex.robots.values()}
        free_names = {r.name for r in free}
        out = []
        for r in self.ex.robots.values():
            if r.status == "broken":
                continue
            job = self.jobs.get(r.name)
            a = job.assignment if job is not None else None
            taken = frozenset(t for n, t in mounted.items() if n != r.name and t not in
                              (None, own))
            key = (a.order_id, a.seq) if a is not None else None
            ahead = key if job is not None and job.kind in ("ahead", "staged") else None
            if r.name in free_names or a is None or job.kind == "staged":
                out.append(FreeRobot(r.name, r.context.tool, frozenset(self.avoid[r.name]),
                                     taken=taken, ahead_for=ahead))
                continue
            left = job.started + a.cost_s - now
            if job.kind == "step":
                left += self.options.step_s.get(a.step.type, 0.0)
            place = self._end_of(a.step) if job.kind == "step" else self._place_of(a.step)
            out.append(FreeRobot(r.name, a.tool_change or r.context.tool,
                                 frozenset(self.avoid[r.name]), max(1.0, left), place, taken,
                                 key if job.kind == "step" else None, ahead))
        return out

    def _start(self, a: Assignment, now: float) -> None:
        robot = self.ex.robots[a.robot]
        job = self.jobs.get(a.robot)
        if a.ahead and job is not None and job.kind in ("ahead", "staged") and \
                job.assignment is not None and (job.assignment.order_id, job.assignment.seq) \
                == (a.order_id, a.seq):
            return  # already on its way there (or there)
        if robot.status == "running":  # driving home or ahead: it gives way to work
            self.ex.halt(a.robot)
        if a.ahead:
            self._ahead(a, now)
            return
        self.ex.assign(a.robot, self._tree(a))
        self.jobs[a.robot] = Job("step", a, now)
        self._note_rush(a, now)
        self._logged(a, now, "assign", f"{a.order_id}/{a.seq} {a.step.type}")
        self.queue.step_state(a.order_id, a.seq, "dispatched", now, a.robot,
                              f"cost {a.cost_s:.1f} s (travel {a.travel_s:.1f}, tool "
                              f"{a.tool_s:.1f})")
        self.queue.step_state(a.order_id, a.seq, "running", now, a.robot)

    def _note_rush(self, a: Assignment, now: float) -> None:
        """A rush order's first step started: by the first robot to free up since it could
        start? (One free then, or, none being free, the first to free up after.)"""
        ready = self._rush_ready.get((a.order_id, a.seq))
        if a.priority < 10 or ready is None or a.order_id in self.log.rush:
            return
        at, free_then = ready
        later = [n for t, n in self._freed if t > at]  # in the order they freed up
        first = free_then or frozenset(later[:1])
        self.log.rush[a.order_id] = {"ready_s": round(at, 2), "robot": a.robot,
                                     "first_free": a.robot in first}

    def _ahead(self, a: Assignment, now: float) -> None:
        """Drive (and change tools) ahead of a step that waits for another to end."""
        place = self._place_of(a.step)
        pose = self.scene.locations[place].base_pose if place in self.scene.locations else None
        here = self.ex.robots[a.robot].context.robot.base_pose()[:2]
        if a.tool_change is None and (pose is None or np.hypot(*(here - np.array(
                pose[:2]))) < 0.3):
            self.jobs[a.robot] = Job("staged", a, now)  # there already
            return
        parts = [*self._tool_change(a), {"navigate": {"to": place}}]
        text = json.dumps({"mission": {"name": f"{a.order_id}/{a.seq} ahead",
                                       "scene": self.scene.name},
                           "tree": {"sequence": parts}})
        self.ex.assign(a.robot, load_mission(tasks_dir() / "step.tree", text=text).root)
        self.jobs[a.robot] = Job("ahead", a, now)
        self._logged(a, now, "ahead", f"{a.order_id}/{a.seq} ahead to {place}")

    def _logged(self, a: Assignment, now: float, kind: str, label: str) -> None:
        """An assignment begun: in the shift's log, and (recording) the robot's new tree and
        the decision."""
        self.log.tool_changes += int(a.tool_change is not None)
        self.log.assignments.append({"time": round(now, 2), **a.to_json()})
        if self.recorder is not None:
            self.recorder.retree(a.robot, label)
            self.recorder.decision({"time": round(now, 3), "kind": kind, **a.to_json()})

    def _tool_change(self, a: Assignment) -> list[dict[str, Any]]:
        """The tool change the assignment makes first, as a tree part (none: [])."""
        if not a.tool_change:
            return []
        return [{"include": {"file": str(self.tasks["tool_change"].path.resolve()),
                             "params": {"end_effector": a.tool_change}}}]

    def _tree(self, a: Assignment) -> Any:
        task = self.tasks[a.step.type]
        values = dict(a.step.values)
        if task.uses_object:
            values["at"] = self.object_at[values["object"]]
        parts = [*self._tool_change(a),
                 {"include": {"file": str(task.path.resolve()), "params": values}}]
        text = json.dumps({"mission": {"name": f"{a.order_id}/{a.seq}",
                                       "scene": self.scene.name},
                           "tree": {"sequence": parts}})
        return load_mission(tasks_dir() / "step.tree", text=text).root

    def _park(self, robot: FleetRobot) -> None:
        spot = self.parking[robot.name]
        pose = self.scene.locations[spot].base_pose
        if pose is not None and np.hypot(*(robot.context.robot.base_pose()[:2] -
                                           np.array(pose[:2]))) < 0.1:
            return
        text = json.dumps({"mission": {"name": f"{robot.name} home", "scene": self.scene.name},
                           "tree": {"navigate": {"to": spot}}})
        self.ex.assign(robot.name, load_mission(tasks_dir() / "park.tree", text=text).root)
        self.jobs[robot.name] = Job(_PARK)
        if self.recorder is not None:
            self.recorder.retree(robot.name, f"{robot.name} to {spot}")

    def _ended(self, robot: FleetRobot) -> None:
        job = self.jobs.pop(robot.name, None)
        if job is not None and job.kind == "ahead" and robot.status == "success":
            self.jobs[robot.name] = Job("staged", job.assignment, job.started)  # it waits there
            return
        if job is not None and job.kind == "put_down":
            self._put_down_ended(robot)
            return
        if job is None or job.kind != "step":
            return
        a, now = job.assignment, self.ex.world.time
        self.log.busy_s[robot.name] += now - job.started
        self.quick_fails[robot.name] = 0 if robot.status == "success" or \
            now - job.started > QUICK_FAIL else self.quick_fails[robot.name] + 1
        if robot.status == "success":
            self.queue.step_state(a.order_id, a.seq, "completed", now, robot.name)
            obj, to = a.step.values.get("object"), a.step.values.get("to") or \
                a.step.values.get("into")
            if obj and to:
                self.object_at[obj] = to
            return
        reason = _last_reason(robot)
        self.avoid[robot.name].add((a.order_id, a.seq))
        attempts = self.queue.retry(a.order_id, a.seq, now, reason, robot.name)
        if self.recorder is not None:
            self.recorder.decision({"time": round(now, 3), "kind": "retry", "order": a.order_id,
                                    "seq": a.seq, "type": a.step.type, "robot": robot.name,
                                    "reason": reason, "attempts": attempts})
        if attempts >= self.options.max_attempts:
            self.queue.step_state(a.order_id, a.seq, "failed", now, robot.name,
                                  f"step {a.seq} failed {attempts} times; last: {reason}")
        if self.quick_fails[robot.name] >= STUCK_AFTER:
            self._out_of_service(robot, f"{STUCK_AFTER} steps in a row failed as they started; "
                                 f"last: {reason}", now)
        elif robot.status != "broken" and robot.context.held is not None:
            self._put_down(robot, a, now)

    def _put_down(self, robot: FleetRobot, a: Assignment, now: float) -> None:
        """A step failed with a part in the hand (a drive given up, say): the robot puts it
        back where it took it from before anything else, so that the step's next try (on any
        robot) finds it where the cell believes it is; until then no one else is given it."""
        held, place = robot.context.held, self.object_at.get(robot.context.held or "")
        if place is None or place not in self.scene.locations:
            self._out_of_service(robot, f"holding {held}, with nowhere known to put it", now)
            return
        text = json.dumps({"mission": {"name": f"{robot.name} puts {held} back",
                                       "scene": self.scene.name},
                           "tree": {"sequence": [{"navigate": {"to": place}},
                                                 {"place": {"on": place}}]}})
        self.ex.assign(robot.name, load_mission(tasks_dir() / "step.tree", text=text).root)
        self.jobs[robot.name] = Job("put_down", a, now)
        if self.recorder is not None:
            self.recorder.retree(robot.name, f"{robot.name} puts {held} back on {place}")
            self.recorder.decision({"time": round(now, 3), "kind": "put_down",
                                    "robot": robot.name, "object": held, "on": place,
                                    "order": a.order_id, "seq": a.seq})

    def _put_down_ended(self, robot: FleetRobot) -> None:
        """Put back: the part is where it was; else the robot holds it still and can take no
        other work: out of service, saying so (the part's orders are lost with it)."""
        if robot.status in ("success", "broken"):
            return
        self._out_of_service(robot, f"could not put {robot.context.held} back: "
                             f"{_last_reason(robot)}", self.ex.world.time)

    def _out_of_service(self, robot: FleetRobot, reason: str, now: float) -> None:
        """A robot that cannot go on (stuck, a part it cannot put down) stops for good, as a
        breakdown, with why (a person must look)."""
        why = f"{robot.name} out of service: {reason}"
        self.log.out_of_service[robot.name] = why
        if self.recorder is not None:
            self.recorder.decision({"time": round(now, 3), "kind": "out_of_service",
                                    "robot": robot.name, "reason": why})
        self.ex.break_down(robot.name)

    def _lost_to(self, broken: frozenset[str]) -> dict[str, str]:
        """What the ``broken`` robots take out of the cell, each with why: the single tools
        they hold, the places no robot in service can reach past them (a robot stopped for
        good holds the floor it stands on)."""
        why = {r: self.log.out_of_service.get(r, f"{r} broke down") for r in sorted(broken)}
        lost = {}
        for r in why:
            ctx = self.ex.robots[r].context
            if ctx.tool in self.dispatcher.single_tools:
                lost[f"tool:{ctx.tool}"] = f"the cell's one {ctx.tool} is on {r} ({why[r]})"
            if ctx.held is not None:
                lost[f"object:{ctx.held}"] = f"{ctx.held} is in {r}'s hand ({why[r]})"
        working = [n for n, r in self.ex.robots.items() if n not in broken]
        if not working:
            return {"all": f"no robot in service ({'; '.join(why.values())})"}
        for name, loc in self.scene.locations.items():
            if loc.base_pose is None:
                continue
            goal = np.array(loc.base_pose)
            if all(self._cut_off(n, goal, broken) for n in working):
                lost[f"place:{name}"] = (f"no robot in service can reach {name}: "
                                         f"{', '.join(why)} in the way ({'; '.join(why.values())})")
        return lost

    def _cut_off(self, robot: str, goal: np.ndarray, broken: frozenset[str]) -> bool:
        """Would ``robot`` find a way to ``goal`` without the ``broken`` robots, and none past
        them? (A way it cannot find anyway is not theirs to block.)"""
        fleet, state = self.ex.coordinator, self.ex.world.robots[robot].state()
        motion = self.ex.robots[robot].context.motion
        if not motion.plan_base(state, goal).success:
            return False
        # longer than a detour's search: a way missed here fails orders for good
        return not motion.plan_base(state, goal, fleet.traffic.free_check(robot, among=broken),
                                    max(1.0, fleet.options.detour_time)).success

    def _fail_lost(self, now: float) -> None:
        """Orders with a step that needs what a broken robot took (its tool, a place behind
        it) fail now, saying so, rather than wait to the end of the shift. An order with a
        step under way is left to it (it ends, and this is asked again)."""
        if not self.lost:
            return
        busy = {job.assignment.order_id for job in self.jobs.values()
                if job.assignment is not None}
        pending = [(o, s) for o, s in self.queue.ready()] + \
            [(o, s) for o, s, _ in self.queue.waiting()]
        failed: set[str] = set()
        for order, step in pending:
            if order["id"] in busy or order["id"] in failed:
                continue
            reason = self._needs_lost(step)
            if reason:
                failed.add(order["id"])
                self.queue.step_state(order["id"], step.seq, "failed", now, None,
                                      f"step {step.seq} cannot be done: {reason}")
                if self.recorder is not None:
                    self.recorder.decision({"time": round(now, 3), "kind": "lost",
                                            "order": order["id"], "seq": step.seq,
                                            "reason": reason})

    def _needs_lost(self, step: OrderStep) -> str:
        """Why the step cannot be done with what the cell has left ("" where it can)."""
        if "all" in self.lost:
            return self.lost["all"]
        tool = self.dispatcher._wanted_tool(step, None)
        if f"tool:{tool}" in self.lost:
            return self.lost[f"tool:{tool}"]
        if f"object:{step.values.get('object')}" in self.lost:
            return self.lost[f"object:{step.values.get('object')}"]
        for place in (self._place_of(step), self._end_of(step)):
            if f"place:{place}" in self.lost:
                return self.lost[f"place:{place}"]
        return ""

    def _fail_orphans(self, now: float) -> None:
        """Orders whose dependency failed or was cancelled fail, saying which."""
        states = {o["id"]: o["state"] for o in self.queue.orders()}
        for order in self.queue.orders("stored"):
            dead = [d for d in order["depends_on"] if states.get(d) in ("failed", "cancelled")]
            if dead:
                self.queue.step_state(order["id"], order["steps"][0]["seq"], "failed", now,
                                      None, f"depends on {', '.join(dead)}, which did not "
                                      "complete")


def _last_reason(robot: FleetRobot) -> str:
    """Why the robot's tree failed: its last skill's reason (the idioms' own nodes only say
    that they gave up), or that it broke down."""
    skills = [f for f in robot.failures if "skill" in f or f["reason"] == "broke down"]
    return str((skills or robot.failures or [{"reason": "failed"}])[-1]["reason"])


def shift_as_recorded(info: dict[str, str]) -> FleetExecutive:
    """The fleet of a recorded orders shift (``orders run --record``: the shift's orders and
    cell in the recording's ``shift`` metadata), its orchestrator attached, at the start."""
    from flexbt.orders.order import OrderChecker
    from flexbt.scene.spec import load_scene_spec

    shift = json.loads(info["shift"])
    tasks = load_tasks()
    checker = OrderChecker(load_scene_spec(info["scene"]), tasks)
    cell = OrderCell(OrderQueue(":memory:"), int(shift["robots"]), info["scene"],
                     int(info["seed"]), tasks=tasks, time_limit=float(shift["time_limit"]))
    for at, body in shift["arrivals"]:
        cell.submit_at(float(at), checker.check(body))
    return cell.ex


RERUNS["shift"] = shift_as_recorded
