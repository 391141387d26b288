"""say: tell the people around what the robot is doing (logged with its time)."""

from __future__ import annotations

from flexbt.skill import Param, Skill, Status


class Say(Skill):
    """The ``say`` skill: say a sentence (logged; shown in the live view and the recording)."""

    NAME = "say"
    DOC = "say a sentence (logged; shown in the live view and the recording)"
    PARAMS = (Param("text", str, doc="what to say"),)

    def step(self) -> Status:
        self.ctx.say(self.params["text"])
        self.feedback_message = self.params["text"]
        return Status.SUCCESS


SKILLS = [Say]
