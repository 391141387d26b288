"""PlanningScene: perceived objects in the arm's collision scene, padded, less what is held or
allowed; a pipeline query keeps clear of them, except one the robot already touches."""

import itertools
from types import SimpleNamespace

import numpy as np
import pytest

from flexbt.errors import FlexbtError
from flexbt.motion.pipeline import MotionPipeline
from flexbt.motion.planning_scene import (
    PREFIX,
    PlanningScene,
    PlanningSceneOptions,
    estimate_obstacle,
)
from flexbt.scene.objects import GraspHints, ObjectSpec

BOX = ObjectSpec("box", "box", "red", "box", (0.06, 0.04, 0.05), 0.1, None, 0.03, GraspHints())
CUP = ObjectSpec("cup", "cup", "blue", "cylinder", (0.07, 0.09), 0.1, None, 0.03, GraspHints())


def _est(name, xyz, yaw=None):
    return SimpleNamespace(name=name, position=np.array(xyz, float), yaw=yaw)


def test_an_estimate_is_its_database_shape_grown_by_the_padding():
    box = estimate_obstacle(BOX, np.array([1.0, 0.0, 0.8]), np.pi / 2, padding=0.01)
    assert box.name == PREFIX + "box" and box.shape == "box"
    assert box.size == pytest.approx((0.08, 0.06, 0.07))
    assert box.quaternion == pytest.approx((np.cos(np.pi / 4), 0, 0, np.sin(np.pi / 4)))
    cup = estimate_obstacle(CUP, np.array([1.0, 0.0, 0.8]), None, padding=0.01)
    assert cup.shape == "cylinder" and cup.size == pytest.approx((0.045, 0.11))


def test_a_round_object_lying_is_a_level_cylinder_along_its_yaw():
    cup = estimate_obstacle(CUP, np.array([1.0, 0.0, 0.8]), np.pi / 6, padding=0.01, lying=True)
    assert cup.shape == "cylinder" and cup.size == pytest.approx((0.045, 0.11))
    axis = cup.placement().rotation[:, 2]
    assert axis == pytest.approx((np.cos(np.pi / 6), np.sin(np.pi / 6), 0.0), abs=1e-9)
    scene = PlanningScene(lambda: [SimpleNamespace(name="cup", position=np.array([1, 0, 0.8]),
                                                   yaw=0.0, lying=True)], {"cup": CUP})
    assert scene.obstacles()[0].placement().rotation[:, 2] == pytest.approx((1, 0, 0), abs=1e-9)


def test_what_is_held_or_allowed_is_left_out():
    scene = PlanningScene(lambda: [_est("box", (1, 0, 0.8)), _est("cup", (1, 0.2, 0.8))],
                          {"box": BOX, "cup": CUP})
    assert [o.name for o in scene.obstacles()] == [PREFIX + "box", PREFIX + "cup"]
    scene.held = lambda: "cup"
    with scene.allowing("box"):
        assert scene.obstacles() == []
    assert [o.name for o in scene.obstacles()] == [PREFIX + "box"]


def test_an_object_missing_from_the_database_is_not_an_obstacle():
    scene = PlanningScene(lambda: [_est("mystery", (1, 0, 0.8))], {"box": BOX})
    assert scene.obstacles() == []


def test_a_padding_beyond_5_cm_is_refused():
    with pytest.raises(FlexbtError, match="0 to 0.05 m"):
        PlanningSceneOptions(padding=0.2)


def test_a_descent_onto_a_perceived_box_is_refused_until_it_is_allowed(world):
    pipeline = MotionPipeline(world)
    tcp = world.robot.tcp_pose()[0]
    under = (tcp[0], tcp[1], tcp[2] - 0.08)  # the descent's last 4 cm go into it
    pipeline.scene = PlanningScene(lambda: [_est("box", under)], {"box": BOX})
    state = world.robot.state()
    blocked = pipeline.plan_cartesian(state, np.array([0, 0, -1.0]), 0.1)
    assert not blocked.success
    with pipeline.scene.allowing("box"):
        assert pipeline.plan_cartesian(state, np.array([0, 0, -1.0]), 0.1).success


def test_a_perceived_object_the_hand_already_touches_does_not_block_moving_away(world):
    pipeline = MotionPipeline(world)
    tcp = world.robot.tcp_pose()[0]
    pipeline.scene = PlanningScene(lambda: [_est("box", tcp)], {"box": BOX})
    up = pipeline.plan_cartesian(world.robot.state(), np.array([0, 0, 1.0]), 0.1)
    assert up.success, up.reason


def test_a_plan_from_touching_a_perceived_object_keeps_clear_of_it_after(world):
    """Order shift seed 2: a carry motion from beside a cup the held box touched (within the
    padding) was planned without the cup and swept the box through it. The plan now leaves the
    contact in a short first step and keeps clear of the object the rest of the way."""
    pipeline = MotionPipeline(world)
    state = world.robot.state()
    goal = np.array(pipeline.model.spec.named_pose("carry"))
    q = pipeline.configuration(state)
    start = q[pipeline.model.arm_idx].copy()
    q[pipeline.model.arm_idx] = start + 0.14 * (goal - start)  # on the straight way, grazing
    box = pipeline.model.tcp_pose(q).translation
    pipeline.scene = PlanningScene(lambda: [_est("box", box)], {"box": BOX})
    obstacles = pipeline.scene.obstacles()
    assert pipeline._touched(state, obstacles), "the hand should start touching the box"
    motion = pipeline.plan_to_joints(state, goal)
    assert motion.success, motion.reason
    path = motion.plan.waypoints
    assert np.max(np.abs(path[1] - path[0])) <= 0.15 + 1e-9  # only the way out of the contact
    with pipeline.checker.with_obstacles(obstacles):
        for a, b in itertools.pairwise(path[1:]):
            for t in np.linspace(0.0, 1.0, 30):
                q[pipeline.model.arm_idx] = a + t * (b - a)
                assert not pipeline.checker.in_collision(q)
