"""SpeedOverride: the fraction of its planned speed a robot moves at, changed smoothly.

An industrial controller's speed override: every motion plays its planned path at ``s`` times the
planned speed (the arm's trajectory time advances at ``s``; the base's velocity limits scale with
``s``), so slowing down and stopping keep to the planned, collision-checked path (a path-keeping
category 2 stop). ``s`` itself moves along a jerk-limited profile (Ruckig, one degree of freedom:
``s`` as a velocity, its rate as an acceleration), within rate and jerk limits chosen so that the
joints stay within their own limits: see :func:`rate_limits`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from ruckig import ControlInterface, InputParameter, Result, Ruckig, Trajectory

from flexbt.errors import FlexbtError

_SAMPLE = 0.005  # s between the samples of the stop profiles the base's stops are reckoned on
_STANDING = 1e-3  # m/s (rad/s) of a base axis that is as good as standing


@dataclass(frozen=True)
class BaseStop:
    """How the base stops from each override of the stop table, as it drives now."""

    speed: float            # its top point speed at full override, as it is told to drive (m/s)
    times: np.ndarray       # s to standstill, from each override of the table
    distances: np.ndarray   # m its farthest point travels meanwhile


class SpeedOverride:
    """``s`` in [0, 1] over time: set a target, read it at any time since."""

    ROWS = 51  # overrides the stop table is reckoned at, 0 to 1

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
        self._profiles = self._stop_profiles()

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
        for s in np.linspace(0.0, 1.0, self.ROWS):
            if s == 0:
                rows.append((0.0, 0.0, 0.0))
                continue
            traj = self._plan(float(s), 0.0, 0.0)
            rows.append((s, traj.duration, float(traj.at_time(traj.duration)[0][0])))
        return np.array(rows)

    def _stop_profiles(self) -> np.ndarray:
        """``s`` along each stop of the table (rows), sampled every ``_SAMPLE`` s, 0 once
        stopped."""
        n = math.ceil(float(self._stops[:, 1].max()) / _SAMPLE) + 2
        out = np.zeros((len(self._stops), n))
        for i, s in enumerate(self._stops[1:, 0], start=1):
            traj = self._plan(float(s), 0.0, 0.0)
            for k in range(n):
                t = k * _SAMPLE
                if t >= traj.duration:
                    break
                out[i, k] = max(0.0, traj.at_time(t)[1][0])
        return out

    def base_stop(self, start: np.ndarray, want: np.ndarray, accel: np.ndarray,
                  radius: float, lag: np.ndarray) -> BaseStop:
        """The base's stops from each override of the table, the base moving there as it
        would under that override: at ``start`` (world-frame x, y, yaw rates, its ramp's now)
        or toward ``want`` (the twist it is told, at full override), whichever is faster, its
        ramp capping every point within ``radius`` at ``s`` times ``base_speed``; each axis's
        ramp slows at most ``accel``, and its servo follows the ramp ``lag`` s behind (a
        velocity servo's time constant, inertia over gain).

        Each axis's ramp follows its capped target ``x(t)`` within its rate, so its speed is at
        most ``max over t' <= t of (x(t') - a (t - t'))``: the stop begins as soon as the
        falling cap meets the speed the base has, not once the override is down."""
        start, want = np.abs(np.asarray(start, float)), np.abs(np.asarray(want, float))
        accel, lag = np.asarray(accel, float), np.asarray(lag, float)
        start = np.where(start < _STANDING, 0.0, start)  # the ramp's last steps to rest
        told = float(np.hypot(want[0], want[1]) + radius * want[2])
        rows = len(self._stops)
        if not (told > 0 or start.any()):
            return BaseStop(0.0, np.zeros(rows), np.zeros(rows))
        cap = self._profiles * self.base_speed
        share = np.minimum(1.0, cap / told) if told > 0 else np.zeros_like(cap)
        x = share[:, :, None] * want[None, None, :]          # rows x samples x axes
        # still faster than it is told (slowing to arrive): as fast as the row's cap lets it
        fast = float(np.hypot(start[0], start[1]) + radius * start[2])
        if fast > 0:
            held = np.minimum(1.0, self._profiles[:, 0] * self.base_speed / fast)
            x[:, 0, :] = np.maximum(x[:, 0, :], held[:, None] * start[None, :])
        tau = np.arange(x.shape[1])[:, None] * _SAMPLE
        m = np.maximum.accumulate(x + accel * tau, axis=1)
        y = np.maximum(0.0, m - accel * tau)
        last = m[:, -1, :] - accel * tau[-1]                  # speed left when the cap is 0
        tail = np.maximum(0.0, last)
        moving = y > 0  # a prefix: once at rest, the cap keeps it there
        times = np.where(tail > 0, m[:, -1, :] / accel, moving.sum(axis=1) * _SAMPLE)
        # a first-order servo runs on its lag's worth of the speed, and settles in two lags
        dist = y.sum(axis=1) * _SAMPLE + tail ** 2 / (2 * accel) + x[:, 0, :] * lag
        times = times + np.where(x[:, 0, :] > 0, 2 * lag, 0.0)
        far = np.hypot(dist[:, 0], dist[:, 1]) + radius * dist[:, 2]
        # a sample's worth more of time and travel: the samples, and reading between rows
        top = np.hypot(x[:, 0, 0], x[:, 0, 1]) + radius * x[:, 0, 2]
        return BaseStop(told, times.max(axis=1) + 2 * _SAMPLE, far + top * _SAMPLE)

    def base_at(self, stop: BaseStop, s: float) -> tuple[float, float, float]:
        """At override ``s``: the base's top point speed, its stopping time and distance."""
        speed = stop.speed * min(1.0, s * self.base_speed / stop.speed) if stop.speed else 0.0
        grid = self._stops[:, 0]
        return (speed, float(np.interp(s, grid, stop.times)),
                float(np.interp(s, grid, stop.distances)))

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
