"""WorldModel: what a look folds in, and what an object seen in part may change."""

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from flexbt.perception.detection import Detection
from flexbt.perception.world_model import WorldModel


def _seen(name: str, colour: str, xy, partial: bool = False, t: float = 0.0) -> Detection:
    return Detection(name, "box" if name.endswith("box") else "cup", colour,
                     np.array([*xy, 0.78]), 0.0, np.array([0.05, 0.05, 0.05]), 0.9, "wrist", t,
                     partial=partial)


def test_a_full_view_moves_a_belief():
    wm = WorldModel()
    wm.update([_seen("green_box", "green", (1.178, 0.677))])
    wm.update([_seen("green_box", "green", (1.183, 0.692), t=1.0)])
    assert np.allclose(wm.objects["green_box"].position[:2], (1.183, 0.692))


@given(st.floats(0.0, 0.0199), st.floats(-np.pi, np.pi))
def test_an_object_seen_in_part_near_its_belief_only_confirms_it(off, angle):
    """Cut by the image's edge, a box's centre came out 16 mm off (fallen_cup seed 70), and the
    descent then met the box where it was not: near its belief, it only says it is there."""
    wm = WorldModel()
    wm.update([_seen("green_box", "green", (1.178, 0.677))])
    moved = (1.178 + off * np.cos(angle), 0.677 + off * np.sin(angle))
    wm.update([_seen("green_box", "green", moved, partial=True, t=1.0)])
    est = wm.objects["green_box"]
    assert np.allclose(est.position[:2], (1.178, 0.677)) and est.time == 1.0 and est.seen == 2


def test_an_object_seen_in_part_far_from_its_belief_has_moved():
    wm = WorldModel()
    wm.update([_seen("green_box", "green", (1.178, 0.677))])
    wm.update([_seen("green_box", "green", (1.25, 0.677), partial=True, t=1.0)])
    est = wm.objects["green_box"]
    assert est.moved and np.allclose(est.position[:2], (1.25, 0.677))


def test_something_seen_in_part_where_another_of_its_colour_is_believed_is_that_one():
    """The wrist camera saw part of the lying red cup and named it the red box (which stands
    at the other station): the box stays where it is believed and the cup is not forgotten."""
    wm = WorldModel()
    wm.update([_seen("red_cup", "red", (1.117, 0.739)), _seen("red_box", "red", (-1.2, 0.5))])
    wm.update([_seen("red_box", "red", (1.129, 0.753), partial=True, t=1.0)],
              in_view=lambda o: o.position[0] > 0)
    assert np.allclose(wm.objects["red_box"].position[:2], (-1.2, 0.5))
    assert "red_cup" in wm.objects and wm.forgotten == []
