"""flexbt robots check: the figures for a robot that agrees, and a problem where MuJoCo collides
beyond the planner's shapes."""

import json

import coal
import numpy as np

from flexbt.cli import main
from flexbt.testing.robot_check import _outside


def test_flexmm_checks_clean(capsys):
    assert main(["robots", "check", "flexmm", "--samples", "20", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert {"frames_max_err_m", "collision_agree", "self_pairs_kept", "self_pairs_dropped",
            "tracking_err_max_rad", "spheres_conservative", "problems"} <= set(out)
    assert out["frames_max_err_m"] < 1e-6 and out["collision_agree"]
    assert out["tracking_err_max_rad"] < 0.05 and out["problems"] == []
    assert out["self_pairs_kept"] > 0 and out["self_pairs_dropped"] > 0


def test_a_point_beyond_the_planners_shapes_is_measured():
    box = (coal.Box(0.2, 0.2, 0.2), coal.Transform3s(np.eye(3), np.zeros(3)))
    assert _outside(np.array([[0.05, 0.0, 0.0]]), [box]) <= 0          # inside
    assert abs(_outside(np.array([[0.15, 0.0, 0.0]]), [box]) - 0.05) < 1e-5  # 5 cm out
