"""The protective separation distance of ISO/TS 15066 speed and separation monitoring.

``S_p = S_h + S_r + S_s + C + Z_d + Z_r``: the person's approach while the robot reacts and stops
(``S_h = v_h (T_r + T_s)``), the robot's travel while it reacts (``S_r = v_r T_r``) and while it
stops (``S_s``, measured), the intrusion distance (``C``, ISO 13855: how far a body part reaches
past where the sensor detects the person), and the position uncertainties of person and robot.
"""

from __future__ import annotations

from dataclasses import dataclass

from flexbt.errors import FlexbtError

HUMAN_SPEED = 1.6  # m/s, ISO 13855's approach speed for S_h


def intrusion_distance(height: float) -> float:
    """ISO 13855's ``C`` for a horizontal protective field at ``height`` (m): 1200 mm - 0.4 H,
    at least 850 mm (an arm reaching over a field that detects legs)."""
    if height < 0:
        raise FlexbtError(f"a scan plane's height must be >= 0 m, got {height}")
    return max(0.85, 1.2 - 0.4 * height)


@dataclass(frozen=True)
class SeparationParams:
    """The terms of S_p that do not depend on how fast the robot moves."""

    reaction_time: float             # T_r, s: sensor response plus processing
    intrusion: float                 # C, m
    sensor_uncertainty: float        # Z_d, m
    robot_uncertainty: float = 0.02  # Z_r, m: the robot's position measurement
    human_speed: float = HUMAN_SPEED

    def __post_init__(self) -> None:
        for name in ("reaction_time", "intrusion", "sensor_uncertainty", "robot_uncertainty",
                     "human_speed"):
            if getattr(self, name) < 0:
                raise FlexbtError(f"separation term {name} must be >= 0, got "
                                  f"{getattr(self, name)}")

    def distance(self, robot_speed: float, stop_time: float, stop_distance: float) -> float:
        """S_p for a robot moving at ``robot_speed`` toward the person, which stops in
        ``stop_time`` over ``stop_distance``."""
        s_h = self.human_speed * (self.reaction_time + stop_time)
        s_r = robot_speed * self.reaction_time
        return (s_h + s_r + stop_distance + self.intrusion + self.sensor_uncertainty +
                self.robot_uncertainty)

    def terms(self, robot_speed: float, stop_time: float, stop_distance: float
              ) -> dict[str, float]:
        """Each term of S_p, for the record and the docs."""
        return {"S_h": self.human_speed * (self.reaction_time + stop_time),
                "S_r": robot_speed * self.reaction_time, "S_s": stop_distance,
                "C": self.intrusion, "Z_d": self.sensor_uncertainty,
                "Z_r": self.robot_uncertainty}
