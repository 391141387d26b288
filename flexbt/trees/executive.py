"""Executive: ticks a mission's tree at a set rate in simulated time, stepping the world between.

As fast as possible headless, or paced to the wall clock (``realtime``). Every tick reports to the
observers (the live view, a recorder). A KeyboardInterrupt halts the tree safely.
"""

from __future__ import annotations

import gc
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import py_trees

from flexbt.errors import FlexbtError
from flexbt.scene.people import PersonSpec
from flexbt.scene.spec import load_scene_spec
from flexbt.sim import World
from flexbt.sim.crowd import resolve_people
from flexbt.skill.context import SkillContext
from flexbt.trees.context import skill_context
from flexbt.trees.expect import evaluate
from flexbt.trees.faults import FaultInjector
from flexbt.trees.loader import Mission, mission_scene
from flexbt.trees.safety_audit import install_audited

Status = py_trees.common.Status
Observer = Callable[["Executive"], None]


@dataclass
class RunResult:
    """How a run ended: the tree's status, times, failures, expectations and faults."""

    status: str
    sim_time_s: float
    wall_time_s: float
    ticks: int
    failures: list[dict[str, str]] = field(default_factory=list)
    expectations: list[dict[str, Any]] = field(default_factory=list)
    interrupted: bool = False
    faults: list[dict[str, str]] = field(default_factory=list)
    fleet: dict[str, Any] | None = None  # a fleet run's robots, contacts, deadlocks and waits
    safety: dict[str, Any] | None = None  # the safety layer's audit, where it ran

    @property
    def rtf(self) -> float:
        return self.sim_time_s / self.wall_time_s if self.wall_time_s > 0 else 0.0

    @property
    def reason(self) -> str:
        """Why it failed: the failed nodes' reasons and the expectations that did not hold."""
        bits = [f"{f['node']}: {f['reason']}" for f in self.failures]
        bits += [f"expected {e['expectation']}, measured {e['measured']}"
                 for e in self.expectations if not e["ok"]]
        return "; ".join(bits) or ("" if self.ok else "failed")

    @property
    def ok(self) -> bool:
        return self.status == "success" and all(e["ok"] for e in self.expectations) and \
            not (self.safety and self.safety["violations"])

    def to_json(self) -> dict[str, Any]:
        return {"status": "success" if self.ok else "failure", "tree_status": self.status,
                "expectations": self.expectations, "sim_time_s": self.sim_time_s,
                "wall_time_s": self.wall_time_s, "rtf": self.rtf, "ticks": self.ticks,
                "failures": self.failures, "interrupted": self.interrupted,
                "faults": self.faults, **({"fleet": self.fleet} if self.fleet else {}),
                **({"safety": self.safety} if self.safety else {})}


def mission_people(mission: Mission, seed: int) -> tuple[PersonSpec, ...] | None:
    """The mission's people for a run with ``seed`` (random routes drawn from it)."""
    if not mission.people:
        return None
    return resolve_people(mission.people, load_scene_spec(mission.scene), seed)


class Executive:
    """Ticks a mission's tree at its rate, stepping the world between ticks."""
    def __init__(self, mission: Mission, world: World | None = None, rate: float = 50.0,
                 realtime: bool = False, seed: int | None = None,
                 context: SkillContext | None = None) -> None:
        """A fresh world is reset to the mission's seed (or ``seed``); with a ``context`` (a
        live session: the shell) and its ``world``, the world goes on from where it is, beliefs
        included."""
        self.mission = mission
        if context is not None:
            if world is None:
                raise FlexbtError("an executive given a skill context needs its world too")
            self.world = world
        else:  # a fresh run: nothing on the blackboard from an earlier one
            py_trees.blackboard.Blackboard.clear()
            run_seed = mission.seed if seed is None else seed
            self.world = world or World(mission.robot, mission_scene(mission),
                                        people=mission_people(mission, run_seed))
            self.world.reset(run_seed)
        self.rate = rate
        self.realtime = realtime
        self.context = context or skill_context(self.world)
        self.tree = py_trees.trees.BehaviourTree(mission.root)
        self.tree.setup(context=self.context)
        self.steps_per_tick = max(1, round(1.0 / (rate * self.world.timestep)))
        self.observers: list[Observer] = []
        self.faults = FaultInjector(mission.faults)
        if mission.faults:
            self.observers.append(self.faults)
        self.failures: list[dict[str, str]] = []
        self.ticks = 0
        self.safety = install_audited(self.world, mission.safety, self.observers)
        self._nodes = list(self.tree.root.iterate())  # a mission's tree keeps its shape

    def _record_failures(self) -> None:
        for node in self._nodes:
            if node.status == Status.FAILURE and node.feedback_message and not any(
                    f["node"] == node.name and f["reason"] == node.feedback_message
                    for f in self.failures):
                self.failures.append({"node": node.name, "reason": node.feedback_message,
                                      "time": f"{self.world.time:.2f}"})

    def _tick(self) -> None:
        tree = self.tree
        if tree.visitors or tree.pre_tick_handlers or tree.post_tick_handlers:
            tree.tick()
            return
        # what BehaviourTree.tick does without visitors or handlers, less its walk over every
        # node for visitors that are not there
        tree.root.tick_once()
        tree.count += 1

    def run(self, max_ticks: int | None = None) -> RunResult:
        """Tick until the tree ends (or, with ``max_ticks``, stop after that many ticks with
        the tree still running: a re-simulation goes no further than its recording did)."""
        start_wall = time.perf_counter()
        start_sim = self.world.time
        interrupted = False
        status = Status.RUNNING
        # what is alive now (the libraries, the models) is left out of the garbage collector's
        # passes until the run ends: a full pass over it costs 0.05-0.15 s, and a run's own
        # garbage does not need it
        gc.freeze()
        try:
            while status == Status.RUNNING:
                self._tick()
                self.ticks += 1
                status = self.tree.root.status
                self._record_failures()
                for observer in self.observers:
                    observer(self)
                if status != Status.RUNNING or (max_ticks is not None and
                                                self.ticks >= max_ticks):
                    break
                if self.world.time - start_sim >= self.mission.time_limit:
                    self.tree.interrupt()
                    self.failures.append({"node": self.mission.name, "reason":
                                          f"mission time limit {self.mission.time_limit:g} s",
                                          "time": f"{self.world.time:.2f}"})
                    status = Status.FAILURE
                    break
                self.world.step(self.steps_per_tick)
                if self.realtime:
                    ahead = self.world.time - start_sim - (time.perf_counter() - start_wall)
                    if ahead > 0:
                        time.sleep(ahead)  # pacing to the wall clock, between ticks
        except KeyboardInterrupt:
            self.tree.interrupt()
            self.world.step(self.steps_per_tick)
            interrupted, status = True, Status.FAILURE
            self.failures.append({"node": self.mission.name, "reason": "interrupted (Ctrl-C)",
                                  "time": f"{self.world.time:.2f}"})
        finally:
            gc.unfreeze()
        wall = time.perf_counter() - start_wall
        name = "success" if status == Status.SUCCESS else "failure"
        sim = self.world.time - start_sim
        expectations = [evaluate(e, self.world, name, sim) for e in self.mission.expectations]
        safety = None
        if self.safety is not None:
            self.failures += self.safety.failures()
            safety = self.safety.to_json()
        return RunResult(name, sim, wall, self.ticks, self.failures, expectations,
                         interrupted, self.faults.log, safety=safety)
