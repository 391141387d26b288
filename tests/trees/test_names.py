"""Every name a mission uses is checked against its scene and robot when it loads: exit 2 with
file:line:column and the nearest valid names, before anything moves."""

import pytest

from flexbt.cli import main
from flexbt.errors import ConfigError
from flexbt.trees.loader import load_mission


def _load(tmp_path, text):
    path = tmp_path / "m.tree"
    path.write_text(text)
    return load_mission(path)


@pytest.mark.parametrize("node, message", [
    ("navigate: {to: trey}", "m.tree:2:20: unknown destination 'trey'; destinations are: "),
    ("place: {on: trey}", "m.tree:2:17: unknown place 'trey'; places are: "),
    ("grasp: {object: purple_cup}", "m.tree:2:21: unknown object 'purple_cup'; objects are: "),
    ("move_arm: {pose: stoww}", "m.tree:2:22: unknown named pose 'stoww'; named poses are: "),
    ("change_tool: {tool: sucton}", "m.tree:2:25: unknown tool 'sucton'; tools are: "),
    ("perceive: {colour: purple}", "m.tree:2:24: unknown colour 'purple'; colours are: "),
    ("perceive: {camera: hed}", "m.tree:2:24: unknown camera 'hed'; cameras are: "),
    ("at: {location: statin_a}", "m.tree:2:20: unknown location 'statin_a'; locations are: "),
])
def test_an_unknown_name_is_refused_at_load_with_where_and_the_valid_names(tmp_path, node,
                                                                           message):
    with pytest.raises(ConfigError) as err:
        _load(tmp_path, f"tree:\n    {node}\n")
    assert message in str(err.value)


def test_the_nearest_names_are_suggested(tmp_path):
    with pytest.raises(ConfigError, match=r"did you mean 'tray'\?"):
        _load(tmp_path, "tree:\n  navigate: {to: trey}\n")


def test_names_in_expectations_and_faults_are_checked(tmp_path):
    with pytest.raises(ConfigError, match="m.tree:4:5: unknown location 'tary'"):
        _load(tmp_path, "tree:\n  wait: {seconds: 1}\nexpect:\n  - object: red_cup\n"
                        "    in: tary\n")
    with pytest.raises(ConfigError, match="m.tree:4:5: unknown object 'red_cap'"):
        _load(tmp_path, "tree:\n  wait: {seconds: 1}\nfaults:\n  - push: {object: red_cap, "
                        "force: [1, 0, 0]}\n    at: 0.5\n")


def test_an_unknown_robot_names_the_file_and_line(tmp_path):
    with pytest.raises(ConfigError, match=r"m.tree:1:27: unknown robot 'flexmn'; robots are: "
                                          r"flexmm; did you mean 'flexmm'\?"):
        _load(tmp_path, "mission: {seed: 0, robot: flexmn}\ntree:\n  wait: {seconds: 1}\n")


def test_a_blackboard_reference_is_left_to_the_skill(tmp_path):
    _load(tmp_path, "tree:\n  sequence:\n    - set: {key: t, value: tray}\n"
                    "    - navigate: {to: \"{t}\"}\n")


def test_run_and_test_exit_2_before_anything_moves(tmp_path, capsys):
    path = tmp_path / "m.tree"
    path.write_text("tree:\n  sequence:\n    - navigate: {to: station_a}\n"
                    "    - navigate: {to: trey}\n")
    assert main(["run", str(path), "--no-record"]) == 2
    assert "unknown destination 'trey'" in capsys.readouterr().err
    assert main(["test", str(path), "--no-record"]) == 2
