"""Jerk-limited time parameterization of joint paths, through Ruckig.

Ruckig's community edition times one segment at a time (no offline waypoints), so a path is timed
segment by segment with non-zero velocities at the waypoints where the path turns gently, and a
stop where it turns sharply. A segment with boundary velocities may leave the straight line between
its waypoints: it is checked against the joint position limits (Ruckig's extrema) and, when a
validity function is given, densely for collisions; if it fails either, it is replaced by a
stop-to-stop segment (which, phase-synchronized, stays on the line).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from ruckig import InputParameter, Result, Ruckig, Synchronization, Trajectory

from flexbt.errors import FlexbtError

CONTAINS_STEP = 0.005  # s between samples of a segment checked against the position limits
REDUCED_SPEED = 0.25  # m/s, ISO 10218-1's reduced speed, for every point of the robot


@dataclass(frozen=True)
class TrajectoryOptions:
    """Time parameterisation with Ruckig: waypoint blending and its limits."""

    velocity_scaling: float = 1.0
    acceleration_scaling: float = 1.0
    collaborative: bool = False
    link_speed_limit: float = REDUCED_SPEED  # collaborative: no point of the arm faster
    blend: bool = True            # pass through waypoints without stopping where it is safe
    check_step: float = 0.01      # rad, dense check of blended segments

    def __post_init__(self) -> None:
        for name in ("velocity_scaling", "acceleration_scaling"):
            v = getattr(self, name)
            if not 0 < v <= 1:
                raise FlexbtError(f"trajectory option {name} must be in (0, 1], got {v}")
        if self.link_speed_limit <= 0 or self.check_step <= 0:
            raise FlexbtError("trajectory options link_speed_limit and check_step must be positive")


@dataclass(frozen=True)
class Limits:
    """An arm's joint position, velocity, acceleration and jerk limits."""

    velocity: np.ndarray
    acceleration: np.ndarray
    jerk: np.ndarray
    lower: np.ndarray | None = None   # joint position limits, where the path must stay within
    upper: np.ndarray | None = None

    def contains(self, traj: Trajectory) -> bool:
        """Does a segment stay inside the position limits? Sampled every ``CONTAINS_STEP`` s,
        each sample allowed only what stays inside once the most the path can pass it between
        samples is added: at an extremum the velocity is zero, so within half a step of a
        sample the path passes it by at most half the acceleration limit times that half-step
        squared. (Ruckig's own extrema are sometimes wrong in its community edition,
        pantor/ruckig#215: one said 0.0095 past a waypoint where the path went 0.0107.)"""
        if self.lower is None or self.upper is None:
            return True
        n = max(2, math.ceil(traj.duration / CONTAINS_STEP) + 1)
        half = traj.duration / (n - 1) / 2
        rise = 0.5 * np.asarray(self.acceleration) * half**2
        q = np.array([traj.at_time(t)[0] for t in np.linspace(0.0, traj.duration, n).tolist()])
        return bool(np.all(q.max(axis=0) + rise <= self.upper + 1e-9)
                    and np.all(q.min(axis=0) - rise >= self.lower - 1e-9))


class JointTrajectory:
    """A timed joint trajectory: Ruckig segments, optionally stretched in time by ``scale``."""

    def __init__(self, segments: list[Trajectory], waypoints: np.ndarray, scale: float = 1.0
                 ) -> None:
        self.segments = segments
        self.waypoints = waypoints
        self.scale = scale
        self._starts = np.concatenate([[0.0], np.cumsum([s.duration for s in segments])])

    @property
    def duration(self) -> float:
        return float(self._starts[-1] * self.scale)

    @property
    def dof(self) -> int:
        return self.waypoints.shape[1]

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position, velocity and acceleration at time ``t`` (clamped to the trajectory)."""
        q, dq, ddq = self.sample_many(np.array([t]))
        return q[0], dq[0], ddq[0]

    def sample_many(self, times: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`sample` at each of ``times``: arrays of shape (len(times), dof)."""
        times = np.asarray(times, float)
        if not self.segments:
            z = np.zeros((len(times), self.dof))
            return np.tile(self.waypoints[-1], (len(times), 1)), z, z.copy()
        u = np.clip(times / self.scale, 0.0, self._starts[-1])
        ks = np.minimum(np.searchsorted(self._starts, u, side="right") - 1,
                        len(self.segments) - 1)
        local = (u - self._starts[ks]).tolist()
        rows = [self.segments[k].at_time(t) for k, t in zip(ks.tolist(), local, strict=True)]
        q, dq, ddq = (np.array([r[i] for r in rows]) for i in range(3))
        return q, dq / self.scale, ddq / self.scale**2

    def times(self, dt: float) -> np.ndarray:
        return np.append(np.arange(0.0, self.duration, dt), self.duration)

    def stretched(self, factor: float) -> JointTrajectory:
        """The same path, ``factor`` times slower (every derivative bound still holds)."""
        return JointTrajectory(self.segments, self.waypoints, self.scale * factor)


def _segment(a: np.ndarray, b: np.ndarray, va: np.ndarray, vb: np.ndarray, lim: Limits
             ) -> Trajectory:
    n = len(a)
    inp = InputParameter(n)
    inp.current_position, inp.target_position = a.tolist(), b.tolist()
    inp.current_velocity, inp.target_velocity = va.tolist(), vb.tolist()
    inp.max_velocity = lim.velocity.tolist()
    inp.max_acceleration = lim.acceleration.tolist()
    inp.max_jerk = lim.jerk.tolist()
    stop_to_stop = not (va.any() or vb.any())
    inp.synchronization = Synchronization.Phase if stop_to_stop else Synchronization.Time
    traj = Trajectory(n)
    result = Ruckig(n).calculate(inp, traj)
    if result not in (Result.Working, Result.Finished):
        if stop_to_stop:
            inp.synchronization = Synchronization.Time
            result = Ruckig(n).calculate(inp, traj)
        if result not in (Result.Working, Result.Finished):
            raise FlexbtError(f"Ruckig could not time a segment ({result})")
    return traj


def _via_velocities(waypoints: np.ndarray, lim: Limits) -> np.ndarray:
    """Pass-through velocities: along the bisector of the two segments, slower as they turn."""
    v = np.zeros_like(waypoints)
    for i in range(1, len(waypoints) - 1):
        d_in = waypoints[i] - waypoints[i - 1]
        d_out = waypoints[i + 1] - waypoints[i]
        n_in, n_out = np.linalg.norm(d_in), np.linalg.norm(d_out)
        if n_in < 1e-9 or n_out < 1e-9:
            continue
        cos = float(d_in @ d_out / (n_in * n_out))
        if cos <= 0.5:
            continue  # a sharp turn: stop there
        direction = d_in / n_in + d_out / n_out
        direction /= np.linalg.norm(direction)
        # as fast as the joints allow, but no faster than stopping within the shorter segment
        vmax = np.min(lim.velocity / np.maximum(np.abs(direction), 1e-9))
        stop = np.min(np.sqrt(lim.acceleration * min(n_in, n_out)) /
                      np.maximum(np.abs(direction), 1e-9))
        v[i] = direction * 0.9 * min(vmax, stop) * (cos - 0.5) / 0.5
    return v


def _segment_valid(traj: Trajectory, is_valid: Callable[[np.ndarray], bool], step: float,
                   vmax: np.ndarray) -> bool:
    dt = step / float(np.max(vmax))
    for t in np.append(np.arange(dt, traj.duration, dt), traj.duration):
        if not is_valid(np.array(traj.at_time(t)[0])):
            return False
    return True


def _segments(waypoints: np.ndarray, via: np.ndarray, lim: Limits,
              fits: Callable[[Trajectory], bool]) -> list[Trajectory]:
    """The segments between the waypoints, through them at the ``via`` velocities where a
    segment so timed ``fits``; where one does not, it leaves its waypoint from a stop and
    arrives at the next stopped (which, phase-synchronized, stays on the line), and the
    segments on either side are timed again and checked again."""
    via = via.copy()
    segments: list[Trajectory] = [None] * (len(waypoints) - 1)  # type: ignore[list-item]
    todo = set(range(len(segments)))
    while todo:
        failed = []
        for i in sorted(todo):
            segments[i] = _segment(waypoints[i], waypoints[i + 1], via[i], via[i + 1], lim)
            if (via[i].any() or via[i + 1].any()) and not fits(segments[i]):
                failed.append(i)
        todo = set()
        for i in failed:
            for k in (i, i + 1):
                if via[k].any():
                    via[k] = 0.0
                    todo |= {j for j in (k - 1, k) if 0 <= j < len(segments)}
    return segments


def time_parameterize(waypoints: np.ndarray, limits: Limits,
                      options: TrajectoryOptions = TrajectoryOptions(),
                      is_valid: Callable[[np.ndarray], bool] | None = None,
                      link_speed: Callable[[np.ndarray, np.ndarray], float] | None = None
                      ) -> JointTrajectory:
    """Time a joint path (rows are waypoints) within the limits.

    ``link_speed(q, dq)``: the top speed of any point of the arm (m/s), needed for the
    collaborative cap (ISO 10218-1's reduced speed on every link).
    """
    waypoints = np.asarray(waypoints, float)
    if waypoints.ndim != 2 or len(waypoints) < 1:
        raise FlexbtError("a trajectory needs at least one waypoint (rows of joint values)")
    lim = Limits(np.asarray(limits.velocity) * options.velocity_scaling,
                 np.asarray(limits.acceleration) * options.acceleration_scaling,
                 np.asarray(limits.jerk) * options.acceleration_scaling,
                 limits.lower, limits.upper)
    keep = [0] + [i for i in range(1, len(waypoints))
                  if np.max(np.abs(waypoints[i] - waypoints[i - 1])) > 1e-9]
    waypoints = waypoints[keep]
    via = _via_velocities(waypoints, lim) if options.blend else np.zeros_like(waypoints)
    segments = _segments(waypoints, via, lim, lambda traj: lim.contains(traj) and (
        is_valid is None or _segment_valid(traj, is_valid, options.check_step, lim.velocity)))
    result = JointTrajectory(segments, waypoints)
    if options.collaborative:
        if link_speed is None:
            raise FlexbtError("collaborative mode needs the link speeds of the robot")
        peak = max_link_speed(result, link_speed)
        if peak > options.link_speed_limit:
            result = result.stretched(peak / options.link_speed_limit)
    return result


def max_link_speed(traj: JointTrajectory, link_speed: Callable[[np.ndarray, np.ndarray], float],
                   dt: float = 0.01) -> float:
    """The top of ``link_speed(q, dq)`` along the trajectory, sampled every ``dt``."""
    q, dq, _ = traj.sample_many(traj.times(dt))
    return max((link_speed(a, b) for a, b in zip(q, dq, strict=True)), default=0.0)
