"""Shared fixtures. MuJoCo renders headless (EGL) in tests, as in the CLI."""

import os
from pathlib import Path

import pytest

os.environ.setdefault("MUJOCO_GL", "egl")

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
