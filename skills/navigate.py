"""navigate: drive the base to a named location, or to where the arm reaches an object."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from flexbt.fleet.drive import FleetDrive
from flexbt.motion.frames import DOWN
from flexbt.skill import MotionStatus, Param, Skill, Status, arm_to

_STOWED = 0.05  # rad: the arm counts as stowed this close to its stow pose
_ON_MARGIN = 0.05  # m: an object this far past a surface's edge still stands on it


class Navigate(Skill):
    """The ``navigate`` skill: drive to a location (station_a, tray, ...) or near a perceived
    object."""

    NAME = "navigate"
    DOC = "drive to a location (station_a, tray, ...) or near a perceived object"
    PARAMS = (Param("to", str, doc="a location or a perceived object's name",
                    names="destination"),)
    TIME_LIMIT = 90.0

    def start(self) -> None:
        self.arm = self.base = None
        self.reason = ""
        self.stays = self.ctx.robot.spec.base is None
        if self.stays:  # a fixed arm: there already, or never
            self.reason = self._out_of_reach(self.params["to"])
            if not self.reason:
                self.feedback_message = f"works at {self.params['to']} from where it stands"
            return
        goal = self._goal()
        if goal is None:
            return
        self.goal = goal
        poses = self.ctx.robot.spec.named_poses
        # drive with the arm folded; with a load, high and tool down so that it stays upright
        pose = "carry" if self.ctx.held and "carry" in poses else "stow"
        if pose in poses:
            self.arm, reason = arm_to(self.ctx, pose, _STOWED)
            if reason:
                self.reason = f"cannot stow the arm for driving: {reason}"
                return
        if self.arm is not None:
            self.feedback_message = "stowing the arm"
        else:
            self._drive()

    def _goal(self) -> np.ndarray | None:
        target = self.params["to"]
        scene = self.ctx.scene
        if target in scene.locations:
            pose = scene.locations[target].base_pose
            if pose is None:
                self.reason = f"location '{target}' has no base pose to drive to"
                return None
            return np.array(pose)
        wm = self.ctx.perception.world_model if self.ctx.perception else None
        if wm is not None and target in wm.objects:
            est = wm.objects[target]
            grasp = pin.SE3(DOWN, est.position + np.array([0.0, 0.0, 0.1]))
            placement = self.ctx.motion.place_for(self.ctx.robot.state(), grasp)
            if not placement.success:
                self.reason = f"no place to stand near '{target}': {placement.reason}"
                return None
            return placement.base_pose
        known = sorted(scene.locations) + (sorted(wm.objects) if wm else [])
        self.reason = f"unknown destination '{target}'; locations and perceived objects are: " \
                      f"{', '.join(known)}"
        return None

    def _drive(self) -> None:
        if self.ctx.fleet is not None:
            self._fleet_drive()
            self._last_step = self.ctx.time
            return
        plan = self.ctx.motion.plan_base(self.ctx.robot.state(), self.goal)
        if not plan.success:
            self.reason = plan.reason
            return
        self.base = self.ctx.motion.follower(plan)
        self.base.start()
        self.feedback_message = f"driving to {self.params['to']} ({plan.length:.2f} m)"

    def _fleet_drive(self) -> None:
        """Among other robots: the destination's place asked for, the way claimed (see
        :class:`~flexbt.fleet.drive.FleetDrive`)."""
        target = self.params["to"]
        loc = self.ctx.scene.locations.get(target)
        resource = target if loc is not None and loc.is_resource else None
        self.base = FleetDrive(self.ctx.fleet, self.ctx.robot, self.ctx.motion, self.goal,
                               target, resource, release_others=loc is not None)

    def _out_of_reach(self, target: str) -> str:
        """Why a fixed-base arm cannot work at ``target`` from where it stands ("" where it
        can): a location its config's ``mount.reaches`` names, or a perceived object on one."""
        spec, scene = self.ctx.robot.spec, self.ctx.scene
        reaches = spec.mount.reaches if spec.mount is not None else ()
        where = (f"robot '{spec.name}' has a fixed base and works only at {', '.join(reaches)}"
                 if reaches else f"robot '{spec.name}' has a fixed base and its config names "
                 "no location it reaches (mount.reaches)")
        if target in scene.locations:
            return "" if target in reaches else f"{where}, not at '{target}'"
        wm = self.ctx.perception.world_model if self.ctx.perception else None
        if wm is not None and target in wm.objects:
            xy = wm.objects[target].position[:2]
            if any(scene.locations[r].contains_xy(xy, _ON_MARGIN) for r in reaches):
                return ""
            return f"{where}; '{target}' at ({xy[0]:.2f}, {xy[1]:.2f}) is on none of them"
        known = sorted(scene.locations) + (sorted(wm.objects) if wm else [])
        return f"unknown destination '{target}'; locations and perceived objects are: " \
               f"{', '.join(known)}"

    def step(self) -> Status:
        if self.stays:
            return self.fail(self.reason) if self.reason else Status.SUCCESS
        if isinstance(self.base, FleetDrive):
            return self._fleet_step()
        if self.arm is not None:
            if self.arm.status == MotionStatus.RUNNING:
                return Status.RUNNING
            if self.arm.status != MotionStatus.SUCCEEDED:
                return self.fail(f"stowing the arm failed: {self.arm.reason}")
            self.arm = None
            self._drive()
        if self.base is None:
            return self.fail(self.reason)
        if self.base.status == MotionStatus.RUNNING:
            return Status.RUNNING
        if self.base.status == MotionStatus.SUCCEEDED:
            return Status.SUCCESS
        return self.fail(self.base.reason)

    def _fleet_step(self) -> Status:
        now = self.ctx.time
        if self.base.waiting:  # waiting for others is outside the skill's time limit
            self.waited += now - self._last_step
        self._last_step = now
        status = self.base.step()
        self.feedback_message = self.base.feedback
        if status == MotionStatus.RUNNING:
            return Status.RUNNING
        return Status.SUCCESS if status == MotionStatus.SUCCEEDED else self.fail(self.base.reason)

    def cancel(self) -> None:
        if getattr(self, "arm", None) is not None:
            self.arm.halt("cancelled")
        if getattr(self, "base", None) is not None:
            self.base.halt("cancelled")


SKILLS = [Navigate]
