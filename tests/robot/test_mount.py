"""A fixed-base arm mounted in the cell by its config's ``mount:``: MuJoCo and Pinocchio put it at
the same place, the planner sees the station it stands on, and it works only where it reaches."""

import textwrap

import mujoco
import numpy as np
import pytest

from flexbt.errors import ConfigError

ARM = """\
<mujoco model="arm3">
  <compiler angle="radian"/>
  <worldbody>
    <body name="base">
      <geom name="plinth" type="cylinder" size="0.06 0.02" pos="0 0 0.02"/>
      <body name="link1" pos="0 0 0.04">
        <joint name="j1" axis="0 0 1" range="-3 3"/>
        <geom name="upright" type="capsule" fromto="0 0 0 0 0 0.2" size="0.03"/>
        <body name="link2" pos="0 0 0.2">
          <joint name="j2" axis="0 1 0" range="-2.5 2.5"/>
          <geom name="upper" type="capsule" fromto="0 0 0 0.3 0 0" size="0.025"/>
          <body name="link3" pos="0.3 0 0">
            <joint name="j3" axis="0 1 0" range="-2.5 2.5"/>
            <geom name="fore" type="capsule" fromto="0 0 0 0.25 0 0" size="0.02"/>
            <site name="tcp" pos="0.25 0 0"/>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
"""

# on station B's table top, facing its objects and the tray
MOUNT = {"at": [1.45, -0.9, 0.75], "yaw": 3.1416, "reaches": ["station_b", "tray"]}


def _config(tmp_path, mount=MOUNT, extra=""):
    (tmp_path / "arm3.xml").write_text(ARM)
    reaches = ", ".join(mount["reaches"])
    text = textwrap.dedent(f"""\
        name: arm3
        model: arm3.xml
        root_body: base
        arm:
          joints: [j1, j2, j3]
          velocity_limits: [2.0, 2.0, 2.0]
          acceleration_limits: [8.0, 8.0, 8.0]
          jerk_limits: [400, 400, 400]
        servo: {{kp: 60, kv: 6}}
        tcp: tcp
        named_poses:
          up: [0.0, -1.2, 0.0]
        mount:
          at: {mount["at"]}
          yaw: {mount["yaw"]}
          reaches: [{reaches}]
        """) + extra
    path = tmp_path / "arm3.yaml"
    path.write_text(text)
    return path


@pytest.fixture()
def mounted(tmp_path):
    from flexbt.motion.pipeline import MotionPipeline
    from flexbt.sim import World

    world = World(str(_config(tmp_path)), "cell")
    yield world, MotionPipeline(world)
    world.close()


def _pose_mujoco(world, motion, q_arm):
    m, d = world.model, world.data
    d.qpos[world.robot.arm_qadr] = q_arm
    mujoco.mj_forward(m, d)
    return motion.model.configuration(q_arm)


def test_pinocchio_and_mujoco_put_every_link_at_the_mount(mounted):
    world, motion = mounted
    rng = np.random.default_rng(3)
    for _ in range(30):
        q_arm = rng.uniform(-2.0, 2.0, 3)
        q = _pose_mujoco(world, motion, q_arm)
        for body in ("base", "link1", "link2", "link3"):
            pose = motion.model.frame_pose(q, body)
            bid = world.model.body(world.robot.mj_name(body)).id
            np.testing.assert_allclose(pose.translation, world.data.xpos[bid], atol=1e-9)
            np.testing.assert_allclose(pose.rotation, world.data.xmat[bid].reshape(3, 3),
                                       atol=1e-9)
    np.testing.assert_allclose(motion.model.frame_pose(q, "base").translation, MOUNT["at"])


def test_what_mujoco_finds_touching_the_station_the_planner_refuses(mounted):
    # the planner's fixtures are where the mounted arm meets them: the table it stands on and
    # the tray on it, not the floor it would meet at the world's origin
    world, motion = mounted
    m, d = world.model, world.data
    own = set(world.robot.geoms())
    rng = np.random.default_rng(5)
    touched = set()
    for _ in range(300):
        q_arm = rng.uniform(-2.5, 2.5, 3)
        q = _pose_mujoco(world, motion, q_arm)
        hits = {m.geom(c.geom[1] if c.geom[0] in own else c.geom[0]).name
                for c in d.contact[:d.ncon] if (c.geom[0] in own) != (c.geom[1] in own)
                and c.dist < -1e-4}
        if hits:
            touched |= hits
            assert not motion.checker.is_valid(q), f"MuJoCo finds {hits} at {q_arm}"
    assert touched & {"station_b_top", "tray_floor", "tray_wall_nx", "tray_wall_px"}
    assert "floor" not in touched


def test_an_unknown_location_it_reaches_is_named_with_the_choices(tmp_path):
    from flexbt.sim import World

    path = _config(tmp_path, {**MOUNT, "reaches": ["station_c"]})
    with pytest.raises(ConfigError) as exc:
        World(str(path), "cell")
    msg = str(exc.value)
    assert "mount.reaches" in msg and "unknown location 'station_c'" in msg
    assert "station_b" in msg and str(path) in msg


def test_a_mount_needs_finite_numbers(tmp_path):
    from flexbt.robot.spec import load_robot_spec

    with pytest.raises(ConfigError, match="mount.*at.*three numbers|expected 3 numbers"):
        load_robot_spec(_config(tmp_path, {**MOUNT, "at": [1.0, 2.0]}))
    with pytest.raises(ConfigError, match="finite"):
        load_robot_spec(_config(tmp_path, {**MOUNT, "yaw": ".inf"}))


def test_a_mobile_robot_cannot_be_mounted(robot_dir):
    from flexbt.robot.spec import load_robot_spec

    cfg = robot_dir / "flexmm.yaml"
    cfg.write_text(cfg.read_text() + "\nmount: {at: [0.0, 0.0, 0.0]}\n")
    with pytest.raises(ConfigError, match="cannot be mounted; remove mount:"):
        load_robot_spec(cfg)


def test_it_works_where_it_reaches_and_says_where_else_it_cannot(tmp_path):
    from flexbt.trees.executive import Executive
    from flexbt.trees.loader import load_mission

    config = _config(tmp_path)
    tree = tmp_path / "stay.tree"
    tree.write_text(textwrap.dedent(f"""\
        mission: {{name: stay, robot: {config}, scene: cell, seed: 0, time_limit: 20}}
        tree:
          sequence:
            - navigate: {{to: tray}}
            - navigate: {{to: station_a}}
        """))
    executive = Executive(load_mission(tree), seed=0)
    start = executive.world.robot.state().q_arm.copy()
    result = executive.run(max_ticks=50)
    assert result.status == "failure"
    assert "works only at station_b, tray, not at 'station_a'" in result.failures[0]["reason"]
    np.testing.assert_allclose(executive.world.robot.state().q_arm, start, atol=1e-3)
