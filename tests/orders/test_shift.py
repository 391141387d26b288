"""A shift file is checked whole before anything moves; a shift runs its orders to the end."""

import json
import subprocess
import sys

import pytest

from flexbt.errors import ConfigError
from flexbt.orders.order import OrderChecker
from flexbt.orders.shift import read_shift
from flexbt.orders.task import load_tasks
from flexbt.scene.spec import load_scene_spec

CHECK = OrderChecker(load_scene_spec("fleet_cell"), load_tasks())
STEP = "steps: [{seq: 1, type: quality_inspection, object: red_cup}]"


def shift(tmp_path, text):
    path = tmp_path / "shift.yaml"
    path.write_text(text)
    return path


def test_orders_and_later_arrivals_are_read_in_arrival_order(tmp_path):
    out = read_shift(shift(tmp_path, f"arrivals:\n  - {{at_s: 40, order: {{id: R, priority: 10, "
                                     f"{STEP}}}}}\norders:\n  - {{id: A, {STEP}}}\n"), CHECK)
    assert [(at, o.id) for at, o in out] == [(0.0, "A"), (40.0, "R")]


def test_a_bad_order_names_the_file_line_and_field(tmp_path):
    with pytest.raises(ConfigError, match=r"shift.yaml:2:5: .*steps\[0\].object"):
        read_shift(shift(tmp_path, "orders:\n  - {id: A, steps: [{seq: 1, type: "
                                   "quality_inspection, object: mug}]}\n"), CHECK)


def test_a_cycle_and_a_missing_dependency_are_refused(tmp_path):
    with pytest.raises(ConfigError, match="cycle: A -> B -> A"):
        read_shift(shift(tmp_path, f"orders:\n  - {{id: A, depends_on: [B], {STEP}}}\n"
                                   f"  - {{id: B, depends_on: [A], {STEP}}}\n"), CHECK)
    with pytest.raises(ConfigError, match="not in the shift"):
        read_shift(shift(tmp_path, f"orders:\n  - {{id: A, depends_on: [Z], {STEP}}}\n"), CHECK)


def test_a_shift_runs_its_orders_in_the_cell(tmp_path):
    path = shift(tmp_path, "orders:\n"
                 "  - {id: T, priority: 3, steps: [{seq: 1, type: tool_change, "
                 "end_effector: suction}, {seq: 2, type: tool_change, end_effector: gripper}]}\n"
                 "  - {id: P, priority: 8, steps: [{seq: 1, type: pick_and_place, "
                 "object: blue_cup, to: tray}]}\n"
                 "  - {id: Q, depends_on: [P], steps: [{seq: 1, type: quality_inspection, "
                 "object: blue_cup}]}\n")
    proc = subprocess.run([sys.executable, "-m", "flexbt", "orders", "run", str(path),
                           "--robots", "2", "--json"], capture_output=True, text=True,
                          timeout=600)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    out = json.loads(proc.stdout)
    assert out["completed"] == 3 and out["dependency_violations"] == 0
    by_id = {o["id"]: o for o in out["per_order"]}
    assert by_id["Q"]["started_s"] >= by_id["P"]["ended_s"]
    assert set(out["robot_utilization"]) == {"r1", "r2"}
    assert out["assignments"][0]["order"] == "P"  # the higher priority first


def test_a_bad_shift_is_exit_2_with_one_line(tmp_path):
    path = shift(tmp_path, "orders:\n  - {id: A, priority: 12, " + STEP + "}\n")
    proc = subprocess.run([sys.executable, "-m", "flexbt", "orders", "run", str(path)],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and "priority" in proc.stderr and "Traceback" not in proc.stderr


@pytest.fixture(scope="module")
def rush_shift(tmp_path_factory):
    """A recorded shift: a routine order, a rush order 5 s in, another order on the same cup."""
    tmp_path = tmp_path_factory.mktemp("rush")
    path = shift(tmp_path, "orders:\n  - {id: A, steps: [{seq: 1, type: pick_and_place, "
                 "object: red_cup, to: tray}]}\narrivals:\n  - {at_s: 5, order: {id: RUSH, "
                 "priority: 10, steps: [{seq: 1, type: quality_inspection, object: blue_cup}]}}"
                 "\n  - {at_s: 6, order: {id: SAME, steps: [{seq: 1, type: quality_inspection, "
                 "object: red_cup}]}}\n")
    rec = tmp_path / "shift.mcap"
    proc = subprocess.run([sys.executable, "-m", "flexbt", "orders", "run", str(path),
                           "--json", "--record", str(rec)], capture_output=True, text=True,
                          timeout=600)
    assert proc.returncode == 0, proc.stderr[-2000:]
    return json.loads(proc.stdout), rec


def test_a_rush_order_starts_on_a_free_robot_at_once_and_decisions_are_recorded(rush_shift):
    from flexbt.record.recording import Recording

    out, rec = rush_shift
    rush = next(a for a in out["assignments"] if a["order"] == "RUSH")
    first = next(a for a in out["assignments"] if a["order"] == "A")
    assert 5.0 <= rush["time"] < 5.2 and rush["robot"] != first["robot"]
    (audit,) = out["rush"]
    assert audit["id"] == "RUSH" and audit["robot"] == rush["robot"] and audit["first_free"]
    decisions = [e.data for e in Recording.open(rec).topic("/orders/decisions")]
    assert [d["order"] for d in decisions] == ["A", "RUSH", "SAME"]
    same = next(a for a in out["assignments"] if a["order"] == "SAME")
    ended_a = next(o for o in out["per_order"] if o["id"] == "A")["ended_s"]
    assert same["time"] >= ended_a  # the red cup was A's until A ended
    assert {"travel_s", "tool_s", "cost_s", "robot"} <= set(decisions[0])


def test_a_shift_replays_each_robot_with_the_tree_of_its_step_then(rush_shift):
    """Each step is a new tree for its robot: a replay at a moment of the step reads that tree
    (it read the first, the robot's wait, and failed on the step's node numbers)."""
    from flexbt.record import replay
    from flexbt.record.recording import Recording

    out, rec = rush_shift
    first = next(a for a in out["assignments"] if a["order"] == "A")
    view = Recording.open(rec).for_robot(first["robot"])
    state = replay.state_at(view, replay.tick_index(view, time=first["time"] + 10.0))
    names = [n["name"] for n in state["tree"]]
    assert "pick red_cup" in names and state["active"]
    assert set(state["active"]) <= set(names)
    history = replay.node_history(view, "pick red_cup")
    assert history and history[-1]["status"] == "SUCCESS"


def test_a_shift_snapshot_runs_the_shift_again_to_that_moment(rush_shift, tmp_path):
    """The recording keeps the shift's orders: a snapshot runs the orchestrated shift again to
    the moment asked and matches the recorded state (it ran the robots' first tree, a wait,
    and showed the start)."""
    import flexbt.orders.cell  # noqa: F401  (how a recorded orders shift runs again)
    from flexbt.record import replay
    from flexbt.record.recording import Recording
    from flexbt.record.snapshot import snapshot

    out, rec = rush_shift
    first = next(a for a in out["assignments"] if a["order"] == "A")
    view = Recording.open(rec).for_robot(first["robot"])
    index = replay.tick_index(view, time=first["time"] + 10.0)
    shot = snapshot(view, tmp_path / "shot.png", index, size=(320, 240))
    assert shot["matches_recording"] and abs(shot["time"] - (first["time"] + 10.0)) < 0.05
