"""SpeedOverride: the fraction of its planned speed a robot moves at, changed smoothly.

An industrial controller's speed override: every motion plays its planned path at ``s`` times the
planned speed (the arm's trajectory time advances at ``s``; the base's velocity limits scale with
``s``), so slowing down and stopping keep to the planned, collision-checked path (a path-keeping
category 2 stop). ``s`` itself moves along a jerk-limited profile (Ruckig, one degree of freedom:
``s`` as a velocity, its rate as an acceleration), within rate and jerk limits chosen so that the
joints stay within their own limits: see :func:`rate_limits`.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from ruckig import ControlInterface, InputParameter, Result, Ruckig, Trajectory

from flexbt.errors import FlexbtError


class SpeedOverride:
    """``s`` in [0, 1] over time: set a target, read it at any time since."""

    def __init__(self, rate: float, jerk: float) -> None:
        if rate <= 0 or jerk <= 0:
            raise FlexbtError(f"a speed override needs a positive rate and jerk, got {rate}, "
                              f"{jerk}")
        self.rate, self.jerk = float(rate), float(jerk)
        self.target = 1.0
        self.fault = ""          # set when a stop lasted too long: motions fail with it
        self.watcher: Callable[[], None] | None = None  # told when a motion starts
        # the base: how far the robot's shapes reach from its centre (m), and the point speed at
        # full override the safety layer planned for (m/s; the base never drives faster than
        # s times it: a base that sets off waits for the next decision)
        self.radius = 0.0
        self.base_speed = 0.0
        self._t0 = 0.0
        self._profile: Trajectory | None = None
        self._s0 = 1.0
        self._stops = self._stop_table()

    def _plan(self, s: float, ds: float, target: float) -> Trajectory:
        inp = InputParameter(1)
        inp.control_interface = ControlInterface.Velocity
        inp.current_position, inp.current_velocity = [0.0], [s]
        inp.current_acceleration = [ds]
        inp.target_velocity, inp.target_acceleration = [target], [0.0]
        inp.max_velocity = [1.0]
        inp.max_acceleration, inp.max_jerk = [self.rate], [self.jerk]
        traj = Trajectory(1)
        if Ruckig(1).calculate(inp, traj) not in (Result.Working, Result.Finished):
            raise FlexbtError(f"no override profile from {s:.3f} to {target:.3f}")
        return traj

    def state(self, time: float) -> tuple[float, float]:
        """``s`` and its rate at ``time``."""
        if self._profile is None:
            return self._s0, 0.0
        t = time - self._t0
        if t >= self._profile.duration:
            return self.target, 0.0
        _, v, a = self._profile.at_time(max(t, 0.0))
        return float(np.clip(v[0], 0.0, 1.0)), float(a[0])

    def settled(self, time: float) -> bool:
        return self._profile is None or time - self._t0 >= self._profile.duration

    def set_target(self, target: float, time: float) -> None:
        """Head for ``target`` from wherever ``s`` is at ``time``."""
        target = float(np.clip(target, 0.0, 1.0))
        if abs(target - self.target) < 1e-9:
            return
        s, ds = self.state(time)
        self.target, self._t0, self._s0 = target, time, s
        self._profile = self._plan(s, ds, target)

    def settle(self, time: float) -> None:
        """Be at the target now (a robot standing still when it is set)."""
        self._profile, self._s0, self._t0 = None, self.target, time

    def values(self, times: np.ndarray) -> np.ndarray:
        """``s`` at each of ``times`` (at or after the last target's time)."""
        times = np.asarray(times, float)
        if self._profile is None or times[0] - self._t0 >= self._profile.duration:
            return np.full(len(times), self.target if self._profile else self._s0)
        return np.array([self.state(float(t))[0] for t in times])

    # --- stopping ------------------------------------------------------------------------------
    def _stop_table(self) -> np.ndarray:
        """Rows of (s, time to stop, trajectory time covered while stopping) from rest rate."""
        rows = []
        for s in np.linspace(0.0, 1.0, 51):
            if s == 0:
                rows.append((0.0, 0.0, 0.0))
                continue
            traj = self._plan(float(s), 0.0, 0.0)
            rows.append((s, traj.duration, float(traj.at_time(traj.duration)[0][0])))
        return np.array(rows)

    def stop(self, s: float) -> tuple[float, float]:
        """From ``s``: the time a stop takes and the trajectory time it covers (a planned
        motion's points each move at most that times their planned top speed)."""
        s = float(np.clip(s, 0.0, 1.0))
        return (float(np.interp(s, self._stops[:, 0], self._stops[:, 1])),
                float(np.interp(s, self._stops[:, 0], self._stops[:, 2])))


def rate_limits(velocity: np.ndarray, acceleration: np.ndarray, jerk: np.ndarray,
                velocity_scaling: float, acceleration_scaling: float) -> tuple[float, float]:
    """The override's rate and jerk for an arm whose trajectories use ``velocity_scaling`` of
    its joint velocity limits and ``acceleration_scaling`` of the rest.

    A joint's acceleration under a changing override is ``q'' s^2 + q' ds/dt``: with ``q''`` at
    most ``acceleration_scaling * A`` and ``q'`` at most ``velocity_scaling * V``, the rate may use
    what is left, ``(1 - acceleration_scaling) * A / (velocity_scaling * V)``, the tightest joint's.
    The override's jerk is bounded the same way from the jerk limits.
    """
    spare = 1.0 - acceleration_scaling
    if spare <= 0:
        raise FlexbtError("a speed override needs trajectories planned below the acceleration "
                          "limits (acceleration_scaling < 1) to slow them down within limits")
    v = np.asarray(velocity) * velocity_scaling
    rate = float(np.min(spare * np.asarray(acceleration) / v))
    jerk = float(np.min(spare * np.asarray(jerk) / v)) / 3.0  # three terms share the jerk
    return rate, jerk
