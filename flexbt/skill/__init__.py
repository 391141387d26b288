"""The skill contract, for built-in and third-party skills alike::

    from flexbt.skill import Param, Skill, Status

A package adds skills through the ``flexbt.skills`` entry-point group: each entry names a module
whose ``SKILLS`` lists its Skill classes (flexbt's own, in the top-level ``skills/`` folder, are
registered the same way).
"""

from flexbt.motion.status import MotionStatus
from flexbt.skill.context import SkillContext, docked_tool
from flexbt.skill.skill import REQUIRED, Param, Skill, Status, blackboard_key
from flexbt.skill.steps import Steps, StepsSkill, arm_to

__all__ = ["REQUIRED", "MotionStatus", "Param", "Skill", "SkillContext", "Status", "Steps",
           "StepsSkill", "arm_to", "blackboard_key", "docked_tool"]
