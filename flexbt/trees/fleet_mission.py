"""A fleet mission's ``robots:`` section: each robot's instance name, config, start and tree.

```yaml
robots:
  r1: {robot: flexmm, start: park_1, tree: {sequence: [...]}}
  r2: {start: [0.7, 2.3, -1.5708], tree: {...}}
```
``start`` is one of the scene's parking spots or a base pose; left out, the robots take the
scene's parking spots in order.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

import py_trees

from flexbt import yamlio
from flexbt.config import Section
from flexbt.errors import ConfigError, FlexbtError, UnknownNameError
from flexbt.robot.spec import DEFAULT_ROBOT
from flexbt.scene.spec import SceneSpec

_ROBOT_KEYS = ("robot", "start", "tree")
_INSTANCE = re.compile(r"^[a-z][a-z0-9_]{0,15}$")


@dataclass(frozen=True)
class FleetMember:
    """One robot of a fleet mission: its instance name, config, start pose and tree."""

    instance: str
    robot: str
    start: tuple[float, float, float]
    root: py_trees.behaviour.Behaviour


def read_fleet(data: Any, where: str, scene: SceneSpec,
               build: Any) -> dict[str, FleetMember]:
    """The members of ``robots:`` (``build(body, parent, key)`` turns a tree into nodes)."""
    if not isinstance(data, dict) or not data:
        raise ConfigError(f"{where}: 'robots:' maps instance names (r1, r2, ...) to "
                          "{robot:, start:, tree:}")
    spots = list(scene.parking)
    members: dict[str, FleetMember] = {}
    for index, (name, body) in enumerate(data.items()):
        here = yamlio.where(data, name) or where
        if not isinstance(name, str) or not _INSTANCE.match(name):
            raise ConfigError(f"{here}: robot name '{name}' must be lower-case letters, digits "
                              "and _ (up to 16), starting with a letter: r1, left_arm")
        sec = Section(body, f"robots.{name}", here)
        sec.check_keys(_ROBOT_KEYS)
        if not sec.has("tree"):
            raise ConfigError(f"{here}: robot '{name}' needs 'tree:' (the behavior tree it runs)")
        start = _start(sec, scene, spots, index, name)
        tree = build(body["tree"], body, "tree")
        root = py_trees.composites.Sequence(name, True, [tree])
        members[name] = FleetMember(name, sec.str("robot", DEFAULT_ROBOT), start, root)
    _check_starts(members, where)
    return members


def _start(sec: Section, scene: SceneSpec, spots: list[str], index: int,
           name: str) -> tuple[float, float, float]:
    if not sec.has("start"):
        if index >= len(spots):
            raise sec.error("start", f"robot '{name}' has no start and scene '{scene.name}' "
                            f"has {len(spots)} parking spots: give 'start:' a spot or [x, y, yaw]")
        return scene.parking[spots[index]]
    raw = sec.raw("start")
    if isinstance(raw, str):
        if raw not in scene.parking:
            raise sec.error("start", str(UnknownNameError("parking spot", raw, scene.parking)))
        return scene.parking[raw]
    return sec.numbers("start", 3)  # type: ignore[return-value]


def _check_starts(members: dict[str, FleetMember], where: str) -> None:
    seen: list[FleetMember] = []
    for m in members.values():
        for other in seen:
            gap = ((m.start[0] - other.start[0]) ** 2 + (m.start[1] - other.start[1]) ** 2) ** .5
            if gap < 0.9:
                raise ConfigError(f"{where}: robots '{other.instance}' and '{m.instance}' start "
                                  f"{gap:.2f} m apart; give them starts at least 0.9 m apart "
                                  "(the scene's parking spots)")
        seen.append(m)


def fleet_root(name: str, members: dict[str, FleetMember]) -> py_trees.behaviour.Behaviour:
    """One root over the robots' trees, to show and to walk (the executive ticks each robot's
    own tree, never this)."""
    try:
        return py_trees.composites.Parallel(name, py_trees.common.ParallelPolicy.SuccessOnAll(),
                                            [m.root for m in members.values()])
    except py_trees.behaviour.BehaviourError as exc:  # pragma: no cover - a bug, not input
        raise FlexbtError(str(exc)) from exc
