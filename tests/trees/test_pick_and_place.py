"""The demo mission in the physics simulation: the cup is carried by friction into the tray."""

from pathlib import Path

import numpy as np
import pytest

from flexbt.sim.truth import GroundTruth
from flexbt.trees.executive import Executive
from flexbt.trees.loader import load_mission

TREE = Path(__file__).resolve().parents[2] / "trees" / "pick_and_place.tree"


@pytest.mark.parametrize("seed", [3])  # seed 0 runs as trees/pick_and_place.tree (pytest plugin)
def test_pick_and_place_succeeds(seed):
    result = Executive(load_mission(TREE), seed=seed).run()
    assert result.ok, (result.failures, result.expectations)


def test_the_grasp_holds_by_friction(pick):
    """Grasp and lift: the cup rises with the hand, between the pads, and nothing welds it."""
    executive = pick("red_cup", then="    - wait: {seconds: 2.0}\n")
    before = GroundTruth(executive.world).object_pose("red_cup").position.copy()
    result = executive.run()
    assert result.status == "success", result.failures
    world = executive.world
    after = GroundTruth(world).object_pose("red_cup").position
    assert after[2] > before[2] + 0.08                      # lifted with the hand
    tcp, _ = world.robot.tcp_pose()
    assert np.linalg.norm(after[:2] - tcp[:2]) < 0.01       # held under the TCP
    assert world.model.neq == 1 and world.model.eq_type[0] == 2  # only the finger coupling
    assert world.robot.gripper_width() == pytest.approx(0.07, abs=0.006)


def test_grasp_without_perceiving_says_so(tmp_path):
    path = tmp_path / "g.tree"
    path.write_text("tree: {grasp: {object: red_cup}}\n")
    result = Executive(load_mission(path)).run()
    assert result.status == "failure"
    assert "'red_cup' has not been perceived" in result.failures[0]["reason"]


def test_place_without_holding_says_so(tmp_path):
    path = tmp_path / "p.tree"
    path.write_text("tree: {place: {on: tray}}\n")
    result = Executive(load_mission(path)).run()
    assert result.failures[0]["reason"] == "not holding anything"


def test_a_part_lost_on_the_way_is_not_reported_placed(tmp_path):
    """The jaws forced open on the way to the tray drop the cup: place fails saying so (it went
    through the motions and reported the cup placed; visitors seed 94 left it on the floor)."""
    path = tmp_path / "drop.tree"
    path.write_text("mission: {time_limit: 60}\ntree:\n  sequence:\n"
                    "    - navigate: {to: station_a}\n    - perceive: {object: red_cup}\n"
                    "    - grasp: {object: red_cup}\n    - navigate: {to: tray}\n"
                    "    - place: {on: tray}\n"
                    "faults:\n  - {gripper_open: {}, when: navigate2}\n")
    ex = Executive(load_mission(path))
    result = ex.run()
    assert result.status == "failure"
    assert "red_cup is no longer in the hand: the fingers are open at" in \
        result.failures[-1]["reason"]
    assert ex.context.held is None


def test_a_part_is_set_down_clear_of_what_the_robot_had_not_seen_there(pick):
    """Station B holds a blue cup and a red box the robot never perceived: place looks first,
    so they are in its world model, the part stands clear of them and they stand where they
    were (seed 24 of crowded_station set a cylinder down on that unseen cup)."""
    ex = pick("orange_cylinder", seed=24, then="    - navigate: {to: station_b}\n"
              "    - place: {on: station_b}\n")
    before = {n: GroundTruth(ex.world).object_pose(n).position.copy()
              for n in ("blue_cup", "red_box")}
    result = ex.run()
    assert result.status == "success", result.failures
    truth = GroundTruth(ex.world)
    placed = truth.object_pose("orange_cylinder").position
    known = ex.context.perception.world_model.objects
    for name, was in before.items():
        assert name in known
        now = truth.object_pose(name).position
        assert np.linalg.norm(now - was) < 0.005
        assert np.linalg.norm(placed[:2] - now[:2]) > 0.06


def test_a_part_set_down_to_make_room_leaves_the_object_in_sight(pick):
    """Making room, a neighbour set down between the robot and the object hides it from the
    head camera (fallen_cup seed 11: a lying cup, half hidden, was not recognised): the part
    goes where the object stays in view, and it is perceived again from where the robot is."""
    ex = pick("orange_cylinder", seed=4, then="    - place: {on: station_a, clear_of: red_cup}\n"
              "    - perceive: {object: red_cup}\n")
    result = ex.run()
    assert result.status == "success", result.failures
    truth = GroundTruth(ex.world)
    placed = truth.object_pose("orange_cylinder").position[:2]
    cup = truth.object_pose("red_cup").position[:2]
    eye = ex.world.robot.base_pose()[:2]
    ray = (cup - eye) / np.linalg.norm(cup - eye)
    along = float(np.dot(placed - eye, ray))
    off = float(np.linalg.norm(placed - eye - along * ray))
    assert not (0 < along < np.linalg.norm(cup - eye) and off < 0.06), (placed, cup, eye)


def test_a_spot_whose_way_down_cannot_be_planned_gives_way_to_the_next(pick, monkeypatch):
    """The touch-down's straight line, planned from where the arm has got to, can meet a
    neighbour the spot was chosen clear of (crowded_station seed 55): place tries the next
    free spot instead of failing. Here the first spot's touch-down is refused."""
    from flexbt.motion.pipeline import ArmMotion, MotionPipeline
    from skills.place import TOUCH

    plan, refused = MotionPipeline.plan_cartesian, []

    def refuse_first_touch_down(self, state, direction, distance, *args, **kwargs):
        if distance == TOUCH and not refused:
            refused.append(self.model.tcp_pose(self.configuration(state)).translation.copy())
            return ArmMotion(False, "straight-line move stops after 0.015 m: collision")
        return plan(self, state, direction, distance, *args, **kwargs)

    monkeypatch.setattr(MotionPipeline, "plan_cartesian", refuse_first_touch_down)
    ex = pick("orange_cylinder", seed=24, then="    - navigate: {to: station_b}\n"
              "    - place: {on: station_b}\n")
    result = ex.run()
    assert result.status == "success", result.failures
    assert len(refused) == 1
    placed = GroundTruth(ex.world).object_pose("orange_cylinder").position
    assert np.linalg.norm(placed[:2] - refused[0][:2]) > 0.03   # set down at another spot
