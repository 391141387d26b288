"""``flexbt bench plan --suite mbm --robot R.yaml --problems P``: MoveIt scene/request pairs for
any robot, its arm joints read by name, a collision object's pose composed with its primitives'."""

import tarfile
import textwrap

import numpy as np
import pytest

from flexbt.bench.mbm import load_problems
from flexbt.bench.plan import bench_mbm
from flexbt.cli import main
from flexbt.errors import ConfigError, FlexbtError
from flexbt.motion.planner import PlannerOptions
from tests.robot.test_template import tiny_config

# a post beside the tiny arm, as MoveIt writes it: the object's pose, its primitive's relative
SCENE = textwrap.dedent("""\
    name: post
    world:
      collision_objects:
        - id: post
          pose: {position: [0.18, 0.0, 0.0], orientation: [0, 0, 0.7071068, 0.7071068]}
          primitives:
            - {type: box, dimensions: [0.05, 0.05, 0.6]}
          primitive_poses:
            - {position: [0.1, 0.0, 0.3], orientation: [0, 0, 0, 1]}
    """)
REQUEST = textwrap.dedent("""\
    start_state:
      joint_state: {name: [j1, j2, j3, left_finger_joint], position: [-1.2, 0.9, 0.6, 0.0]}
    goal_constraints:
      - joint_constraints:
          - {joint_name: j1, position: 1.2}
          - {joint_name: j2, position: 0.9}
          - {joint_name: j3, position: 0.6}
    """)


def _problems(tmp_path, request=REQUEST):
    folder = tmp_path / "problems" / "post_tiny"
    folder.mkdir(parents=True)
    (folder / "scene0001.yaml").write_text(SCENE)
    (folder / "request0001.yaml").write_text(request)
    return tmp_path / "problems"


def _robot(tmp_path):
    return str(tiny_config(tmp_path))


def test_an_objects_pose_is_composed_with_its_primitives():
    import yaml

    from flexbt.bench.mbm import _obstacles

    (post,) = _obstacles(yaml.safe_load(SCENE))
    # turned a quarter about z, the primitive's 0.1 m along x lands 0.1 m along y
    np.testing.assert_allclose(post.position, (0.18, 0.1, 0.3), atol=1e-6)


def test_problems_for_any_arm_are_read_by_joint_name_and_planned(tmp_path):
    problems = load_problems(_problems(tmp_path), joints=("j1", "j2", "j3"))
    assert [(p.scene, p.index) for p in problems] == [("post", 1)]
    np.testing.assert_allclose(problems[0].start, [-1.2, 0.9, 0.6])
    options = PlannerOptions(time_limit=2.0)
    result = bench_mbm(options=options, checker="meshes", robot_config=_robot(tmp_path),
                       problems_path=_problems(tmp_path / "again"))
    assert (result["solved"], result["total"]) == (1, 1), result["failures"]
    # the post stands in the straight way: the path goes round it (longer than the 2.4 rad)
    assert result["median_path_length"] > 2.4 + 1e-3


def test_an_archive_of_problems_is_unpacked_once(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    folder = _problems(tmp_path)
    archive = tmp_path / "post.tar.bz2"
    with tarfile.open(archive, "w:bz2") as tar:
        tar.add(folder, arcname="problems")
    assert len(load_problems(archive, joints=("j1", "j2", "j3"))) == 1
    assert len(list((tmp_path / "cache" / "flexbt").glob("mbm-*/.complete"))) == 1


def test_a_joint_the_problems_do_not_name_is_a_clear_error(tmp_path):
    with pytest.raises(ConfigError) as exc:
        load_problems(_problems(tmp_path), joints=("j1", "j2", "elbow"))
    msg = str(exc.value)
    assert "no value for the arm's elbow" in msg and "j3" in msg and "arm.joints" in msg


def test_spheres_are_the_benchmarks_panda_only(tmp_path):
    with pytest.raises(FlexbtError, match="use --checker cover"):
        bench_mbm(checker="spheres", robot_config=_robot(tmp_path),
                  problems_path=_problems(tmp_path))


def test_the_command_takes_robot_and_problems(tmp_path, capsys):
    import json

    args = ["bench", "plan", "--suite", "mbm", "--robot", _robot(tmp_path), "--problems",
            str(_problems(tmp_path)), "--checker", "cover", "--time-limit", "2", "--json"]
    assert main(args) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["solved"] == 1 and out["checker"] == "cover" and set(out["scenes"]) == {"post"}
