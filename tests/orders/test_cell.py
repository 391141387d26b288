"""OrderCell: a robot that breaks down gives its step back to another robot; a packaging step
puts the part into the bin."""

import numpy as np

from flexbt.orders.cell import OrderCell
from flexbt.orders.order import OrderChecker, OrderStep
from flexbt.orders.queue import OrderQueue
from flexbt.orders.task import load_tasks
from flexbt.scene.spec import load_scene_spec


def test_a_broken_robots_step_is_done_by_another():
    queue = OrderQueue()
    check = OrderChecker(load_scene_spec("fleet_cell"), load_tasks())
    cell = OrderCell(queue, robots=2, time_limit=300)
    cell.submit_at(0.0, check.check({"id": "A", "steps": [
        {"seq": 1, "type": "pick_and_place", "object": "red_cup", "to": "tray"}]}))
    broken = []

    def break_the_worker(ex):
        job = next((n for n, j in cell.jobs.items() if j.assignment is not None), None)
        if ex.world.time > 0.5 and job and not broken:  # near its spot: in no one's way
            broken.append(job)
            ex.break_down(job)

    cell.ex.observers.append(break_the_worker)
    cell.run()
    order = queue.order("A")
    step = order["steps"][0]
    assert order["state"] == "completed" and broken
    assert step["robot"] != broken[0] and step["attempts"] == 2
    assert step["reasons"] == [f"{broken[0]}: broke down"]


def test_a_packaging_step_puts_the_part_into_the_bin():
    queue = OrderQueue()
    check = OrderChecker(load_scene_spec("fleet_cell"), load_tasks())
    cell = OrderCell(queue, robots=1, time_limit=300)
    cell.submit_at(0.0, check.check({"id": "P", "steps": [
        {"seq": 1, "type": "packaging", "object": "red_cup"}]}))
    cell.run()
    assert queue.order("P")["state"] == "completed"
    bin_a = cell.ex.world.scene.locations["bin_a"]
    cup = cell.ex.world.data.body("red_cup").xpos
    # inside the bin's walls, standing on its floor (the simulator's truth)
    assert np.all(np.abs(cup[:2] - np.array(bin_a.center[:2])) < np.array(bin_a.half_extents))
    assert bin_a.center[2] < cup[2] < bin_a.center[2] + 0.1


def test_a_robot_whose_steps_fail_as_they_start_is_taken_out_of_service(tmp_path):
    """Stuck (an arm it cannot move, say), a robot failing every step at once would use up
    every order's tries: after three in a row it is out of service, saying why."""
    import shutil

    from flexbt.orders.task import tasks_dir

    for task in tasks_dir().glob("*.tree"):
        shutil.copy(task, tmp_path)
    (tmp_path / "jammed.tree").write_text(
        "task:\n  doc: fails at once (a stuck robot)\n  params: {}\n"
        "tree:\n  inverter: {child: {say: {text: stuck}}}\n")
    tasks = load_tasks(tmp_path)
    check = OrderChecker(load_scene_spec("fleet_cell"), tasks)
    queue = OrderQueue()
    cell = OrderCell(queue, robots=1, tasks=tasks, time_limit=30)
    for k in range(5):
        cell.submit_at(0.0, check.check({"id": f"J{k}", "steps": [{"seq": 1, "type": "jammed"}]}))
    cell.run()
    assert cell.ex.robots["r1"].status == "broken"
    assert cell.log.out_of_service["r1"].startswith(
        "r1 out of service: 3 steps in a row failed as they started; last: ")
    attempts = sum(s["attempts"] for o in queue.orders() for s in o["steps"])
    assert attempts == 3  # the other orders' tries are left for a robot that can work


def test_orders_that_need_what_a_broken_robot_took_fail_at_once_saying_so():
    """A robot that stops for good at the tool stand with the cell's one suction takes both out
    of the cell: the orders that need them fail when it stops, not at the end of the shift."""
    queue = OrderQueue()
    check = OrderChecker(load_scene_spec("fleet_cell"), load_tasks())
    cell = OrderCell(queue, robots=2, time_limit=120)
    cell.submit_at(0.0, check.check({"id": "A", "steps": [
        {"seq": 1, "type": "tool_change", "end_effector": "suction"}]}))
    broken: list[tuple[str, float]] = []

    def break_it_at_the_stand(ex):
        holder = next((n for n, r in ex.robots.items() if r.context.tool == "suction"), None)
        if holder and not broken and queue.order("A")["state"] == "completed":
            broken.append((holder, ex.world.time))
            ex.break_down(holder)
            for oid, tool in (("B", "suction"), ("C", "gripper")):
                cell.submit_at(ex.world.time, check.check({"id": oid, "steps": [
                    {"seq": 1, "type": "tool_change", "end_effector": tool}]}))

    cell.ex.observers.append(break_it_at_the_stand)
    cell.run()
    (robot, when), = broken
    b, c = queue.order("B"), queue.order("C")
    assert b["state"] == c["state"] == "failed"
    assert b["updated"] < when + 1.0 and c["updated"] < when + 1.0
    assert f"the cell's one suction is on {robot} ({robot} broke down)" in b["reason"]
    assert f"no robot in service can reach tool_stand: {robot} in the way" in c["reason"]


def test_a_part_in_the_hand_of_a_failed_step_is_put_back_for_the_next_try(tmp_path):
    """A step that fails with the part in the hand (a drive to the place given up, order shift
    seed 16) leaves it there: the robot puts it back where it took it, so the next try, on
    another robot, finds it (it found "no red_cup in view", the cup parked in a hand)."""
    import shutil

    from flexbt.orders.dispatcher import DispatchOptions
    from flexbt.orders.task import tasks_dir
    from flexbt.sim.truth import GroundTruth

    for task in tasks_dir().glob("*.tree"):
        shutil.copy(task, tmp_path)
    pick = (tasks_dir().parent / "idioms" / "pick.tree").resolve()
    (tmp_path / "fumble.tree").write_text(
        "task:\n  doc: picks the part up, then fails\n  params: {object: {names: object}}\n"
        f"tree:\n  sequence:\n    - include: {{file: '{pick}', params: {{object: '${{object}}', "
        "station: '${at}'}}\n    - inverter: {child: {say: {text: fumbled}}}\n")
    tasks = load_tasks(tmp_path)
    check = OrderChecker(load_scene_spec("fleet_cell"), tasks)
    queue = OrderQueue()
    cell = OrderCell(queue, robots=2, tasks=tasks, time_limit=240,
                     options=DispatchOptions(max_attempts=2))
    cell.submit_at(0.0, check.check({"id": "F", "steps": [
        {"seq": 1, "type": "fumble", "object": "red_cup"}]}))
    cell.run()
    step = queue.order("F")["steps"][0]
    assert step["attempts"] == 2
    assert all("in view" not in r for r in step["reasons"]), step["reasons"]
    assert not any(r.context.held for r in cell.ex.robots.values())
    station = cell.ex.world.scene.locations["station_a"]
    cup = GroundTruth(cell.ex.world).object_pose("red_cup").position
    assert np.all(np.abs(cup[:2] - np.array(station.center[:2])) < np.array(station.half_extents))


def test_a_rush_step_given_to_a_robot_that_freed_up_later_is_not_first_free():
    """The audit of `rush` in `orders run --json`: a rush step that could start at 10 s, when
    no robot was free, goes first to the robot that frees up first after (r2 at 12 s); given to
    r1, free at 15 s, it says so."""
    from flexbt.orders.dispatcher import Assignment

    cell = OrderCell(OrderQueue(), robots=2, time_limit=1)
    step = OrderStep(1, "quality_inspection", {"object": "red_cup"}, None)
    cell._rush_ready[("R", 1)] = (10.0, frozenset())
    cell._freed = [(12.0, "r2"), (15.0, "r1")]
    for robot, first in (("r1", False), ("r2", True)):
        cell.log.rush.clear()
        cell._note_rush(Assignment("R", 1, step, robot, 10, 0.0, 0.0, None), 15.0)
        assert cell.log.rush["R"] == {"ready_s": 10.0, "robot": robot, "first_free": first}
