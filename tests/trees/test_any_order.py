"""any_order runs each child once, the next one where the safety scanners see no one."""

import pytest

from flexbt.trees.any_order import AnyOrder
from flexbt.trees.executive import Executive
from flexbt.trees.loader import load_mission

TASKS = """tree:
  any_order:
    - sequence:
        name: tend station_a
        children: [{navigate: {to: station_a}}, {wait: {seconds: 0.5}}]
    - sequence:
        name: tend the tray
        children: [{navigate: {to: tray}}, {wait: {seconds: 0.5}}]
"""
# a person working beyond station A, 1.7 m from where the robot stands to tend it
WORKER = """people:
  - name: ana
    speed: 1.0
    path:
      - {at: [2.2, 0.7], dwell: 60}
      - [3.8, 0.55]
"""


def _run(tmp_path, people: str, tasks: str = TASKS) -> AnyOrder:
    path = tmp_path / "m.tree"
    path.write_text("mission: {name: m, time_limit: 120}\n" + people + tasks)
    ex = Executive(load_mission(path), seed=0)
    result = ex.run()
    ex.world.close()
    assert result.ok, result.failures
    return next(n for n in ex.tree.root.iterate() if isinstance(n, AnyOrder))


def test_with_no_one_there_the_children_run_in_their_order(tmp_path):
    node = _run(tmp_path, "")
    assert node.places == ["station_a", "tray"]
    assert node.chosen == ["tend station_a", "tend the tray"]


def test_a_person_at_the_first_place_sends_the_robot_to_the_second_first(tmp_path):
    node = _run(tmp_path, WORKER)
    assert node.chosen == ["tend the tray", "tend station_a"]


# someone walks up to station A as the robot sets out for it, and stays
ARRIVING = """people:
  - name: ben
    speed: 1.0
    path:
      - [3.4, 0.7]
      - {at: [1.9, 0.7], dwell: 40}
      - [3.8, 0.7]
"""


def test_held_on_its_way_by_someone_at_the_place_the_robot_goes_elsewhere_first(tmp_path):
    node = _run(tmp_path, ARRIVING)
    assert node.chosen == ["tend station_a", "tend the tray", "tend station_a"]


# someone comes to stand by station A once the robot is there, working
LATE = """people:
  - name: cy
    speed: 1.0
    path:
      - {at: [3.6, 0.9], dwell: 6}
      - {at: [1.95, 0.9], dwell: 40}
      - [3.8, 0.9]
"""


@pytest.mark.parametrize("restartable,order", [
    (False, ["tend station_a", "tend the tray"]),
    (True, ["tend station_a", "tend the tray", "tend station_a"])])
def test_restartable_children_give_way_once_there_too(tmp_path, restartable, order):
    tasks = f"""tree:
  any_order:
    restartable: {str(restartable).lower()}
    children:
      - sequence:
          name: tend station_a
          children: [{{navigate: {{to: station_a}}}}, {{wait: {{seconds: 8}}}}]
      - sequence:
          name: tend the tray
          children: [{{navigate: {{to: tray}}}}, {{wait: {{seconds: 8}}}}]
"""
    assert _run(tmp_path, LATE, tasks).chosen == order
