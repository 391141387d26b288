"""NameChecker: every name a mission uses (locations, objects, tools, poses, cameras, colours,
classes) checked against its scene and robot when it loads, before anything moves.

A skill parameter says what it names (``Param(..., names="location")``); a blackboard reference
("{key}") is checked when the skill reads it, and an empty optional name means "any".
"""

from __future__ import annotations

from typing import Any

from flexbt.errors import ConfigError, UnknownNameError
from flexbt.robot.spec import RobotSpec
from flexbt.scene.spec import SceneSpec
from flexbt.skill.skill import blackboard_key


class NameChecker:
    """The names valid in one scene for one robot, by kind."""

    def __init__(self, robot: RobotSpec, scene: SceneSpec) -> None:
        db = scene.objects
        objects = sorted(db.objects) if db is not None else []
        locations = sorted(scene.locations)
        self.valid: dict[str, list[str]] = {
            "location": locations,
            "place": sorted(n for n, loc in scene.locations.items() if loc.center is not None),
            "destination": locations + objects,
            "object": objects,
            # what ground truth can locate: the spawned objects and the tools' bodies
            "body": sorted(set(scene.spawn) | {s.body for s in (scene.tools.slots.values()
                                                                 if scene.tools else ())}),
            "tool": list(scene.tools.names) if scene.tools else [],
            "pose": sorted(robot.named_poses),
            "camera": sorted({c.role for c in robot.cameras.values()} |
                             {c.name for c in robot.cameras.values()}),
            "colour": sorted({o.colour for o in db.objects.values()}) if db else [],
            "class": sorted({o.cls for o in db.objects.values()}) if db else [],
        }
        self.scene, self.robot = scene.name, robot.name

    def check(self, kind: str, value: Any, where: str) -> None:
        """Raise a ConfigError at ``where`` unless ``value`` is a valid ``kind`` name."""
        if kind not in self.valid:
            raise ValueError(f"unknown kind of name '{kind}'; kinds are: {', '.join(self.valid)}")
        if value == "" or blackboard_key(value) is not None or value in self.valid[kind]:
            return
        owner = f"robot '{self.robot}'" if kind in ("pose", "camera") else f"scene '{self.scene}'"
        error = UnknownNameError(_KIND_WORDS[kind], str(value), self.valid[kind])
        raise ConfigError(f"{where}: {error} (in {owner})")

    def check_skill(self, skill: Any, body: Any, where: str) -> None:
        """A skill node's parameters (``body``: its YAML mapping, for the positions)."""
        for param in skill.PARAMS:
            if param.names and param.name in skill.given:
                at = body.where_value(param.name) if hasattr(body, "where_value") else where
                self.check(param.names, skill.given[param.name], at)
        fixed = getattr(skill, "POSE", "")  # home, stow: a named pose of their own
        if fixed:
            self.check("pose", fixed, where)


_KIND_WORDS = {"location": "location", "place": "place", "destination": "destination",
               "object": "object", "body": "object", "tool": "tool", "pose": "named pose",
               "camera": "camera",
               "colour": "colour", "class": "class"}
