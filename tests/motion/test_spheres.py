"""SphereChecker: conservative for primitives, agrees with the exact checker's free space, edges."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from flexbt.motion.collision import CollisionChecker
from flexbt.motion.obstacle import Obstacle
from flexbt.motion.planner import ArmPlanner, PlannerOptions, first_invalid_segment
from flexbt.motion.spheres import SphereChecker

OBSTACLES = [Obstacle("table", "box", (0.7, 1.0, 0.04), (1.0, 0.0, 0.73)),
             Obstacle("post", "cylinder", (0.05, 1.0), (0.6, 0.3, 0.5)),
             Obstacle("ball", "sphere", (0.08,), (0.5, -0.3, 1.1)),
             Obstacle("rail", "capsule", (0.03, 0.8), (0.55, 0.0, 1.3), (0.7071, 0.7071, 0, 0))]


@pytest.fixture(scope="module")
def checkers(flexmm_model):
    exact = CollisionChecker(flexmm_model, OBSTACLES)
    base = flexmm_model.configuration(flexmm_model.spec.named_pose("home"), gripper_width=0.08)
    return exact, SphereChecker(flexmm_model, OBSTACLES, base, exact.self_pairs), base


def test_spheres_cover_the_primitives(checkers, flexmm_model):
    """Every configuration the exact checker finds in collision, the spheres do too."""
    exact, spheres, base = checkers
    rng = np.random.default_rng(0)
    spec = flexmm_model.spec.arm
    misses = 0
    n = 1500
    free = 0
    for _ in range(n):
        q_arm = rng.uniform(spec.lower, spec.upper)
        q = base.copy()
        q[flexmm_model.arm_idx] = q_arm
        hit = exact.in_collision(q)
        free += not hit
        misses += hit and spheres.is_valid(q_arm)
    assert misses == 0
    assert free > 100  # and it still finds free space


def test_edge_check_matches_states(checkers, flexmm_model):
    _, spheres, _ = checkers
    home = flexmm_model.spec.named_pose("home")
    into_table = home.copy()
    into_table[1] = 1.2  # the arm swings down through the table
    states = [home + (into_table - home) * t for t in np.linspace(0, 1, 200)[1:]]
    expected = all(spheres.is_valid(q) for q in states)
    assert spheres.motion_valid(home, into_table, 0.005) == expected
    assert not expected
    assert spheres.motion_valid(home, home + 0.01, 0.005)


def test_planner_with_edge_checker_gives_exactly_valid_paths(checkers, flexmm_model):
    exact, spheres, base = checkers
    spec = flexmm_model.spec.arm
    idx = flexmm_model.arm_idx
    q = base.copy()

    def valid(q_arm):
        q[idx] = q_arm
        return exact.is_valid(q)

    start = flexmm_model.spec.named_pose("home")
    goal = np.array([-1.2, 0.6, 0.0, -1.6, 0.0, 2.2, 0.785])
    planner = ArmPlanner(spheres.is_valid, np.array(spec.lower), np.array(spec.upper),
                         PlannerOptions(time_limit=3.0), spheres.motion_valid)
    plan = planner.plan(start, goal)
    assert plan.success, plan.reason
    # the spheres contain the primitives, so the path is free for the exact checker too
    assert first_invalid_segment(plan.waypoints, valid, 0.005) is None


def test_no_configuration_puts_a_sphere_outside_the_reach_ball(checkers, flexmm_model):
    import pinocchio as pin

    _, spheres, base = checkers
    centre, radius = spheres._reach
    model, data = flexmm_model.model, flexmm_model.model.createData()
    rng = np.random.default_rng(3)
    spec = flexmm_model.spec.arm
    for _ in range(300):
        q = base.copy()
        q[flexmm_model.arm_idx] = rng.uniform(spec.lower, spec.upper)
        pin.forwardKinematics(model, data, q)
        for joint, c, r in zip(spheres.sphere_joint, spheres.sphere_center,
                               spheres.sphere_radius, strict=True):
            assert np.linalg.norm(data.oMi[int(joint)].act(c) - centre) + r <= radius


def test_against_some_obstacles_checks_those_alone_and_none_out_of_reach(checkers,
                                                                        flexmm_model):
    _, spheres, _ = checkers
    far = Obstacle("far", "box", (0.2, 0.2, 0.2), (5.0, 0.0, 0.5))
    assert spheres.against([far]) is None
    ball = OBSTACLES[2]  # in the way of some configurations
    only = spheres.against([ball])
    rng = np.random.default_rng(4)
    spec = flexmm_model.spec.arm
    alone = SphereChecker(flexmm_model, [ball], spheres.base_q, [])
    for _ in range(300):
        q_arm = rng.uniform(spec.lower, spec.upper)
        assert only.is_valid(q_arm) == alone.is_valid(q_arm)


@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2**31), st.integers(8, 40),
       st.tuples(*[st.floats(0.01, 0.2)] * 3))
def test_a_mesh_cover_holds_every_point_of_its_hull(seed, n, scales):
    import coal

    from flexbt.motion.spheres import _cover_convex

    # points in general position (qhull crashes on some degenerate sets: a mesh's are not)
    rng = np.random.default_rng(seed)
    points = rng.normal(size=(n, 3)) * scales  # long, flat and round hulls
    vec = coal.StdVec_Vec3s()
    for p in points:
        vec.append(p)
    hull = coal.ConvexBase.convexHull(vec, True, "Qt")
    spheres = _cover_convex(hull)
    centres, radii = np.array([c for c, _ in spheres]), np.array([r for _, r in spheres])
    corners = np.asarray(hull.points())
    inside = rng.dirichlet(np.ones(len(corners)), 200) @ corners  # points within the hull
    for p in np.vstack([corners, inside]):
        assert np.min(np.linalg.norm(centres - p, axis=1) - radii) <= 1e-9


def test_robots_check_says_a_mesh_robots_cover_is_conservative():
    from flexbt.testing.robot_check import CheckOptions, check_robot

    from ..conftest import MBM_PANDA, PANDA_CONFIG

    if not (MBM_PANDA / "panda.urdf").is_file():
        pytest.skip(f"the MotionBenchMaker Panda is not at {MBM_PANDA}")
    report = check_robot(PANDA_CONFIG, CheckOptions(samples=5))
    assert report["spheres_conservative"] is True and report["spheres"] > 0
    assert report["spheres_outside_max_m"] == 0.0
