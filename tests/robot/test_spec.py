"""RobotSpec: the config is read, checked against the model, and errors name file and choices."""

import re

import pytest

from flexbt.errors import ConfigError, ModelError, UnknownNameError
from flexbt.robot.spec import load_robot_spec


def _edit(path, old, new):
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new, 1))


def test_flexmm_parts(flexmm_spec):
    s = flexmm_spec
    assert s.arm.dof == 7
    assert s.base is not None and s.gripper is not None and s.head is not None
    assert set(s.cameras) == {"head", "wrist"}
    assert {"home", "stow"} <= set(s.named_poses)
    assert len(s.arm.jerk_limits) == 7


def test_joint_limits_come_from_the_model(flexmm_spec):
    assert flexmm_spec.arm.lower[3] == pytest.approx(-3.0718)
    assert flexmm_spec.arm.upper[5] == pytest.approx(3.7525)


def test_unknown_joint_lists_the_joints(robot_dir):
    cfg = robot_dir / "flexmm.yaml"
    _edit(cfg, "joint6, joint7]\n  actuators", "joint6, j8]\n  actuators")
    with pytest.raises(ConfigError) as exc:
        load_robot_spec(cfg)
    msg = str(exc.value)
    assert str(cfg) in msg
    assert "unknown joint 'j8'; joints are: " in msg
    assert "joint7" in msg


def test_error_gives_line_and_column(robot_dir):
    cfg = robot_dir / "flexmm.yaml"
    _edit(cfg, "tcp: tcp", "tcp: flange_tip")
    with pytest.raises(ConfigError) as exc:
        load_robot_spec(cfg)
    assert re.search(re.escape(str(cfg)) + r":\d+:\d+: .*unknown frame \(site or body\) "
                     r"'flange_tip'", str(exc.value))


def test_yaml_syntax_error_names_the_line(robot_dir):
    cfg = robot_dir / "flexmm.yaml"
    _edit(cfg, "tcp: tcp", "tcp: [tcp")
    with pytest.raises(ConfigError, match=re.escape(str(cfg)) + r":\d+:\d+: YAML syntax error"):
        load_robot_spec(cfg)


def test_unknown_key_lists_valid_keys(robot_dir):
    cfg = robot_dir / "flexmm.yaml"
    _edit(cfg, "tcp: tcp", "tcp: tcp\ntool_frame: tcp")
    with pytest.raises(ConfigError, match="unknown key in robot 'tool_frame'; .*named_poses"):
        load_robot_spec(cfg)


def test_wrong_limit_count(robot_dir):
    cfg = robot_dir / "flexmm.yaml"
    _edit(cfg, "jerk_limits: [7500, 3750, 5000, 6250, 7500, 10000, 10000]",
          "jerk_limits: [7500, 3750]")
    with pytest.raises(ConfigError, match="arm.jerk_limits: expected 7 numbers, got 2"):
        load_robot_spec(cfg)


def test_named_pose_outside_joint_range(robot_dir):
    cfg = robot_dir / "flexmm.yaml"
    _edit(cfg, "home: [0.0, -0.785, 0.0, -2.356,", "home: [0.0, -0.785, 0.0, 0.5,")
    with pytest.raises(ConfigError, match=r"named_poses.home: value 3 \(0.5\) is outside"):
        load_robot_spec(cfg)


def test_unknown_robot_lists_robots():
    with pytest.raises(UnknownNameError, match="unknown robot 'r2d2'; robots are: .*flexmm"):
        load_robot_spec("r2d2")


def test_broken_model_file_names_file_and_mujoco_message(robot_dir):
    model = robot_dir / "flexmm.xml"
    _edit(model, '<joint name="joint4"', '<joint name="joint4" bogus="1"')
    with pytest.raises(ModelError) as exc:
        load_robot_spec(robot_dir / "flexmm.yaml")
    assert str(model) in str(exc.value) and "MuJoCo" in str(exc.value)
    assert "bogus" in str(exc.value)


def test_camera_lookup_by_role_or_name(flexmm_spec):
    assert flexmm_spec.camera("head").name == "head_camera"
    assert flexmm_spec.camera("wrist_camera").role == "wrist"
    with pytest.raises(UnknownNameError, match="cameras are: head, wrist"):
        flexmm_spec.camera("tail")


def test_the_wrist_sensor_is_read_and_checked(robot_dir, flexmm_spec):
    assert flexmm_spec.force_torque == ("wrist_force", "wrist_torque")
    cfg = robot_dir / "flexmm.yaml"
    _edit(cfg, "{force: wrist_force,", "{force: wrist_torque,")
    with pytest.raises(ConfigError, match="unknown force sensor 'wrist_torque'; force sensors "
                                          "are: wrist_force"):
        load_robot_spec(cfg)
