"""Execution through the actuators: tracks within tolerance, halts within the limits."""

import numpy as np
import pytest

from flexbt.motion.executor import TrajectoryExecutor
from flexbt.motion.status import MotionStatus
from flexbt.motion.trajectory import Limits, time_parameterize


def _limits(spec):
    return Limits(np.array(spec.arm.velocity_limits), np.array(spec.arm.acceleration_limits),
                  np.array(spec.arm.jerk_limits))


def _run(world, executor, max_steps=20000):
    executor.start()
    for _ in range(max_steps):
        if executor.status != "running":
            break
        world.step()
    return executor.status


def test_tracks_and_reaches_the_goal(world):
    spec = world.robot.spec
    lim = _limits(spec)
    path = np.array([spec.named_pose(p) for p in ("home", "ready", "look")])
    ex = TrajectoryExecutor(world, world.robot, time_parameterize(path, lim), lim)
    assert _run(world, ex) == MotionStatus.SUCCEEDED, ex.reason
    assert ex.max_tracking_error < 0.02
    np.testing.assert_allclose(world.robot.state().q_arm, path[-1], atol=0.01)


def test_halt_stops_within_the_limits(world):
    spec = world.robot.spec
    lim = _limits(spec)
    path = np.array([spec.named_pose("home"), spec.named_pose("look")])
    ex = TrajectoryExecutor(world, world.robot, time_parameterize(path, lim), lim)
    ex.start()
    world.step(200)
    moving = np.abs(world.robot.state().dq_arm).max()
    assert moving > 0.2
    ex.halt()
    stop = ex._stop
    for t in stop.times(1e-3):
        _, dq, ddq = stop.sample(t)
        assert np.all(np.abs(dq) <= lim.velocity * (1 + 1e-6))
        assert np.all(np.abs(ddq) <= lim.acceleration * (1 + 1e-6))
    while ex.status == "running":
        world.step()
    assert ex.status == MotionStatus.HALTED
    world.step(100)
    assert np.abs(world.robot.state().dq_arm).max() < 0.02


def test_blocked_motion_fails_with_a_reason(world):
    spec = world.robot.spec
    lim = _limits(spec)
    # an impossible tolerance: the servo's small lag is enough to fail the motion
    from flexbt.motion.executor import ExecutionOptions

    path = np.array([spec.named_pose("home"), spec.named_pose("look")])
    ex = TrajectoryExecutor(world, world.robot, time_parameterize(path, lim), lim,
                            ExecutionOptions(tracking_tolerance=1e-5))
    assert _run(world, ex) == MotionStatus.FAILED
    assert "tracking error" in ex.reason and "tolerance" in ex.reason


def test_wrong_dof_is_an_error(world):
    from flexbt.errors import FlexbtError

    lim = Limits(np.ones(2), np.ones(2), np.ones(2))
    traj = time_parameterize(np.array([[0.0, 0.0], [1.0, 1.0]]), lim)
    with pytest.raises(FlexbtError, match="trajectory has 2 joints, the arm has 7"):
        TrajectoryExecutor(world, world.robot, traj, lim)


def test_trajectory_must_start_at_the_arm(world):
    spec = world.robot.spec
    lim = _limits(spec)
    path = np.array([spec.named_pose("look"), spec.named_pose("home")])
    ex = TrajectoryExecutor(world, world.robot, time_parameterize(path, lim), lim)
    ex.start()
    assert ex.status == MotionStatus.FAILED
    assert "starts 2.500 rad away from the arm (joint1)" in ex.reason


def _run_ahead(world, executor, steps=10, max_ticks=3000):
    """As the executive steps: several steps at a time, the references taken ahead."""
    executor.start()
    for _ in range(max_ticks):
        if executor.status != "running":
            break
        world.step(steps)
    return executor.status


def test_stepping_ahead_tracks_as_stepping_one_by_one(world):
    spec = world.robot.spec
    lim = _limits(spec)
    path = np.array([spec.named_pose(p) for p in ("home", "ready", "look")])
    traj = time_parameterize(path, lim)
    ex = TrajectoryExecutor(world, world.robot, traj, lim)
    assert _run(world, ex) == MotionStatus.SUCCEEDED
    one_by_one, finished = world.robot.state().q_arm, ex.elapsed
    world.reset(0)
    ahead = TrajectoryExecutor(world, world.robot, traj, lim)
    assert _run_ahead(world, ahead) == MotionStatus.SUCCEEDED, ahead.reason
    # the same commands step for step: the arm ends where it did, the end seen within a tick
    np.testing.assert_allclose(world.robot.state().q_arm, one_by_one, atol=1e-3)
    assert finished <= ahead.elapsed <= finished + 10 * world.timestep + 1e-9
    assert ahead.max_tracking_error == pytest.approx(ex.max_tracking_error, rel=1e-6)


def test_stepping_ahead_reports_a_tracking_failure_at_its_step(world):
    from flexbt.motion.executor import ExecutionOptions

    spec = world.robot.spec
    lim = _limits(spec)
    path = np.array([spec.named_pose("home"), spec.named_pose("look")])
    opts = ExecutionOptions(tracking_tolerance=1e-3)
    ex = TrajectoryExecutor(world, world.robot, time_parameterize(path, lim), lim, opts)
    assert _run(world, ex) == MotionStatus.FAILED
    world.reset(0)
    ahead = TrajectoryExecutor(world, world.robot, time_parameterize(path, lim), lim, opts)
    assert _run_ahead(world, ahead) == MotionStatus.FAILED
    assert ahead.reason == ex.reason  # the same step, joint and error


def test_a_replayed_control_log_is_the_same_physics(world):
    spec = world.robot.spec
    lim = _limits(spec)
    path = np.array([spec.named_pose("home"), spec.named_pose("look")])
    world.control_log = []
    ex = TrajectoryExecutor(world, world.robot, time_parameterize(path, lim), lim)
    _run_ahead(world, ex)
    world.step(7)
    log, end = world.control_log, world.data.qpos.copy()
    world.control_log = None
    world.reset(0)
    world.replay(log)
    np.testing.assert_array_equal(world.data.qpos, end)


# --- under a speed override (the safety layer's) ----------------------------------------------
def _override(world, scaling=0.5):
    from flexbt.sim.speed_override import SpeedOverride, rate_limits

    arm = world.robot.spec.arm
    rate, jerk = rate_limits(np.array(arm.velocity_limits), np.array(arm.acceleration_limits),
                             np.array(arm.jerk_limits), scaling, scaling)
    world.robot.override = SpeedOverride(rate, jerk)
    return world.robot.override


def _scaled(spec, factor=0.5):
    lim = _limits(spec)
    return Limits(lim.velocity * factor, lim.acceleration * factor, lim.jerk * factor)


def _started_under_override(world, goal):
    """A motion from home to ``goal`` planned at half the limits, started under an override."""
    spec = world.robot.spec
    lim = _scaled(spec)
    traj = time_parameterize(np.array([spec.named_pose("home"), spec.named_pose(goal)]), lim)
    ov = _override(world)
    ex = TrajectoryExecutor(world, world.robot, traj, lim)
    ex.start()
    return traj, ov, ex


def test_an_override_of_a_half_plays_the_path_at_half_speed(world):
    spec = world.robot.spec
    lim = _scaled(spec)
    traj = time_parameterize(np.array([spec.named_pose("home"), spec.named_pose("ready")]), lim)
    _override(world).set_target(0.5, world.time)
    ex = TrajectoryExecutor(world, world.robot, traj, lim)
    assert _run_ahead(world, ex) == MotionStatus.SUCCEEDED, ex.reason
    assert 1.9 * traj.duration < ex.elapsed < 2.0 * traj.duration + 0.5


def test_a_stop_holds_the_arm_on_its_path_and_it_resumes_there(world):
    spec = world.robot.spec
    traj, ov, ex = _started_under_override(world, "look")
    world.step(250)
    ov.set_target(0.0, world.time)
    world.step(500)
    q, dq = world.robot.state().q_arm, world.robot.state().dq_arm
    assert ex.status == MotionStatus.RUNNING and np.abs(dq).max() < 0.02
    samples = traj.sample_many(traj.times(0.002))[0]
    assert np.min(np.abs(samples - q).max(axis=1)) < 0.01  # still on the planned path
    ov.set_target(1.0, world.time)
    while ex.status == MotionStatus.RUNNING:
        world.step(10)
    assert ex.status == MotionStatus.SUCCEEDED, ex.reason
    np.testing.assert_allclose(world.robot.state().q_arm, spec.named_pose("look"), atol=0.01)


def test_slowing_and_stopping_keep_the_joints_within_their_limits(world):
    full = _limits(world.robot.spec)
    _, ov, ex = _started_under_override(world, "look")
    refs = []
    for k in range(900):
        if k == 200:
            ov.set_target(0.0, world.time)
        if k == 600:
            ov.set_target(1.0, world.time)
        world.step()
        refs.append(ex._block[1][0].copy())
    q = np.array(refs)
    dt = world.timestep
    vel, acc = np.diff(q, axis=0) / dt, np.diff(q, 2, axis=0) / dt ** 2
    assert np.all(np.abs(vel) <= full.velocity * 1.01)
    assert np.all(np.abs(acc) <= full.acceleration * 1.05)


def test_a_stop_that_lasted_too_long_fails_the_motion_with_its_reason(world):
    _, ov, ex = _started_under_override(world, "ready")
    world.step(100)
    ov.fault = "protective stop for 60 s: a person"
    world.step(10)
    assert ex.status == MotionStatus.FAILED and ex.reason.startswith("protective stop for 60 s")


def test_an_unexpected_push_at_the_wrist_stops_the_arm(world):
    from flexbt.motion.pipeline import MotionPipeline

    world.place_body("cart", 0.5, 0.0)  # under the hand, and not in the planning scene
    _override(world)  # where people share the cell
    pipeline = MotionPipeline(world)
    motion = pipeline.plan_cartesian(world.robot.state(), [0, 0, -1], 0.25)
    ex = pipeline.executor(motion)
    ex.start()
    while ex.status == MotionStatus.RUNNING:
        world.step(10)
    assert ex.status == MotionStatus.HALTED
    assert ex.reason.startswith("unexpected contact:") and "at the wrist" in ex.reason
