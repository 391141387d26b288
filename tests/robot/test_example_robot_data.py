"""Robots nobody here wrote: the arms of the example-robot-data package (URDFs and meshes in its
wheel) and the TIAGo mobile manipulator. For each, ``flexbt robots init`` writes a config that
``flexbt robots check`` passes, and random plans run in MuJoCo touch nothing and track."""

import importlib.metadata
from pathlib import Path

import pytest

from flexbt.cli import main
from flexbt.testing.robot_check import CheckOptions, check_robot


def _robots_dir() -> Path | None:
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        return None
    path = Path(str(dist.locate_file("cmeel.prefix/share/example-robot-data/robots")))
    return path if path.is_dir() else None


ROBOTS = _robots_dir()
pytestmark = pytest.mark.skipif(ROBOTS is None, reason="example-robot-data is not installed "
                                "(a test extra: pip install -e '.[test]')")

ARMS = {  # name: (URDF, SRDF or None), as the package lays them out
    "ur3": ("ur_description/urdf/ur3_robot.urdf", "ur_description/srdf/ur5.srdf"),
    "ur5": ("ur_description/urdf/ur5_robot.urdf", "ur_description/srdf/ur5.srdf"),
    "ur10": ("ur_description/urdf/ur10_robot.urdf", "ur_description/srdf/ur5.srdf"),
    "panda": ("panda_description/urdf/panda.urdf", "panda_description/srdf/panda.srdf"),
    "kinova": ("kinova_description/robots/kinova.urdf", "kinova_description/srdf/kinova.srdf"),
    "xarm7": ("xarm_description/urdf/xarm7.urdf", "xarm_description/srdf/xarm7.srdf"),
    "z1": ("z1_description/urdf/z1.urdf", "z1_description/srdf/z1.srdf"),
    "so100": ("so_arm_description/urdf/so100.urdf", None),
    "tiago": ("tiago_description/robots/tiago.urdf", None),
}


@pytest.mark.parametrize("name", sorted(ARMS))
def test_init_then_check_passes_and_plans_touch_nothing_in_mujoco(name, tmp_path, capsys):
    urdf, srdf = ARMS[name]
    out = tmp_path / f"{name}.yaml"
    args = ["robots", "init", str(ROBOTS / urdf), "--out", str(out)]
    assert main(args + (["--srdf", str(ROBOTS / srdf)] if srdf else [])) == 0
    report = check_robot(out, CheckOptions(samples=50, plans=3))
    assert report["problems"] == []
    assert report["frames_max_err_m"] < 1e-6 and report["collision_agree"]
    assert report["plans_planned"] >= 2 and report["plans_in_collision"] == 0
    assert report["plans_executed"] == report["plans_planned"]
