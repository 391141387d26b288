"""Dispatcher: priority first, then the cheapest robot, a tool change counted in its cost."""

from flexbt.orders.dispatcher import Dispatcher, FreeRobot
from flexbt.orders.order import OrderStep

PLACES = {"station_a": 0.0, "station_b": 4.0, "tool_stand": 2.0}
WHERE = {"r1": 0.0, "r2": 4.0}


def dispatcher():
    return Dispatcher(lambda robot, place: abs(WHERE[robot] - PLACES[place]),
                      lambda a, b: abs(PLACES[a] - PLACES[b]),
                      lambda step: step.values["at"])


def ready(oid, priority, at, tool=None, submitted=0.0):
    return ({"id": oid, "priority": priority, "due_s": None, "submitted": submitted},
            OrderStep(1, "pick_and_place", {"object": "x", "to": "tray", "at": at}, tool))


def test_each_step_goes_to_the_robot_nearest_its_start():
    out = dispatcher().assign([ready("A", 5, "station_b"), ready("B", 5, "station_a")],
                              [FreeRobot("r1", "gripper"), FreeRobot("r2", "gripper")])
    assert {(a.order_id, a.robot) for a in out} == {("A", "r2"), ("B", "r1")}


def test_a_rush_order_takes_the_only_free_robot():
    out = dispatcher().assign([ready("old", 5, "station_a"), ready("rush", 10, "station_b",
                                                                   submitted=9.0)],
                              [FreeRobot("r1", "gripper")])
    assert [a.order_id for a in out] == ["rush"]


def test_a_tool_change_costs_its_time_and_the_way_round():
    d = dispatcher()
    out = d.assign([ready("A", 5, "station_a", tool="gripper")],
                   [FreeRobot("r1", "suction"), FreeRobot("r2", "gripper")])
    assert out[0].robot == "r2" and out[0].tool_change is None
    out = d.assign([ready("A", 5, "station_a", tool="gripper")], [FreeRobot("r1", "suction")])
    assert out[0].tool_change == "gripper"
    assert out[0].tool_s == d.options.tool_change_s and out[0].travel_s > 0


def test_a_step_avoids_the_robot_it_failed_on_where_another_is_free():
    out = dispatcher().assign([ready("A", 5, "station_a")],
                              [FreeRobot("r1", "gripper", frozenset({("A", 1)})),
                               FreeRobot("r2", "gripper")])
    assert out[0].robot == "r2"
