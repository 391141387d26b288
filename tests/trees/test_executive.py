"""The executive runs missions in simulated time; failures carry their reasons."""

from pathlib import Path

import pytest

from flexbt.trees.executive import Executive
from flexbt.trees.loader import load_mission

TREES = Path(__file__).resolve().parents[2] / "trees"


def test_survey_mission_succeeds_with_its_expectations():
    result = Executive(load_mission(TREES / "survey.tree")).run()
    assert result.ok, (result.failures, result.expectations)
    assert all(e["ok"] for e in result.expectations)
    assert result.sim_time_s > 5 and result.ticks > 100


def _mission(tmp_path, tree, expect="", limit=60):
    path = tmp_path / "m.tree"
    path.write_text(f"mission: {{name: m, time_limit: {limit}}}\ntree:\n{tree}\n{expect}")
    return load_mission(path)


def test_a_missing_object_fails_with_the_reason(tmp_path):
    mission = _mission(tmp_path, "  perceive: {cls: box, colour: blue}")  # none in the cell
    result = Executive(mission).run()
    assert result.status == "failure"
    assert result.failures[0]["reason"] == "no blue box in view of the head camera"


def test_unknown_destination_lists_the_locations(tmp_path):
    # read from the blackboard, the name is checked when the skill starts (a literal at load)
    result = Executive(_mission(tmp_path, "  sequence:\n    - set: {key: k, value: kitchen}\n"
                                          "    - navigate: {to: \"{k}\"}")).run()
    assert result.status == "failure"
    assert "unknown destination 'kitchen'; locations and perceived objects are: bin_a" in \
        result.failures[-1]["reason"]


def test_mission_time_limit(tmp_path):
    result = Executive(_mission(tmp_path, "  wait: {seconds: 10}", limit=1)).run()
    assert result.status == "failure"
    assert "mission time limit 1 s" in result.failures[-1]["reason"]
    assert result.sim_time_s == pytest.approx(1.0, abs=0.05)


def test_retry_recovers_and_expectations_are_checked(tmp_path):
    mission = _mission(tmp_path, "  selector:\n    - perceive: {object: red_box}\n"
                       "    - say: {text: not here}",
                       "expect:\n  - status: success\n  - robot_at: tray\n")
    result = Executive(mission).run()
    assert result.status == "success"
    assert [e["ok"] for e in result.expectations] == [True, False]
    assert not result.ok
