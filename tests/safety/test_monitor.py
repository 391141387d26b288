"""Speed and separation monitoring in whole runs: it slows, stops and resumes the robot, and
the audit (the simulator's truth) finds no violation; blinded, the audit finds them."""

import math
from pathlib import Path

import pytest

from flexbt.safety import SafetyOptions, install_safety
from flexbt.sim.scanner import ScannerOptions
from flexbt.trees.executive import Executive
from flexbt.trees.loader import load_mission
from flexbt.trees.safety_audit import SafetyAudit

ARM_LOOP = """
mission: {{name: arm_loop, time_limit: {limit}}}
people:
  - name: ann
    speed: {speed}
    start: {start}
    path: {path}
{safety}
tree:
  repeat:
    times: {times}
    child:
      sequence:
        - move_arm: {{pose: look}}
        - move_arm: {{pose: ready}}
"""


def _mission(tmp_path: Path, path: str, speed=1.6, start=0.0, times=6, limit=120,
             safety=""):
    text = ARM_LOOP.format(path=path, speed=speed, start=start, times=times, limit=limit,
                           safety=safety)
    return load_mission(tmp_path / "arm_loop.tree", text=text)


def test_a_person_walking_at_the_robot_stops_it_in_time(tmp_path):
    mission = _mission(tmp_path, "[[0.45, 4.5], {at: [0.45, 0.75], dwell: 3}, [0.45, 4.5]]",
                       start=1.0)
    ex = Executive(mission)
    result = ex.run()
    assert result.ok, result.reason
    stats = result.safety["robots"]["flexmm"]
    assert stats["stops"] >= 1 and stats["stopped_s"] > 2.0
    assert result.safety["violations"] == 0 and result.safety["min_true_margin_m"] > 0


def test_nobody_near_means_full_speed(tmp_path):
    far = _mission(tmp_path, "[[0.0, 4.5]]", times=2)
    none = _mission(tmp_path, "[[0.0, 9.0]]", times=2)
    a, b = Executive(far).run(), Executive(none).run()
    assert a.ok and b.ok
    assert a.safety["robots"]["flexmm"]["stops"] == 0
    assert a.sim_time_s == pytest.approx(b.sim_time_s, abs=0.1)


def test_stop_only_stops_for_anyone_in_the_field(tmp_path):
    text = "safety: {mode: stop_only, max_stop: 3}"
    mission = _mission(tmp_path, "[[0.45, 3.5]]", times=2, safety=text)
    result = Executive(mission).run()
    assert not result.ok
    assert "protective stop for 3 s" in result.reason


def test_a_stop_that_lasts_fails_the_skill_with_the_reason(tmp_path):
    mission = _mission(tmp_path, "[{at: [0.0, 0.8], dwell: 100}]",
                       safety="safety: {max_stop: 2}")
    result = Executive(mission).run()
    assert not result.ok and result.safety["violations"] == 0
    assert "protective stop for 2 s" in result.reason and "protective separation" in \
        result.reason


def test_held_counts_only_the_stops_with_someone_inside_the_standstill_distance(tmp_path):
    near = _mission(tmp_path, "[{at: [0.0, 0.8], dwell: 100}]", safety="safety: {max_stop: 2}")
    far = _mission(tmp_path, "[[0.45, 3.5]]", times=2,
                   safety="safety: {mode: stop_only, max_stop: 2}")
    held = Executive(near).run().safety["robots"]["flexmm"]
    stopped = Executive(far).run().safety["robots"]["flexmm"]
    # all of the stop but its first scans (held before the first reading, no one yet measured)
    assert held["stopped_s"] >= 2.0 and held["held_s"] == pytest.approx(held["stopped_s"],
                                                                         abs=0.2)
    assert stopped["stopped_s"] >= 2.0 and stopped["held_s"] == 0.0


def test_a_blind_scanner_lets_the_audit_find_violations(tmp_path):
    mission = _mission(tmp_path, "[[0.45, 3.0], [0.45, 0.6], [0.0, 0.3]]", speed=1.0,
                       safety="safety: {mode: 'off'}")
    ex = Executive(mission)
    blind = SafetyOptions(scanner=ScannerOptions(range=0.05))
    monitors = install_safety(ex.world, blind)
    monitors["flexmm"].cell_scanners = []  # the cell's scanners would see the person
    ex.safety = SafetyAudit(ex.world, monitors)
    ex.observers.append(ex.safety)
    result = ex.run()
    assert result.safety["violations"] > 0 and not result.ok
    assert result.safety["by_kind"]["separation"] > 0
    assert "safety violation" in result.reason
    assert not math.isinf(result.safety["min_true_margin_m"] or math.inf)


FLEET = """
mission: {name: fleet_people, scene: fleet_cell, time_limit: 300}
people:
  - name: dan
    start: 3
    path: [[-3.8, 0.0], {at: [0.0, 0.0], dwell: 4}, [-3.8, 0.0]]
robots:
  r1: {start: park_1, tree: {sequence: [{navigate: {to: station_a}}, {navigate: {to: park_1}}]}}
  r2: {start: park_2, tree: {sequence: [{navigate: {to: station_b}}, {navigate: {to: park_2}}]}}
"""


def test_each_robot_of_a_fleet_is_monitored_and_the_others_are_not_people(tmp_path):
    from flexbt.trees.fleet_executive import FleetExecutive

    result = FleetExecutive(load_mission(tmp_path / "f.tree", text=FLEET)).run()
    assert result.ok, result.reason
    assert set(result.safety["robots"]) == {"r1", "r2"}
    assert result.safety["violations"] == 0
