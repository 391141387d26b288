"""PlanCache: stored paths offered for nearby queries, nearest first, re-validated before use;
a blocked one is dropped and planned again."""

from types import SimpleNamespace

import numpy as np
import pytest

from flexbt.errors import FlexbtError
from flexbt.motion.collision import CollisionChecker
from flexbt.motion.obstacle import Obstacle
from flexbt.motion.plan_cache import PlanCache, PlanCacheOptions
from flexbt.motion.planner import ArmPlanner

from .test_planner import GOAL, START, _densely_valid

CONTEXT = ("station_a", ())


def _path(*rows):
    return np.array(rows, float)


def test_a_query_near_a_stored_path_gets_it_joined_to_its_own_ends():
    cache = PlanCache(PlanCacheOptions(radius=0.1))
    cache.store(CONTEXT, _path([0, 0], [1, 1], [2, 0]))
    (c,) = cache.candidates(CONTEXT, np.array([0.05, 0]), np.array([2, 0.08]))
    np.testing.assert_allclose(c.path, [[0.05, 0], [0, 0], [1, 1], [2, 0], [2, 0.08]])
    assert (c.first, c.last) == (1, 3)


def test_what_a_stored_path_was_not_checked_against_is_named():
    cache = PlanCache()
    fixture, moved = Obstacle("table", "box", (1, 1, 1), (2, 0, 0)), \
        Obstacle("cup", "sphere", (0.05,), (1, 0, 1))
    cache.store(CONTEXT, _path([0, 0], [2, 0]), frozenset({fixture}), b"base here")
    now = frozenset({fixture, moved})
    (same,) = cache.candidates(CONTEXT, np.zeros(2), np.array([2, 0]), now, b"base here")
    assert same.new == (moved,)
    (elsewhere,) = cache.candidates(CONTEXT, np.zeros(2), np.array([2, 0]), now, b"moved base")
    assert elsewhere.new is None  # the robot's other joints differ: check it all


def test_a_query_beyond_the_radius_or_in_another_context_gets_nothing():
    cache = PlanCache(PlanCacheOptions(radius=0.1))
    cache.store(CONTEXT, _path([0, 0], [2, 0]))
    assert cache.candidates(CONTEXT, np.array([0.2, 0]), np.array([2, 0])) == []
    assert cache.candidates(("elsewhere", ()), np.array([0, 0]), np.array([2, 0])) == []


def test_the_nearest_stored_path_is_offered_first_and_the_least_recent_dropped():
    cache = PlanCache(PlanCacheOptions(radius=0.5, capacity=2))
    cache.store(CONTEXT, _path([0.3, 0], [2, 0]))
    cache.store(CONTEXT, _path([0.1, 0], [2, 0]))
    first = cache.candidates(CONTEXT, np.zeros(2), np.array([2, 0]))
    assert [c.path[1, 0] for c in first] == [0.1, 0.3]
    cache.accept(CONTEXT, first[1].key)   # the older one, used: recent again
    cache.store(CONTEXT, _path([0.2, 0], [2, 0]))  # the other is dropped
    assert len(cache) == 2


def test_options_are_checked():
    with pytest.raises(FlexbtError, match="radius must be positive"):
        PlanCacheOptions(radius=0)


@pytest.fixture(scope="module")
def arm(flexmm_model):
    q = flexmm_model.configuration(flexmm_model.spec.named_pose("home"), gripper_width=0.08)
    spec = flexmm_model.spec.arm
    return flexmm_model, q, np.array(spec.lower), np.array(spec.upper)


def _planner(arm, obstacles):
    model, q, lower, upper = arm
    checker = CollisionChecker(model, obstacles)
    q = q.copy()

    def valid(qa):
        q[model.arm_idx] = qa
        return checker.is_valid(q)

    return ArmPlanner(valid, lower, upper), valid


WALL = Obstacle("wall", "box", (0.04, 0.5, 0.6), (0.55, -0.05, 0.95))


def test_a_perturbed_repeat_reuses_the_path_and_it_is_clear(arm):
    planner, valid = _planner(arm, [WALL])
    cache = PlanCache()
    first = planner.plan(START, GOAL, cache, CONTEXT)
    assert first.success and not first.cached and len(first.waypoints) > 2
    start = START + np.random.default_rng(1).uniform(-0.05, 0.05, START.size)
    again = planner.plan(start, GOAL, cache, CONTEXT)
    assert again.cached and again.plan_ms == 0.0
    np.testing.assert_allclose(again.waypoints[0], start)
    assert _densely_valid(valid, again.waypoints)


def test_a_stored_path_an_obstacle_now_blocks_is_dropped_and_planned_again(arm):
    clear, _ = _planner(arm, [WALL])
    cache = PlanCache()
    stored = clear.plan(START, GOAL, cache, CONTEXT)
    # a box put down where the stored path's middle waypoint has the hand
    model, q, _, _ = arm
    mid = stored.waypoints[len(stored.waypoints) // 2]
    q_mid = q.copy()
    q_mid[model.arm_idx] = mid
    elbow = model.frame_pose(q_mid, model.spec.tcp).translation
    box = Obstacle("box", "box", (0.15, 0.15, 0.15), tuple(elbow))
    blocked, valid = _planner(arm, [WALL, box])
    again = blocked.plan(START, GOAL, cache, CONTEXT)
    assert cache.rejected == 1 and not again.cached
    assert again.success and _densely_valid(valid, again.waypoints)


def test_the_pipeline_reuses_a_path_and_never_one_an_object_now_blocks(world):
    from dataclasses import replace

    from flexbt.motion.pipeline import MotionPipeline
    from flexbt.motion.planning_scene import PlanningScene, estimate_obstacle
    from flexbt.scene.objects import GraspHints, ObjectSpec

    pipeline = MotionPipeline(world)
    objects = []
    box = ObjectSpec("box", "box", "red", "box", (0.2, 0.2, 0.2), 0.1, None, 0.03, GraspHints())
    pipeline.scene = PlanningScene(lambda: objects, {"box": box})
    state = world.robot.state()
    look = np.array(pipeline.model.spec.named_pose("look"))
    first = pipeline.plan_to_joints(state, look).plan
    assert first.success and not first.cached
    nudged = replace(state, q_arm=state.q_arm + 0.03)
    again = pipeline.plan_to_joints(nudged, look).plan
    assert again.cached  # checked against nothing new: only its connections
    # a perceived box where the stored path's middle has the hand
    model = pipeline.model
    q = pipeline.configuration(state)
    q[model.arm_idx] = first.waypoints[len(first.waypoints) // 2] if len(first.waypoints) > 2 \
        else (first.waypoints[0] + first.waypoints[-1]) / 2
    objects.append(SimpleNamespace(name="box", yaw=0.0,
                                   position=model.frame_pose(q, model.spec.tcp).translation))
    blocked = pipeline.plan_to_joints(nudged, look)
    exact = estimate_obstacle(box, objects[0].position, 0.0)
    checker = pipeline.checker
    q = pipeline.configuration(nudged)

    def valid(q_arm):
        q[model.arm_idx] = q_arm
        return checker.is_valid(q)

    assert pipeline.cache.rejected >= 1
    if blocked.success:
        with checker.with_obstacles([exact]):
            assert _densely_valid(valid, blocked.plan.waypoints)
