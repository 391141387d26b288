"""move_arm, home, stow: the arm to a named pose, planned around the scene and executed."""

from __future__ import annotations

from flexbt.motion.executor import RUNNING, SUCCEEDED, TrajectoryExecutor
from skills.skill import Param, Skill, Status


class MoveArm(Skill):
    NAME = "move_arm"
    DOC = "move the arm to a named pose (home, stow, ready, look, ...)"
    PARAMS = (Param("pose", str, doc="a named pose of the robot"),)
    TIME_LIMIT = 30.0

    def start(self) -> None:
        self.executor: TrajectoryExecutor | None = None
        self.reason = ""
        pose = self.params["pose"]
        spec = self.ctx.robot.spec
        if pose not in spec.named_poses:
            self.reason = (f"unknown pose '{pose}'; poses are: "
                           f"{', '.join(sorted(spec.named_poses))}")
            return
        motion = self.ctx.motion.plan_to_named(self.ctx.robot.state(), pose)
        if not motion.success:
            self.reason = f"no motion to '{pose}': {motion.reason}"
            return
        self.executor = self.ctx.motion.executor(motion)
        self.executor.start()
        self.feedback_message = f"moving to '{pose}' ({motion.duration:.1f} s)"

    def step(self) -> Status:
        if self.executor is None:
            return self.fail(self.reason)
        if self.executor.status == RUNNING:
            return Status.RUNNING
        if self.executor.status == SUCCEEDED:
            return Status.SUCCESS
        return self.fail(self.executor.reason)

    def cancel(self) -> None:
        if getattr(self, "executor", None) is not None:
            self.executor.halt("cancelled")


class Home(MoveArm):
    NAME = "home"
    DOC = "move the arm to its home pose"
    PARAMS = ()

    def __init__(self, name: str | None = None, **params: object) -> None:
        super().__init__(name, **params)
        self.params["pose"] = "home"


class Stow(MoveArm):
    NAME = "stow"
    DOC = "fold the arm inside the footprint, for driving"
    PARAMS = ()

    def __init__(self, name: str | None = None, **params: object) -> None:
        super().__init__(name, **params)
        self.params["pose"] = "stow"


SKILLS = [MoveArm, Home, Stow]
