"""Bring your own robot: the MotionBenchMaker Panda (URDF with meshes) in MuJoCo and Pinocchio."""

import mujoco
import numpy as np
import pytest

from .conftest import MBM_PANDA, PANDA_CONFIG

pytestmark = pytest.mark.skipif(
    not (MBM_PANDA / "panda.urdf").is_file(),
    reason=f"the MotionBenchMaker Panda is not at {MBM_PANDA} (../shared beside the project)")


@pytest.fixture(scope="module")
def panda_world():
    from flexbt.sim import World

    w = World(str(PANDA_CONFIG), "empty")
    yield w
    w.close()


@pytest.fixture(scope="module")
def panda_model(panda_world):
    from flexbt.robot.model import RobotModel

    return RobotModel(panda_world.robot.spec)


def test_panda_loads_in_both(panda_world, panda_model):
    assert panda_model.model.nq == 7
    assert panda_world.robot.spec.arm.dof == 7
    assert len(panda_model.collision_model.geometryObjects) > 0


def test_panda_kinematics_agree(panda_world, panda_model):
    m, d = panda_world.model, panda_world.data
    body = m.body(panda_world.robot.mj_name("panda_grasptarget")).id
    rng = np.random.default_rng(11)
    for _ in range(100):
        q = panda_model.random_configuration(rng)
        d.qpos[panda_world.robot.arm_qadr] = q[panda_model.arm_idx]
        mujoco.mj_kinematics(m, d)
        pose = panda_model.tcp_pose(q)
        np.testing.assert_allclose(pose.translation, d.xpos[body], atol=1e-6)
        np.testing.assert_allclose(pose.rotation, d.xmat[body].reshape(3, 3), atol=1e-6)


def test_panda_is_driven_by_added_servos(panda_world):
    panda_world.reset(0)
    target = np.array([0.3, -0.5, 0.2, -2.0, 0.1, 1.6, 0.5])
    panda_world.robot.set_arm_target(target)
    panda_world.step_for(3.0)
    np.testing.assert_allclose(panda_world.robot.state().q_arm, target, atol=0.01)


def test_a_clearance_margin_keeps_goals_off_the_floor(panda_world, panda_model):
    # a goal the servos settle a few mrad off must not lie within a hair of the floor
    from flexbt.testing.robot_check import Clearance

    tight, kept = Clearance(panda_world, panda_model), Clearance(panda_world, panda_model, 0.05)
    spec, m = panda_world.robot.spec, panda_world.model
    floor = [g for g in range(m.ngeom) if g not in set(panda_world.robot.geoms())]
    rng = np.random.default_rng(0)
    refused = 0
    for _ in range(300):
        q = rng.uniform(spec.arm.lower, spec.arm.upper)
        if kept(q):
            assert tight(q)  # the margin only ever refuses more
        elif tight(q):
            refused += 1  # clear, but a link within 5 cm of the floor
            d = mujoco.MjData(m)
            d.qpos[kept._qpos] = q
            mujoco.mj_forward(m, d)
            near = min(mujoco.mj_geomDistance(m, d, g, f, 0.1, None)
                       for g in kept._geoms for f in floor)
            assert 0 <= near < 0.05
    assert refused > 0
