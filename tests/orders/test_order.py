"""OrderChecker: an order is accepted whole or refused with every wrong field named."""

import pytest

from flexbt.orders.order import OrderChecker, OrderError, dependency_cycle
from flexbt.orders.task import load_tasks
from flexbt.scene.spec import load_scene_spec

CHECK = OrderChecker(load_scene_spec("fleet_cell"), load_tasks())
GOOD = {"id": "WO-1001", "priority": 7, "due_s": 600, "depends_on": ["WO-1000"],
        "steps": [{"seq": 2, "type": "quality_inspection", "object": "red_cup"},
                  {"seq": 1, "type": "pick_and_place", "object": "red_cup", "to": "tray",
                   "end_effector": "gripper"}]}


def test_a_good_order_is_read_with_its_steps_in_seq_order():
    order = CHECK.check(GOOD)
    assert [s.seq for s in order.steps] == [1, 2] and order.priority == 7
    assert order.steps[0].values == {"object": "red_cup", "to": "tray"}
    assert not order.rush and order.digest == CHECK.check(dict(GOOD)).digest


@pytest.mark.parametrize("change,field", [
    ({"id": ""}, "id"), ({"priority": 11}, "priority"), ({"priority": True}, "priority"),
    ({"due_s": -1}, "due_s"), ({"depends_on": "WO-1"}, "depends_on"),
    ({"depends_on": ["WO-1001"]}, "depends_on"), ({"colour": "red"}, "colour"),
    ({"steps": []}, "steps"),
    ({"steps": [{"seq": 1, "type": "weld"}]}, "steps[0].type"),
    ({"steps": [{"seq": 1, "type": "pick_and_place", "object": "mug", "to": "tray"}]},
     "steps[0].object"),
    ({"steps": [{"seq": 1, "type": "pick_and_place", "object": "red_cup"}]}, "steps[0].to"),
    ({"steps": [{"seq": 1, "type": "pick_and_place", "object": "red_cup", "to": "tray",
                 "end_effector": "suction"}]}, "steps[0].end_effector"),
    ({"steps": [{"seq": 1, "type": "tool_change", "end_effector": "drill"}]},
     "steps[0].end_effector"),
    ({"steps": [{"seq": 1, "type": "quality_inspection", "object": "red_cup"},
                {"seq": 1, "type": "quality_inspection", "object": "blue_cup"}]},
     "steps[1].seq"),
])
def test_a_wrong_field_is_named_with_what_is_valid(change, field):
    with pytest.raises(OrderError) as info:
        CHECK.check({**GOOD, **change})
    assert field in [e.field for e in info.value.errors]


def test_every_wrong_field_is_listed_at_once():
    with pytest.raises(OrderError) as info:
        CHECK.check({"id": "x y", "priority": 0, "steps": "none"})
    assert {e.field for e in info.value.errors} == {"id", "priority", "steps"}


def test_a_default_must_name_something_in_the_cell():
    # packaging goes into bin_a by default: the fleet cell has one, the empty scene none
    packaging = {"id": "P-1", "steps": [{"seq": 1, "type": "packaging", "object": "red_box"}]}
    order = CHECK.check(packaging)
    assert order.steps[0].values["into"] == "bin_a" and order.priority == 5
    bare = OrderChecker(load_scene_spec("empty"), load_tasks())
    with pytest.raises(OrderError, match=r"steps\[0\].into: unknown place 'bin_a'"):
        bare.check(packaging)


def test_a_dependency_cycle_is_found():
    a = CHECK.check({**GOOD, "id": "A", "depends_on": ["B"]})
    b = CHECK.check({**GOOD, "id": "B", "depends_on": ["C"]})
    c = CHECK.check({**GOOD, "id": "C", "depends_on": ["A"]})
    graph = {o.id: o.depends_on for o in (a, b, c)}
    assert dependency_cycle(graph) == ["A", "B", "C", "A"]
    assert dependency_cycle({"A": a.depends_on, "B": b.depends_on}) is None
