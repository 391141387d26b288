"""The whole motion layer in the simulator: place the base, stow, drive, reach."""

import numpy as np
import pinocchio as pin

from flexbt.motion.pipeline import MotionPipeline

DOWN = np.diag([1.0, -1.0, -1.0])


def _run(world, job, limit_s=30.0):
    job.start()
    end = world.time + limit_s
    while job.status == "running" and world.time < end:
        world.step(10)
    return job.status


def test_drive_and_reach_a_target_on_station_a(world):
    pipeline = MotionPipeline(world)
    target = pin.SE3(DOWN, np.array([1.1, 0.55, 0.86]))
    placement = pipeline.place_for(world.robot.state(), target)
    assert placement.success, placement.reason

    stow = pipeline.plan_to_named(world.robot.state(), "stow")
    assert stow.success and _run(world, pipeline.executor(stow)) == "succeeded"

    base = pipeline.plan_base(world.robot.state(), placement.base_pose)
    assert base.success, base.reason
    follower = pipeline.follower(base)
    assert _run(world, follower) == "succeeded", follower.reason

    # IK again from where the base really stopped (odometry), then plan the arm
    reach = pipeline.plan_to_pose(world.robot.state(), target, free_axis=True)
    assert reach.success, reach.reason
    executor = pipeline.executor(reach)
    assert _run(world, executor) == "succeeded", executor.reason
    world.step_for(0.5)
    tcp, rot = world.robot.tcp_pose()
    assert np.linalg.norm(tcp - target.translation) < 0.005
    assert rot[:, 2] @ DOWN[:, 2] > 0.999
