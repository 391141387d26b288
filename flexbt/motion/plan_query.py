"""PlanQuery: one arm motion asked for by name, joint values or TCP pose, planned (and optionally
executed) in a world: what ``flexbt plan`` prints, as a value to check before anything moves."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from flexbt.errors import FlexbtError
from flexbt.motion.frames import DOWN
from flexbt.motion.pipeline import ArmMotion, MotionPipeline
from flexbt.motion.status import MotionStatus
from flexbt.sim.world import World


def parse_floats(text: str, what: str, counts: tuple[int, ...]) -> list[float]:
    """Numbers separated by spaces or commas, as many as one of ``counts``."""
    try:
        values = [float(v) for v in text.replace(",", " ").split()]
    except ValueError:
        raise FlexbtError(f"{what} '{text}': expected numbers separated by spaces") from None
    if len(values) not in counts:
        raise FlexbtError(f"{what} '{text}': expected {' or '.join(map(str, counts))} numbers, "
                          f"got {len(values)}")
    return values


@dataclass(frozen=True)
class PlanQuery:
    """Exactly one goal: a named pose (``to``), joint values or a TCP pose ('x y z', tool
    pointing down, or 'x y z roll pitch yaw'), as typed."""

    to: str | None = None
    joints: str | None = None
    pose: str | None = None
    free_axis: bool = False
    execute: bool = False

    def __post_init__(self) -> None:
        given = [g for g in (self.to, self.joints, self.pose) if g]
        if len(given) != 1:
            raise FlexbtError("a plan query needs exactly one goal: a named pose, joint values "
                              "or a TCP pose")

    def plan(self, pipeline: MotionPipeline) -> tuple[str, ArmMotion]:
        """(what was asked, in words; the motion found or why not), from where the robot is."""
        state = pipeline.robot.state()
        spec = pipeline.model.spec
        if self.to:
            return (f"named pose '{self.to}'",
                    pipeline.plan_to_joints(state, spec.named_pose(self.to)))
        if self.joints:
            goal = np.array(parse_floats(self.joints, "--joints", (spec.arm.dof,)))
            return f"joints {goal.round(3).tolist()}", pipeline.plan_to_joints(state, goal)
        v = parse_floats(self.pose or "", "--pose", (3, 6))
        rot = DOWN if len(v) == 3 else pin.rpy.rpyToMatrix(*v[3:])
        return (f"TCP pose {v}",
                pipeline.plan_to_pose(state, pin.SE3(rot, np.array(v[:3])), self.free_axis))

    def run(self, world: World) -> tuple[dict[str, Any], bool]:
        """Plan (and execute, if asked) in ``world``: (the report ``flexbt plan --json`` prints,
        whether it was solved and, if asked, executed to the end)."""
        pipeline = MotionPipeline(world)
        query, motion = self.plan(pipeline)
        out: dict[str, Any] = {"query": query, "success": motion.success,
                               "reason": motion.reason}
        if motion.plan is not None and motion.success:
            plan = motion.plan
            out.update(planner=plan.planner, waypoints=len(plan.waypoints),
                       path_length=plan.length, plan_ms=plan.plan_ms,
                       simplify_ms=plan.simplify_ms, validate_ms=plan.validate_ms,
                       duration_s=motion.duration,
                       goal=[round(float(x), 4) for x in motion.goal])
        if self.execute and motion.success:
            executor = pipeline.executor(motion)
            executor.start()
            while executor.status == MotionStatus.RUNNING:
                world.step(10)
            out.update(executed=str(executor.status), execution_reason=executor.reason,
                       max_tracking_error=executor.max_tracking_error)
        ok = motion.success and (not self.execute or
                                 out.get("executed") == MotionStatus.SUCCEEDED)
        return out, ok
