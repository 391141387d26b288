"""The .tree loader: trees built before anything moves; errors name file:line:column."""

import py_trees
import pytest

from flexbt.errors import ConfigError
from flexbt.trees.decorators import SimTimeout
from flexbt.trees.loader import load_mission


def _write(tmp_path, text, name="m.tree"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_survey_mission_loads(tmp_path):
    from pathlib import Path

    mission = load_mission(Path(__file__).resolve().parents[2] / "trees" / "survey.tree")
    assert mission.name == "survey" and mission.scene == "cell"
    names = [n.name for n in mission.root.iterate()]
    assert mission.root.name == "sequence" and "navigate" in names and "perceive2" in names
    assert len(mission.expectations) == 4


def test_composites_and_decorators(tmp_path):
    path = _write(tmp_path, """
tree:
  selector:
    - retry: {times: 3, child: {wait: {seconds: 0.5}}}
    - timeout: {seconds: 2, child: {inverter: {child: {say: {text: hi}}}}}
    - parallel:
        policy: one
        children: [{wait: null}, {force_success: {child: {home: null}}}]
    - repeat: {times: 2, child: {stow: {}}}
""")
    root = load_mission(path).root
    kinds = {type(n).__name__ for n in root.iterate()}
    assert {"Selector", "Retry", "SimTimeout", "Inverter", "Parallel", "FailureIsSuccess",
            "Repeat", "Wait", "Say", "Home", "Stow"} <= kinds


@pytest.mark.parametrize("text,message", [
    ("tree:\n  sequence:\n    - navigat: {to: station_a}\n",
     r"m.tree:3:7: unknown node 'navigat'; did you mean 'navigate'\?"),
    ("tree:\n  sequence:\n    - navigate: {to: 3}\n",
     r"m.tree:3:7: skill 'navigate': parameter 'to' must be a str, got 3"),
    ("tree:\n  sequence:\n    - navigate: {}\n",
     r"m.tree:3:7: skill 'navigate': missing parameter 'to'"),
    ("tree:\n  sequence:\n    - navigate: {to: tray, speed: 2}\n",
     r"m.tree:3:7: skill 'navigate': unknown parameter 'speed'; parameters are: to"),
    ("tree:\n  retry: {tries: 3, child: {wait: null}}\n",
     r"m.tree:2:11: unknown option 'tries' for retry; options are: child, name, times"),
    ("tree:\n  sequence: [\n", r"m.tree:3:1: YAML syntax error"),
    ("tree:\n  sequence: []\n", r"m.tree:2:3: expected a list of child nodes"),
    ("tree: {wait: null}\nexpect:\n  - {object: red_cup}\n",
     r"m.tree:3:5: an object expectation needs 'on:' or 'in:'"),
    ("tre: {wait: null}\n", r"m.tree:1:1: unknown key 'tre'; keys are: mission, tree, expect"),
    ("tree:\n  any_order: {clear: -1, children: [{wait: null}]}\n",
     r"m.tree:2:15: any_order's clear is a distance in metres \(a positive number\), got -1"),
    ("tree:\n  any_order: {memory: true, children: [{wait: null}]}\n",
     r"m.tree:2:15: unknown option 'memory' for any_order; options are: children, name, "
     r"clear, restartable"),
])
def test_errors_name_the_place_and_the_fix(tmp_path, text, message):
    with pytest.raises(ConfigError, match=message):
        load_mission(_write(tmp_path, text))


def test_not_a_tree_file(tmp_path):
    with pytest.raises(ConfigError, match=r"a mission file ends in \.tree"):
        load_mission(_write(tmp_path, "tree: {wait: null}\n", "m.yaml"))


def test_sim_timeout_counts_simulated_time():
    clock = [0.0]
    child = py_trees.behaviours.Running(name="forever")
    timeout = SimTimeout("t", child, 2.0, clock=lambda: clock[0])
    timeout.tick_once()
    assert timeout.status == py_trees.common.Status.RUNNING
    clock[0] = 2.5
    timeout.tick_once()
    assert timeout.status == py_trees.common.Status.FAILURE
    assert "timed out after 2 s" in timeout.feedback_message


def test_spawn_puts_objects_in_another_region_of_the_scene(tmp_path):
    from flexbt.trees.loader import mission_scene

    mission = load_mission(_write(tmp_path, """
spawn: {red_cup: station_a_crowded}
tree: {wait: {seconds: 0.1}}
"""))
    assert mission.spawn == {"red_cup": "station_a_crowded"}
    scene = mission_scene(mission)
    assert scene.spawn["red_cup"] == "station_a_crowded" and scene.spawn["blue_cup"] == "station_b"


@pytest.mark.parametrize(("spawn", "message", "choice"), [
    ("{red_cup: nowhere}", "unknown spawn region 'nowhere'", "station_a_crowded"),
    ("{teapot: station_a}", "unknown spawned object 'teapot'", "red_cup"),
])
def test_a_wrong_spawn_names_its_line_and_the_choices(tmp_path, spawn, message, choice):
    path = _write(tmp_path, f"tree: {{wait: {{seconds: 0.1}}}}\nspawn: {spawn}\n")
    with pytest.raises(ConfigError, match=message) as err:
        load_mission(path)
    assert str(err.value).startswith(f"{path}:2:") and choice in str(err.value)
