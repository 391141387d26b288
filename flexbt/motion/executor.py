"""TrajectoryExecutor: plays a joint trajectory through a robot's arm actuators.

It feeds the trajectory's reference to the servos every physics step (as a world controller; the
reference is sampled once, at the physics rate, when the motion starts, so a step costs an index),
watches the tracking error, and can halt: a jerk-limited stop from the current reference state
(Ruckig's velocity interface). It never blocks: callers step the world and read :attr:`status`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from ruckig import ControlInterface, InputParameter, Result, Ruckig, Trajectory

from flexbt.errors import FlexbtError
from flexbt.motion.trajectory import JointTrajectory, Limits
from flexbt.sim.robot_handle import RobotHandle
from flexbt.sim.world import World

RUNNING, SUCCEEDED, FAILED, HALTED = "running", "succeeded", "failed", "halted"


@dataclass(frozen=True)
class ExecutionOptions:
    tracking_tolerance: float = 0.05   # rad, largest joint error during the motion
    goal_tolerance: float = 0.01       # rad, at the end
    settle_time: float = 1.0           # s allowed after the trajectory's end to reach the goal

    def __post_init__(self) -> None:
        if min(self.tracking_tolerance, self.goal_tolerance, self.settle_time) <= 0:
            raise FlexbtError("execution options must be positive")


class TrajectoryExecutor:
    def __init__(self, world: World, robot: RobotHandle, trajectory: JointTrajectory,
                 limits: Limits, options: ExecutionOptions = ExecutionOptions()) -> None:
        if trajectory.dof != robot.spec.arm.dof:
            raise FlexbtError(f"trajectory has {trajectory.dof} joints, the arm has "
                              f"{robot.spec.arm.dof}")
        self.world, self.robot = world, robot
        self.trajectory = trajectory
        self.limits = limits
        self.options = options
        self.status = RUNNING
        self.reason = ""
        self.max_tracking_error = 0.0
        self._t0 = 0.0
        self._stop: JointTrajectory | None = None
        self._data, self._qadr, self._act = world.data, robot.arm_qadr, robot.arm_act

    def start(self) -> None:
        self._t0 = self.world.time
        gap = np.abs(self.robot.state().q_arm - self.trajectory.waypoints[0])
        if gap.max() > self.options.tracking_tolerance:
            joint = self.robot.spec.arm.joints[int(np.argmax(gap))]
            self.status = FAILED
            self.reason = (f"the trajectory starts {gap.max():.3f} rad away from the arm "
                           f"({joint}); plan from the current configuration")
            return
        self._play(self.trajectory, self._t0)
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
        self._q_tab = q
        self._ctrl_tab = self.robot.arm_commands(q, dq)

    def _index(self) -> int:
        i = round((self._data.time - self._play_t0) / self._play_dt)
        return min(max(i, 0), len(self._q_tab) - 1)

    def _reference(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return self._playing.sample(self._data.time - self._play_t0)

    def _finish(self, status: str, reason: str = "", index: int | None = None) -> None:
        self.status, self.reason = status, reason
        # hold where the reference stopped
        self.robot.set_arm_target(self._q_tab[self._index() if index is None else index])
        self.world.remove_batch_controller(self)

    # --- as the world's batch controller --------------------------------------------------------
    def control_step(self) -> None:
        """One physics step: its reference to the servos, then the checks."""
        i = self._index()
        self._data.ctrl[self._act] = self._ctrl_tab[i]
        self._check(self._data.qpos[self._qadr][None], np.array([self._data.time]),
                    np.array([i]))

    def commands(self, n: int) -> tuple[np.ndarray, np.ndarray]:
        """The servo commands for the next ``n`` steps."""
        i = self._index()
        rows = np.minimum(np.arange(i, i + n), len(self._ctrl_tab) - 1)
        return self._act, self._ctrl_tab[rows]

    def observe(self, qpos: np.ndarray, times: np.ndarray) -> None:
        """After stepping ahead: the checks, on the joint positions each step started from."""
        rows = np.clip(np.rint((times - self._play_t0) / self._play_dt).astype(int), 0,
                       len(self._q_tab) - 1)
        self._check(qpos[:, self._qadr], times, rows)

    def _check(self, q: np.ndarray, times: np.ndarray, rows: np.ndarray) -> None:
        """Tracking, halting and arrival, step by step (rows of ``q`` at ``times``, their
        references at ``rows`` of the table); the first step that ends the motion ends it."""
        t = times - self._play_t0
        if self._stop is not None:
            done = np.flatnonzero(t >= self._stop.duration)
            if done.size:
                self._finish(HALTED, self.reason or "halted", int(rows[done[0]]))
            return
        err = np.abs(q - self._q_tab[rows])
        worst = err.max(axis=1)
        opts = self.options
        over = worst > opts.tracking_tolerance
        ended = t >= self.trajectory.duration
        arrived = ended & (worst <= opts.goal_tolerance)
        late = t >= self.trajectory.duration + opts.settle_time
        events = np.flatnonzero(over | arrived | late)
        k = int(events[0]) if events.size else len(worst) - 1
        self.max_tracking_error = max(self.max_tracking_error, float(worst[:k + 1].max()))
        if not events.size:
            return
        if over[k]:
            joint = self.robot.spec.arm.joints[int(err[k].argmax())]
            self._finish(FAILED, f"tracking error {worst[k]:.3f} rad on {joint} at "
                         f"t={t[k]:.2f} s (tolerance {opts.tracking_tolerance} rad): "
                         "blocked or overloaded", int(rows[k]))
        elif arrived[k]:
            self._finish(SUCCEEDED, index=int(rows[k]))
        else:
            self._finish(FAILED, f"did not settle at the goal: error {worst[k]:.3f} rad "
                         f"after {opts.settle_time} s", int(rows[k]))

    def halt(self, reason: str = "halted") -> None:
        """Decelerate to a stop within the velocity, acceleration and jerk limits."""
        if self.status != RUNNING or self._stop is not None:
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
