import pytest

from flexbt.scene.objects import GraspHints, ObjectSpec


def _cup() -> ObjectSpec:
    return ObjectSpec("red_cup", "cup", "red", "cup", (0.07, 0.09), 0.15, 0, 0.03,
                      GraspHints("z", 0.07, "top"))


def test_a_round_object_on_its_side_is_the_box_that_holds_it():
    side = _cup().on_its_side()
    assert side.shape == "box" and side.size == (0.09, 0.07, 0.07)
    assert side.height == 0.07 and side.grasp.width == 0.07
    assert (side.name, side.cls, side.colour) == ("red_cup", "cup", "red")


def test_a_box_has_no_side_to_lie_on():
    box = ObjectSpec("b", "box", "green", "box", (0.05, 0.05, 0.05), 0.2, None, 0.03,
                     GraspHints())
    assert not box.rolls
    with pytest.raises(ValueError, match="box"):
        box.on_its_side()
