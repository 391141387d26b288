"""The world builder gives a URDF's sliding fingers the jaw servo flexmm's MJCF has: they open
and close together to the width asked, and squeeze no harder than the force asked."""

import textwrap

import mujoco
import numpy as np
import pytest

from tests.robot.test_template import tiny_config

ANVIL = """\
<mujoco model="anvil">
  <compiler angle="radian"/>
  <option timestep="0.002" integrator="implicitfast" cone="elliptic" impratio="10"/>
  <worldbody>
    <geom name="floor" type="plane" size="2 2 0.05"/>
    <frame name="robot_mount" pos="0 0 0"/>
    <!-- between the tiny arm's fingers when it stands straight up -->
    <geom name="anvil" type="box" size="0.01 0.03 0.01" pos="0 0 0.51"/>
  </worldbody>
</mujoco>
"""


def _config(tmp_path):
    return tiny_config(tmp_path, "gripper: {joints: [left_finger_joint, right_finger_joint], "
                       "open_width: 0.08, max_force: 40}\ntcp: tool0\n")


def _scene(tmp_path, with_anvil):
    text = ANVIL if with_anvil else "\n".join(line for line in ANVIL.splitlines()
                                              if "anvil" not in line or "model" in line)
    (tmp_path / "anvil.xml").write_text(text)
    (tmp_path / "anvil.yaml").write_text("name: anvil\nmodel: anvil.xml\nlocations:\n"
                                         "  home: {base_pose: [0.0, 0.0, 0.0]}\n")
    return tmp_path / "anvil.yaml"


@pytest.mark.parametrize("width", [0.0, 0.03, 0.08])
def test_the_fingers_go_together_to_the_width_asked(tmp_path, width):
    from flexbt.sim import World

    world = World(str(_config(tmp_path)), str(_scene(tmp_path, with_anvil=False)))
    world.reset(0)
    world.robot.set_gripper(width)
    world.step_for(1.0)
    left, right = world.data.qpos[world.robot.grip_qadr]
    assert world.robot.gripper_width() == pytest.approx(width, abs=1e-3)
    assert left == pytest.approx(right, abs=1e-3)
    world.close()


@pytest.mark.parametrize("force", [10.0, 40.0])
def test_closing_on_something_squeezes_no_harder_than_asked(tmp_path, force):
    from flexbt.sim import World

    world = World(str(_config(tmp_path)), str(_scene(tmp_path, with_anvil=True)))
    world.reset(0)
    world.robot.set_gripper(0.0, force=force)
    world.step_for(1.0)
    m, d = world.model, world.data
    anvil = m.geom("anvil").id
    pressed = np.zeros(6)
    total = 0.0
    for i in range(d.ncon):
        if anvil in (d.contact[i].geom[0], d.contact[i].geom[1]):
            mujoco.mj_contactForce(m, d, i, pressed)
            total += pressed[0]
    # each finger (1 cm thick) stops at the anvil (2 cm wide): 1.5 cm out
    assert world.robot.gripper_width() == pytest.approx(0.03, abs=2e-3)
    # the servo pulls the fingers' mean opening: each finger presses half its force
    assert 0.8 * force / 2 < total / 2 <= force / 2 * 1.02
    world.close()


def test_a_camera_the_config_adds_to_a_link_is_where_the_planner_poses_it(tmp_path):
    from flexbt.perception.camera import CameraModel
    from flexbt.robot.model import RobotModel
    from flexbt.sim import World

    config = _config(tmp_path)
    config.write_text(config.read_text() + textwrap.dedent("""\
        cameras:
          wrist: {link: l3, pos: [0.04, 0.0, 0.05], xyaxes: [0, -1, 0, -1, 0, 0], fovy: 58}
        """))
    world = World(str(config), str(_scene(tmp_path, with_anvil=False)))
    robot = RobotModel(world.robot.spec)
    camera = CameraModel(world.model, world.robot.mj_name("wrist_camera"), robot,
                         world.robot.prefix)
    rng = np.random.default_rng(2)
    for _ in range(10):
        q_arm = rng.uniform(-1.5, 1.5, 3)
        world.data.qpos[world.robot.arm_qadr] = q_arm
        mujoco.mj_forward(world.model, world.data)
        pose = camera.pose(robot.configuration(q_arm, gripper_width=world.robot.gripper_width()))
        cid = world.model.camera(world.robot.mj_name("wrist_camera")).id
        np.testing.assert_allclose(pose.translation, world.data.cam_xpos[cid], atol=1e-9)
        gl = world.data.cam_xmat[cid].reshape(3, 3)
        np.testing.assert_allclose(pose.rotation, gl @ np.diag([1, -1, -1]), atol=1e-9)
    assert camera.fovy == pytest.approx(58)
    world.close()


@pytest.mark.parametrize(("camera", "message"), [
    ("{link: l9}", "unknown body 'l9'"),
    ("{link: l3, xyaxes: [1, 0, 0, 2, 0, 0]}", "two independent directions"),
    ("{link: l3, fovy: 200}", "under 180 degrees"),
])
def test_a_camera_on_a_link_is_checked(tmp_path, camera, message):
    from flexbt.errors import ConfigError
    from flexbt.robot.spec import load_robot_spec

    config = _config(tmp_path)
    config.write_text(config.read_text() + f"cameras:\n  wrist: {camera}\n")
    with pytest.raises(ConfigError, match=message):
        load_robot_spec(config)
