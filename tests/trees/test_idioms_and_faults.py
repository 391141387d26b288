"""Subtrees, conditions and faults: missions recover, or fail with the reason."""

from pathlib import Path

import pytest

from flexbt.errors import ConfigError
from flexbt.trees.executive import Executive
from flexbt.trees.loader import load_mission

TREES = Path(__file__).resolve().parents[2] / "trees"


def _write(tmp_path, text, name="m.tree"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_include_substitutes_parameters(tmp_path):
    path = _write(tmp_path, f"tree:\n  include:\n    file: {TREES / 'idioms' / 'pick.tree'}\n"
                  "    params: {object: blue_cup, station: station_b}\n")
    root = load_mission(path).root
    assert root.name == "pick blue_cup"
    navigate = next(n for n in root.iterate() if n.name == "navigate")
    assert navigate.params["to"] == "station_b"


def test_include_cycle_is_an_error(tmp_path):
    _write(tmp_path, "tree:\n  include: {file: b.tree}\n", "a.tree")
    _write(tmp_path, "tree:\n  include: {file: a.tree}\n", "b.tree")
    with pytest.raises(ConfigError, match=r"include cycle: a.tree -> b.tree -> a.tree"):
        load_mission(tmp_path / "a.tree")


def test_include_missing_parameter_names_it(tmp_path):
    path = _write(tmp_path, f"tree:\n  include:\n    file: {TREES / 'idioms' / 'pick.tree'}\n"
                  "    params: {object: blue_cup}\n")
    with pytest.raises(ConfigError, match=r"'\$\{station\}' has no value; the include gives: "
                       "object"):
        load_mission(path)


@pytest.mark.parametrize("text,message", [
    ("tree: {wait: null}\nfaults:\n  - {explode: {}, at: 1}\n", "a fault is one of: move"),
    ("tree: {wait: null}\nfaults:\n  - {move: {object: red_cup, by: [0, 0.1]}}\n",
     "either 'at:'"),
    ("tree: {wait: null}\nfaults:\n  - {push: {object: red_cup}, at: 1}\n",
     "push needs 'object:' and 'force"),
    ("tree: {wait: null}\nfaults:\n  - {gripper_open: {}, when: grab}\n",
     "unknown skill or node 'grab' in 'when:'"),
])
def test_fault_errors(tmp_path, text, message):
    with pytest.raises(ConfigError, match=message):
        load_mission(_write(tmp_path, text))


def test_conditions(tmp_path):
    path = _write(tmp_path, "tree:\n  sequence:\n    - at: {location: home}\n"
                  "    - inverter: {child: {holding: null}}\n"
                  "    - inverter: {child: {visible: {object: red_cup}}}\n"
                  "    - perceive: {object: red_cup}\n    - visible: {object: red_cup}\n"
                  "    - holding: {object: red_cup}\n")
    result = Executive(load_mission(path)).run()
    assert result.status == "failure"
    assert result.failures[-1]["reason"] == "not holding red_cup"


def test_object_moved_during_the_approach_is_recovered():
    result = Executive(load_mission(TREES / "moved_during_approach.tree")).run()
    assert result.ok, (result.failures, result.expectations)
    assert result.faults and "move red_cup" in result.faults[0]["fault"]
    # it did go wrong, and a camera saw it before the fingers closed on nothing
    assert any("red_cup has moved" in f["reason"] for f in result.failures)


def test_a_cup_moved_into_the_approach_is_seen_and_the_arm_stops_before_it():
    # seed 9: the fault sets the cup down where the approach, planned around its old place,
    # sweeps; the wrist camera saw it only once it was tipping. The head camera, watching
    # while the hand approaches, sees it moved: the arm stops short, and the cup is picked up
    # where it now stands.
    result = Executive(load_mission(TREES / "moved_during_approach.tree"), seed=9).run()
    assert result.ok, (result.failures, result.expectations)
    assert any("seen by the head camera while approaching" in f["reason"]
               for f in result.failures)


def test_gripper_forced_open_drops_the_part_and_says_so(tmp_path):
    path = _write(tmp_path, "mission: {time_limit: 60}\ntree:\n  sequence:\n"
                  "    - navigate: {to: station_a}\n    - perceive: {object: red_cup}\n"
                  "    - grasp: {object: red_cup}\n    - navigate: {to: tray}\n"
                  "    - holding: {object: red_cup}\n"
                  "faults:\n  - {gripper_open: {}, when: navigate2}\n")
    result = Executive(load_mission(path)).run()
    assert result.status == "failure"
    reasons = " ".join(f["reason"] for f in result.failures)
    assert "no longer between the fingers" in reasons or "not holding" in reasons


def test_a_blocked_path_fails_with_the_reason_and_does_not_hang(tmp_path):
    path = _write(tmp_path, "mission: {time_limit: 60}\ntree:\n  navigate: {to: station_b}\n"
                  "faults:\n  - block: {position: [0.3, -0.5]}\n    at: 0.3\n")
    result = Executive(load_mission(path)).run()
    assert result.status == "failure" and result.sim_time_s < 30
    assert "blocked" in result.failures[-1]["reason"]
    assert "block the way at [0.3, -0.5] with the cart" in result.faults[0]["fault"]


def test_block_needs_a_position_and_a_movable_body(tmp_path):
    path = _write(tmp_path, "tree:\n  wait: {seconds: 1}\nfaults:\n  - block: {}\n    at: 0.1\n")
    with pytest.raises(ConfigError, match=r"m.tree:4:5: block needs 'position: \[x, y\]'"):
        load_mission(path)
    from flexbt.errors import UnknownNameError
    from flexbt.sim import World

    with pytest.raises(UnknownNameError, match="movable fixtures are: cart"):
        World().place_body("station_a", 0.0, 0.0)


def test_an_object_knocked_over_is_seen_lying_where_it_fell(tmp_path):
    # a light push tips the cup onto its side: no upright cup any more, but a cup lying there
    from flexbt.sim.truth import GroundTruth

    path = _write(tmp_path, "mission: {seed: 0, time_limit: 40}\ntree:\n  sequence:\n"
                  "    - navigate: {to: station_a}\n    - wait: {seconds: 2}\n"
                  "    - perceive: {object: red_cup}\n"
                  "faults:\n  - push: {object: red_cup, force: [2, 0, 0], duration: 0.1}\n"
                  "    when: wait\n")
    executive = Executive(load_mission(path))
    result = executive.run()
    truth = GroundTruth(executive.world).object_pose("red_cup").position
    assert truth[2] < 0.79, "the push no longer tips the cup (upright its centre is at 0.795)"
    assert result.ok, result.failures
    seen = executive.context.perception.world_model.objects["red_cup"]
    assert seen.lying
    assert abs(seen.position[0] - truth[0]) < 0.02 and abs(seen.position[1] - truth[1]) < 0.02


def test_an_object_gone_before_the_descent_fails_the_grasp_above_it(tmp_path):
    # moved 0.3 m while the arm reaches for it: out of the wrist camera's view over its old place,
    # so the grasp says so there instead of closing the jaws on nothing below
    path = _write(tmp_path, "mission: {seed: 0}\ntree:\n  sequence:\n"
                  "    - navigate: {to: station_a}\n    - perceive: {object: red_cup}\n"
                  "    - grasp: {object: red_cup}\n"
                  "faults:\n  - move: {object: red_cup, by: [0.0, 0.3]}\n    when: grasp\n")
    result = Executive(load_mission(path)).run()
    assert result.status == "failure" and result.faults
    assert "red_cup is gone: the wrist camera above" in result.failures[-1]["reason"]


def test_a_cup_knocked_over_is_seen_lying_picked_across_and_put_on_the_tray():
    result = Executive(load_mission(TREES / "fallen_cup.tree")).run()
    assert result.ok, (result.failures, result.expectations)
    assert result.faults and "tip red_cup over" in result.faults[0]["fault"]
    assert any("red_cup has moved" in f["reason"] for f in result.failures)


def test_a_tip_names_its_object_and_direction(tmp_path):
    path = _write(tmp_path, "mission: {time_limit: 60}\ntree:\n  wait: {seconds: 1}\n"
                  "faults:\n  - tip: {object: red_cup, toward: [0, 0]}\n    at: 0.3\n")
    with pytest.raises(ConfigError, match="toward"):
        load_mission(path)


def test_a_tip_of_a_box_is_refused_before_anything_moves(tmp_path):
    path = _write(tmp_path, "mission: {time_limit: 60}\ntree:\n  wait: {seconds: 1}\n"
                  "faults:\n  - tip: {object: green_box, toward: [1, 0]}\n    at: 0.3\n")
    with pytest.raises(ConfigError, match="unknown round object 'green_box'.*red_cup"):
        load_mission(path)
