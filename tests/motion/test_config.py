"""Motion configuration YAML: read into the option dataclasses, errors name file and keys."""

import pytest

from flexbt.errors import ConfigError
from flexbt.motion.config import load_motion_config


def test_flexmm_motion_config(flexmm_spec):
    cfg = load_motion_config(flexmm_spec.motion_config)
    assert cfg.planner.planner == "RRTConnect"
    assert cfg.trajectory.velocity_scaling == 0.5
    assert cfg.navigation.padding == 0.05


def test_defaults_without_a_file():
    assert load_motion_config(None).planner.time_limit == 1.0


def test_unknown_key_lists_the_valid_ones(tmp_path):
    f = tmp_path / "motion.yaml"
    f.write_text("planner:\n  planer: RRTstar\n")
    with pytest.raises(ConfigError, match=r"motion.yaml:2:3: .*unknown key in planner 'planer'"
                       r"; .*planner, range"):
        load_motion_config(f)


def test_wrong_type_names_the_line(tmp_path):
    f = tmp_path / "motion.yaml"
    f.write_text("trajectory:\n  velocity_scaling: fast\n")
    with pytest.raises(ConfigError, match=r"motion.yaml:2:3: trajectory.velocity_scaling: "
                       "expected a number"):
        load_motion_config(f)


def test_bad_value_is_checked(tmp_path):
    f = tmp_path / "motion.yaml"
    f.write_text("planner:\n  planner: Dijkstra\n")
    with pytest.raises(ConfigError, match="unknown planner 'Dijkstra'; planners are: RRTConnect"):
        load_motion_config(f)


def test_unknown_section(tmp_path):
    f = tmp_path / "motion.yaml"
    f.write_text("grasping: {}\n")
    with pytest.raises(ConfigError, match="unknown key in motion 'grasping'"):
        load_motion_config(f)
