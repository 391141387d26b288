"""bench fleet: fleet_three's tasks spread over fewer robots, each ending at its own spot."""

from pathlib import Path

import pytest

from flexbt import yamlio
from flexbt.bench.fleet import FLEET_THREE, spread_text
from flexbt.trees.loader import load_mission


def test_one_robot_takes_every_task_list_in_order():
    text = spread_text(FLEET_THREE, 1)
    data = yamlio.loads(text, "spread")
    steps = data["robots"]["r1"]["tree"]["sequence"]
    assert list(data["robots"]) == ["r1"]
    assert [next(iter(s)) for s in steps].count("include") == 3  # the three picks
    assert steps[-1] == {"navigate": {"to": "park_1"}}


def test_two_robots_split_round_robin_and_the_mission_loads():
    mission = load_mission(Path(FLEET_THREE), text=spread_text(FLEET_THREE, 2))
    assert mission.robots == ["r1", "r2"]
    names = [n.name for n in mission.fleet["r1"].root.iterate()]
    assert any("red_cup" in n for n in names) and any("red_box" in n for n in names)


def test_more_robots_than_task_lists_is_refused():
    with pytest.raises(ValueError, match="1 to 3"):
        spread_text(FLEET_THREE, 4)
