"""change_tool: set the tool in the jaws back in its slot on the tool stand, and take another.

The robot must stand at the stand (navigate there first). The tools in the stand's slots are
bodies of the scene: to take one, the arm goes over its slot, descends around its handle, closes
the jaws (friction holds it, as any part), checks the hold and rises; to set one back, it goes over
the slot, descends until the tool stands in it, opens and rises. The robot's own jaws are the tool
it starts with. A mounted tool joins the planner's collision model.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from flexbt.events import LogEvent
from flexbt.motion.frames import DOWN
from flexbt.motion.obstacle import Obstacle
from flexbt.scene.spec import ToolSlot
from flexbt.skill import Param, Steps, StepsSkill, docked_tool

from .manipulation import jaw_geometries

APPROACH = 0.12    # m above the handle for the approach and the retreat
AT_STAND = 0.15    # m: how close to the stand's base pose counts as standing there
BELOW_TOP = 0.02   # m: the jaws close this far below the top of the handle
FORCE = 40.0       # N squeeze on the handle
TOOL_RADIUS = 0.035  # m, the collision shape of a held tool (a cylinder around the handle)
LIP = 0.015        # m at the bottom of a held tool that the collision shape leaves out


class ChangeTool(StepsSkill):
    """The ``change_tool`` skill: set the mounted tool back at the tool stand and take another
    (stand at the stand first)."""

    NAME = "change_tool"
    DOC = "set the mounted tool back at the tool stand and take another (stand at the stand first)"
    PARAMS = (Param("tool", str, doc="the tool to mount (the jaws, or one in the scene's stand)",
                    names="tool"),)
    TIME_LIMIT = 80.0

    def start(self) -> None:
        self.steps = None
        self.reason = ""
        ctx = self.ctx
        stand = ctx.scene.tools
        want = self.params["tool"]
        if stand is None:
            self.reason = f"scene '{ctx.scene.name}' has no tool stand"
            return
        if want not in stand.names:
            self.reason = f"unknown tool '{want}'; tools are: {', '.join(stand.names)}"
            return
        if ctx.held is not None:
            self.reason = f"holding {ctx.held}: put it down before changing the tool"
            return
        self.done_message = f"tool {want} mounted"
        if ctx.tool == want:
            self.done_message = f"tool {want} is already mounted"
            self.steps = Steps(ctx, [])
            return
        loc = ctx.scene.locations[stand.location]
        dist = loc.base_distance(ctx.robot.base_pose())
        if dist is None or dist > AT_STAND:
            self.reason = f"not at the tool stand: navigate to {stand.location} first"
            return
        self.surface = float(loc.center[2])
        s = Steps(ctx, [])
        if ctx.tool != stand.mounted:
            s.steps += self._set_back(s, ctx.tool, stand.slots[ctx.tool], stand.mounted)
        if want != stand.mounted:
            s.steps += self._take(s, want, stand.slots[want])
        s.steps.append(("home", s.move(lambda: ctx.motion.plan_to_named(ctx.robot.state(),
                                                                        "home"))))
        self.steps = s

    def _grip_pose(self, slot: ToolSlot, above: float) -> pin.SE3:
        z = self.surface + slot.handle_top - BELOW_TOP + above
        return pin.SE3(DOWN, np.array([slot.at[0], slot.at[1], z]))

    def _moves(self, s: Steps, slot: ToolSlot, what: str, jaws: tuple[str, object],
               after: tuple[str, object]) -> list:
        ctx = self.ctx
        return [
            (f"over the {what} slot", s.move(lambda: ctx.motion.plan_to_pose(
                ctx.robot.state(), self._grip_pose(slot, APPROACH), True))),
            ("descend", s.move(lambda: ctx.motion.plan_cartesian(ctx.robot.state(), [0, 0, -1],
                                                                 APPROACH))),
            jaws, after,
            ("rise", s.move(lambda: ctx.motion.plan_cartesian(ctx.robot.state(), [0, 0, 1],
                                                              APPROACH))),
        ]

    def _take(self, s: Steps, tool: str, slot: ToolSlot) -> list:
        open_width = min(self.ctx.robot.spec.gripper.open_width, slot.handle_diameter + 0.03)
        moves = self._moves(s, slot, tool, ("couple " + tool, s.gripper(0.0, FORCE)),
                            ("check the hold", lambda: self._mounted(tool, slot)))
        # over the slot the docked tool stops being an obstacle: the jaws go around it
        return [("open", s.gripper(open_width)), moves[0],
                ("reach " + tool, lambda: self._undock(slot.body)),
                *moves[1:]]

    def _set_back(self, s: Steps, tool: str, slot: ToolSlot, own: str) -> list:
        width = self.ctx.robot.spec.gripper.open_width
        return [*self._moves(s, slot, tool, ("release " + tool, s.gripper(width)),
                             ("dismounted", lambda: self._dismounted(tool, own))),
                ("docked", lambda: self._dock(tool))]

    def _undock(self, body: str) -> None:
        """The docked tool out of the planning scene (already out after a failed take)."""
        checker = self.ctx.motion.checker
        if any(o.name == body for o in checker.obstacles):
            checker.remove_obstacle(body)

    def _dock(self, tool: str) -> None:
        checker, docked = self.ctx.motion.checker, docked_tool(self.ctx.scene, tool)
        if not any(o.name == docked.name for o in checker.obstacles):
            checker.add_obstacle(docked)

    def _mounted(self, tool: str, slot: ToolSlot) -> str | None:
        ctx = self.ctx
        gap = ctx.robot.gripper_width()
        if abs(gap - slot.handle_diameter) > 0.008:
            return (f"the jaws closed to {gap * 1000:.0f} mm on the {tool} tool's handle "
                    f"(expected about {slot.handle_diameter * 1000:.0f} mm): not coupled")
        # in the TCP frame the tool axis points down: the tool hangs along +z. Its last
        # centimetres (the suction lip) are left out so that it can be set down on the stand
        length = slot.handle_top - LIP
        centre = pin.SE3(np.eye(3), np.array([0.0, 0.0, length / 2 - BELOW_TOP]))
        shape = Obstacle(slot.body, "cylinder", (TOOL_RADIUS, length), (0, 0, 0))
        ctx.motion.checker.attach(slot.body, shape, ctx.robot.spec.tcp, centre,
                                  touching=jaw_geometries(ctx))
        ctx.tool = tool
        ctx.events.emit(LogEvent(f"tool changed to {tool}"))
        return None

    def _dismounted(self, tool: str, own: str) -> None:
        ctx = self.ctx
        ctx.motion.checker.detach(ctx.scene.tools.slots[tool].body)
        ctx.tool = own
        ctx.events.emit(LogEvent(f"tool {tool} set back; {own} mounted"))

    def label(self) -> str:
        return f"change tool to {self.params['tool']}"

    def done(self) -> str:
        return self.done_message


SKILLS = [ChangeTool]
