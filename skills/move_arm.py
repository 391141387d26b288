"""move_arm, home, stow: the arm to a named pose, planned around the scene and executed."""

from __future__ import annotations

from typing import ClassVar

from flexbt.motion.executor import TrajectoryExecutor
from flexbt.skill import MotionStatus, Param, Skill, Status, arm_to


class MoveArm(Skill):
    """The ``move_arm`` skill: move the arm to a named pose (home, stow, ready, look, ...)."""

    NAME = "move_arm"
    DOC = "move the arm to a named pose (home, stow, ready, look, ...)"
    PARAMS = (Param("pose", str, doc="a named pose of the robot", names="pose"),)
    POSE: ClassVar[str] = ""  # fixed pose of the named variants (home, stow)
    TIME_LIMIT = 30.0

    def start(self) -> None:
        self.executor: TrajectoryExecutor | None = None
        pose = self.POSE or self.params["pose"]
        self.executor, self.reason = arm_to(self.ctx, pose)
        if self.executor is not None:
            duration = self.executor.trajectory.duration
            self.feedback_message = f"moving to '{pose}' ({duration:.1f} s)"

    def step(self) -> Status:
        if self.executor is None:
            return self.fail(self.reason)
        if self.executor.status == MotionStatus.RUNNING:
            return Status.RUNNING
        if self.executor.status == MotionStatus.SUCCEEDED:
            return Status.SUCCESS
        return self.fail(self.executor.reason)

    def cancel(self) -> None:
        if getattr(self, "executor", None) is not None:
            self.executor.halt("cancelled")


class Home(MoveArm):
    """The ``home`` skill: move the arm to its home pose."""

    NAME = "home"
    DOC = "move the arm to its home pose"
    PARAMS = ()
    POSE = "home"


class Stow(MoveArm):
    """The ``stow`` skill: fold the arm inside the footprint, for driving."""

    NAME = "stow"
    DOC = "fold the arm inside the footprint, for driving"
    PARAMS = ()
    POSE = "stow"


SKILLS = [MoveArm, Home, Stow]
