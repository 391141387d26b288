"""What the gripper skills (grasp, place, change_tool) share: the hand's collision geometries, and
the ways of closing the jaws on an object among its perceived neighbours."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pinocchio as pin

from flexbt.motion.frames import DOWN
from flexbt.scene.objects import ObjectSpec
from flexbt.skill import SkillContext

GRIP_BELOW_TOP = 0.02  # m: the TCP sits this far below the object's top
CLEARANCE = 0.012      # m of jaw opening beyond the object on each side
JAW_SPARE = 0.004      # m the jaws must open beyond an object at least

GRIP_LOST = 0.3        # jaws closed below this share of the part's width: nothing between them
GRIP_LOOSE = 0.01      # m: jaws open this much wider than the part: not a firm hold
GRIP_SLACK = 0.005     # m: jaws open this much wider than when they took it: it is not held
LIFT_AT_LEAST = 0.05   # m: a lift or retreat stopped past this has cleared what it left
ALONG = (0.0, 0.02, -0.02)  # m along a lying round object's axis: off its middle, past a neighbour

# tool rotation, jaw width, turned a quarter, where the TCP closes (x, y), and whether the
# rotation's turn about the tool axis must be kept (a round object's: the one found clear)
Grip = tuple[np.ndarray, float, bool, np.ndarray, bool]


def jaw_geometries(ctx: SkillContext) -> tuple[str, ...]:
    """The collision geometries of the hand (its links in the robot description) and the finger
    pads: what a held thing touches."""
    model = ctx.motion.model
    gripper = ctx.robot.spec.gripper
    links, pads = set(gripper.links), set(gripper.pads)
    return tuple(o.name for o in model.collision_model.geometryObjects
                 if model.model.frames[o.parentFrame].name in links or o.name in pads)


def hold_lost(ctx: SkillContext) -> str | None:
    """Why the held part is no longer between the jaws (they closed on nothing, or opened
    beyond the hold measured when they took it), or None: it is, or the jaws did not take it."""
    width, gap = ctx.held_width, ctx.robot.gripper_width()
    if ctx.held is None or width <= 0:
        return None
    if gap < GRIP_LOST * width:
        return f"the fingers have closed to {gap * 1000:.0f} mm"
    if gap > width + GRIP_SLACK:
        return f"the fingers are open at {gap * 1000:.0f} mm"
    return None


def believed_shape(ctx: SkillContext, name: str) -> ObjectSpec:
    """The database entry of ``name``, or, where it is believed lying on its side, the box that
    holds it (what the hand closes on, carries and sets down)."""
    spec = ctx.scene.objects.get(name)
    wm = ctx.perception.world_model if ctx.perception else None
    est = wm.objects.get(name) if wm is not None else None
    return spec.on_its_side() if est is not None and est.lying else spec


def grip_below_top(spec: ObjectSpec, est) -> float:
    """How far below the object's top the TCP closes on it: ``GRIP_BELOW_TOP``; a round object
    lying on its side (``spec`` its box) is taken at its axis, where the pads meet its sides
    square."""
    return spec.height / 2 if est.lying else GRIP_BELOW_TOP


def grasp_height(spec: ObjectSpec, est) -> float:
    """The TCP's height at the grasp of an object estimated at ``est``."""
    return float(est.position[2]) + spec.height / 2 - grip_below_top(spec, est)


def turned(yaw: float) -> np.ndarray:
    """The tool pointing down, turned ``yaw`` about the vertical."""
    return pin.rpy.rpyToMatrix(0, 0, yaw) @ DOWN


def clear_grasps(ctx: SkillContext, spec: ObjectSpec, est, grasp_z: float) -> list[Grip]:
    """The ways of closing the jaws on the object whose open hand, at the grasp, meets none of
    the perceived neighbours in the planning scene: across the narrow side (either way round)
    first, then across the wide side if the jaws open that far; a round object lying on its
    side, across its middle, else 2 cm to either side of it along its axis (a neighbour beside
    one end). Empty: every way is blocked."""
    width = spec.grasp.width
    if spec.shape != "box" or est.yaw is None:
        groups = [[(DOWN, width, False)]]
    else:
        yaw = est.yaw + (0.0 if spec.size[1] <= spec.size[0] else np.pi / 2)
        wide = float(max(spec.size[0], spec.size[1]))
        groups = [[(turned(yaw), width, False), (turned(yaw + np.pi), width, False)]]
        if wide <= ctx.robot.spec.gripper.open_width - JAW_SPARE:
            groups.append([(turned(yaw + np.pi / 2), wide, True),
                           (turned(yaw - np.pi / 2), wide, True)])
    free_axis = spec.shape != "box"
    centre = np.asarray(est.position[:2], float)
    spots = [centre]
    if est.lying and est.yaw is not None:
        axis = np.array([np.cos(est.yaw), np.sin(est.yaw)])
        spots = [centre + s * axis for s in ALONG]
    for group in groups:
        for xy in spots:
            clear = []
            for rot, w, quarter in group:
                blocked, turn = neighbour_check(ctx, est.name, xy, grasp_z, rot, w, free_axis)
                if not blocked:
                    clear.append((rot if turn is None else turn, w, quarter, xy,
                                  turn is not None))
            if clear:
                return clear
    return []


def neighbour_check(ctx: SkillContext, name: str, xy: np.ndarray, grasp_z: float,
                    rot: np.ndarray, jaw_width: float, free_axis: bool
                    ) -> tuple[bool, np.ndarray | None]:
    """Would the hand, open around the object at the grasp, meet a perceived object beside it?
    (IK at the grasp in the planning scene, the object itself allowed.) With the turn about the
    tool axis free (a round object), also the hand's rotation in the clear answer: the approach
    must keep it, as IK above the object, where nothing is near, keeps the arm's own turn and
    the straight descent brings that down onto the neighbour."""
    scene = ctx.motion.scene
    if scene is None:
        return False, None
    opened = min(ctx.robot.spec.gripper.open_width, jaw_width + 2 * CLEARANCE)
    state = replace(ctx.robot.state(), gripper_width=opened)
    pose = pin.SE3(rot, np.array([xy[0], xy[1], grasp_z]))
    with scene.allowing(name):
        result = ctx.motion.solve_ik(state, pose, free_axis)
    if not result.success:
        return "only in collision" in result.reason, None
    if not free_axis:
        return False, None
    model = ctx.motion.model
    q = model.configuration(result.q_arm, state.base_pose, state.q_head, opened)
    return False, model.tcp_pose(q).rotation
