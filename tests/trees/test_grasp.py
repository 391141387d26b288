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
