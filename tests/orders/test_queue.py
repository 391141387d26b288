"""OrderQueue: durable, idempotent, ISA-95 states, steps ready in order and after dependencies."""

import pytest

from flexbt.orders.order import OrderChecker
from flexbt.orders.queue import OrderConflict, OrderQueue
from flexbt.orders.task import load_tasks
from flexbt.scene.spec import load_scene_spec

CHECK = OrderChecker(load_scene_spec("fleet_cell"), load_tasks())


def order(oid, priority=5, deps=(), steps=1):
    return CHECK.check({"id": oid, "priority": priority, "depends_on": list(deps),
                        "steps": [{"seq": k + 1, "type": "quality_inspection",
                                   "object": "red_cup"} for k in range(steps)]})


def test_a_repeat_is_accepted_once_and_a_different_body_conflicts():
    q = OrderQueue()
    assert q.submit(order("A"), 0.0) is True
    assert q.submit(order("A"), 1.0) is False
    with pytest.raises(OrderConflict, match="different body"):
        q.submit(order("A", priority=9), 2.0)
    assert len(q.orders()) == 1


def test_an_accepted_order_survives_the_process(tmp_path):
    path = tmp_path / "queue.db"
    q = OrderQueue(path)
    q.submit(order("A"), 0.0)
    q.db.close()  # as a killed process leaves it: no clean shutdown
    again = OrderQueue(path)
    assert again.order("A")["state"] == "stored"


def test_steps_run_in_seq_order_and_after_dependencies():
    q = OrderQueue()
    q.submit(order("A", steps=2), 0.0)
    q.submit(order("B", priority=9, deps=["A"]), 0.0)
    assert [(o["id"], s.seq) for o, s in q.ready()] == [("A", 1)]
    q.step_state("A", 1, "running", 1.0, "r1")
    assert q.ready() == []                       # step 2 waits for step 1
    q.step_state("A", 1, "completed", 2.0, "r1")
    assert [(o["id"], s.seq) for o, s in q.ready()] == [("A", 2)]
    q.step_state("A", 2, "completed", 3.0, "r1")
    assert q.order("A")["state"] == "completed"
    assert [(o["id"], s.seq) for o, s in q.ready()] == [("B", 1)]


def test_higher_priority_is_ready_first():
    q = OrderQueue()
    q.submit(order("low", 2), 0.0)
    q.submit(order("rush", 10), 1.0)
    assert [o["id"] for o, _ in q.ready()] == ["rush", "low"]


def test_a_retry_keeps_the_reason_and_counts_the_attempts():
    q = OrderQueue()
    q.submit(order("A"), 0.0)
    q.step_state("A", 1, "running", 1.0, "r1")
    assert q.retry("A", 1, 2.0, "grasp slipped", "r1") == 1
    step = q.order("A")["steps"][0]
    assert step["state"] == "stored" and step["reasons"] == ["r1: grasp slipped"]


def test_a_restart_runs_in_flight_steps_again_from_their_start(tmp_path):
    q = OrderQueue(tmp_path / "q.db")
    q.submit(order("A"), 0.0)
    q.step_state("A", 1, "running", 1.0, "r1")
    assert q.recover(5.0) == [("A", 1)]
    assert q.order("A")["steps"][0]["state"] == "stored"
    assert "restart" in q.events("A")[-1]["detail"]


def test_cancel_ends_an_order_once():
    q = OrderQueue()
    q.submit(order("A"), 0.0)
    assert q.cancel("A", 1.0) and not q.cancel("A", 2.0)
    assert q.order("A")["state"] == "cancelled" and q.ready() == []
