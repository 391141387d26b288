"""Base navigation: collision-free SE(2) plans, followed to the goal; blocked ways are reported."""

import numpy as np
import pytest

from flexbt.motion.collision import CollisionChecker
from flexbt.motion.navigation import BaseFollower, BasePlanner, NavigationOptions
from flexbt.motion.planner import first_invalid_segment
from flexbt.motion.scene_obstacles import fixed_obstacles


@pytest.fixture(scope="module")
def nav(cell):
    world, model, _ = cell
    checker = CollisionChecker(model, fixed_obstacles(world.model), padding=0.05)
    return BasePlanner(checker), model


def _stowed(model, pose=(0.0, 0.0, 0.0)):
    return model.configuration(model.spec.named_pose("stow"), base_pose=np.array(pose),
                               q_head=np.array([0.0, 0.55]), gripper_width=0.08)


@pytest.mark.parametrize("location", ["station_a", "shelf_low", "bin_a", "tray"])
def test_plans_to_every_work_location(nav, cell, location):
    planner, model = nav
    world = cell[0]
    goal = np.array(world.scene.location(location).base_pose)
    plan = planner.plan(_stowed(model), goal)
    assert plan.success, plan.reason
    q = _stowed(model)
    assert first_invalid_segment(plan.waypoints, lambda p: planner.pose_valid(q, p), 0.005) is None
    np.testing.assert_allclose(plan.waypoints[-1], goal)


def test_goal_inside_a_fixture_is_reported(nav):
    planner, model = nav
    plan = planner.plan(_stowed(model), np.array([1.25, 0.55, 0.0]))  # under station_a's top
    assert not plan.success and "is blocked" in plan.reason and "station_a" in plan.reason


def test_enclosed_goal_is_a_blocked_way(cell):
    from flexbt.motion.obstacle import Obstacle

    world, model, _ = cell
    walls = [Obstacle(f"wall{i}", "box", size, pos) for i, (size, pos) in enumerate([
        ((0.05, 2.0, 2.0), (2.0, 3.0, 1.0)), ((0.05, 2.0, 2.0), (3.6, 3.0, 1.0)),
        ((1.7, 0.05, 2.0), (2.8, 2.0, 1.0)), ((1.7, 0.05, 2.0), (2.8, 3.9, 1.0))])]
    checker = CollisionChecker(model, fixed_obstacles(world.model) + walls, padding=0.05)
    planner = BasePlanner(checker, NavigationOptions(time_limit=0.5))
    plan = planner.plan(_stowed(model), np.array([2.8, 3.0, 0.0]))
    assert not plan.success and "the way is blocked" in plan.reason


def test_follower_reaches_the_goal(world, cell):
    _, model, _ = cell
    checker = CollisionChecker(model, fixed_obstacles(world.model), padding=0.05)
    goal = np.array(world.scene.location("bin_a").base_pose)
    plan = BasePlanner(checker).plan(_stowed(model), goal)
    world.robot.set_arm_target(model.spec.named_pose("stow"))
    world.step_for(2.0)
    follower = BaseFollower(world, world.robot, plan.waypoints)
    follower.start()
    while follower.status == "running" and world.time < 30:
        world.step(10)
    assert follower.status == "succeeded", follower.reason
    pose = world.robot.base_pose()
    assert np.linalg.norm(pose[:2] - goal[:2]) <= 0.02


def test_follower_reports_a_blocked_base(world):
    # a path straight through station_a (planned without its fixtures): the base gets stuck
    follower = BaseFollower(world, world.robot, np.array([[0.0, 0.55, 0.0], [2.5, 0.55, 0.0]]),
                            NavigationOptions(stuck_time=1.0))
    world.robot.set_base_target(0.0, 0.55, 0.0)
    world.step_for(2.0)
    follower.start()
    while follower.status == "running" and world.time < 30:
        world.step(10)
    assert follower.status == "failed"
    assert "the base is blocked at" in follower.reason


def test_a_long_way_round_away_from_the_goal_is_progress(world):
    # out to the south for 2.4 m first (the goal 0.4 m north grows further away), then back:
    # progress along the path counts, not only the straight distance to the goal
    world.robot.set_arm_target(world.robot.spec.named_pose("stow"))
    world.step_for(1.0)
    start = world.robot.base_pose()
    path = start + np.array([[0.0, 0.0, 0.0], [0.0, -1.2, 0.0], [-0.4, -1.2, 0.0],
                             [-0.4, 0.4, 0.0], [0.0, 0.4, 0.0]])
    follower = BaseFollower(world, world.robot, path, NavigationOptions(stuck_time=1.0))
    follower.start()
    while follower.status == "running" and world.time < 40:
        world.step(10)
    assert follower.status == "succeeded", follower.reason
