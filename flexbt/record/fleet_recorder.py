"""FleetRecorder: one MCAP file for a fleet run, each robot's channels under its name.

The file's own channels are the fleet's: the mission, the world's starting state, faults, the
log and the outcome. Each robot's part writes what a one-robot recording holds under
``/<robot>``: ``/r1/flexbt/tick``, ``/r1/joint_states``, ``/r1/tf``, ``/r1/flexbt/skill_events``,
``/r1/camera/head/compressed``, ... (Foxglove shows them side by side).
"""

from __future__ import annotations

import base64
import hashlib
import json
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from flexbt import __version__
from flexbt.record import versions
from flexbt.record.recorder import (
    START_STATE,
    Recorder,
    RecorderOptions,
    describe_nodes,
    file_hash,
    robot_topics,
    tree_nodes,
    world_state,
)
from flexbt.record.schemas import CHANNELS
from flexbt.sim.robot_world import RobotWorld

# the fleet's own channels (each robot's are under its name), opened at the start
FLEET_TOPICS: dict[str, str] = {
    **{t: CHANNELS[t] for t in ("/flexbt/tree", "/flexbt/start", "/flexbt/faults", "/log",
                                "/flexbt/outcome")},
    "/orders/decisions": "flexbt.OrderDecision"}


def live_topics(world: Any, fleet: bool, images: bool = True) -> list[tuple[str, str]]:
    """The channels a run on ``world`` opens at its start, with their schema names: a fleet's
    (``fleet``: each robot's under its name) or one recorder's for any of its robots (the
    live stream makes them before a client can connect)."""
    if fleet:
        return list(FLEET_TOPICS.items()) + [
            (f"/{name}{topic}", schema_name) for name, handle in world.robots.items()
            for topic, schema_name in robot_topics(handle.spec.cameras, images)]
    cameras = {c: None for handle in world.robots.values() for c in handle.spec.cameras}
    return robot_topics(cameras, images)


@dataclass
class _RobotRun:
    """What a recorder reads of an executive, for one robot of a fleet run."""

    fleet: Any
    unit: Any
    observers: list[Any] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.world = RobotWorld(self.fleet.world, self.fleet.world.robots[self.unit.name],
                                 self.unit.events)
        self.mission = self.fleet.mission
        self.rate, self.realtime = self.fleet.rate, self.fleet.realtime

    @property
    def tree(self) -> Any:
        return self.unit.tree  # an orchestrator gives the robot new trees

    @property
    def ticks(self) -> int:
        return self.unit.ticks


@dataclass
class _RobotOutcome:
    """A robot's part of the result, as its channel ``/<robot>/flexbt/outcome`` holds it."""

    unit: Any

    def to_json(self) -> dict[str, Any]:
        return {"status": self.unit.status, "failures": self.unit.failures,
                "ticks": self.unit.ticks}


class FleetRecorder:
    """``start(fleet_executive)``; every tick written per robot; ``finish(result)``."""

    def __init__(self, path: str | Path | None, options: RecorderOptions | None = None,
                 command_line: list[str] | None = None, live: Any = None) -> None:
        self.main = Recorder(path, options, command_line, live)
        self.path = self.main.path
        self.parts: dict[str, tuple[Recorder, _RobotRun]] = {}
        # an orders shift run (``orders run --record``): its orders and cell, so that a replay
        # can run the shift again (the robots' trees are the orchestrator's, step by step)
        self.shift: dict[str, Any] | None = None

    @property
    def live(self) -> Any:
        return self.main.live

    @live.setter
    def live(self, value: Any) -> None:
        self.main.live = value

    def start(self, executive: Any, command: str = "", steps: Any = None,
              prelude: Any = None) -> None:
        main, world, mission = self.main, executive.world, executive.mission
        main._executive, main._world_time = executive, world.time
        main._file.metadata("flexbt", {
            "version": __version__, "mission": mission.name, "mission_path": str(mission.source),
            "mission_hash": hashlib.sha256(mission.text.encode()).hexdigest()[:16],
            "robots": json.dumps({n: h.spec.name for n, h in world.robots.items()}),
            "robot": "fleet", "scene": world.scene.name,
            "scene_hash": file_hash(world.scene.config_path, world.scene.model_path),
            "seed": str(world.seed), "rate_hz": f"{executive.rate:g}",
            "realtime": str(executive.realtime).lower(), "timestep": f"{world.timestep:g}",
            "time_limit_s": f"{mission.time_limit:g}",
            "command_line": json.dumps(main.command_line),
            "started": datetime.now(UTC).isoformat(timespec="seconds"),
            "versions": json.dumps(versions.installed()),
            **({"shift": json.dumps(self.shift)} if self.shift is not None else {})})
        main._attach("scene config", Path(world.scene.config_path))
        for topic, schema_name in FLEET_TOPICS.items():
            main._channel(topic, schema_name)
        main.write("/flexbt/tree", {"mission": mission.name, "source": mission.text,
                                    "command": command, "robots": list(executive.robots),
                                    "nodes": describe_nodes(executive.tree.root)})
        main.write("/flexbt/start", {"time": world.time, "spec": int(START_STATE),
                                     "physics": base64.b64encode(world_state(world)).decode(),
                                     "prelude": prelude or []})
        world.events.subscribe(main.on_event)  # faults and the world's log
        for name, unit in executive.robots.items():
            part, run = main.share(f"/{name}"), _RobotRun(executive, unit)
            part.start(run, command)
            self.parts[name] = (part, run)
        executive.observers.append(self.observe)
        main.log(f"fleet mission '{mission.name}' started (robots "
                 f"{', '.join(executive.robots)}, scene {world.scene.name}, seed {world.seed})")
        main._flush()

    def retree(self, robot: str, label: str) -> None:
        """The robot was given a new tree (an orchestrator's step): its definition, so that
        its ticks read against it."""
        part, run = self.parts[robot]
        part._nodes = tree_nodes(run.tree.root)
        part.write("/flexbt/tree", {"mission": label, "source": "", "command": label,
                                    "nodes": describe_nodes(run.tree.root)},
                   self.main._world_time)

    def decision(self, message: dict[str, Any]) -> None:
        """One of the orchestrator's decisions (an assignment with its cost terms, a retry)."""
        self.main.write("/orders/decisions", message, self.main._world_time,
                        FLEET_TOPICS["/orders/decisions"])

    def observe(self, executive: Any) -> None:
        self.main._world_time = executive.world.time
        for part, run in self.parts.values():
            part.observe(run)
        self.main.tick = executive.ticks

    def finish(self, result: Any = None, error: str = "") -> None:
        """Each robot's outcome, then the fleet's; the file closed (safe to call twice)."""
        if self.main.finished:
            return
        for part, run in self.parts.values():
            part.finish(_RobotOutcome(run.unit), error)
        self.main.finish(result, error)
