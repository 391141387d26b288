"""grasp: the choice of grasp where a neighbour stands in the hand's way."""

import pytest

from flexbt.trees.executive import Executive
from flexbt.trees.loader import load_mission


def test_a_box_with_a_cup_beside_it_is_taken_across_its_wide_side(tmp_path):
    # seed 9: the red cup stands 13 cm from the yellow box, where the palm would go for the
    # usual grasp across the box's narrow side (40 mm); across the wide side (60 mm) it is clear
    path = tmp_path / "g.tree"
    path.write_text("mission: {seed: 9, time_limit: 60}\ntree:\n  sequence:\n"
                    "    - navigate: {to: station_a}\n    - perceive: {object: yellow_box}\n"
                    "    - grasp: {object: yellow_box}\n")
    executive = Executive(load_mission(path))
    result = executive.run()
    assert result.status == "success", result.failures
    assert executive.context.held == "yellow_box"
    assert executive.context.robot.gripper_width() == pytest.approx(0.06, abs=0.006)


def test_the_wrist_camera_sees_the_object_before_the_descent(tmp_path):
    # the check that the object has not moved is worth something only if the wrist camera,
    # above the object, finds it (at 320x240 it did not, and the check passed unseen)
    path = tmp_path / "g.tree"
    path.write_text("mission: {seed: 1, time_limit: 60}\ntree:\n  sequence:\n"
                    "    - navigate: {to: station_a}\n    - perceive: {object: red_cup}\n"
                    "    - grasp: {object: red_cup}\n")
    executive = Executive(load_mission(path))
    seen = []

    def on(topic, payload):
        if topic == "look" and payload["look"].camera == "wrist":
            seen.append([d.name for d in payload["look"].detections])

    executive.world.events.subscribe(on)
    assert executive.run().status == "success"
    assert seen and "red_cup" in seen[0]
