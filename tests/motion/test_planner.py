"""ArmPlanner: exact, collision-free (checked densely, independently of OMPL), repeatable."""

import itertools

import numpy as np
import pytest

from flexbt.errors import FlexbtError
from flexbt.motion.collision import CollisionChecker
from flexbt.motion.obstacle import Obstacle
from flexbt.motion.planner import ArmPlanner, PlannerOptions


@pytest.fixture(scope="module")
def setup(flexmm_model):
    # A wall in front of the robot, between home and a pose reaching down to the right.
    wall = Obstacle("wall", "box", (0.04, 0.5, 0.6), (0.55, -0.05, 0.95))
    checker = CollisionChecker(flexmm_model, [wall])
    q = flexmm_model.configuration(flexmm_model.spec.named_pose("home"), gripper_width=0.08)
    idx = flexmm_model.arm_idx

    def valid(qa):
        q[idx] = qa
        return checker.is_valid(q)

    spec = flexmm_model.spec.arm
    return valid, np.array(spec.lower), np.array(spec.upper)


START = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
GOAL = np.array([-1.2, 0.6, 0.0, -1.6, 0.0, 2.2, 0.785])


def _densely_valid(valid, waypoints, step=0.005):
    for a, b in itertools.pairwise(waypoints):
        n = max(2, int(np.ceil(np.max(np.abs(b - a)) / step)) + 1)
        for t in np.linspace(0, 1, n):
            if not valid(a + t * (b - a)):
                return False
    return True


def test_goal_needs_a_detour(setup):
    valid, _, _ = setup
    assert valid(START) and valid(GOAL)
    assert not _densely_valid(valid, np.array([START, GOAL]))


@pytest.mark.parametrize("name", ["RRTConnect", "RRTstar", "PRMstar", "BITstar"])
def test_plan_is_exact_and_collision_free(setup, name):
    valid, lo, hi = setup
    opts = PlannerOptions(planner=name, time_limit=2.0 if name == "RRTConnect" else 3.0)
    plan = ArmPlanner(valid, lo, hi, opts).plan(START, GOAL)
    assert plan.success, plan.reason
    np.testing.assert_allclose(plan.waypoints[0], START)
    np.testing.assert_allclose(plan.waypoints[-1], GOAL)
    assert np.all(plan.waypoints >= lo - 1e-9) and np.all(plan.waypoints <= hi + 1e-9)
    assert _densely_valid(valid, plan.waypoints, step=opts.validation_step)


def test_same_seed_same_plan(setup):
    valid, lo, hi = setup
    a = ArmPlanner(valid, lo, hi, PlannerOptions(seed=5)).plan(START, GOAL)
    b = ArmPlanner(valid, lo, hi, PlannerOptions(seed=5)).plan(START, GOAL)
    np.testing.assert_array_equal(a.waypoints, b.waypoints)


class _SlowClock:
    """A machine so loaded that every clock read finds 0.2 s more gone."""

    def __init__(self) -> None:
        self.now = 0.0

    def perf_counter(self) -> float:
        self.now += 0.2
        return self.now


def test_a_loaded_machine_plans_the_same_path(setup, monkeypatch):
    import flexbt.motion.planner as planner_module

    valid, lo, hi = setup
    # a short range: a long raw path, so that the rounds matter; the search is not what is timed
    opts = PlannerOptions(seed=2, range=0.2, time_limit=30.0)
    idle = ArmPlanner(valid, lo, hi, opts).plan(START, GOAL)
    monkeypatch.setattr(planner_module, "time", _SlowClock())
    loaded = ArmPlanner(valid, lo, hi, opts).plan(START, GOAL)
    assert len(idle.waypoints) > 2  # it was shortcut, not a straight line
    np.testing.assert_array_equal(idle.waypoints, loaded.waypoints)


def test_free_straight_line_is_returned_directly(setup):
    valid, lo, hi = setup
    goal = START + np.array([0.2, 0, 0, 0, 0, 0, 0])
    plan = ArmPlanner(valid, lo, hi).plan(START, goal)
    assert plan.success and len(plan.waypoints) == 2


def test_start_in_collision_is_a_reason(setup):
    valid, lo, hi = setup
    inside = np.array([0.0, 0.3, 0.0, -1.2, 0.0, 1.5, 0.785])
    assert not valid(inside)
    plan = ArmPlanner(valid, lo, hi).plan(inside, GOAL)
    assert not plan.success and plan.reason == "start is in collision"


def test_a_start_just_in_collision_is_planned_from_a_free_state_beside_it(setup):
    """As MoveIt's FixStartStateCollision: an arm left grazing the wall (a descent that
    pressed on a part) is planned from the nearest free state found, its path's first step."""
    valid, lo, hi = setup
    inside = np.array([0.0, 0.3, 0.0, -1.2, 0.0, 1.5, 0.785])
    ts = np.linspace(0, 1, 401)
    first = next(t for t in ts if not valid(START + t * (inside - START)))
    grazing = START + (first + 0.005) * (inside - START)
    assert not valid(grazing)
    plan = ArmPlanner(valid, lo, hi).plan(grazing, GOAL)
    assert plan.success, plan.reason
    np.testing.assert_array_equal(plan.waypoints[0], grazing)
    assert valid(plan.waypoints[1]) and np.max(np.abs(plan.waypoints[1] - grazing)) <= 0.15
    assert _densely_valid(valid, plan.waypoints[1:])
    refused = ArmPlanner(valid, lo, hi, PlannerOptions(start_jiggle=0.0)).plan(grazing, GOAL)
    assert not refused.success and refused.reason == "start is in collision"


def test_goal_outside_limits_is_a_reason(setup):
    valid, lo, hi = setup
    plan = ArmPlanner(valid, lo, hi).plan(START, GOAL + np.array([0, 0, 0, 5.0, 0, 0, 0]))
    assert not plan.success and "goal is outside the joint limits (joint 3" in plan.reason


def test_a_start_a_servo_left_just_past_a_limit_is_planned_from_the_limit(setup):
    # a joint sent to its limit settles ~2 mrad past it; every later plan was refused from there
    valid, lo, hi = setup
    start = START.copy()
    start[3] = lo[3] - 0.003
    plan = ArmPlanner(valid, lo, hi).plan(start, GOAL)
    assert plan.success and plan.waypoints[0][3] == pytest.approx(lo[3])
    start[3] = lo[3] - 0.05
    plan = ArmPlanner(valid, lo, hi).plan(start, GOAL)
    assert not plan.success and "start is outside the joint limits (joint 3" in plan.reason


def test_unreachable_goal_fails_within_the_time_limit(setup):
    valid, lo, hi = setup

    def split(q):  # a slab across joint 1 that no path can cross
        return valid(q) and not (-0.5 < q[0] < -0.3)

    plan = ArmPlanner(split, lo, hi, PlannerOptions(time_limit=0.3)).plan(START, GOAL)
    assert not plan.success and "no collision-free path found within 0.3 s" in plan.reason
    assert plan.plan_ms < 1000


def test_unknown_planner_lists_planners():
    with pytest.raises(FlexbtError, match="unknown planner 'A\\*'; planners are: RRTConnect"):
        PlannerOptions(planner="A*")


def test_a_sliver_the_planners_steps_miss_is_planned_round_at_the_last_try():
    """An obstacle thinner than OMPL's check step (it steps by distance, the final check by the
    largest joint step, so their states differ) lies across the straight line: every search
    returned that line and the dense check refused it (an arm beside its tool stand, order
    shift seed 8). The last search checks motions as the dense check does."""
    def valid(q):
        return not (abs(q[0] - 0.37) < 0.001 and abs(q[1]) < 0.5)

    planner = ArmPlanner(valid, np.array([-3.0, -3.0]), np.array([3.0, 3.0]), PlannerOptions())
    plan = planner.plan(np.array([0.0, 0.0]), np.array([1.0, 0.3]))
    assert plan.success, plan.reason
    assert len(plan.waypoints) > 2 and planner._first_invalid(plan.waypoints) is None
