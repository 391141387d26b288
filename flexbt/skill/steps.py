"""Steps and StepsSkill: a skill as a chain of non-blocking steps (arm motions, gripper waits,
checks), and ``arm_to``, the start of a motion to a named pose.

A step is a callable run once per tick until it is over: it returns ``MotionStatus.RUNNING``
while it goes on, ``None`` when it is done, or the reason it failed (a ``str``).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from flexbt.motion.executor import TrajectoryExecutor
from flexbt.motion.pipeline import ArmMotion
from flexbt.motion.status import MotionStatus
from flexbt.skill.context import SkillContext
from flexbt.skill.skill import Skill, Status

Step = Callable[[], "MotionStatus | str | None"]
GRIP_SETTLE = 0.05                 # s the fingers must stay still to count as closed
GRIP_STILL = 2e-4                  # m: "still" (contact jitter is smaller than this)
GRIP_MAX_WAIT = 1.5                # s: then the hold check decides
WATCH_PERIOD = 0.3                 # s between a watched motion's checks (each renders a camera)


def arm_to(ctx: SkillContext, pose: str, tolerance: float = -1.0
           ) -> tuple[TrajectoryExecutor | None, str]:
    """Start moving the arm to a named pose: (executor, "") or (None, reason); (None, "") when
    the arm is already within ``tolerance`` rad of it (a negative tolerance always moves)."""
    target = ctx.robot.spec.named_poses.get(pose)
    if target is None:
        return None, (f"unknown pose '{pose}'; poses are: "
                      f"{', '.join(sorted(ctx.robot.spec.named_poses))}")
    if tolerance >= 0 and np.max(np.abs(ctx.robot.arm_q() - target)) <= tolerance:
        return None, ""
    motion = ctx.motion.plan_to_named(ctx.robot.state(), pose)
    if not motion.success:
        return None, f"no motion to '{pose}': {motion.reason}"
    executor = ctx.motion.executor(motion)
    executor.start()
    return executor, ""


class Steps:
    """A chain of named non-blocking steps, run in order; ``reason`` says why one failed."""

    def __init__(self, ctx: SkillContext, steps: list[tuple[str, Step]]):
        self.ctx = ctx
        self.reason = ""
        self.steps = steps
        self.index = 0
        self.executor: TrajectoryExecutor | None = None
        self.wait_until = 0.0
        self.last_width = -1.0
        self.still_since = 0.0
        self.started_at = 0.0

    @property
    def name(self) -> str:
        return self.steps[min(self.index, len(self.steps) - 1)][0]

    def run(self) -> MotionStatus:
        """RUNNING, SUCCEEDED when all are done, or FAILED with the reason in ``reason``."""
        while self.index < len(self.steps):
            outcome = self.steps[self.index][1]()
            if outcome == MotionStatus.RUNNING:
                return MotionStatus.RUNNING
            if outcome is not None:
                self.reason = f"{self.name}: {outcome}"
                return MotionStatus.FAILED
            self.index += 1
        return MotionStatus.SUCCEEDED

    # --- building blocks ----------------------------------------------------------------------
    def move(self, plan: Callable[[], ArmMotion], guard: float | None = None,
             watch: Callable[[], str | None] | None = None,
             unplanned: Callable[[str], MotionStatus | str] | None = None) -> Step:
        """Plan when first reached (from the state then), then wait for the execution. With
        ``guard`` (N) and a wrist force/torque sensor, a push at the wrist beyond it (from its
        reading when the motion starts) stops the arm and ends the step: a guarded move, done
        on contact or at its end. ``watch``, called every ``WATCH_PERIOD`` s while the arm
        moves, returns why to stop (something seen to have changed): the arm halts within its
        limits and the step fails with that reason. ``unplanned``, given why the plan failed,
        says what the step returns instead of that reason (RUNNING: the skill goes on another
        way)."""
        started = [False]
        watched = [0.0]

        def step() -> MotionStatus | str | None:
            if not started[0]:
                motion = plan()
                if not motion.success:
                    return motion.reason if unplanned is None else unplanned(motion.reason)
                self.executor = self.ctx.motion.executor(motion)
                if guard is not None and self.ctx.robot.wrist_force() is not None:
                    self.executor.guard(guard)
                self.executor.start()
                started[0] = True
                watched[0] = self.ctx.time
            if self.executor.status == MotionStatus.RUNNING:
                if watch is not None and self.ctx.time - watched[0] >= WATCH_PERIOD:
                    watched[0] = self.ctx.time
                    problem = watch()
                    if problem:
                        self.executor.halt(problem)
                return MotionStatus.RUNNING
            if self.executor.status == MotionStatus.HALTED and self.executor.touched:
                self.executor = None
                return None  # stopped on contact: what a guarded move is for
            if self.executor.status != MotionStatus.SUCCEEDED:
                return self.executor.reason
            self.executor = None
            return None

        return step

    def gripper(self, width: float, force: float | None = None) -> Step:
        """Command the jaws, then wait until they stop moving."""
        started = [False]

        def step() -> MotionStatus | None:
            robot = self.ctx.robot
            if not started[0]:
                robot.set_gripper(width, force)
                started[0] = True
                self.wait_until = self.ctx.time + 0.15
                self.started_at = self.ctx.time
                self.last_width, self.still_since = -1.0, self.ctx.time
                return MotionStatus.RUNNING
            now, w = self.ctx.time, robot.gripper_width()
            if abs(w - self.last_width) > GRIP_STILL:
                self.last_width, self.still_since = w, now
            if now - self.started_at > GRIP_MAX_WAIT:
                return None
            if now < self.wait_until or now - self.still_since < GRIP_SETTLE:
                return MotionStatus.RUNNING
            return None

        return step

    def halt(self) -> None:
        if self.executor is not None:
            self.executor.halt("cancelled")


class StepsSkill(Skill):
    """A skill whose ``start`` builds ``self.steps`` (or sets ``self.reason`` to refuse)."""

    steps: Steps | None = None
    reason: str = ""

    def label(self) -> str:
        return self.NAME

    def done(self) -> str:
        return "done"

    def step(self) -> Status:
        if self.steps is None or self.reason:
            return self.fail(self.reason)
        outcome = self.steps.run()
        if outcome == MotionStatus.RUNNING:
            self.feedback_message = f"{self.label()}: {self.steps.name}"
            return Status.RUNNING
        if outcome == MotionStatus.FAILED:
            return self.fail(self.steps.reason)
        self.feedback_message = self.done()
        return Status.SUCCESS

    def cancel(self) -> None:
        if self.steps is not None:
            self.steps.halt()
