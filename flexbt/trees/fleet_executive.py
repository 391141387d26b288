"""FleetExecutive: the robots of one cell in lockstep, one world between them.

Every tick, in the fleet's order, each robot whose tree still runs is ticked once; then the
coordinator gives back driven-over floor and breaks deadlocks; then one run of physics steps
for all. Same seed, same run: nothing depends on the wall clock. A robot whose tree fails (or
that breaks down) stops alone: it gives back its resources, keeps the floor it stands on, and
the others go on. Robot-robot contacts are counted every tick from MuJoCo's contacts.
"""

from __future__ import annotations

import gc
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import mujoco
import numpy as np
import py_trees

from flexbt.events import EventBus, LookEvent, WorldModelEvent
from flexbt.fleet.coordinator import FleetCoordinator, FleetOptions
from flexbt.robot.spec import load_robot_spec
from flexbt.sim import World
from flexbt.sim.builder import RobotPlacement
from flexbt.sim.robot_world import RobotWorld
from flexbt.skill.context import SkillContext
from flexbt.trees.context import skill_context
from flexbt.trees.executive import Observer, RunResult, mission_people
from flexbt.trees.expect import evaluate
from flexbt.trees.faults import FaultInjector
from flexbt.trees.loader import Mission, mission_scene
from flexbt.trees.safety_audit import install_audited

Status = py_trees.common.Status


@dataclass
class FleetRobot:
    """One robot of the run: its tree, its context and events, how its tree ended."""

    name: str
    tree: py_trees.trees.BehaviourTree
    context: SkillContext
    events: EventBus
    nodes: list[py_trees.behaviour.Behaviour]
    failures: list[dict[str, str]] = field(default_factory=list)
    status: str = "running"   # running | success | failure | broken
    ticks: int = 0


class FleetExecutive:
    """Ticks each robot's tree of a fleet mission at ``rate``, stepping one world for all."""

    def __init__(self, mission: Mission, rate: float = 50.0, realtime: bool = False,
                 seed: int | None = None, options: FleetOptions | None = None) -> None:
        if not mission.fleet:
            raise ValueError("a FleetExecutive runs a fleet mission (one with 'robots:')")
        py_trees.blackboard.Blackboard.clear()
        self.mission = mission
        placements = [RobotPlacement(m.instance, load_robot_spec(m.robot), m.start)
                      for m in mission.fleet.values()]
        run_seed = mission.seed if seed is None else seed
        self.world = World(scene=mission_scene(mission), fleet=placements,
                           people=mission_people(mission, run_seed))
        self.world.reset(run_seed)
        self.rate, self.realtime = rate, realtime
        self.speed = 1.0              # realtime: simulated seconds per wall second
        self.stop_requested = False   # set from another thread (a server shutting down)
        self.coordinator = FleetCoordinator(
            self.world.robots, self.world.scene, lambda: self.world.time,
            {m.instance: m.start for m in mission.fleet.values()}, options or FleetOptions())
        self.robots = {name: self._robot(name, member.root)
                       for name, member in mission.fleet.items()}
        self.tree = py_trees.trees.BehaviourTree(mission.root)  # the whole fleet, to walk
        self.steps_per_tick = max(1, round(1.0 / (rate * self.world.timestep)))
        self.observers: list[Observer] = []
        self.faults = FaultInjector(mission.faults)
        if mission.faults:
            self.observers.append(self.faults)
        self.ticks = 0
        self.contacts: list[dict[str, Any]] = []
        self._geom_robot = self._geom_owners()
        self.safety = install_audited(self.world, mission.safety, self.observers)
        # an orchestrator's hooks: work for idle robots each tick (True while the shift goes on),
        # and each tree's end; without them a robot whose tree ended stops for good
        self.work: Callable[[FleetExecutive], bool] | None = None
        self.ended: Callable[[FleetRobot], None] | None = None

    def _robot(self, name: str, root: py_trees.behaviour.Behaviour) -> FleetRobot:
        events = EventBus()
        handle = self.world.robots[name]
        ctx = skill_context(self.world, handle, events)
        ctx.fleet = self.coordinator
        ctx.motion.others = lambda: self.coordinator.obstacles_for(name)
        tree = py_trees.trees.BehaviourTree(root)
        for node in root.iterate():
            node.setup(context=ctx)
        events.subscribe(lambda event: self._share(name, event))
        return FleetRobot(name, tree, ctx, events, list(root.iterate()))

    def _share(self, name: str, event: Any) -> None:
        """What a robot sees or puts down, the others learn from it (a fleet's shared world
        model, as a fleet manager relays reports), where they know nothing newer: so that no
        one places onto a part it has not seen itself."""
        if not isinstance(event, WorldModelEvent | LookEvent):
            return
        for other, robot in self.robots.items():
            perception = robot.context.perception
            if other == name or perception is None:
                continue
            known = perception.world_model.objects
            for obj in event.changed:
                if obj == robot.context.held:
                    continue  # what it holds it knows best
                new = event.world_model.objects.get(obj)
                if new is not None and (obj not in known or known[obj].time <= new.time):
                    known[obj] = new
            if isinstance(event, LookEvent):  # what it looked for and found gone, too
                for obj in event.world_model.forgotten:
                    if obj != robot.context.held and obj in known and \
                            known[obj].time <= event.look.image.time:
                        del known[obj]

    def _geom_owners(self) -> np.ndarray:
        """Each geom's robot (its index in the fleet's order), -1 for the rest."""
        m = self.world.model
        owners = np.full(m.ngeom, -1)
        prefixes = [h.prefix for h in self.world.robots.values()]
        for g in range(m.ngeom):
            body = m.body(int(m.geom_bodyid[g])).name
            for k, prefix in enumerate(prefixes):
                if body.startswith(prefix):
                    owners[g] = k
        return owners

    # --- the run -------------------------------------------------------------------------------
    @property
    def running(self) -> list[FleetRobot]:
        return [r for r in self.robots.values() if r.status == "running"]

    def break_down(self, name: str) -> None:
        """A fault: the robot stops for good where it is (its tree halted, brakes on)."""
        robot = self.robots[name]
        if robot.status == "broken" or (self.ended is None and robot.status != "running"):
            return
        if robot.status == "running":
            robot.tree.interrupt()
        robot.status = "broken"
        robot.failures.append({"node": name, "reason": "broke down",
                               "time": f"{self.world.time:.2f}"})
        self.coordinator.stop(name)
        if self.ended is not None:
            self.ended(robot)

    def _tick_robot(self, robot: FleetRobot) -> None:
        root = robot.tree.root
        root.tick_once()
        robot.ticks += 1
        for node in robot.nodes:
            if node.status == Status.FAILURE and node.feedback_message and not any(
                    f["node"] == node.name and f["reason"] == node.feedback_message
                    for f in robot.failures):
                robot.failures.append({"node": node.name, "reason": node.feedback_message,
                                       "time": f"{self.world.time:.2f}",
                                       **({"skill": node.NAME} if hasattr(node, "NAME")
                                          else {})})
        if root.status != Status.RUNNING:
            robot.status = "success" if root.status == Status.SUCCESS else "failure"
            if self.ended is None:
                self.coordinator.stop(robot.name)
            else:
                self.ended(robot)

    def halt(self, name: str) -> None:
        """Stop a robot's tree where it is (its motions halted), leaving the robot free."""
        robot = self.robots[name]
        if robot.status == "running":
            robot.tree.interrupt()
            robot.status = "idle"

    def assign(self, name: str, root: py_trees.behaviour.Behaviour) -> None:
        """Give an idle robot a new tree (an orchestrator's step), set up in its context."""
        robot = self.robots[name]
        if robot.status in ("running", "broken"):
            raise ValueError(f"robot '{name}' is {robot.status}: it takes no new tree")
        for node in root.iterate():
            node.setup(context=robot.context)
        robot.tree = py_trees.trees.BehaviourTree(root)
        robot.nodes = list(root.iterate())
        robot.failures = []
        robot.status = "running"

    def _count_contacts(self) -> None:
        d = self.world.data
        if d.ncon == 0:
            return
        geoms = d.contact.geom[:d.ncon]
        a, b = self._geom_robot[geoms[:, 0]], self._geom_robot[geoms[:, 1]]
        hit = (a >= 0) & (b >= 0) & (a != b)
        if hit.any():
            names = list(self.robots)
            k = int(np.flatnonzero(hit)[0])
            pair = sorted((names[a[k]], names[b[k]]))
            m = self.world.model
            self.contacts.append({"robots": pair, "time": f"{self.world.time:.2f}", "geoms": [
                mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, int(g)) for g in geoms[k]]})

    def run(self, max_ticks: int | None = None) -> RunResult:
        """Tick until every robot's tree has ended (or the time limit, or ``max_ticks``)."""
        start_wall, start_sim = time.perf_counter(), self.world.time
        interrupted = False
        gc.freeze()
        try:
            while True:
                # an orchestrator hands out work every tick, before the robots tick
                more = self.work(self) if self.work is not None else False
                if not self.running and not more:
                    break
                for robot in self.running:
                    self._tick_robot(robot)
                self.coordinator.tick()
                self.ticks += 1
                self._count_contacts()
                for observer in self.observers:
                    observer(self)
                if (not self.running and self.work is None) or (
                        max_ticks is not None and self.ticks >= max_ticks):
                    break
                if self.world.time - start_sim >= self.mission.time_limit:
                    self._halt_all(f"mission time limit {self.mission.time_limit:g} s")
                    break
                if self.stop_requested:
                    break
                self.world.step(self.steps_per_tick)
                if self.realtime:
                    ahead = (self.world.time - start_sim) / self.speed - (
                        time.perf_counter() - start_wall)
                    if ahead > 0:
                        time.sleep(ahead)
        except KeyboardInterrupt:
            self._halt_all("interrupted (Ctrl-C)")
            self.world.step(self.steps_per_tick)
            interrupted = True
        finally:
            gc.unfreeze()
        return self._result(time.perf_counter() - start_wall, self.world.time - start_sim,
                            interrupted)

    def _halt_all(self, reason: str) -> None:
        """Every running tree halted and failed, with ``reason``."""
        for robot in self.running:
            robot.tree.interrupt()
            robot.status = "failure"
            robot.failures.append({"node": robot.name, "reason": reason,
                                   "time": f"{self.world.time:.2f}"})

    def _result(self, wall: float, sim: float, interrupted: bool) -> RunResult:
        statuses = {n: r.status for n, r in self.robots.items()}
        ok = all(s in ("success", "broken") for s in statuses.values()) and not self.contacts
        name = "success" if ok else "failure"
        expectations = [evaluate(e, self.world, name, sim, statuses)
                        for e in self.mission.expectations]
        failures = [{**f, "robot": n} for n, r in self.robots.items() for f in r.failures]
        failures += [{"node": "fleet", "reason": "robot-robot collision: "
                      f"{' and '.join(c['robots'])} touch ({' / '.join(c['geoms'])})",
                      "time": c["time"]} for c in self.contacts[:1]]
        coord = self.coordinator
        for robot in list(coord.waits):  # a wait still open at the end counts too
            coord.end_wait(robot)
        waits = [w.traffic_s for w in coord.records]
        fleet = {"robots": {n: {"status": r.status, "ticks": r.ticks} for n, r in
                            self.robots.items()},
                 "contacts": len(self.contacts), "deadlocks": len(coord.deadlocks),
                 "max_wait_s": round(max([w.seconds for w in coord.records], default=0.0), 3),
                 "max_traffic_wait_s": round(max(waits, default=0.0), 3),
                 "waits": len(coord.records)}
        safety = None
        if self.safety is not None:
            failures += self.safety.failures()
            safety = self.safety.to_json()
        return RunResult(name, sim, wall, self.ticks, failures, expectations, interrupted,
                         self.faults.log, fleet=fleet, safety=safety)


def executive_for(mission: Mission, seed: int | None = None, rate: float = 50.0,
                  realtime: bool = False) -> Any:
    """The executive a mission needs: a fleet's for one with ``robots:``, else one robot's."""
    from flexbt.trees.executive import Executive

    if mission.fleet:
        return FleetExecutive(mission, rate, realtime, seed)
    return Executive(mission, rate=rate, realtime=realtime, seed=seed)


class RobotView:
    """One robot of a fleet run as a one-robot executive's readers see it (a picture, a video):
    its world, context and tree; running it runs the fleet."""

    def __init__(self, fleet: FleetExecutive, name: str) -> None:
        unit = fleet.robots[name]
        self.fleet, self.name = fleet, name
        self.world = RobotWorld(fleet.world, fleet.world.robots[name], unit.events)
        self.context, self.mission = unit.context, fleet.mission
        self.rate, self.realtime = fleet.rate, fleet.realtime
        self.observers: list[Observer] = []
        fleet.observers.append(lambda _: [observer(self) for observer in list(self.observers)])

    @property
    def tree(self) -> Any:
        """The robot's tree now (an orchestrator gives it a new one per step)."""
        return self.fleet.robots[self.name].tree

    @property
    def ticks(self) -> int:
        return self.fleet.ticks

    def run(self, max_ticks: int | None = None) -> RunResult:
        return self.fleet.run(max_ticks)
