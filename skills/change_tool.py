"""change_tool: dock the mounted tool in its slot on the tool stand and take another.

The robot must stand at the stand (navigate there first). The arm goes over the mounted tool's
slot, descends, opens the coupling, rises; goes over the new tool's slot, descends, closes the
coupling, rises. The motions are planned and executed like any other; the coupling is the
gripper's jaws (there is no tool body in the simulation yet), and the mounted tool is recorded in
the skill context.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from skills.manipulation import DOWN, Steps, StepsSkill
from skills.skill import Param

APPROACH = 0.12    # m above the dock for the approach and the retreat
AT_STAND = 0.15    # m: how close to the stand's base pose counts as standing there


class ChangeTool(StepsSkill):
    NAME = "change_tool"
    DOC = "dock the mounted tool at the tool stand and take another (stand at the stand first)"
    PARAMS = (Param("tool", str, doc="the tool to mount (a slot on the scene's tool stand)"),)
    TIME_LIMIT = 60.0

    def start(self) -> None:
        self.steps = None
        self.reason = ""
        ctx = self.ctx
        stand = ctx.world.scene.tools
        want = self.params["tool"]
        if stand is None:
            self.reason = f"scene '{ctx.world.scene.name}' has no tool stand"
            return
        if want not in stand.slots:
            self.reason = f"unknown tool '{want}'; tools are: {', '.join(stand.slots)}"
            return
        if ctx.held is not None:
            self.reason = f"holding {ctx.held}: put it down before changing the tool"
            return
        self.done_message = f"tool {want} mounted"
        if ctx.tool == want:
            self.done_message = f"tool {want} is already mounted"
            self.steps = Steps(ctx, [])
            return
        loc = ctx.world.scene.locations[stand.location]
        dist = loc.base_distance(ctx.robot.base_pose())
        if dist is None or dist > AT_STAND:
            self.reason = f"not at the tool stand: navigate to {stand.location} first"
            return
        z = loc.center[2] + stand.dock_height
        s = Steps(ctx, [])
        s.steps = [*self._dock(s, stand.slots[ctx.tool], z, "open", "release " + ctx.tool),
                   *self._dock(s, stand.slots[want], z, "close", "couple " + want),
                   ("home", s.move(lambda: ctx.motion.plan_to_named(ctx.robot.state(), "home"))),
                   ("mounted", lambda: self._mounted(want))]
        self.steps = s

    def _mounted(self, tool: str) -> None:
        self.ctx.tool = tool
        self.ctx.world.events.emit("log", text=f"tool changed to {tool}", level="info")

    def _dock(self, s: Steps, xy: tuple[float, float], z: float, coupling: str, label: str):
        ctx = self.ctx
        above = pin.SE3(DOWN, np.array([xy[0], xy[1], z + APPROACH]))
        gripper = ctx.robot.spec.gripper
        width = gripper.open_width if coupling == "open" else 0.0
        return [
            (f"over the {label.split()[1]} dock", s.move(
                lambda: ctx.motion.plan_to_pose(ctx.robot.state(), above, True))),
            ("descend", s.move(lambda: ctx.motion.plan_cartesian(ctx.robot.state(), [0, 0, -1],
                                                                 APPROACH))),
            (label, s.gripper(width)),
            ("rise", s.move(lambda: ctx.motion.plan_cartesian(ctx.robot.state(), [0, 0, 1],
                                                              APPROACH))),
        ]

    def label(self) -> str:
        return f"change tool to {self.params['tool']}"

    def done(self) -> str:
        return self.done_message


SKILLS = [ChangeTool]
