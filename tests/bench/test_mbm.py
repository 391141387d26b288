"""MotionBenchMaker problems load as given and plan with flexbt's checker."""

import numpy as np
import pytest

from flexbt.bench.mbm import default_problems, load_problems, panda_spec
from flexbt.bench.plan import bench_mbm
from flexbt.motion.collision import CollisionChecker
from flexbt.motion.planner import PlannerOptions
from flexbt.robot.model import RobotModel

from ..conftest import MBM_PANDA

pytestmark = pytest.mark.skipif(
    not (MBM_PANDA / "problems.tar.bz2").is_file(),
    reason=f"MotionBenchMaker problems are not at {MBM_PANDA} (../shared beside the project)")

MBM_DIR = MBM_PANDA.parent


def test_problems_load_with_valid_endpoints():
    robot = RobotModel(panda_spec(MBM_DIR))
    problems = load_problems(default_problems(MBM_DIR), ["table_pick", "cage"], limit=3)
    assert len(problems) == 6
    for problem in problems:
        assert problem.obstacles and problem.start.shape == (7,)
        checker = CollisionChecker(robot, problem.obstacles)
        for q_arm in (problem.start, problem.goal):
            q = robot.neutral()
            q[robot.arm_idx] = q_arm
            assert checker.is_valid(q), checker.describe_collision(q)


def test_bench_solves_table_pick_problems():
    # a generous time limit: this checks that the problems are solvable as loaded, not speed
    result = bench_mbm(MBM_DIR, PlannerOptions(time_limit=20.0), scenes=["table_pick"], limit=2)
    assert result["total"] == 2
    assert result["solved"] == 2, result["failures"]
    assert np.isfinite(result["median_ms"])
    assert {"solved", "total", "median_ms", "p95_ms", "median_simplify_ms",
            "median_path_length"} <= set(result)


def test_the_cover_of_the_meshes_gives_paths_the_meshes_accept():
    from flexbt.bench.mbm import default_problems, load_problems, panda_spec
    from flexbt.motion.collision import CollisionChecker
    from flexbt.motion.planner import ArmPlanner, first_invalid_segment
    from flexbt.motion.spheres import SphereChecker, sure_or_exact
    from flexbt.robot.model import RobotModel

    robot = RobotModel(panda_spec(MBM_DIR))
    problem = load_problems(default_problems(MBM_DIR), ["table_pick"], 1)[0]
    exact, q = CollisionChecker(robot, problem.obstacles), robot.neutral()

    def valid(q_arm):
        q[robot.arm_idx] = q_arm
        return exact.is_valid(q)

    state, edge = sure_or_exact(SphereChecker(robot, problem.obstacles, q, exact.self_pairs),
                                valid)
    options = PlannerOptions(time_limit=20.0)
    plan = ArmPlanner(state, np.array(robot.spec.arm.lower), np.array(robot.spec.arm.upper),
                      options, edge).plan(problem.start, problem.goal)
    assert plan.success, plan.reason
    assert first_invalid_segment(plan.waypoints, valid, options.validation_step) is None


def test_a_relative_mbm_dir_finds_the_meshes(monkeypatch):
    # `flexbt bench plan --suite mbm --mbm-dir ../shared/...` from the project folder: the
    # meshes are found however the folder is written
    import os

    monkeypatch.chdir(MBM_DIR.parent)
    relative = os.path.relpath(MBM_DIR)
    result = bench_mbm(relative, PlannerOptions(time_limit=5.0), scenes=["table_pick"], limit=1)
    assert result["total"] == 1


def test_a_collision_objects_own_pose_places_its_primitives():
    # MoveIt: a primitive's pose is relative to its object's pose (turned a quarter about z and
    # moved by 1 m in x here: the primitive 0.5 m along the object's x ends 0.5 m along world y)
    from flexbt.bench.mbm import _obstacles

    s = 2 ** -0.5
    scene = {"world": {"collision_objects": [{
        "id": "box", "pose": {"position": [1.0, 0.0, 0.0], "orientation": [0, 0, s, s]},
        "primitives": [{"type": "box", "dimensions": [0.1, 0.2, 0.3]}],
        "primitive_poses": [{"position": [0.5, 0.0, 0.0], "orientation": [0, 0, 0, 1]}]}]}}
    (obstacle,) = _obstacles(scene)
    assert np.allclose(obstacle.position, (1.0, 0.5, 0.0))
    assert np.allclose(np.abs(obstacle.quaternion), (s, 0, 0, s))


def test_the_sphere_paths_the_meshes_reject_are_told_by_the_links_touching():
    # cage: the spherized Panda's paths the meshes reject there meet the cage's bars
    result = bench_mbm(MBM_DIR, PlannerOptions(time_limit=5.0), scenes=["cage"], limit=6)
    rejected = result["solved"] - result["mesh_valid"]
    assert rejected > 0 and sum(result["mesh_rejected_by"].values()) >= rejected
    for pair in result["mesh_rejected_by"]:
        a, b = pair.split("/")
        assert a <= b and ("panda_" in a or a == "obstacle")
