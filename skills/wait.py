"""wait: let simulated time pass."""

from __future__ import annotations

from flexbt.skill import Param, Skill, Status


class Wait(Skill):
    """The ``wait`` skill: wait for a number of seconds (simulated time)."""

    NAME = "wait"
    DOC = "wait for a number of seconds (simulated time)"
    PARAMS = (Param("seconds", float, 1.0, "how long"),)

    def step(self) -> Status:
        return Status.SUCCESS if self.elapsed() >= self.params["seconds"] else Status.RUNNING


SKILLS = [Wait]
