"""FleetExecutive: lockstep ticks, one robot's failure alone, the live tree of every robot."""

import io

from rich.console import Console

from flexbt.running import LiveView
from flexbt.trees.fleet_executive import FleetExecutive
from flexbt.trees.loader import load_mission


def fleet_mission(tmp_path, r1, r2, extra=""):
    path = tmp_path / "f.tree"
    path.write_text(f"mission: {{scene: fleet_cell, time_limit: 20}}\nrobots:\n"
                    f"  r1: {{tree: {r1}}}\n  r2: {{tree: {r2}}}\n{extra}")
    return load_mission(path)


def test_one_robots_failure_stops_it_alone(tmp_path):
    mission = fleet_mission(tmp_path, "{inverter: {child: {wait: {seconds: 0.5}}}}",
                            "{wait: {seconds: 2}}")
    ex = FleetExecutive(mission)
    result = ex.run()
    assert ex.robots["r1"].status == "failure" and ex.robots["r2"].status == "success"
    assert result.sim_time_s >= 2.0          # r2 went on after r1 had failed
    assert result.status == "failure"
    assert ex.robots["r1"].ticks < ex.robots["r2"].ticks


def test_the_robots_tick_in_lockstep_on_one_clock(tmp_path):
    ex = FleetExecutive(fleet_mission(tmp_path, "{wait: {seconds: 1}}", "{wait: {seconds: 1}}"))
    ex.run()
    assert ex.robots["r1"].ticks == ex.robots["r2"].ticks == ex.ticks


def test_a_breakdown_is_counted_as_broken_not_failed(tmp_path):
    ex = FleetExecutive(fleet_mission(tmp_path, "{wait: {seconds: 2}}", "{wait: {seconds: 5}}",
                                      "faults:\n  - {at: 1.0, breakdown: {robot: r2}}\n"))
    result = ex.run()
    assert ex.robots["r2"].status == "broken" and result.status == "success"
    assert result.sim_time_s < 3.0


def test_the_live_view_draws_every_robots_tree(tmp_path):
    ex = FleetExecutive(fleet_mission(tmp_path, "{wait: {seconds: 0.4}}",
                                      "{wait: {seconds: 0.4}}"))
    out = io.StringIO()
    console = Console(file=out, force_terminal=True, width=100)
    with LiveView(ex, console):
        ex.run()
    text = out.getvalue()
    assert "r1" in text and "r2" in text and "f" in text


def test_robots_that_touch_are_a_robot_robot_collision(tmp_path):
    ex = FleetExecutive(fleet_mission(tmp_path, "{wait: {seconds: 1}}", "{wait: {seconds: 1}}"))
    r1 = ex.world.robots["r1"]
    r1.set_base_velocity(0.5, 0.0, 0.0, frame="world")  # straight at r2, past the traffic rules
    for _ in range(200):
        ex.world.step(10)
        ex._count_contacts()
    assert ex.contacts and ex.contacts[0]["robots"] == ["r1", "r2"]
    result = ex._result(1.0, 1.0, False)
    assert result.status == "failure" and "robot-robot collision" in result.reason


def test_what_one_robot_sees_the_others_learn_but_not_of_what_they_hold(tmp_path):
    import numpy as np

    from flexbt.events import WorldModelEvent
    from flexbt.perception.world_model import ObjectEstimate, WorldModel

    ex = FleetExecutive(fleet_mission(tmp_path, "{wait: {seconds: 1}}", "{wait: {seconds: 1}}"))
    seen = WorldModel()
    for name in ("green_box", "red_cup"):
        seen.objects[name] = ObjectEstimate(name, "box", "green", np.array([1.6, 1.2, 0.8]),
                                            0.0, np.array([0.05] * 3), 0.9, "head", 5.0)
    ex.robots["r2"].context.held = "red_cup"
    ex.robots["r1"].events.emit(WorldModelEvent(seen, ["green_box", "red_cup"]))
    r2 = ex.robots["r2"].context.perception.world_model.objects
    assert "green_box" in r2 and "red_cup" not in r2
