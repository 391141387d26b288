"""SafetyOptions: how a cell's safety layer is set up, and its ``safety:`` section in a mission."""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

from flexbt.config import Section
from flexbt.errors import FlexbtError, UnknownNameError
from flexbt.sim.scanner import ScannerOptions

MODES = ("ssm", "stop_only", "off")


@dataclass(frozen=True)
class SafetyOptions:
    """How the cell's safety layer is set up (one set for every robot)."""

    mode: str = "ssm"              # ssm, stop_only (the baseline), off
    reduced_speed: float = 0.25    # m/s, ISO 10218-1: every point of the robot
    tracking_margin: float = 0.05  # under the reduced speed the plan aims: servos overshoot it
    processing_time: float = 0.02  # s from a reading to the override changing (one tick)
    robot_uncertainty: float = 0.02  # Z_r, m
    resume_margin: float = 0.1     # m more than S_p before speeding up again
    resume_delay: float = 0.25     # s the room must last before speeding up again
    intrusion_hold: float = 1.0    # s a person no longer seen is kept, nearing at 1.6 m/s
    max_stop: float = 60.0         # s a motion may wait in a protective stop, then it fails
    status_period: float = 0.2     # s between status records
    scanner: ScannerOptions = field(default_factory=ScannerOptions)

    def __post_init__(self) -> None:
        if self.mode not in MODES:
            raise UnknownNameError("safety mode", self.mode, MODES)
        for name in ("reduced_speed", "resume_delay", "intrusion_hold", "max_stop",
                     "status_period"):
            if getattr(self, name) <= 0:
                raise FlexbtError(f"safety option {name} must be positive, got "
                                  f"{getattr(self, name)}")
        if not 0 <= self.tracking_margin < 1:
            raise FlexbtError(f"safety option tracking_margin must be in [0, 1), got "
                              f"{self.tracking_margin}")


def read_safety(raw: Any, source: str) -> SafetyOptions:
    """``safety: {mode: ssm|stop_only|off, max_stop: s, reduced_speed: m/s, resume_delay: s}``."""
    sec = Section(raw, "safety", source)
    sec.check_keys(("mode", "max_stop", "reduced_speed", "resume_delay"))
    mode = sec.str("mode", "ssm")
    if mode not in MODES:
        raise sec.error("mode", str(UnknownNameError("safety mode", mode, MODES)))
    base = SafetyOptions(mode=mode)
    try:
        return replace(base, max_stop=sec.number("max_stop", base.max_stop),
                       reduced_speed=sec.number("reduced_speed", base.reduced_speed),
                       resume_delay=sec.number("resume_delay", base.resume_delay))
    except FlexbtError as exc:
        raise sec.error("max_stop", str(exc)) from None
