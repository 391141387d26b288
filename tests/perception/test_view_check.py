import numpy as np
import pinocchio as pin
import pytest

from flexbt.errors import InvalidValueError
from flexbt.perception.view_check import ViewCheck, ViewCheckOptions
from flexbt.sim.state import CameraImage, Intrinsics


def _image(depth=1.5):
    k = Intrinsics.from_fovy(160, 120, 60.0)
    return CameraImage("head", 0.0, np.zeros((120, 160, 3), np.uint8),
                       np.full((120, 160), depth, np.float32), k)


CAMERA = pin.SE3.Identity()  # OpenCV axes: looking along +z


def test_an_object_in_the_middle_with_nothing_in_front_is_in_view():
    assert ViewCheck(_image(), CAMERA).in_view(np.array([0.0, 0.0, 1.2]), 0.04)


def test_an_object_behind_something_nearer_is_not():
    assert not ViewCheck(_image(depth=0.8), CAMERA).in_view(np.array([0.0, 0.0, 1.2]), 0.04)


@pytest.mark.parametrize("position", [[1.5, 0.0, 1.2],     # beyond the image's side
                                      [0.0, 0.0, -1.0],    # behind the camera
                                      [0.0, 0.0, 2.5]])    # beyond the range
def test_an_object_outside_the_image_or_the_range_is_not(position):
    assert not ViewCheck(_image(depth=3.0), CAMERA).in_view(np.array(position), 0.04)


def test_an_object_crossing_the_margin_is_not():
    check = ViewCheck(_image(), CAMERA)
    edge = 1.2 * 80 / check.image.intrinsics.fx  # the image's side at 1.2 m
    assert check.in_view(np.array([0.5 * edge, 0.0, 1.2]), 0.04)
    assert not check.in_view(np.array([0.85 * edge, 0.0, 1.2]), 0.04)


def test_options_are_checked():
    with pytest.raises(InvalidValueError, match="margin"):
        ViewCheckOptions(margin=0.5)
    with pytest.raises(InvalidValueError, match="max_range"):
        ViewCheckOptions(max_range=0.0)
