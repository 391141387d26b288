"""ScannerCoverage: a small inline cell whose one scanner is shadowed by a box."""

import json
import subprocess
import sys

import numpy as np
import pytest

from flexbt.errors import FlexbtError
from flexbt.safety.coverage import CoverageOptions, scanner_coverage
from flexbt.scene.spec import load_scene_spec

_XML = """<mujoco model="c">
  <worldbody>
    <geom name="floor" type="plane" size="2 2 0.05"/>
    <body name="crate" pos="0 0 0.3"><freejoint/>
      <geom name="crate_body" type="box" size="0.2 0.2 0.3"/></body>
    <geom name="table" type="box" size="0.3 0.3 0.02" pos="1.2 1.2 0.73"/>
    <frame name="robot_mount" pos="0 0 0"/>
  </worldbody>
</mujoco>
"""


def _scene(tmp_path, scanners):
    (tmp_path / "c.xml").write_text(_XML)
    (tmp_path / "c.yaml").write_text(
        "name: c\nmodel: c.xml\nrobot_mount: robot_mount\nrobot_start: [0, 0, 0]\n"
        "locations:\n  work: {base_pose: [1.0, 0.0, 0.0]}\n" + scanners)
    return load_scene_spec(tmp_path / "c.yaml")


def test_a_crate_casts_a_shadow_behind_it(tmp_path):
    scene = _scene(tmp_path, "scanners:\n  - {at: [-1.9, 0.0], yaw: 0.0, fov: 180}\n")
    cov = scanner_coverage(scene, CoverageOptions(step=0.1))
    shadows = cov.shadows
    shadows = shadows[shadows[:, 0] > -1.9]  # the strip behind the scanner is out of its view
    # behind the crate from the scanner (x > 0.2) and nowhere in front of it
    assert len(shadows) and np.all(shadows[:, 0] > 0.2)
    assert np.any((np.abs(shadows[:, 1]) < 0.1) & (shadows[:, 0] > 1.0))
    assert cov.nearest_shadow(1.0, 0.0) == pytest.approx(0.0, abs=0.08)


def test_under_a_table_and_inside_a_crate_no_one_stands(tmp_path):
    cov = scanner_coverage(_scene(tmp_path, "scanners: []\n"))
    col = lambda x: int(np.argmin(np.abs(cov.xs - x)))  # noqa: E731
    row = lambda y: int(np.argmin(np.abs(cov.ys - y)))  # noqa: E731
    assert not cov.standable[row(0.0), col(0.0)] and not cov.standable[row(1.2), col(1.2)]
    assert cov.standable[row(-1.0), col(-1.0)] and cov.covered_fraction == 0.0


def test_scanners_on_both_sides_see_everything(tmp_path):
    scene = _scene(tmp_path, "scanners:\n  - {at: [-1.9, -1.9], yaw: 0.785, fov: 100}\n"
                             "  - {at: [1.9, 1.9], yaw: -2.356, fov: 100}\n"
                             "  - {at: [1.9, -1.9], yaw: 2.356, fov: 100}\n"
                             "  - {at: [-1.9, 1.9], yaw: -0.785, fov: 100}\n")
    cov = scanner_coverage(scene)
    assert cov.covered_fraction > 0.99
    assert cov.summary(2.5)["places"]["work"]["shadow_m2_within_near"] < 0.05


def test_options_are_checked():
    with pytest.raises(FlexbtError, match="step must be > 0"):
        CoverageOptions(step=0.0)


def test_the_command_prints_the_cells_coverage(tmp_path):
    out = subprocess.run([sys.executable, "-m", "flexbt", "robots", "coverage", "--scene",
                          "cell", "--json", "--out", str(tmp_path / "m.png")],
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert {"covered_fraction", "shadow_m2", "places", "scanners"} <= set(data)
    assert data["scanners"] == 4 and 0.99 < data["covered_fraction"] <= 1.0
    assert (tmp_path / "m.png").stat().st_size > 0
