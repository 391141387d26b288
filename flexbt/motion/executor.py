"""TrajectoryExecutor: plays a joint trajectory through a robot's arm actuators.

It feeds the trajectory's reference to the servos every physics step (as a world controller; the
reference is sampled once, at the physics rate, when the motion starts, so a step costs an index),
watches the tracking error, and can halt: a jerk-limited stop from the current reference state
(Ruckig's velocity interface). It never blocks: callers step the world and read :attr:`status`.

Under a robot's speed override (the safety layer's) the trajectory's own time advances at the
override's ``s`` per second: the same path, slower, stopped and resumed where it was; a stop that
lasted too long fails the motion with the override's reason.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numba
import numpy as np
from ruckig import ControlInterface, InputParameter, Result, Ruckig, Trajectory

from flexbt.errors import FlexbtError
from flexbt.motion.status import MotionStatus
from flexbt.motion.trajectory import JointTrajectory, Limits
from flexbt.sim.robot_handle import RobotHandle
from flexbt.sim.shape_extents import ShapeExtents
from flexbt.sim.world import World


@dataclass(frozen=True)
class ExecutionOptions:
    """Tolerances of trajectory execution: tracking, goal and settling."""

    tracking_tolerance: float = 0.05   # rad, largest joint error during the motion
    goal_tolerance: float = 0.01       # rad, at the end
    settle_time: float = 1.0           # s allowed after the trajectory's end to reach the goal
    contact_limit: float = 80.0        # N at the wrist sensor beyond its reading at the start

    def __post_init__(self) -> None:
        if min(self.tracking_tolerance, self.goal_tolerance, self.settle_time,
               self.contact_limit) <= 0:
            raise FlexbtError("execution options must be positive")


class TrajectoryExecutor:
    """Plays a timed trajectory on the arm's servos and watches it track; never blocks."""
    def __init__(self, world: World, robot: RobotHandle, trajectory: JointTrajectory,
                 limits: Limits, options: ExecutionOptions = ExecutionOptions()) -> None:
        if trajectory.dof != robot.spec.arm.dof:
            raise FlexbtError(f"trajectory has {trajectory.dof} joints, the arm has "
                              f"{robot.spec.arm.dof}")
        self.world, self.robot = world, robot
        self.trajectory = trajectory
        self.limits = limits
        self.options = options
        self.status = MotionStatus.RUNNING
        self.reason = ""
        self.max_tracking_error = 0.0
        self._t0 = 0.0
        self._stop: JointTrajectory | None = None
        self._data, self._qadr, self._act = world.data, robot.arm_qadr, robot.arm_act
        self._override = None
        self._tare: np.ndarray | None = None  # the wrist sensor's reading at the start
        self._guard: float | None = None      # N: a guarded move stops at this push
        self.touched = False                  # a guarded move stopped on contact
        self._tau = 0.0  # the trajectory's time (under an override: not the world's)

    def start(self) -> None:
        self._t0 = self.world.time
        gap = np.abs(self.robot.state().q_arm - self.trajectory.waypoints[0])
        if gap.max() > self.options.tracking_tolerance:
            joint = self.robot.spec.arm.joints[int(np.argmax(gap))]
            self.status = MotionStatus.FAILED
            self.reason = (f"the trajectory starts {gap.max():.3f} rad away from the arm "
                           f"({joint}); plan from the current configuration")
            return
        self._play(self.trajectory, self._t0)
        self._tare = None  # taken once the motion is under way (a reset's transient passes)
        self._override = self.robot.override
        if self._override is not None:
            self._speed_table()
            self.robot.motion = self
            if self._override.watcher is not None:  # the safety layer sees the plan at once
                self._override.watcher()
        self.world.add_batch_controller(self)

    @property
    def elapsed(self) -> float:
        return self.world.time - self._t0

    def _play(self, trajectory: JointTrajectory, t0: float) -> None:
        """Sample ``trajectory`` at the physics rate from ``t0``: the servo commands and the
        reference positions, one row per step."""
        dt = self.world.timestep
        times = np.arange(int(np.ceil(trajectory.duration / dt)) + 1) * dt
        q, dq, _ = trajectory.sample_many(times)
        self._playing, self._play_t0, self._play_dt = trajectory, t0, dt
        self._q_tab, self._dq_tab = q, dq
        self._ctrl_tab = self.robot.arm_commands(q, dq)

    def _index(self, time: float | None = None) -> int:
        """The table's row for the step at ``time`` (now)."""
        t = self._data.time if time is None else time
        return self._row(round((t - self._play_t0) / self._play_dt))

    def _reference(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        if self._override is None or self._stop is not None:
            return self._playing.sample(self._data.time - self._play_t0)
        q, dq, ddq = self._playing.sample(self._tau)
        s, ds = self._override.state(self.world.time)
        return q, dq * s, ddq * s * s + dq * ds

    def _finish(self, status: MotionStatus, reason: str = "", index: int | None = None) -> None:
        self.status, self.reason = status, reason
        # hold where the reference stopped
        self.robot.set_arm_target(self._q_tab[self._index() if index is None else index])
        self.world.remove_batch_controller(self)
        if self.robot.motion is self:
            self.robot.motion = None

    # --- under a speed override -------------------------------------------------------------
    def _speed_table(self) -> None:
        """The arm's top point speed along the plan at full speed, every 10 ms: each collision
        shape's centre speed and turn rate between the rows (its own, from the kinematics),
        and the speeds of its points from those (:class:`ShapeExtents`), the faster of the
        two intervals about each row."""
        m, scratch = self.world.model, self.world.scratch()
        scratch.qpos[:] = self._data.qpos
        geoms = self.robot.arm_geoms()
        stride = max(1, round(0.01 / self._play_dt))
        rows = np.append(np.arange(0, len(self._q_tab) - 1, stride), len(self._q_tab) - 1)
        pos = np.empty((len(rows), len(geoms), 3))
        mat = np.empty((len(rows), len(geoms), 3, 3))
        for i, r in enumerate(rows):
            scratch.qpos[self._qadr] = self._q_tab[r]
            mujoco.mj_kinematics(m, scratch)
            pos[i] = scratch.geom_xpos[geoms]
            mat[i] = scratch.geom_xmat[geoms].reshape(-1, 3, 3)
        if len(rows) < 2:
            self._v1, self._v1_dt = np.zeros(1), stride * self._play_dt
            return
        step = (np.maximum(np.diff(rows), 1) * self._play_dt)[:, None]
        lin = np.diff(pos, axis=0) / step[:, :, None]
        turn = _rotation_vectors(mat[1:] @ np.swapaxes(mat[:-1], 2, 3)) / step[:, :, None]
        extents = ShapeExtents(m, np.array(geoms))  # each interval at its either end's turn
        top = np.maximum(extents.point_speeds(lin, turn, mat[:-1]),
                         extents.point_speeds(lin, turn, mat[1:])).max(axis=1)
        self._v1 = np.maximum(np.append(top, top[-1]), np.insert(top, 0, top[0]))
        self._v1_dt = stride * self._play_dt

    def speed_ahead(self, window: float) -> float:
        """The arm's top point speed at full override over the next ``window`` seconds of
        its trajectory (0 once it has played out)."""
        if self._override is None or self._stop is not None:
            return 0.0
        i0 = int(self._tau / self._v1_dt)
        i1 = int(np.ceil((self._tau + window) / self._v1_dt)) + 1
        part = self._v1[i0:i1]
        return float(part.max()) if part.size else 0.0

    def _override_commands(self, n: int) -> tuple[np.ndarray, np.ndarray]:
        dt, duration = self._play_dt, self.trajectory.duration
        s = self._override.values(self._data.time + np.arange(n) * dt)
        tau, t = np.empty(n), self._tau
        for k in range(n):  # past the end, time runs on at its own pace: the settling time
            tau[k] = t
            t += dt * (s[k] if t < duration else 1.0)
        self._tau_next = t
        last = len(self._q_tab) - 1
        u = np.minimum(tau, duration) / dt
        i0 = np.minimum(np.floor(u).astype(int), last)
        i1, f = np.minimum(i0 + 1, last), (u - i0)[:, None]
        q = self._q_tab[i0] * (1 - f) + self._q_tab[i1] * f
        dq = (self._dq_tab[i0] * (1 - f) + self._dq_tab[i1] * f) * (s * (tau < duration))[:, None]
        self._block = tau, q
        return self._act, self.robot.arm_commands(q, dq)

    def _override_check(self, qpos: np.ndarray) -> None:
        tau, q_ref = self._block
        self._tau = self._tau_next
        opts, dt = self.options, self._play_dt
        if self._override.fault:
            self._finish(MotionStatus.FAILED, self._override.fault,
                         self._row(round(tau[-1] / dt)))
            return
        k, kind, worst, joint, peak = _first_event(
            qpos, self._qadr, q_ref, 0, tau, self.trajectory.duration,
            opts.tracking_tolerance, opts.goal_tolerance, opts.settle_time)
        self._end_on(kind, k, worst, joint, peak, self._row(round(tau[k] / dt)), float(tau[k]))

    # --- as the world's batch controller --------------------------------------------------------
    def horizon(self) -> int:
        if self._guard is not None:  # a guarded move feels for contact every step
            return 1
        return 1 << 30  # the whole reference is known: any number of steps

    def guard(self, limit: float) -> None:
        """Make this a guarded move: a push of ``limit`` (N) at the wrist sensor stops it,
        with :attr:`touched` set (halted, on contact: what it was for)."""
        if self.robot.wrist_force() is None:
            raise FlexbtError(f"robot '{self.robot.instance}' has no wrist force/torque sensor "
                              "for a guarded move")
        self._guard = float(limit)

    def commands(self, n: int) -> tuple[np.ndarray, np.ndarray]:
        """The servo commands for the next ``n`` steps."""
        if self._override is not None and self._stop is None:
            return self._override_commands(n)
        i, table = self._index(), self._ctrl_tab
        if i + n <= len(table):
            return self._act, table[i:i + n]
        return self._act, table[np.minimum(np.arange(i, i + n), len(table) - 1)]

    def observe(self, qpos: np.ndarray, times: np.ndarray) -> None:
        """After stepping ahead: the checks, on the joint positions each step started from."""
        if self._override is not None and self._stop is None:
            self._override_check(qpos)
        else:
            self._check(qpos, times, self._index(float(times[0])))
        self._check_contact()

    def _check_contact(self) -> None:
        """Where people share the cell (the safety layer is on), a push at the wrist beyond
        ``contact_limit`` stops the arm: power and force limiting's unexpected-contact stop
        (contacts on the other links show as tracking errors). A guarded move stops at its own
        limit, always."""
        if self._guard is None and self._override is None:
            return
        force = self.robot.wrist_force()
        if force is None or self.status != MotionStatus.RUNNING or self._stop is not None:
            return
        if self._tare is None:
            if self.elapsed >= _TARE_AFTER or self._guard is not None:
                self._tare = force.copy()
            return
        push = float(np.linalg.norm(force - self._tare))
        if self._guard is not None and push > self._guard:
            self.touched = True
            self.halt("contact")
        elif push > self.options.contact_limit:
            self.halt(f"unexpected contact: {push:.0f} N at the wrist (limit "
                      f"{self.options.contact_limit:g} N)")

    def _check(self, qpos: np.ndarray, times: np.ndarray, first: int) -> None:
        """Tracking, halting and arrival, step by step (full joint positions ``qpos`` at
        ``times``, their references from row ``first`` of the table on); the first step that
        ends the motion ends it."""
        t0 = self._play_t0
        if self._stop is not None:
            done = np.flatnonzero(times - t0 >= self._stop.duration)
            if done.size:
                k = int(done[0])
                self._finish(MotionStatus.HALTED, self.reason or "halted", self._row(first + k))
            return
        opts = self.options
        k, kind, worst, joint, peak = _first_event(
            qpos, self._qadr, self._q_tab, first, times - t0, self.trajectory.duration,
            opts.tracking_tolerance, opts.goal_tolerance, opts.settle_time)
        self._end_on(kind, k, worst, joint, peak, self._row(first + k), float(times[k] - t0))

    def _end_on(self, kind: int, k: int, worst: float, joint: int, peak: float, row: int,
                t: float) -> None:
        opts = self.options
        self.max_tracking_error = max(self.max_tracking_error, peak)
        if kind == _TRACKING:
            name = self.robot.spec.arm.joints[joint]
            self._finish(MotionStatus.FAILED, f"tracking error {worst:.3f} rad on {name} at "
                         f"t={t:.2f} s (tolerance {opts.tracking_tolerance} rad): "
                         "blocked or overloaded", row)
        elif kind == _ARRIVED:
            self._finish(MotionStatus.SUCCEEDED, index=row)
        elif kind == _LATE:
            self._finish(MotionStatus.FAILED, f"did not settle at the goal: error {worst:.3f} rad "
                         f"after {opts.settle_time} s", row)

    def _row(self, i: int) -> int:
        return min(max(i, 0), len(self._q_tab) - 1)

    def halt(self, reason: str = "halted") -> None:
        """Decelerate to a stop within the velocity, acceleration and jerk limits."""
        if self.status != MotionStatus.RUNNING or self._stop is not None:
            return
        self._stop = stop_trajectory(*self._reference(), self.limits)
        self._play(self._stop, self.world.time)
        self.reason = reason

    def cancel(self) -> None:
        """Stop now (for terminate()): halts if running; the controller leaves when stopped."""
        self.halt("cancelled")


def stop_trajectory(q: np.ndarray, dq: np.ndarray, ddq: np.ndarray, limits: Limits
                    ) -> JointTrajectory:
    n = len(q)
    inp = InputParameter(n)
    inp.control_interface = ControlInterface.Velocity
    inp.current_position, inp.current_velocity = q.tolist(), dq.tolist()
    inp.current_acceleration = ddq.tolist()
    inp.target_velocity = [0.0] * n
    inp.target_acceleration = [0.0] * n
    inp.max_velocity = limits.velocity.tolist()
    inp.max_acceleration = limits.acceleration.tolist()
    inp.max_jerk = limits.jerk.tolist()
    traj = Trajectory(n)
    result = Ruckig(n).calculate(inp, traj)
    if result not in (Result.Working, Result.Finished):
        raise FlexbtError(f"Ruckig could not compute a stop ({result})")
    end = np.array(traj.at_time(traj.duration)[0])
    return JointTrajectory([traj], np.array([q, end]))


_TARE_AFTER = 0.05  # s into a motion when the wrist sensor's reference reading is taken


# --- compiled kernel ------------------------------------------------------------------------
_NONE, _TRACKING, _ARRIVED, _LATE = 0, 1, 2, 3


@numba.njit(cache=True)
def _first_event(qpos, qadr, q_tab, first, t, duration, tracking_tol, goal_tol, settle):
    """The first step (of ``qpos``'s rows, referenced from table row ``first`` on) that ends
    the motion, and how: off track, arrived, or too late to settle; its worst joint error and
    joint; the largest error up to it."""
    last = q_tab.shape[0] - 1
    peak = 0.0
    for k in range(qpos.shape[0]):
        row = min(max(first + k, 0), last)
        worst, joint = 0.0, 0
        for j in range(qadr.shape[0]):
            e = abs(qpos[k, qadr[j]] - q_tab[row, j])
            if e > worst:
                worst, joint = e, j
        peak = max(peak, worst)
        if worst > tracking_tol:
            return k, _TRACKING, worst, joint, peak
        if t[k] >= duration:
            if worst <= goal_tol:
                return k, _ARRIVED, worst, joint, peak
            if t[k] >= duration + settle:
                return k, _LATE, worst, joint, peak
    return qpos.shape[0] - 1, _NONE, 0.0, 0, peak


def _rotation_vectors(rel: np.ndarray) -> np.ndarray:
    """The rotation vectors (axis times angle, ... x 3) of rotation matrices ``rel``."""
    skew = np.stack([rel[..., 2, 1] - rel[..., 1, 2], rel[..., 0, 2] - rel[..., 2, 0],
                     rel[..., 1, 0] - rel[..., 0, 1]], -1)
    cos = np.clip((np.trace(rel, axis1=-2, axis2=-1) - 1) / 2, -1.0, 1.0)
    angle = np.arccos(cos)
    sin = np.sin(angle)
    scale = np.where(sin > 1e-9, angle / np.maximum(2 * sin, 1e-12), 0.5)
    return skew * scale[..., None]
