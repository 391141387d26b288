"""IKSolver: poses reached within tolerance, collision-free, ranked; failures say why."""

import numpy as np
import pinocchio as pin
import pytest

from flexbt.motion.ik import IKOptions, IKSolver

DOWN = np.diag([1.0, -1.0, -1.0])  # tool axis pointing down


@pytest.fixture(scope="module")
def ik(cell):
    _, model, checker = cell
    return IKSolver(model, checker)


@pytest.mark.parametrize("xyz", [(1.05, 0.55, 0.85), (1.2, 0.7, 0.82), (1.0, 0.35, 0.9)])
def test_reaches_the_pose(ik, cell, at_station_a, xyz):
    _, model, checker = cell
    target = pin.SE3(DOWN, np.array(xyz))
    result = ik.solve(target, at_station_a)
    assert result.success, result.reason
    q = at_station_a.copy()
    q[model.arm_idx] = result.q_arm
    pose = model.tcp_pose(q)
    assert np.linalg.norm(pose.translation - target.translation) < 1e-4
    assert np.linalg.norm(pin.log3(pose.rotation.T @ target.rotation)) < 1e-3
    assert checker.is_valid(q)
    spec = model.spec.arm
    assert np.all(result.q_arm >= spec.lower) and np.all(result.q_arm <= spec.upper)


def test_solutions_ranked_by_distance(ik, at_station_a, cell):
    _, model, _ = cell
    result = ik.solve(pin.SE3(DOWN, np.array([1.1, 0.5, 0.88])), at_station_a)
    current = at_station_a[model.arm_idx]
    dists = [np.linalg.norm(s - current) for s in result.solutions]
    assert dists == sorted(dists)


def test_free_rotation_about_the_tool_axis(ik, cell, at_station_a):
    _, model, _ = cell
    # yaw the target about the tool axis: with free_axis any yaw is accepted
    yawed = DOWN @ pin.rpy.rpyToMatrix(0, 0, 2.5)
    result = ik.solve(pin.SE3(yawed, np.array([1.1, 0.55, 0.85])), at_station_a, free_axis=True)
    assert result.success
    q = at_station_a.copy()
    q[model.arm_idx] = result.q_arm
    z = model.tcp_pose(q).rotation[:, 2]
    assert z @ yawed[:, 2] == pytest.approx(1.0, abs=1e-5)


def test_unreachable_says_so(ik, at_station_a):
    result = ik.solve(pin.SE3(DOWN, np.array([2.5, 0.55, 0.85])), at_station_a)
    assert not result.success and result.reason.startswith("unreachable")


def test_in_collision_says_so(ik, at_station_a):
    result = ik.solve(pin.SE3(DOWN, np.array([1.0, 0.3, 0.76])), at_station_a)
    assert not result.success
    assert "only in collision" in result.reason and "station_a_top" in result.reason


def test_same_seed_same_solution(cell, at_station_a):
    _, model, checker = cell
    target = pin.SE3(DOWN, np.array([1.15, 0.6, 0.86]))
    a = IKSolver(model, checker, IKOptions(seed=3)).solve(target, at_station_a)
    b = IKSolver(model, checker, IKOptions(seed=3)).solve(target, at_station_a)
    np.testing.assert_array_equal(a.q_arm, b.q_arm)


def test_cartesian_approach_is_straight(ik, cell, at_station_a):
    _, model, _ = cell
    start = ik.solve(pin.SE3(DOWN, np.array([1.05, 0.55, 0.95])), at_station_a)
    q = at_station_a.copy()
    q[model.arm_idx] = start.q_arm
    path, why = ik.cartesian_path(q, [0, 0, -1], 0.1)
    assert path is not None, why
    p0 = model.tcp_pose(q).translation
    for row in path:
        q[model.arm_idx] = row
        p = model.tcp_pose(q).translation
        assert np.linalg.norm(p[:2] - p0[:2]) < 1e-3  # stays on the vertical line
    assert p[2] == pytest.approx(p0[2] - 0.1, abs=1e-3)


def test_cartesian_move_into_the_table_stops_with_the_reason(ik, cell, at_station_a):
    _, model, _ = cell
    start = ik.solve(pin.SE3(DOWN, np.array([1.05, 0.55, 0.9])), at_station_a)
    q = at_station_a.copy()
    q[model.arm_idx] = start.q_arm
    path, why = ik.cartesian_path(q, [0, 0, -1], 0.3)
    assert path is None and "collision" in why and "station_a_top" in why


def test_a_cartesian_move_with_at_least_goes_as_far_as_it_can(ik, cell, at_station_a):
    """As MoveIt's path fraction: a line that stops past ``at_least`` is kept up to where it
    stops (restock_shelf seed 42: a lift stopped 5 mm short of its 10 cm and failed the pick)."""
    _, model, _ = cell
    start = ik.solve(pin.SE3(DOWN, np.array([1.05, 0.55, 0.9])), at_station_a)
    q = at_station_a.copy()
    q[model.arm_idx] = start.q_arm
    z0 = model.tcp_pose(q).translation[2]
    path, why = ik.cartesian_path(q, [0, 0, -1], 0.3, at_least=0.05)
    assert path is not None and "collision" in why
    assert ik.cartesian_path(q, [0, 0, -1], 0.3, at_least=0.3)[0] is None
    q[model.arm_idx] = path[-1]
    assert 0.05 <= z0 - model.tcp_pose(q).translation[2] < 0.3
