"""Faults: perturbations injected during a run, to test that missions recover.

``move`` sets an object down elsewhere (someone moved it: the only write of a position outside
``World.reset``, through ``World.reset_object``); ``push`` applies a force to an object for a
moment (a knock: physics moves it); ``gripper_open`` forces the jaws open (a dropped part);
``block`` parks a scene body (the cell's cart) at a point, in the way of the robot; ``tip`` lays a
cup or a cylinder on its side (knocked over: ``World.tip_object``).
Each fires at a simulated time (``at: T``) or when a node of a given skill, or of a given
name, starts (``when: grasp``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from flexbt import yamlio
from flexbt.errors import ConfigError
from flexbt.events import FaultEvent

KINDS = ("move", "push", "gripper_open", "block", "breakdown", "tip")
# faults turned to where the object fits: their vector, the world's check, the log's key
_TURNED = {"move": ("by", "object_fits", "moved_by"), "tip": ("toward", "tip_fits", "fell_toward")}


@dataclass
class Fault:
    """A declared fault: what happens (push, move, block, drop), and when."""

    kind: str
    params: dict[str, Any]
    at: float | None
    when: str | None
    where: str
    fired: bool = False
    due: bool = False      # triggered, waiting for its moment (a move waits for a clear spot)
    until: float = 0.0

    def describe(self) -> str:
        trigger = f"at t={self.at:g} s" if self.at is not None else f"when {self.when} starts"
        what = {"push": f"push {self.params.get('object')} with {self.params.get('force')} N",
                "move": f"move {self.params.get('object')} by {self.params.get('by')} m",
                "gripper_open": "force the gripper open",
                "tip": f"tip {self.params.get('object')} over toward {self.params.get('toward')}",
                "breakdown": f"break {self.params.get('robot')} down",
                "block": f"block the way at {self.params.get('position')} with the "
                         f"{self.params.get('with', 'cart')}"}[self.kind]
        return f"{what} {trigger}"


def read_faults(items: Any, source: str, skills: set[str]) -> list[Fault]:
    if not isinstance(items, list):
        raise ConfigError(f"{source}: 'faults:' is a list")
    out = []
    for i, item in enumerate(items):
        where = yamlio.where(items, i) or source
        if not isinstance(item, dict) or len([k for k in item if k in KINDS]) != 1:
            raise ConfigError(f"{where}: a fault is one of: {', '.join(KINDS)}, with 'at:' "
                              "(s) or 'when:' (a skill)")
        kind = next(k for k in item if k in KINDS)
        params = item[kind] or {}
        at, when = item.get("at"), item.get("when")
        if (at is None) == (when is None):
            raise ConfigError(f"{where}: give the fault either 'at:' (s) or 'when:' (a skill)")
        if when is not None and when not in skills:
            raise ConfigError(f"{where}: unknown skill or node '{when}' in 'when:'; skills and "
                              f"nodes are: {', '.join(sorted(skills))}")
        if kind == "push" and ("object" not in params or "force" not in params):
            raise ConfigError(f"{where}: push needs 'object:' and 'force: [fx, fy, fz]' (N)")
        if kind == "block" and "position" not in params:
            raise ConfigError(f"{where}: block needs 'position: [x, y]' (m, world) and "
                              f"optionally "
                              f"'with:' (a movable scene body; default cart)")
        if kind == "breakdown" and "robot" not in params:
            raise ConfigError(f"{where}: breakdown needs 'robot:' (the fleet robot that stops "
                              "for good)")
        if kind == "tip" and ("object" not in params or not _pair(params.get("toward"))):
            raise ConfigError(f"{where}: tip needs 'object:' (a cup or a cylinder) and "
                              f"'toward: [dx, dy]' (the way it falls, not [0, 0])")
        if kind == "move" and ("object" not in params or "by" not in params):
            raise ConfigError(f"{where}: move needs 'object:' and 'by: [dx, dy]' (m)")
        out.append(Fault(kind, dict(params), None if at is None else float(at), when, where))
    return out


class FaultInjector:
    """An executive observer: fires the faults and keeps a log of them."""

    def __init__(self, faults: list[Fault]) -> None:
        self.faults = faults
        self.log: list[dict[str, str]] = []
        self._started: set[int] = set()

    def __call__(self, executive: Any) -> None:
        world = executive.world
        now = world.time
        starting = set()
        for node in executive.tree.root.iterate():
            running = node.status.name == "RUNNING"
            if running and id(node) not in self._started:
                starting.update((getattr(node, "NAME", ""), node.name))
                self._started.add(id(node))
            elif not running:
                self._started.discard(id(node))
        for fault in self.faults:
            if fault.fired:
                if fault.kind == "push" and now >= fault.until:
                    world.data.xfrc_applied[world.model.body(fault.params["object"]).id] = 0.0
                continue
            if (fault.at is not None and now >= fault.at) or (fault.when in starting):
                fault.due = True
            if not fault.due:
                continue
            if fault.kind == "breakdown":
                self._fire(fault, world)
                executive.break_down(str(fault.params["robot"]))
                continue
            if fault.kind not in _TURNED:
                self._fire(fault, world)
                continue
            offset = _free_offset(world, fault)
            if offset is not None:  # else wait: the robot stands where it would go
                self._fire(fault, world, offset)

    def _fire(self, fault: Fault, world: Any, offset: tuple[float, float] | None = None) -> None:
        fault.fired = True
        if fault.kind == "push":
            name = fault.params["object"]
            body = world.model.body(name).id
            force = np.array(fault.params["force"], float)
            world.data.xfrc_applied[body, :3] = force  # at its centre: tall things may tip
            fault.until = world.time + float(fault.params.get("duration", 0.1))
        elif fault.kind == "move":
            world.reset_object(fault.params["object"], *offset)  # type: ignore[misc]
        elif fault.kind == "tip":
            world.tip_object(fault.params["object"], offset)
        elif fault.kind == "block":
            x, y = (float(v) for v in fault.params["position"])
            world.place_body(str(fault.params.get("with", "cart")), x, y)
        elif fault.kind == "gripper_open":
            robot = world.robots[fault.params["robot"]] if "robot" in fault.params \
                else world.robot
            robot.set_gripper(robot.spec.gripper.open_width)
        entry = {"fault": fault.describe(), "time": f"{world.time:.2f}"}
        if offset is not None:
            vector, _, key = _TURNED[fault.kind]
            if not np.allclose(offset, fault.params[vector]):
                entry[key] = f"[{offset[0]:.3f}, {offset[1]:.3f}]"
        self.log.append(entry)
        world.events.emit(FaultEvent(fault.describe(), fault.kind, fault.params))


def _pair(value: Any) -> bool:
    """Two numbers, not both zero."""
    return (isinstance(value, list) and len(value) == 2
            and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)
            and any(v != 0 for v in value))


def _free_offset(world: Any, fault: Fault) -> tuple[float, float] | None:
    """The move's offset (a tip's direction), or the same turned by the least angle (30 degree
    steps) to where the object fits: a person moving a cup puts it beside the box, not into
    it; a cup knocked over falls where nothing stands. None while no such spot is clear."""
    vector, check, _ = _TURNED[fault.kind]
    fits = getattr(world, check)
    dx, dy = (float(v) for v in fault.params[vector])
    for turn in (0, 30, -30, 60, -60, 90, -90, 120, -120, 150, -150, 180):
        c, s = np.cos(np.radians(turn)), np.sin(np.radians(turn))
        offset = (c * dx - s * dy, s * dx + c * dy)
        if fits(fault.params["object"], *offset):
            return offset
    return None
