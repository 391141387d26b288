"""grasp: pick up a perceived object, held by the friction of the gripper's pads."""

from __future__ import annotations

from contextlib import nullcontext
from dataclasses import replace

import numpy as np
import pinocchio as pin

from flexbt.motion.obstacle import Obstacle
from flexbt.motion.pipeline import ArmMotion
from flexbt.skill import Param, Steps, StepsSkill

from .manipulation import (
    CLEARANCE,
    GRIP_LOOSE,
    GRIP_LOST,
    LIFT_AT_LEAST,
    believed_shape,
    clear_grasps,
    grasp_height,
    grip_below_top,
    jaw_geometries,
)

APPROACH = 0.10      # m above the grasp for the approach and the lift
SUPPORT_GAP = 0.002  # m: a held object's model ends this far above the surface it stood on
SUPPORT_REACH = 0.03  # m: a surface this far above an object's modelled bottom is under it
MOVED = 0.015        # m: seen this far from where it was perceived, it has moved
NEIGHBOURS = 0.25    # m: objects this near the one grasped are watched (moved less than
#                      this) and lifted clear of
LIFT_CLEARANCE = 0.03  # m the held part's bottom is lifted above its neighbours' tops
MAX_LIFT = 0.2       # m: the highest lift
# rad: a round object's hand turned about the tool axis, where no listed grasp descends
TURNS = (np.pi / 2, -np.pi / 2, np.pi, np.pi / 4, -np.pi / 4)
GLANCE_MOVED = 0.03  # m: a glance with the arm in view misplaces a partly hidden object by ~2 cm


class Grasp(StepsSkill):
    """The ``grasp`` skill: pick up a perceived object from above: approach, open, descend, squeeze,
    check, lift."""

    NAME = "grasp"
    DOC = "pick up a perceived object from above: approach, open, descend, squeeze, check, lift"
    PARAMS = (Param("object", str, doc="the object's name (perceive it first)", names="object"),
              Param("force", float, 40.0, "squeeze force (N)"))
    TIME_LIMIT = 40.0

    def start(self) -> None:
        self.steps: Steps | None = None
        self.reason = ""
        name = self.params["object"]
        ctx = self.ctx
        if ctx.held is not None:
            self.reason = f"already holding {ctx.held}"
            return
        stand = ctx.scene.tools
        if stand is not None and ctx.tool != stand.mounted:
            self.reason = (f"the {ctx.tool} tool is mounted: grasping needs the {stand.mounted} "
                           f"(change_tool first)")
            return
        wm = ctx.perception.world_model if ctx.perception else None
        if wm is None or name not in wm.objects:
            known = ", ".join(sorted(wm.objects)) if wm else "(none)"
            self.reason = f"'{name}' has not been perceived; perceived objects are: {known}"
            return
        est = wm.objects[name]
        self.spec = believed_shape(ctx, name)  # lying on its side: taken across it
        self.below_top = grip_below_top(self.spec, est)
        width = self.spec.grasp.width
        if width > ctx.robot.spec.gripper.open_width - 0.004:  # a few mm to spare at least
            width_mm = width * 1000
            self.reason = (f"'{name}' is {width_mm:.0f} mm wide: too wide for the gripper "
                           f"(it opens {ctx.robot.spec.gripper.open_width * 1000:.0f} mm)")
            return
        self.grasp_z = grasp_height(self.spec, est)
        self.free_axis = self.spec.shape != "box"
        grasps = clear_grasps(ctx, self.spec, est, self.grasp_z)
        if not grasps:
            self.reason = (f"every way of closing the jaws on '{name}' meets a perceived "
                           f"neighbour")
            return
        _, self.jaw_width, self.quarter, xy, kept = grasps[0]
        # a round object's turn the neighbour check found clear is kept on the way down
        self.approach_free = self.free_axis and not kept
        width = self.jaw_width
        # off the middle of a lying object (past a neighbour): the object's centre from the TCP
        self.off_centre = np.append(est.position[:2] - xy, 0.0)
        at = np.array([*xy, self.grasp_z + APPROACH])
        # parallel jaws: a box held turned half a turn about the tool axis is the same grasp,
        # and may be the one the wrist reaches
        self.pre, *self.alternatives = [pin.SE3(rot, at) for rot, w, *_ in grasps
                                        if w == width]
        s = Steps(ctx, [])
        open_width = self.open_width = min(ctx.robot.spec.gripper.open_width,
                                           width + 2 * CLEARANCE)
        s.steps = [
            ("open", s.gripper(open_width)),
            ("approach", s.move(self._plan_approach, watch=self._watch)),
            ("verify", self._verify),
            ("allow contact", self._allow_target),
            ("descend", s.move(lambda: ctx.motion.plan_cartesian(ctx.robot.state(),
                                                                 [0, 0, -1], APPROACH))),
            ("close", s.gripper(0.0, self.params["force"])),
            ("check", self._check_hold),
            ("lift", s.move(lambda: ctx.motion.plan_cartesian(
                ctx.robot.state(), [0, 0, 1], self._lift_height(), at_least=LIFT_AT_LEAST))),
            ("check after lift", self._check_hold),
        ]
        self.steps = s
        self.feedback_message = f"grasping {name}"

    def _allow_target(self) -> None:
        """From the descent on, the hand closes around the object: it may touch it."""
        if self.ctx.motion.scene is not None:
            self.ctx.motion.scene.allow(self.params["object"])

    def terminate(self, new_status) -> None:
        if self.context is not None and self.ctx.motion.scene is not None:
            self.ctx.motion.scene.forbid(getattr(self, "params", {}).get("object", ""))
        super().terminate(new_status)

    def _plan_approach(self) -> ArmMotion:
        """To above the object: the first of the equivalent grasps that plans and from whose
        end the straight descent goes all the way down (MoveIt's pick checks the approach
        too); a round object's hand turned about the tool axis as well (a wrist near its limit
        stops the descent: "the arm would jump"); else the first that plans, as before."""
        ctx = self.ctx
        first = reachable = None
        tries = [(pose, self.approach_free) for pose in [self.pre, *self.alternatives]]
        if self.free_axis and not self.approach_free:  # the kept turn out of reach: any turn
            tries.append((self.pre, True))           # (the descent still stops short of a hit)
        if self.free_axis:
            tries += [(self.pre * pin.SE3(pin.utils.rotate("z", turn), np.zeros(3)), False)
                      for turn in TURNS]
        for pose, free in tries:
            motion = ctx.motion.plan_to_pose(ctx.robot.state(), pose, free)
            if motion.success:
                if self._descends_from(motion):
                    return motion
                reachable = reachable or motion
            first = first or motion
        return reachable or first

    def _descends_from(self, motion: ArmMotion) -> bool:
        """Does the straight descent from where ``motion`` ends reach the grasp (in the planning
        scene, the object itself allowed: the hand closes around it)?"""
        ctx = self.ctx
        state = replace(ctx.robot.state(), q_arm=np.asarray(motion.goal, float),
                        gripper_width=self.open_width)
        scene = ctx.motion.scene
        with scene.allowing(self.params["object"]) if scene is not None else nullcontext():
            return ctx.motion.plan_cartesian(state, [0, 0, -1], APPROACH).success

    def _watch(self) -> str | None:
        """While the hand approaches, the head camera (which sees the station; the wrist
        camera mostly does not until the hand is above the object) glances: the object, or a
        neighbour of it, seen moved nearby since the approach was planned around them stops
        the arm before it meets it. A glance is compared with the beliefs, not folded into
        them: with the arm in view, a partly hidden object can pass for another."""
        ctx = self.ctx
        cameras = ctx.robot.spec.cameras
        camera = "head" if "head" in cameras else "wrist" if "wrist" in cameras else None
        if camera is None or ctx.perception is None:
            return None
        objects = ctx.perception.world_model.objects
        target = objects[self.params["object"]].position[:2]
        for d in ctx.perception.look(camera, fold=False).detections:
            if d.name not in objects:
                continue
            believed = objects[d.name].position[:2]
            moved = float(np.linalg.norm(d.position[:2] - believed))
            near = float(np.linalg.norm(believed - target)) < NEIGHBOURS
            if GLANCE_MOVED < moved < NEIGHBOURS and near:
                return (f"{d.name} has moved {moved * 1000:.0f} mm since it was perceived "
                        f"(seen by the {camera} camera while approaching)")
        return None

    def _verify(self) -> str | None:
        """Above the object, before going down to it: if the wrist camera sees it somewhere else
        than it was perceived, it has moved; if it sees nothing of its colour, it is gone (from
        here the wrist reads every tag of the bench's scenes, ``flexbt bench perceive``: not
        seeing it is news, and going down would close the jaws on nothing)."""
        ctx, name = self.ctx, self.params["object"]
        if "wrist" not in ctx.robot.spec.cameras or ctx.perception is None:
            return None
        before = ctx.perception.world_model.objects[name].position.copy()
        looked = ctx.perception.look("wrist").detections
        seen = [d for d in looked if d.name == name]
        if not seen:
            if any(d.colour == self.spec.colour for d in looked):
                return None  # something of its colour, not told apart: the descent will tell
            return (f"{name} is gone: the wrist camera above where it was perceived sees "
                    f"no {self.spec.colour} object")
        moved = float(np.linalg.norm(seen[0].position[:2] - before[:2]))
        if moved > MOVED:
            return f"{name} has moved {moved * 1000:.0f} mm since it was perceived"
        return None

    def _check_hold(self) -> str | None:
        """Something is between the fingers, about as wide as the object."""
        gap = self.ctx.robot.gripper_width()
        expect = self.jaw_width
        if gap < GRIP_LOST * expect:
            return f"the fingers closed to {gap * 1000:.0f} mm: nothing held (expected about " \
                   f"{expect * 1000:.0f} mm)"
        if gap > expect + GRIP_LOOSE:
            return f"the fingers stopped at {gap * 1000:.0f} mm: not a firm hold"
        if self.ctx.held is None:
            self._attach()
        return None

    def _attach(self) -> None:
        ctx = self.ctx
        bottom_drop = self.spec.height - self.below_top  # TCP above the object's bottom
        height = self._held_height()
        offset = np.array([0.0, 0.0, height / 2 - self.below_top])
        if np.any(self.off_centre):
            offset += self.ctx.robot.tcp_pose()[1].T @ self.off_centre  # world to TCP frame
        centre = pin.SE3(np.eye(3), offset)
        size = self.spec.size
        if self.spec.shape == "box" and (size[1] > size[0]) != self.quarter:  # turned a quarter
            size = (size[1], size[0], size[2])
        shape = (Obstacle(self.spec.name, "box", (size[0], size[1], height), (0, 0, 0))
                 if self.spec.shape == "box" else
                 Obstacle(self.spec.name, "cylinder", (size[0] / 2, height), (0, 0, 0)))
        # in the TCP frame the tool axis points down: the object's centre is along +z
        ctx.motion.checker.attach(self.spec.name, shape, ctx.robot.spec.tcp, centre,
                                  touching=jaw_geometries(ctx))
        ctx.held, ctx.held_drop = self.spec.name, bottom_drop
        ctx.held_width = ctx.robot.gripper_width()  # the hold, measured

    def _lift_height(self) -> float:
        """How far to lift: ``APPROACH``, or more (up to ``MAX_LIFT``) until the held part's
        bottom is ``LIFT_CLEARANCE`` above every perceived neighbour within ``NEIGHBOURS``: a
        box lifted 10 cm beside a cup cleared its top by 5 mm in the model, and, swinging a
        little in the fingers as the arm moved on, tipped it over (an order shift, seed 2)."""
        ctx = self.ctx
        wm = ctx.perception.world_model if ctx.perception else None
        here = ctx.robot.tcp_pose()[0]
        bottom = float(here[2]) - ctx.held_drop
        tops = [float(o.position[2]) + believed_shape(ctx, o.name).height / 2
                for o in (wm.objects.values() if wm else [])
                if o.name != ctx.held and o.name in ctx.scene.objects.objects
                and float(np.linalg.norm(o.position[:2] - here[:2])) < NEIGHBOURS]
        need = max(tops, default=-np.inf) + LIFT_CLEARANCE - bottom
        return float(min(MAX_LIFT, max(APPROACH, need)))

    def _held_height(self) -> float:
        """The held object's height for the collision model, from its top (where the fingers
        hold it) down: all of it, unless that would reach into the surface it stands on (it was
        perceived lower than it stands, tilted, say: every motion would then start in collision
        with the surface); then down to just above the surface."""
        top = float(self.ctx.robot.tcp_pose()[0][2]) + self.below_top
        bottom = top - self.spec.height
        support = self._support_top(self.ctx.perception.world_model.objects[
            self.spec.name].position, bottom)
        if support is None or bottom >= support:
            return self.spec.height
        return top - support - SUPPORT_GAP

    def _support_top(self, xy: np.ndarray, bottom: float) -> float | None:
        """The top of the cell's surface under ``xy`` that an object with its bottom at
        ``bottom`` stands on (the highest one not far above it), if any."""
        tops = [loc.center[2] for loc in self.ctx.scene.locations.values()
                if loc.kind in ("surface", "container") and loc.contains_xy(xy)
                and loc.center[2] <= bottom + SUPPORT_REACH]
        return max(tops) if tops else None

    def label(self) -> str:
        return f"grasp {self.params['object']}"

    def done(self) -> str:
        return f"holding {self.params['object']}"


SKILLS = [Grasp]
