"""What the gripper skills (grasp, place, change_tool) share: the hand's collision geometries."""

from __future__ import annotations

from flexbt.skill import SkillContext


def jaw_geometries(ctx: SkillContext) -> tuple[str, ...]:
    """The collision geometries of the hand (its links in the robot description) and the finger
    pads: what a held thing touches."""
    model = ctx.motion.model
    gripper = ctx.robot.spec.gripper
    links, pads = set(gripper.links), set(gripper.pads)
    return tuple(o.name for o in model.collision_model.geometryObjects
                 if model.model.frames[o.parentFrame].name in links or o.name in pads)
