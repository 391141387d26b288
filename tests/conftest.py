"""Shared fixtures. MuJoCo renders headless (EGL) in tests, as in the CLI."""

import os
from pathlib import Path

import pytest
from hypothesis import settings

os.environ.setdefault("MUJOCO_GL", "egl")
# property tests draw the same examples on every run: a suite that passes passes again (a
# random search found a blend past a limit: tests/motion/test_trajectory.py, an xfail)
settings.register_profile("flexbt", derandomize=True, print_blob=True)
settings.load_profile("flexbt")

ROOT = Path(__file__).resolve().parents[1]
SHARED = ROOT.parent / "shared"
PANDA_CONFIG = ROOT / "examples" / "byo_panda" / "panda.yaml"
MBM_PANDA = SHARED / "benchmarks" / "motionbenchmaker" / "panda"


@pytest.fixture(autouse=True, scope="session")
def _consoles_as_in_a_pipe():
    """pytest-xdist's workers run with COLUMNS=80, and the CLI's consoles honour COLUMNS:
    they would wrap long lines that the tests read whole, as a CI log (a pipe) has them."""
    from flexbt.cli import common

    for made in (common.console, common.err_console):
        if not made.is_terminal:
            made.width, made.soft_wrap = common.WIDE, True


@pytest.fixture(autouse=True)
def _recordings_in_tmp(tmp_path, monkeypatch):
    """Runs record by default: keep the tests' recordings out of the checkout."""
    monkeypatch.setenv("FLEXBT_RECORDINGS", str(tmp_path / "recordings"))


@pytest.fixture(scope="session")
def flexmm_spec():
    from flexbt.robot.spec import load_robot_spec

    return load_robot_spec("flexmm")


@pytest.fixture(scope="session")
def flexmm_model(flexmm_spec):
    from flexbt.robot.model import RobotModel

    return RobotModel(flexmm_spec)


@pytest.fixture()
def world():
    from flexbt.sim import World

    w = World("flexmm", "cell")
    yield w
    w.close()


@pytest.fixture()
def robot_dir(tmp_path):
    """A copy of the flexmm robot folder that a test may break."""
    import shutil

    from flexbt.paths import robots_dir

    dst = tmp_path / "flexmm"
    shutil.copytree(robots_dir() / "flexmm", dst)
    return dst


def posed(xml: str):
    """(model, data) of an inline MJCF world, its positions computed."""
    import mujoco

    model = mujoco.MjModel.from_xml_string(xml)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    return model, data


# a small rendered world with every kind of moving body: a hinge arm with a sliding hand (and a
# camera on it), a free cup, a mocap person; and fixed ones: a textured floor, a table, the sky
MOVING_WORLD = """
<mujoco>
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.4 0.6 0.8" rgb2="0 0 0"
             width="64" height="64"/>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.2 0.3 0.4" rgb2="0.3 0.4 0.5"
             width="64" height="64"/>
    <material name="grid" texture="grid" texrepeat="4 4"/>
  </asset>
  <worldbody>
    <light pos="0 0 3"/>
    <light pos="1 -1 2" dir="-1 1 -2"/>
    <geom type="plane" size="2 2 0.1" material="grid"/>
    <body name="table" pos="0 0.3 0.2">
      <geom type="box" size="0.3 0.2 0.02" rgba="0.8 0.7 0.5 1"/>
    </body>
    <body name="arm" pos="0 0 0.1">
      <joint name="hinge" type="hinge" axis="0 0 1"/>
      <geom type="capsule" fromto="0 0 0 0.4 0 0.3" size="0.04" rgba="1 0 0 1"/>
      <body name="hand" pos="0.4 0 0.3">
        <joint type="slide" axis="0 0 1"/>
        <geom type="sphere" size="0.06" rgba="0 1 0 1"/>
        <camera name="on_hand" pos="0 0 0.1"/>
      </body>
    </body>
    <body name="cup" pos="0.1 0.3 0.27"><freejoint/><geom type="cylinder" size="0.04 0.05"/></body>
    <body name="person" mocap="true" pos="-0.5 0.2 0.4">
      <geom type="capsule" size="0.1 0.3" rgba="0.9 0.6 0.4 1"/>
    </body>
    <camera name="fixed" pos="0 -1.5 1.2" xyaxes="1 0 0 0 0.6 0.8"/>
  </worldbody>
</mujoco>
"""


@pytest.fixture()
def moving_world():
    """(model, data) of ``MOVING_WORLD``, fresh for each test."""
    return posed(MOVING_WORLD)
