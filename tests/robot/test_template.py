"""flexbt robots init: a config written from a URDF loads, names the arm's chain, its TCP, its
gripper and the SRDF's poses, and passes flexbt robots check."""

import json
import math

import pytest

from flexbt.cli import main

INERTIA = ('<inertial><mass value="0.5"/><inertia ixx="0.001" iyy="0.001" izz="0.001" ixy="0" '
           'ixz="0" iyz="0"/></inertial>')


def _link(name, size="0.04 0.04 0.1"):
    return (f'<link name="{name}">{INERTIA}<collision><origin xyz="0 0 0.05"/><geometry>'
            f'<box size="{size}"/></geometry></collision></link>')


def _joint(name, kind, parent, child, z=0.12, axis="0 1 0", lo=-2.0, hi=2.0):
    return (f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
            f'<origin xyz="0 0 {z}"/><axis xyz="{axis}"/>'
            f'<limit lower="{lo}" upper="{hi}" effort="50" velocity="1.5"/></joint>')


URDF = ("<robot name='tiny'>" + "".join(_link(n) for n in ("base", "l1", "l2", "l3")) +
        _link("left_finger", "0.01 0.01 0.03") + _link("right_finger", "0.01 0.01 0.03") +
        '<link name="tool0"/>' +
        _joint("j1", "revolute", "base", "l1", axis="0 0 1") + _joint("j2", "revolute", "l1", "l2")
        + _joint("j3", "revolute", "l2", "l3") +
        '<joint name="tcp_joint" type="fixed"><parent link="l3"/><child link="tool0"/>'
        '<origin xyz="0 0 0.15"/></joint>' +
        _joint("left_finger_joint", "prismatic", "l3", "left_finger", 0.1, "1 0 0", 0.0, 0.04) +
        _joint("right_finger_joint", "prismatic", "l3", "right_finger", 0.1, "-1 0 0", 0.0, 0.04)
        + "</robot>")
TINY_ARM = ("name: tiny\nmodel: tiny.urdf\nroot_body: base\n"
            "arm: {joints: [j1, j2, j3], velocity_limits: [1.5, 1.5, 1.5], "
            "acceleration_limits: [3, 3, 3], jerk_limits: [150, 150, 150]}\n"
            "servo: {kp: 400, kv: 40}\n")


def tiny_config(folder, extra="tcp: tool0\n"):
    """The tiny URDF arm and a config of it in ``folder``, with ``extra`` YAML lines (its TCP
    by default): for tests of what a config adds to a URDF."""
    (folder / "tiny.urdf").write_text(URDF)
    path = folder / "tiny.yaml"
    path.write_text(TINY_ARM + extra)
    return path


SRDF = ("<robot name='tiny'><group_state name='ready' group='arm'><joint name='j1' value='0.1'/>"
        "<joint name='j2' value='0.5'/><joint name='j3' value='-0.5'/></group_state></robot>")


def test_init_writes_a_config_that_loads_and_checks(tmp_path, capsys):
    (tmp_path / "tiny.urdf").write_text(URDF)
    (tmp_path / "tiny.srdf").write_text(SRDF)
    out = tmp_path / "configs" / "tiny.yaml"
    assert main(["robots", "init", str(tmp_path / "tiny.urdf"), "--srdf",
                 str(tmp_path / "tiny.srdf"), "--out", str(out)]) == 0
    text = out.read_text()
    assert "joints: [j1, j2, j3]" in text and "tcp: tool0" in text
    # sliding fingers: flexbt adds their servo, so the block is live
    assert "gripper:\n  joints: [left_finger_joint, right_finger_joint]" in text
    assert "ready: [0.1, 0.5, -0.5]" in text and "model: ../tiny.urdf" in text
    capsys.readouterr()
    assert main(["robots", "check", str(out), "--samples", "20", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["problems"] == [] and report["frames_max_err_m"] < 1e-6


def test_init_refuses_what_is_not_a_urdf(tmp_path, capsys):
    (tmp_path / "x.xml").write_text("<mujoco/>")
    assert main(["robots", "init", str(tmp_path / "x.xml")]) == 2
    assert "robots init reads a URDF" in capsys.readouterr().err


def test_a_pose_a_turn_out_of_range_is_brought_in_and_one_that_cannot_be_is_left_out():
    from flexbt.robot.template import Joint, _fit_poses

    arm = [Joint("a", "revolute", "l0", "l1", 0.3, 5.9), Joint("b", "revolute", "l1", "l2", -1, 1)]
    kept, notes = _fit_poses({"up": [-1.571, 0.5], "bad": [0.5, 3.0]}, arm)
    assert kept["up"][0] == pytest.approx(-1.571 + 2 * math.pi) and "bad" not in kept
    assert "brought into range" in notes["up"] and "b = 3 outside" in notes["bad"]


def test_servo_gains_are_critically_damped_on_each_joints_least_inertia(tmp_path):
    from flexbt.robot.template import SERVO_OMEGA, RobotTemplate, servo_gains

    (tmp_path / "tiny.urdf").write_text(URDF)
    arm = RobotTemplate.from_urdf(tmp_path / "tiny.urdf").arm
    kp, kv = servo_gains(tmp_path / "tiny.urdf", arm)
    inertia = [p / SERVO_OMEGA ** 2 for p in kp]
    assert min(kp) > 0 and len(kp) == len(arm) == 3
    assert kv == pytest.approx([2 * math.sqrt(p * i) for p, i in zip(kp, inertia, strict=True)])
