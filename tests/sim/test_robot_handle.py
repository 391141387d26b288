import mujoco
import numpy as np


def test_tcp_views_follow_the_simulation_and_agree_with_tcp_pose(world):
    pos, mat, quat = world.robot.tcp_views()
    world.data.qpos[world.robot.arm_qadr] += 0.3
    mujoco.mj_forward(world.model, world.data)
    want_pos, want_rot = world.robot.tcp_pose()
    assert np.allclose(pos, want_pos) and np.allclose(mat.reshape(3, 3), want_rot)
    from_mat = np.empty(4)
    mujoco.mju_mat2Quat(from_mat, want_rot.reshape(-1))
    assert quat is not None and np.isclose(abs(quat @ from_mat), 1.0)


def test_a_tcp_site_turned_on_its_body_has_no_quaternion_view(world):
    site = world.robot._tcp_site
    world.model.site_quat[site] = [0.0, 1.0, 0.0, 0.0]
    assert world.robot.tcp_views()[2] is None
