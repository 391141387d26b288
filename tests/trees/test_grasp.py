"""grasp: the grasp chosen where a neighbour is in the way; the wrist camera's check."""

from pathlib import Path

import pytest

from flexbt.events import LookEvent
from flexbt.trees.executive import Executive
from flexbt.trees.loader import load_mission

TREES = Path(__file__).resolve().parents[2] / "trees"


def test_a_box_with_a_cup_beside_it_is_taken_across_its_wide_side(pick):
    # seed 9: the red cup stands 13 cm from the yellow box, where the palm would go for the
    # usual grasp across the box's narrow side (40 mm); across the wide side (60 mm) it is clear
    executive = pick("yellow_box", seed=9)
    result = executive.run()
    assert result.status == "success", result.failures
    assert executive.context.held == "yellow_box"
    assert executive.context.robot.gripper_width() == pytest.approx(0.06, abs=0.006)


def test_the_wrist_camera_sees_the_object_before_the_descent(pick):
    # the check that the object has not moved is worth something only if the wrist camera,
    # above the object, finds it (at 320x240 it did not, and the check passed unseen)
    executive = pick("red_cup", seed=1)
    seen = []

    def on(event):
        if isinstance(event, LookEvent) and event.look.camera == "wrist":
            seen.append([d.name for d in event.look.detections])

    executive.world.events.subscribe(on)
    assert executive.run().status == "success"
    assert seen and "red_cup" in seen[0]


def test_a_box_perceived_lower_than_it_stands_is_lifted_clear_of_its_station():
    # restock_shelf, seed 35: the yellow box stands tilted and is perceived 9 mm low; held, its
    # full height below the fingers reached 9 mm into the station's top, so the lift and every
    # motion after it "started in collision". Its model now ends just above the surface.
    result = Executive(load_mission(TREES / "restock_shelf.tree"), seed=35).run()
    assert result.ok, result.failures
    assert not any("attached/yellow_box" in f["reason"] for f in result.failures)


def test_an_object_too_wide_for_the_jaws_is_refused_before_any_step(pick):
    # the jaws opened to 30 mm: the 70 mm cup does not fit, and the grasp builds no steps
    # (no approach is planned for it)
    import dataclasses

    executive = pick("red_cup")
    robot = executive.context.robot
    robot.spec = dataclasses.replace(robot.spec, gripper=dataclasses.replace(
        robot.spec.gripper, open_width=0.03))
    result = executive.run()
    grasp = next(n for n in executive.tree.root.iterate() if n.name == "grasp")
    assert result.status == "failure"
    assert "too wide for the gripper" in result.failures[-1]["reason"]
    assert grasp.steps is None


def test_a_box_hemmed_in_by_its_neighbours_is_freed_by_moving_one_aside():
    # restock_shelf, seed 30: the yellow box stands 10-11 cm from the red cup and the orange
    # cylinder, both taller than it; every way of closing the jaws puts the palm into one of
    # them (the descent used to push into it). Now the grasp refuses before moving, `blocked`
    # names the neighbour in the way, and it is set aside on the station first.
    result, events = _run_with_skill_events("restock_shelf.tree", 30)
    assert result.ok, result.failures
    refused = [e for e in events if e.skill == "grasp" and e.event == "failure"]
    assert refused and "meets a perceived neighbour" in refused[0].reason
    moved = [e for e in events if e.skill == "blocked" and e.event == "success"]
    assert moved and moved[0].reason.endswith("is in the way of grasping yellow_box")


def test_blocked_fails_where_nothing_is_in_the_way(tmp_path):
    path = tmp_path / "blocked.tree"
    path.write_text("mission: {seed: 1, time_limit: 60}\ntree:\n  sequence:\n"
                    "    - navigate: {to: station_a}\n    - perceive: {object: red_cup}\n"
                    "    - blocked: {object: red_cup}\n")
    result = Executive(load_mission(path)).run()
    assert result.status == "failure"
    assert "nothing perceived is in the way of grasping red_cup" in result.failures[-1]["reason"]


def test_a_lying_cup_with_a_neighbour_beside_its_middle_is_taken_off_its_middle(monkeypatch):
    """A round object on its side: across its middle, else 2 cm to either side along its
    axis; the rest of the ways (a cup has one: across its diameter) at each spot in turn."""
    from types import SimpleNamespace

    import numpy as np

    from flexbt.builtin_skills import manipulation

    spec = SimpleNamespace(shape="box", size=(0.09, 0.07, 0.07), grasp=SimpleNamespace(width=0.07))
    est = SimpleNamespace(name="red_cup", position=np.array([1.0, 0.5, 0.8]), yaw=np.pi / 2,
                          lying=True)
    ctx = SimpleNamespace(robot=SimpleNamespace(spec=SimpleNamespace(
        gripper=SimpleNamespace(open_width=0.08))))
    tried = []

    def meets(ctx, name, xy, grasp_z, rot, width, free_axis):
        tried.append(np.round(xy, 3).tolist())
        return abs(xy[1] - 0.5) < 0.01 or xy[1] > 0.5, None  # the middle and +axis end blocked

    monkeypatch.setattr(manipulation, "neighbour_check", meets)
    grips = manipulation.clear_grasps(ctx, spec, est, 0.8)
    assert [np.round(g[3], 3).tolist() for g in grips] == [[1.0, 0.48]] * 2
    assert tried[:2] == [[1.0, 0.5]] * 2 and [1.0, 0.52] in tried  # middle first
    est.lying = False
    assert manipulation.clear_grasps(ctx, spec, est, 0.8) == []  # standing: the middle only


def test_a_knocked_over_cup_beside_a_neighbour_is_picked_past_it():
    # seed 53: the cup falls with the green box beside its middle; taken 2 cm off it
    result = Executive(load_mission(TREES / "fallen_cup.tree"), seed=53).run()
    assert result.ok, (result.failures, result.expectations)


def test_a_neighbour_hemming_in_the_one_in_the_way_is_moved_first():
    # fallen_cup: the orange cylinder stands in the lying cup's way, and the green box and the
    # cup hem it in; the green box can be taken: it goes first (the next try takes the orange)
    from types import SimpleNamespace

    import numpy as np
    from flexbt.builtin_skills.conditions import room_maker

    def obj(name, x, y):
        return SimpleNamespace(name=name, position=np.array([x, y, 0.8]))

    orange, green, yellow = obj("orange", 1.08, 0.48), obj("green", 1.06, 0.35), obj(
        "yellow", 1.05, 0.70)
    near = [orange, yellow, green]  # from the cup, nearest first
    chosen, in_way = room_maker(near, lambda o: o is orange, lambda o: o is not orange)
    assert (chosen, in_way) == (green, orange)  # 13 cm from the orange; the yellow 22
    # one in the way that can be taken goes itself; nothing takeable near it: it, to say why
    assert room_maker(near, lambda o: o is orange, lambda o: True) == (orange, orange)
    assert room_maker(near, lambda o: o is orange, lambda o: o is yellow) == (orange, orange)
    assert room_maker(near, lambda o: False, lambda o: o is orange) == (orange, orange)


def test_a_cup_beside_a_neighbour_is_approached_turned_as_the_check_found_it_clear():
    # pick_and_place seed 17: the red cup stands 8 cm from the orange cylinder. The neighbour
    # check found a turn of the hand about the tool axis clear of it; the approach, planned 10 cm
    # above with the turn free again, kept the arm's own turn, and the descent met the cylinder
    result, events = _run_with_skill_events("pick_and_place.tree", 17)
    assert result.ok, result.failures
    assert not [e for e in events if e.skill == "grasp" and e.event == "failure"]


def _run_with_skill_events(tree: str, seed: int):
    """A mission of ``trees/`` run at ``seed``, and the skill events it sent."""
    from flexbt.events import SkillEvent

    executive = Executive(load_mission(TREES / tree), seed=seed)
    events = []
    executive.world.events.subscribe(
        lambda e: events.append(e) if isinstance(e, SkillEvent) else None)
    return executive.run(), events


def test_a_part_is_lifted_clear_of_a_taller_neighbour():
    """Order shift seed 2: the green box lifted 10 cm beside the red cup cleared its top by
    5 mm in the model, swung a little as the arm moved on and tipped the cup over: the lift
    goes on until the part's bottom is 3 cm above the neighbours' tops."""
    from types import SimpleNamespace

    import numpy as np
    from flexbt.builtin_skills.grasp import APPROACH, LIFT_CLEARANCE, Grasp

    from flexbt.scene.spec import load_scene_spec

    scene = load_scene_spec("fleet_cell")
    cup = SimpleNamespace(name="red_cup", position=np.array([1.0, 0.587, 0.806]), lying=False)
    box = SimpleNamespace(name="green_box", position=np.array([1.0, 0.5, 0.786]), lying=False)
    wm = SimpleNamespace(objects={"red_cup": cup, "green_box": box})
    ctx = SimpleNamespace(scene=scene, held="green_box", held_drop=0.03,
                          perception=SimpleNamespace(world_model=wm),
                          robot=SimpleNamespace(tcp_pose=lambda: (np.array([1.0, 0.5, 0.791]),
                                                                  np.eye(3))))
    lift = Grasp._lift_height(SimpleNamespace(ctx=ctx))
    cup_top = 0.806 + 0.045
    assert 0.791 - 0.03 + lift == pytest.approx(cup_top + LIFT_CLEARANCE)
    cup.position = np.array([1.0, 0.9, 0.806])  # 40 cm away: the usual lift
    assert Grasp._lift_height(SimpleNamespace(ctx=ctx)) == APPROACH


def test_a_round_part_is_approached_with_a_turn_from_which_the_descent_goes_down(pick):
    """Seed 187's orange cylinder, far to the side of station A: the hand's turn IK chose
    above it left the wrist near a limit and the descent stopped after 3 cm ("the arm would
    jump"). The approach is the first whose descent reaches the grasp; the cylinder is held."""
    ex = pick("orange_cylinder", seed=187)
    result = ex.run()
    assert result.status == "success", result.failures
    assert ex.context.held == "orange_cylinder"
