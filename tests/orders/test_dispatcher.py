"""Dispatcher: priority first, then the cheapest robot, a tool change counted in its cost;
its plan keeps every step after what it waits for and every robot's steps apart."""

from hypothesis import given, settings
from hypothesis import strategies as st

from flexbt.orders.dispatcher import Dispatcher, FreeRobot, Waiting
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


def later(oid, priority, at, needs, tool=None, seq=1):
    o, step = ready(oid, priority, at, tool)
    return Waiting(o, OrderStep(seq, step.type, step.values, tool), frozenset(needs))


def test_a_robot_whose_next_step_waits_drives_and_changes_tools_ahead():
    out = dispatcher().assign([ready("A", 5, "station_a")],
                              [FreeRobot("r1", "gripper"), FreeRobot("r2", "gripper")],
                              [later("B", 5, "station_b", {("A", 1)}, tool="suction")])
    ahead = next(a for a in out if a.ahead)
    assert (ahead.order_id, ahead.tool_change) == ("B", "suction")
    assert next(a for a in out if not a.ahead).order_id == "A"


def test_a_routine_order_a_more_urgent_one_waits_on_goes_first():
    """Priority is inherited: C (9) waits on A (5), so A goes before B (7)."""
    out = dispatcher().assign([ready("A", 5, "station_a"), ready("B", 7, "station_a")],
                              [FreeRobot("r1", "gripper")],
                              [later("C", 9, "station_a", {("A", 1)})])
    assert [a.order_id for a in out] == ["A"]


def test_a_rush_order_stays_with_the_robot_driving_ahead_for_it():
    """r2 began the rush step by driving ahead for it; r1, free sooner, does not take it."""
    out = dispatcher().assign([ready("R", 10, "station_b", tool="suction")],
                              [FreeRobot("r1", "gripper"),
                               FreeRobot("r2", "suction", busy_s=1.0, place="station_b",
                                         ahead_for=("R", 1))])
    assert out == []
    plan = dispatcher().plan([ready("R", 10, "station_b", tool="suction")],
                             [FreeRobot("r1", "gripper"),
                              FreeRobot("r2", "suction", busy_s=1.0, place="station_b",
                                        ahead_for=("R", 1))])
    assert plan.first("r2").assignment.order_id == "R"


@settings(max_examples=40, deadline=None, derandomize=True)
@given(st.lists(st.tuples(st.integers(1, 10), st.sampled_from(sorted(PLACES)),
                          st.sampled_from(["gripper", "suction", None]),
                          st.integers(0, 3)), min_size=1, max_size=10),
       st.lists(st.tuples(st.sampled_from(["gripper", "suction"]), st.floats(0, 30)),
                min_size=1, max_size=3))
def test_a_plan_keeps_steps_after_what_they_wait_for_and_each_robots_steps_apart(steps, fleet):
    """Each step of a random queue (some waiting on an earlier one) is planned once, after what
    it waits for, and a robot's steps follow one another with the way between them."""
    robots = [FreeRobot(f"r{k}", tool, busy_s=busy, place="station_a" if busy else None)
              for k, (tool, busy) in enumerate(fleet)]
    d = Dispatcher(lambda robot, place: abs(1.0 - PLACES[place]),
                   lambda a, b: abs(PLACES[a] - PLACES[b]), lambda step: step.values["at"])
    ready_now, waiting = [], []
    for k, (priority, at, tool, dep) in enumerate(steps):
        if dep and k >= dep:
            waiting.append(later(f"O{k}", priority, at, {(f"O{k - dep}", 1)}, tool))
        else:
            ready_now.append(ready(f"O{k}", priority, at, tool))
    plan = d.plan(ready_now, robots, waiting)
    assert sorted(p.assignment.order_id for p in plan.steps) == sorted(f"O{k}" for k in
                                                                       range(len(steps)))
    end = {p.assignment.order_id: p.end_s for p in plan.steps}
    for w in waiting:
        mine = next(p for p in plan.steps if p.assignment.order_id == w.order["id"])
        assert all(mine.begin_s >= end[n[0]] - 1e-9 for n in w.needs)
    for r in robots:
        mine = [p for p in plan.steps if p.assignment.robot == r.name]
        free = r.busy_s
        for p in mine:
            assert p.begin_s >= free + p.assignment.cost_s - 1e-9
            free = p.end_s
    assert abs(plan.makespan_s - max(end.values())) < 1e-5


def test_with_one_robot_a_place_none_waits_where_another_works_first():
    """B waits on A, and both are at station A: r2 would drive ahead there and wait, but with
    one robot at a place (the cell's), the place is A's first, so r2 does not go."""
    from dataclasses import replace as with_


    queue = ([ready("A", 5, "station_a")], [FreeRobot("r1", "gripper"),
                                            FreeRobot("r2", "suction")],
             [later("B", 5, "station_a", {("A", 1)}, tool="suction")])
    shared = dispatcher().assign(*queue)
    assert any(a.ahead and a.robot == "r2" for a in shared)
    d = dispatcher()
    d.options = with_(d.options, exclusive_places=True)
    assert not any(a.ahead for a in d.assign(*queue))


def test_a_tool_the_cell_has_one_of_goes_to_one_robot_in_a_plan():
    """Two orders each want the suction tool: the cell has one, so one robot takes both (the
    other would drive to an empty slot)."""
    d = Dispatcher(lambda robot, place: abs(WHERE[robot] - PLACES[place]),
                   lambda a, b: abs(PLACES[a] - PLACES[b]), lambda step: step.values["at"],
                   single_tools=frozenset({"suction"}))
    plan = d.plan([ready("A", 5, "station_a", tool="suction"),
                   ready("B", 5, "station_b", tool="suction")],
                  [FreeRobot("r1", "gripper"), FreeRobot("r2", "gripper")])
    assert len({p.assignment.robot for p in plan.steps}) == 1 and len(plan.steps) == 2
    held = d.plan([ready("A", 5, "station_a", tool="suction")],
                  [FreeRobot("r1", "gripper", taken=frozenset({"suction"})),
                   FreeRobot("r2", "suction", busy_s=20.0, place="station_b")])
    assert [p.assignment.robot for p in held.steps] == ["r2"]
