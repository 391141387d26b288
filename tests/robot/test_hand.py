"""An MJCF hand bolted onto an arm by its config (``hand:``): MuJoCo and Pinocchio put its
bodies, TCP and camera at the same place, its names carry the prefix, and mistakes say what to
fix."""

from pathlib import Path

import mujoco
import numpy as np
import pytest

from flexbt.errors import ConfigError, ModelError
from tests.robot.test_template import URDF, tiny_config

JAWS = Path(__file__).resolve().parents[2] / "examples" / "fixed_ur5" / "jaws.xml"


def _config(tmp_path, hand=f"{{model: {JAWS}, at: tool0}}"):
    return tiny_config(tmp_path, f"hand: {hand}\ntcp: hand/tcp\n")


def test_the_hand_is_where_pinocchio_and_mujoco_both_put_it(tmp_path):
    from flexbt.robot.model import RobotModel
    from flexbt.sim import World

    world = World(str(_config(tmp_path)), "empty")
    robot = RobotModel(world.robot.spec)
    m, d = world.model, world.data
    rng = np.random.default_rng(4)
    for _ in range(20):
        q = robot.random_configuration(rng)
        for jid in range(1, robot.model.njoints):
            mj = m.joint(world.robot.mj_name(robot.model.names[jid])).id
            d.qpos[m.jnt_qposadr[mj]] = q[robot.model.idx_qs[jid]]
        mujoco.mj_kinematics(m, d)
        site = m.site(world.robot.mj_name("hand/tcp")).id
        np.testing.assert_allclose(robot.tcp_pose(q).translation, d.site_xpos[site], atol=1e-9)
        for body in ("hand/hand", "hand/left_finger", "hand/right_finger"):
            bid = m.body(world.robot.mj_name(body)).id
            np.testing.assert_allclose(robot.frame_pose(q, body).translation, d.xpos[bid],
                                       atol=1e-9)
    names = {o.name for o in robot.collision_model.geometryObjects}
    assert {"hand/pad_left", "hand/pad_right", "hand/hand_c"} <= names
    assert "hand/wrist_cam_box" not in names  # visual only
    world.close()


def test_an_unknown_link_is_named_with_the_arms_links(tmp_path):
    from flexbt.robot.spec import load_robot_spec

    with pytest.raises(ConfigError) as exc:
        load_robot_spec(_config(tmp_path, f"{{model: {JAWS}, at: tool9}}"))
    assert "unknown link 'tool9'" in str(exc.value) and "tool0" in str(exc.value)


def test_a_hand_must_be_an_mjcf_file(tmp_path):
    from flexbt.robot.spec import load_robot_spec

    (tmp_path / "hand.urdf").write_text(URDF)
    with pytest.raises(ConfigError, match="a hand is an MJCF file"):
        load_robot_spec(_config(tmp_path, "{model: hand.urdf, at: tool0}"))


def test_a_body_and_a_joint_of_one_name_is_a_clear_error(tmp_path):
    from flexbt.robot.model import RobotModel
    from flexbt.robot.spec import load_robot_spec

    clash = tmp_path / "clash.xml"
    clash.write_text(JAWS.read_text().replace('<body name="left_finger"',
                                              '<body name="finger_left"'))
    spec = load_robot_spec(_config(tmp_path, f"{{model: {clash}, at: tool0}}"))
    with pytest.raises(ModelError, match="give its bodies and joints different names"):
        RobotModel(spec)
