"""One description, two consumers: Pinocchio and MuJoCo agree on kinematics and geometry."""

import coal
import mujoco
import numpy as np
import pinocchio as pin
import pytest

N_CONFIGS = 120


def _set_mujoco(world, model, q):
    """Write a Pinocchio configuration into MuJoCo's qpos (tests only) and run kinematics."""
    m, d = world.model, world.data
    for jid in range(1, model.model.njoints):
        name = model.model.names[jid]
        mj = m.joint(world.robot.mj_name(name)).id
        d.qpos[m.jnt_qposadr[mj]] = q[model.model.idx_qs[jid]]
    mujoco.mj_kinematics(m, d)


@pytest.fixture(scope="module")
def cell_world():
    from flexbt.sim import World

    w = World("flexmm", "cell")
    yield w
    w.close()


def test_tcp_pose_agrees_at_random_configurations(cell_world, flexmm_model):
    rng = np.random.default_rng(7)
    site = cell_world.model.site(cell_world.robot.mj_name("tcp")).id
    for _ in range(N_CONFIGS):
        q = flexmm_model.random_configuration(rng)
        _set_mujoco(cell_world, flexmm_model, q)
        tcp = flexmm_model.tcp_pose(q)
        np.testing.assert_allclose(tcp.translation, cell_world.data.site_xpos[site], atol=1e-6)
        np.testing.assert_allclose(tcp.rotation, cell_world.data.site_xmat[site].reshape(3, 3),
                                   atol=1e-6)


def test_every_body_frame_agrees(cell_world, flexmm_model):
    rng = np.random.default_rng(8)
    m = cell_world.model
    bodies = [f for f in flexmm_model.model.frames if f.type == pin.FrameType.BODY]
    assert len(bodies) >= 15
    for _ in range(20):
        q = flexmm_model.random_configuration(rng)
        _set_mujoco(cell_world, flexmm_model, q)
        for frame in bodies:
            pose = flexmm_model.frame_pose(q, frame.name)
            bid = m.body(cell_world.robot.mj_name(frame.name)).id
            np.testing.assert_allclose(pose.translation, cell_world.data.xpos[bid], atol=1e-6)


def _mujoco_collision_geoms(world):
    m = world.model
    robot_bodies = {i for i in range(m.nbody) if m.body(i).name.startswith(world.robot.prefix)}
    return {m.geom(i).name[len(world.robot.prefix):]: i for i in range(m.ngeom)
            if m.geom_bodyid[i] in robot_bodies and (m.geom_contype[i] or m.geom_conaffinity[i])}


def test_same_collision_geometry(cell_world, flexmm_model):
    """Same geoms (names, shapes, sizes), at the same world poses, at random configurations."""
    m, d = cell_world.model, cell_world.data
    mj_geoms = _mujoco_collision_geoms(cell_world)
    gm = flexmm_model.collision_model
    assert sorted(o.name for o in gm.geometryObjects) == sorted(mj_geoms)
    gdata = pin.GeometryData(gm)
    rng = np.random.default_rng(9)
    shape_of = {coal.Box: mujoco.mjtGeom.mjGEOM_BOX, coal.Capsule: mujoco.mjtGeom.mjGEOM_CAPSULE,
                coal.Cylinder: mujoco.mjtGeom.mjGEOM_CYLINDER,
                coal.Sphere: mujoco.mjtGeom.mjGEOM_SPHERE}
    for _ in range(20):
        q = flexmm_model.random_configuration(rng)
        _set_mujoco(cell_world, flexmm_model, q)
        pin.updateGeometryPlacements(flexmm_model.model, flexmm_model.data, gm, gdata, q)
        for i, obj in enumerate(gm.geometryObjects):
            g = mj_geoms[obj.name]
            geom = obj.geometry
            assert int(shape_of[type(geom)]) == int(m.geom_type[g]), obj.name
            if isinstance(geom, coal.Box):
                np.testing.assert_allclose(geom.halfSide, m.geom_size[g], atol=1e-9)
            elif isinstance(geom, coal.Capsule | coal.Cylinder):
                np.testing.assert_allclose([geom.radius, geom.halfLength], m.geom_size[g][:2],
                                           atol=1e-9)
            pose = gdata.oMg[i]
            np.testing.assert_allclose(pose.translation, d.geom_xpos[g], atol=1e-6)
            rot = d.geom_xmat[g].reshape(3, 3)
            if isinstance(geom, coal.Box):
                np.testing.assert_allclose(pose.rotation, rot, atol=1e-6)
            else:  # axially symmetric: the axis must agree (up to its sign)
                assert abs(pose.rotation[:, 2] @ rot[:, 2]) == pytest.approx(1.0, abs=1e-9)


def test_configuration_places_the_parts(flexmm_model):
    q = flexmm_model.configuration(np.full(7, 0.1), base_pose=np.array([1.0, 2.0, 0.5]),
                                   q_head=np.array([0.2, 0.3]), gripper_width=0.06)
    assert q[flexmm_model.base_idx].tolist() == [1.0, 2.0, 0.5]
    assert q[flexmm_model.arm_idx].tolist() == [0.1] * 7
    assert q[flexmm_model.grip_idx].tolist() == pytest.approx([0.03, 0.03])
