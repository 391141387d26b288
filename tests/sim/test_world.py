"""World: seeded reset, determinism, actuation, cameras."""

import mujoco
import numpy as np
import pytest

from flexbt.errors import UnknownNameError
from flexbt.sim.truth import GroundTruth


def _run_commands(world):
    robot = world.robot
    robot.set_base_velocity(0.2, 0.1, 0.3)
    robot.set_arm_target(robot.spec.named_pose("ready"))
    robot.set_gripper(0.02)
    world.step(300)
    robot.set_base_target(0.1, -0.1, 0.0)
    world.step(300)
    return world.data.qpos.copy(), world.data.qvel.copy()


def test_same_seed_same_commands_identical_states(world):
    world.reset(3)
    a = _run_commands(world)
    world.reset(3)
    b = _run_commands(world)
    np.testing.assert_array_equal(a[0], b[0])
    np.testing.assert_array_equal(a[1], b[1])


def test_seed_changes_spawn_poses(world):
    truth = GroundTruth(world)
    world.reset(1)
    one = {k: p.position for k, p in truth.object_poses().items()}
    world.reset(2)
    two = {k: p.position for k, p in truth.object_poses().items()}
    world.reset(1)
    again = {k: p.position for k, p in truth.object_poses().items()}
    assert all(np.array_equal(one[k], again[k]) for k in one)
    assert any(not np.allclose(one[k], two[k]) for k in one)


@pytest.mark.parametrize("seed", range(5))
def test_spawns_inside_regions_apart_and_resting(world, seed):
    world.reset(seed)
    world.step_for(0.5)
    truth = GroundTruth(world)
    scene = world.scene
    poses = truth.object_poses()
    for name, pose in poses.items():
        region = scene.spawn_regions[scene.spawn[name]]
        obj = scene.objects.get(name)
        assert np.all(np.abs(pose.position[:2] - region.center[:2]) <= region.half_extents)
        # standing upright on the surface, not fallen or sunk
        assert pose.position[2] == pytest.approx(region.center[2] + obj.height / 2, abs=3e-3)
    names = list(poses)
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            gap = np.linalg.norm(poses[a].position[:2] - poses[b].position[:2])
            ra = scene.objects.get(a).footprint_radius
            rb = scene.objects.get(b).footprint_radius
            assert gap >= ra + rb


def test_reset_puts_robot_home(world):
    world.robot.set_base_velocity(0.5, 0, 0)
    world.step(200)
    world.reset(0)
    state = world.robot.state()
    np.testing.assert_allclose(state.q_arm, world.robot.spec.named_pose("home"))
    np.testing.assert_allclose(state.base_pose, world.scene.robot_start)
    assert state.gripper_width == pytest.approx(world.robot.spec.gripper.open_width)


def test_arm_reaches_position_target(world):
    target = world.robot.spec.named_pose("ready")
    world.robot.set_arm_target(target)
    world.step_for(2.0)
    np.testing.assert_allclose(world.robot.state().q_arm, target, atol=5e-3)


def test_arm_holds_pose_against_gravity(world):
    home = world.robot.spec.named_pose("home")
    world.step_for(2.0)
    np.testing.assert_allclose(world.robot.state().q_arm, home, atol=2e-3)


def test_base_velocity_in_base_frame(world):
    world.robot.set_base_velocity(0.0, 0.0, 0.5)
    world.step_for(1.0)
    world.robot.set_base_velocity(0.3, 0.0, 0.0)
    world.step_for(2.0)
    state = world.robot.state()
    yaw = state.base_pose[2]
    heading = np.array([np.cos(yaw), np.sin(yaw)])
    # moving forward along its own heading
    assert state.base_velocity[:2] @ heading == pytest.approx(0.3, abs=0.02)


def test_base_velocity_respects_limits(world):
    world.robot.set_base_velocity(10.0, 0.0, 0.0)
    limit = world.robot.spec.base.velocity_limits[0]
    accel = world.robot.spec.base.acceleration_limits[0]
    prev = 0.0
    for _ in range(1500):
        world.step()
        v = world.robot.state().base_velocity[0]
        assert v <= limit * 1.02
        assert (v - prev) / world.timestep <= accel * 1.5 + 1.0
        prev = v


def test_base_reaches_pose_target(world):
    world.robot.set_base_target(0.3, -0.2, 0.4)
    world.step_for(5.0)
    np.testing.assert_allclose(world.robot.state().base_pose, [0.3, -0.2, 0.4], atol=0.01)


def test_gripper_closes_and_opens(world):
    world.robot.set_gripper(0.0)
    world.step_for(0.5)
    assert world.robot.state().gripper_width < 0.002
    world.robot.set_gripper(0.06)
    world.step_for(0.5)
    assert world.robot.state().gripper_width == pytest.approx(0.06, abs=0.002)


def test_head_camera_renders_rgb_and_depth(world):
    img = world.render("head")
    assert img.rgb.shape == (480, 640, 3) and img.rgb.dtype == np.uint8
    assert img.depth.shape == (480, 640)
    assert img.rgb.std() > 10  # not a blank image
    valid = img.depth[img.depth < 10]
    assert valid.min() > 0.2 and valid.max() < 10


def test_depth_is_metric_and_intrinsics_project(world):
    """A point on the table seen at pixel (u, v) with depth z back-projects onto the table top."""
    world.robot.set_head(0.0, 0.7)
    world.step_for(1.0)
    img = world.render("head")
    k = img.intrinsics
    m, d = world.model, world.data
    cam = m.camera(world.robot.mj_name("head_camera")).id
    # OpenGL camera (looks along -z, y up) to OpenCV (z forward, y down)
    r_cv = d.cam_xmat[cam].reshape(3, 3) @ np.diag([1.0, -1.0, -1.0])
    table = world.scene.location("station_a")
    objects = [p.position[:2] for p in GroundTruth(world).object_poses().values()]
    hits = 0
    for v in range(0, k.height, 20):
        for u in range(0, k.width, 20):
            z = img.depth[v, u]
            ray = np.array([(u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0])
            p = d.cam_xpos[cam] + r_cv @ (ray * z)
            clear = all(np.linalg.norm(p[:2] - o) > 0.08 for o in objects)
            if clear and table.contains_xy(p, margin=-0.08) and abs(p[2] - table.center[2]) < 0.02:
                hits += 1
                assert p[2] == pytest.approx(table.center[2], abs=2e-3)
    assert hits > 20


def test_unknown_camera_lists_cameras(world):
    with pytest.raises(UnknownNameError, match="unknown camera 'tail'; cameras are: .*head"):
        world.render("tail")


def test_gripper_force_is_limited(world):
    robot = world.robot
    act = robot.grip_act
    robot.set_gripper(0.0, force=20.0)
    peak = 0.0
    for _ in range(500):
        world.step()
        peak = max(peak, abs(world.data.actuator_force[act]))
    assert peak <= 20.0 + 1e-9
    robot.set_gripper(0.0, force=1e6)  # clamped to the gripper's rating
    assert world.model.actuator_forcerange[act][1] == robot.spec.gripper.max_force


def test_an_object_fits_beside_others_not_into_them_nor_in_the_air(world):
    world.reset(14)  # the red cup stands 0.1 m from the green box here
    poses = GroundTruth(world).object_poses()
    cup, box = poses["red_cup"].position, poses["green_box"].position
    before = world.data.qpos.copy()
    into_box = box[:2] - cup[:2]
    assert not world.object_fits("red_cup", *into_box)
    assert not world.object_fits("red_cup", 5.0, 0.0)  # off the table: nothing beneath
    assert world.object_fits("red_cup", *(-0.5 * into_box / np.linalg.norm(into_box) * 0.1))
    np.testing.assert_array_equal(world.data.qpos, before)  # the world is left as it was
    with pytest.raises(UnknownNameError, match="unknown object 'mug'"):
        world.object_fits("mug", 0.0, 0.0)


@pytest.mark.parametrize("command", ["twist", "pose"])
def test_base_ramp_computed_ahead_drives_as_step_by_step(world, command):
    """A tick's base commands computed ahead (from where they take the base) drive it where
    the per-step ramp (from where the base is) does."""
    ends = []
    for ahead in (False, True):
        world.reset(0)
        if command == "twist":
            world.robot.set_base_velocity(0.3, 0.1, 0.6)
        else:
            world.robot.set_base_target(0.4, -0.3, 0.8)
        for _ in range(150):  # 3 s
            if ahead:
                world.step(10)
            else:
                for _ in range(10):
                    world.step()
        ends.append(world.robot.base_pose())
    np.testing.assert_allclose(ends[1], ends[0], atol=1e-4)


def test_a_tipped_cup_lies_at_rest_on_its_side_where_it_fell(world):
    world.reset(14)  # the red cup stands 0.1 m from the green box here
    poses = GroundTruth(world).object_poses()
    cup, box = poses["red_cup"].position, poses["green_box"].position
    toward_box = box[:2] - cup[:2]
    assert not world.tip_fits("red_cup", *toward_box)  # it would fall into the box
    away = -toward_box
    assert world.tip_fits("red_cup", *away)
    world.tip_object("red_cup", tuple(away))
    world.step_for(1.0)  # at rest: it neither rolls nor sinks
    after = GroundTruth(world).object_pose("red_cup")
    radius, height = world.scene.objects.get("red_cup").size[0] / 2, 0.09
    fell = after.position[:2] - cup[:2]
    np.testing.assert_allclose(np.linalg.norm(fell), radius + height / 2, atol=0.005)
    assert float(fell @ away) > 0
    np.testing.assert_allclose(after.position[2], cup[2] - height / 2 + radius, atol=0.003)
    rot = np.empty(9)
    mujoco.mju_quat2Mat(rot, after.quaternion)
    assert abs(rot.reshape(3, 3)[2, 2]) < 0.02  # its axis level
    with pytest.raises(UnknownNameError, match="round object"):
        world.tip_object("green_box", (1.0, 0.0))
