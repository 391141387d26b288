"""set: write a value to the blackboard, for later skills to read as "{key}"."""

from __future__ import annotations

from flexbt.skill import Param, Skill, Status


class Set(Skill):
    """The ``set`` skill: write a value to the blackboard (later parameters read it as "{key}")."""

    NAME = "set"
    DOC = 'write a value to the blackboard (later parameters read it as "{key}")'
    PARAMS = (Param("key", str, doc="the blackboard key"),
              Param("value", str, doc="the value (a name, a location, ...)"))
    WRITES = ("key",)

    def step(self) -> Status:
        self.write(self.params["key"], self.params["value"])
        self.feedback_message = f"{self.params['key']} = {self.params['value']}"
        return Status.SUCCESS


SKILLS = [Set]
