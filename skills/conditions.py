"""Conditions: holding, at, visible, blocked. They answer at once: SUCCESS or FAILURE with the
reason."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from flexbt.skill import Param, Skill, Status

from .manipulation import believed_shape, clear_grasps, grasp_height, hold_lost


class Holding(Skill):
    """The ``holding`` skill: is the gripper holding an object (this one, if named)?."""

    NAME = "holding"
    DOC = "is the gripper holding an object (this one, if named)?"
    PARAMS = (Param("object", str, "", "the object's name (any object if empty)",
                    names="object"),)

    def step(self) -> Status:
        held, want = self.ctx.held, self.params["object"]
        if held is None or (want and held != want):
            return self.fail(f"not holding {want or 'anything'}"
                             + (f" (holding {held})" if held else ""))
        why = hold_lost(self.ctx)
        if why is not None:
            return self.fail(f"{held} is no longer between the fingers: {why}")
        return Status.SUCCESS


class At(Skill):
    """The ``at`` skill: is the robot at a location (within a tolerance)?."""

    NAME = "at"
    DOC = "is the robot at a location (within a tolerance)?"
    PARAMS = (Param("location", str, doc="a location with a base pose", names="location"),
              Param("tolerance", float, 0.05, "m"))

    def step(self) -> Status:
        loc = self.ctx.scene.location(self.params["location"])
        dist = loc.base_distance(self.ctx.robot.base_pose())
        if dist is None:
            return self.fail(f"location '{loc.name}' has no base pose")
        if dist > self.params["tolerance"]:
            return self.fail(f"{dist:.2f} m from {loc.name}")
        return Status.SUCCESS


class Visible(Skill):
    """The ``visible`` skill: has the object been seen recently (in the world model, not moved)?."""

    NAME = "visible"
    DOC = "has the object been seen recently (in the world model, not moved)?"
    PARAMS = (Param("object", str, "", "an object's name", names="object"),
              Param("cls", str, "", "a class", names="class"),
              Param("colour", str, "", "a colour", names="colour"),
              Param("max_age", float, 30.0, "s since it was seen"))

    def step(self) -> Status:
        p = self.params
        wm = self.ctx.perception.world_model if self.ctx.perception else None
        found = wm.find(p["object"] or None, p["cls"] or None, p["colour"] or None) if wm else []
        fresh = [o for o in found if self.ctx.time - o.time <= p["max_age"] and not o.moved]
        if not fresh:
            what = p["object"] or " ".join(w for w in (p["colour"], p["cls"]) if w) or "object"
            return self.fail(f"{what} not seen in the last {p['max_age']:g} s")
        return Status.SUCCESS


_ROOM_NEAR = 0.15  # m: a neighbour this near an object blocked in is moved to make room


def _xy_distance(a, b) -> float:
    return float(np.linalg.norm(a.position[:2] - b.position[:2]))


def room_maker(near: list, frees: Callable[[Any], bool], takeable: Callable[[Any], bool]
               ) -> tuple[Any, Any]:
    """Which neighbour to move aside first, and the one in the way (``near``: the neighbours,
    nearest first): one whose removal frees a grasp and that can itself be taken; else, where
    that one is hemmed in too, a neighbour of it that can be taken (a crowded corner clears a
    step a try); else the one in the way, whose grasp then says why it cannot be taken."""
    freeing = [o for o in near if frees(o)]
    first = next((o for o in freeing if takeable(o)), None)
    if first is not None:
        return first, first
    in_way = (freeing or near)[0]
    around = sorted((o for o in near if _xy_distance(o, in_way) <= _ROOM_NEAR),
                    key=lambda o: _xy_distance(o, in_way))
    return next((o for o in around if takeable(o)), in_way), in_way


class Blocked(Skill):
    """The ``blocked`` skill: is a perceived neighbour in the way of grasping an object? Writes
    the one to move (the nearest whose removal frees a grasp) to the blackboard."""

    NAME = "blocked"
    DOC = "is a perceived neighbour in the way of grasping an object? writes the one to move"
    PARAMS = (Param("object", str, doc="the object to grasp (perceive it first)", names="object"),
              Param("as", str, "blocker", "blackboard key to write the neighbour's name to"))
    WRITES = ("as",)

    def step(self) -> Status:
        ctx, name = self.ctx, self.params["object"]
        wm = ctx.perception.world_model if ctx.perception else None
        scene = ctx.motion.scene
        if wm is None or scene is None or name not in wm.objects:
            return self.fail(f"'{name}' has not been perceived")
        est, db = wm.objects[name], ctx.scene.objects
        spec = believed_shape(ctx, name)
        z = grasp_height(spec, est)
        if clear_grasps(ctx, spec, est, z):
            return self.fail(f"nothing perceived is in the way of grasping {name}")
        near = sorted((o for o in wm.objects.values() if o.name != name and o.name in db.objects
                       and o.name != ctx.held),
                      key=lambda o: float(np.linalg.norm(o.position[:2] - est.position[:2])))
        if not near:
            return self.fail(f"every grasp of {name} is blocked, by nothing perceived")
        def frees(other) -> bool:
            with scene.allowing(other.name):
                return bool(clear_grasps(ctx, spec, est, z))

        blocker, in_way = room_maker(near, frees, self._takeable)
        self.write(self.params["as"], blocker.name)
        self.feedback_message = (f"{blocker.name} is in the way of grasping {name}"
                                 if blocker is in_way else
                                 f"{blocker.name} hems in {in_way.name}, which is in the way of "
                                 f"grasping {name}")
        return Status.SUCCESS

    def _takeable(self, other) -> bool:
        """Is there a way of closing the jaws on ``other`` that meets no perceived neighbour?"""
        spec = believed_shape(self.ctx, other.name)
        return bool(clear_grasps(self.ctx, spec, other, grasp_height(spec, other)))


SKILLS = [Holding, At, Visible, Blocked]
