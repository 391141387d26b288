"""Robot descriptions as people publish them: meshes named relative to the URDF, limits written
as 3.14159, a fixed base told to stand somewhere."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np

from flexbt.robot.model_file import compile_spec, load_mjspec
from flexbt.robot.spec import _meant

CUBE = "\n".join([*(f"v {x} {y} {z}" for z in (-0.05, 0.05) for x, y in
                    ((-0.05, -0.05), (0.05, -0.05), (0.05, 0.05), (-0.05, 0.05))),
                  "f 1 3 2", "f 1 4 3", "f 5 6 7", "f 5 7 8", "f 1 2 6", "f 1 6 5",
                  "f 2 3 7", "f 2 7 6", "f 3 4 8", "f 3 8 7", "f 4 1 5", "f 4 5 8"]) + "\n"
INERTIA = ('<inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" '
           'ixz="0" iyz="0"/></inertial>')
URDF = f"""<robot name="arm">
  <link name="base">{INERTIA}<collision><geometry><mesh filename="meshes/cube.obj"/></geometry>
  </collision></link>
  <link name="l1">{INERTIA}<collision><geometry><mesh filename="meshes/cube.obj"/></geometry>
  </collision></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.2"/><axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="10" velocity="1"/></joint>
</robot>
"""


def test_meshes_named_relative_to_the_urdf_load_from_anywhere(tmp_path, monkeypatch):
    (tmp_path / "robot" / "meshes").mkdir(parents=True)
    (tmp_path / "robot" / "meshes" / "cube.obj").write_text(CUBE)
    (tmp_path / "robot" / "arm.urdf").write_text(URDF)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    model = compile_spec(load_mjspec(Path("../robot/arm.urdf")), "arm.urdf")
    assert model.nmesh == 1 and model.ngeom == 2


def test_a_limit_written_just_inside_pi_is_pi_and_never_narrowed():
    assert _meant(3.14159) == np.pi and _meant(-3.14159) == -np.pi
    assert _meant(6.2831) == 2 * np.pi
    assert _meant(3.1416) == 3.1416 and _meant(2.8973) == 2.8973  # wider, or far: as written


def test_at_is_refused_for_a_fixed_base_robot():
    panda = Path(__file__).resolve().parents[2] / "examples" / "byo_panda" / "panda.yaml"
    res = subprocess.run([sys.executable, "-m", "flexbt", "plan", "--robot", str(panda),
                          "--scene", "empty", "--to", "ready", "--at", "station_a"],
                         capture_output=True, text=True, timeout=60,
                         env={**os.environ, "COLUMNS": "200"})
    if "not found" in res.stderr:  # the MotionBenchMaker Panda lives in ../shared
        import pytest

        pytest.skip("the example Panda's model is not beside the project")
    assert res.returncode == 2 and "has a fixed base" in res.stderr, res.stderr


def test_the_planner_collides_a_mesh_as_its_convex_hull_as_mujoco_does():
    # a U-shaped mesh with a small cube in its notch: the exact mesh is clear of the cube,
    # MuJoCo (which collides meshes as their convex hulls) finds contact, and so must the
    # planner's model
    import coal
    import pinocchio as pin

    from flexbt.robot.model import convex_meshes

    u = [(-0.3, 0, 0), (0.3, 0, 0), (0.3, 0.4, 0), (0.2, 0.4, 0), (0.2, 0.1, 0), (-0.2, 0.1, 0),
         (-0.2, 0.4, 0), (-0.3, 0.4, 0)]
    verts = [np.array([x, y, z]) for x, y, _ in u for z in (-0.05, 0.05)]
    tris = []
    for k in range(len(u)):  # the side walls of the extruded outline
        a, b = 2 * k, 2 * ((k + 1) % len(u))
        tris += [(a, b, b + 1), (a, b + 1, a + 1)]
    mesh = coal.BVHModelOBBRSS()
    mesh.beginModel(len(tris), len(verts))
    mesh.addVertices(np.array(verts))
    mesh.addTriangles(np.array(tris, dtype=np.int32))
    mesh.endModel()
    geom = pin.GeometryModel()
    geom.addGeometryObject(pin.GeometryObject("u", 0, pin.SE3.Identity(), mesh))
    cube = coal.Box(0.1, 0.1, 0.1)
    in_notch = coal.Transform3s(np.eye(3), np.array([0.0, 0.3, 0.0]))

    def collides(shape):
        request, result = coal.CollisionRequest(), coal.CollisionResult()
        return coal.collide(shape, coal.Transform3s(), cube, in_notch, request, result) > 0

    assert not collides(mesh)
    assert collides(convex_meshes(geom).geometryObjects[0].geometry)


def test_a_link_without_inertia_is_a_clear_error_with_a_way_through(tmp_path):
    import pytest

    from flexbt.errors import ModelError

    (tmp_path / "meshes").mkdir()
    (tmp_path / "meshes" / "cube.obj").write_text(CUBE)
    zero = ('<inertial><mass value="0"/><inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" '
            'iyz="0"/></inertial>')  # as published for fingers
    no_inertia = URDF.replace(f'<link name="l1">{INERTIA}', f'<link name="l1">{zero}')
    (tmp_path / "arm.urdf").write_text(no_inertia)
    with pytest.raises(ModelError, match="'inertia: repaired'.*'inertia: from_geometry'"):
        compile_spec(load_mjspec(tmp_path / "arm.urdf"), "arm.urdf")
    model = compile_spec(load_mjspec(tmp_path / "arm.urdf", inertia="from_geometry"),
                         "arm.urdf")
    assert model.body_mass[model.body("l1").id] > 0
    repaired = compile_spec(load_mjspec(tmp_path / "arm.urdf", inertia="repaired"), "arm.urdf")
    assert repaired.body_mass[repaired.body("l1").id] > 0
    assert repaired.body_mass[repaired.body("base").id] == pytest.approx(1.0)  # as written


def test_a_continuous_joint_is_bounded_to_a_turn_either_way_and_keeps_its_own_bounds():
    from flexbt.robot.model_file import bounded_continuous

    text = ('<joint name="a" type="continuous"><limit effort="1" velocity="2"/></joint>'
            '<joint name="b" type="continuous"><limit lower="-1" upper="1"/></joint>'
            '<joint name="c" type="continuous"></joint>')
    out = bounded_continuous(text)
    assert out.count('type="revolute"') == 3
    assert out.count('lower="-6.283185" upper="6.283185"') == 2
    assert 'lower="-1" upper="1"' in out


def test_package_paths_are_found_above_the_urdf(tmp_path):
    from flexbt.robot.model_file import find_package_dirs

    urdf = tmp_path / "share" / "my-robots" / "arm_description" / "urdf" / "arm.urdf"
    urdf.parent.mkdir(parents=True)
    urdf.write_text('<robot><mesh filename="package://my-robots/arm_description/m.stl"/>'
                    '<mesh filename="package://arm_pkg/m.stl"/></robot>')
    (urdf.parent.parent / "package.xml").write_text("<package><name>arm_pkg</name></package>")
    found = find_package_dirs(urdf)
    assert tmp_path / "share" in found and urdf.parent.parent in found


def test_a_collada_mesh_is_converted_for_mujoco(tmp_path, monkeypatch):
    import trimesh

    from flexbt.robot.mesh_convert import for_mujoco

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    box = tmp_path / "box.dae"
    trimesh.creation.box((0.1, 0.2, 0.3)).export(str(box))
    out = for_mujoco(f'<mesh filename="{box}"/><mesh filename="{tmp_path}/keep.stl"/>')
    stl = out.split('"')[1]
    assert stl.endswith(".stl") and f"{tmp_path}/keep.stl" in out
    bounds = trimesh.load(stl).bounds
    assert np.allclose(bounds[1] - bounds[0], (0.1, 0.2, 0.3))


def test_a_config_names_its_model_by_package_as_ros_does(tmp_path, monkeypatch):
    from flexbt.robot.spec import load_robot_spec

    pkg = tmp_path / "ws" / "my_arm_description"
    (pkg / "urdf" / "meshes").mkdir(parents=True)
    (pkg / "urdf" / "arm.urdf").write_text(URDF)
    (pkg / "urdf" / "meshes" / "cube.obj").write_text(CUBE)
    config = tmp_path / "elsewhere" / "arm.yaml"
    config.parent.mkdir()
    config.write_text("name: arm\nmodel: package://my_arm_description/urdf/arm.urdf\n"
                      "arm: {joints: [j1], velocity_limits: [1], acceleration_limits: [2], "
                      "jerk_limits: [50]}\ntcp: l1\n")
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(tmp_path / "ws"))
    assert load_robot_spec(config).model_path == (pkg / "urdf" / "arm.urdf").resolve()


def test_a_package_not_found_says_where_it_looked_and_what_to_do(tmp_path, monkeypatch):
    import pytest

    from flexbt.errors import ConfigError
    from flexbt.robot.spec import load_robot_spec

    config = tmp_path / "arm.yaml"
    config.write_text("name: arm\nmodel: package://no_such_description/urdf/arm.urdf\n")
    monkeypatch.setenv("ROS_PACKAGE_PATH", str(tmp_path))
    with pytest.raises(ConfigError) as exc:
        load_robot_spec(config)
    msg = str(exc.value)
    assert f"{config}:2" in msg and "package 'no_such_description' not found" in msg
    assert str(tmp_path) in msg and "ROS_PACKAGE_PATH" in msg
