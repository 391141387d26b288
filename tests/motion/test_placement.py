"""Whole-body placement: a base pose from which the arm reaches the target, collision-free."""

import numpy as np
import pinocchio as pin
import pytest

from flexbt.motion.collision import CollisionChecker
from flexbt.motion.ik import IKSolver
from flexbt.motion.navigation import BasePlanner
from flexbt.motion.placement import BasePlacement
from flexbt.motion.scene_obstacles import fixed_obstacles

DOWN = np.diag([1.0, -1.0, -1.0])


@pytest.fixture(scope="module")
def placement(cell):
    world, model, checker = cell
    nav = CollisionChecker(model, fixed_obstacles(world.model), padding=0.05)
    return BasePlacement(IKSolver(model, checker), BasePlanner(nav))


@pytest.mark.parametrize("xyz", [(1.1, 0.55, 0.85), (1.15, -0.7, 0.85), (-0.6, -1.75, 0.75)])
def test_chosen_pose_reaches_the_target(placement, cell, xyz):
    _, model, checker = cell
    q = model.configuration(model.spec.named_pose("home"), base_pose=np.zeros(3),
                            q_head=np.array([0.0, 0.55]), gripper_width=0.08)
    target = pin.SE3(DOWN, np.array(xyz))
    result = placement.choose(target, q, stow=model.spec.named_pose("stow"))
    assert result.success, result.reason
    q[model.base_idx] = result.base_pose
    q[model.arm_idx] = result.q_arm
    assert checker.is_valid(q)
    assert np.linalg.norm(model.tcp_pose(q).translation - target.translation) < 1e-3


def test_unreachable_target_says_why(placement, cell):
    _, model, _ = cell
    q = model.configuration(model.spec.named_pose("home"), base_pose=np.zeros(3),
                            gripper_width=0.08)
    result = placement.choose(pin.SE3(DOWN, np.array([1.25, 0.55, 0.3])), q)  # under the table
    assert not result.success
    assert "no base pose reaches the target" in result.reason and "candidates" in result.reason
