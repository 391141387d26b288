"""MotionStatus: the one vocabulary of anything that moves over several ticks (an arm
trajectory, a base path, a skill's chain of steps)."""

from __future__ import annotations

from enum import StrEnum


class MotionStatus(StrEnum):
    """Where a motion is; a ``str`` so that reports and recordings print its value."""

    RUNNING = "running"
    SUCCEEDED = "succeeded"
    FAILED = "failed"
    HALTED = "halted"
