import json
import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from flexbt.record.frame_tracker import MOVED, FrameTracker

A = [0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0]  # x y z, w x y z
B = [1.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0]


def _written(text):
    return {f["child_frame_id"]: f for f in json.loads('{"t":[' + text[1:] + "]}")["t"]}


def test_a_fresh_consumer_gets_every_body_and_then_only_what_moved():
    tracker = FrameTracker(["truth/a", "truth/b"])
    last = tracker.fresh()
    assert set(_written(tracker.moved(A + B, last, 3, 4))) == {"truth/a", "truth/b"}
    assert tracker.moved(A + B, last, 3, 4) == ""              # nothing moved
    moved = B.copy()
    moved[0] += 10 * MOVED
    frames = _written(tracker.moved(A + moved, last, 3, 4))
    assert list(frames) == ["truth/b"]
    assert frames["truth/b"]["translation"]["x"] == pytest.approx(moved[0], abs=1e-5)
    assert frames["truth/b"]["timestamp"] == {"sec": 3, "nsec": 4}


def test_a_move_below_the_threshold_is_not_written_again():
    tracker = FrameTracker(["truth/a"])
    last = tracker.fresh()
    tracker.moved(A, last, 0, 0)
    assert tracker.moved([A[0] + MOVED / 2, *A[1:]], last, 0, 0) == ""


@given(st.lists(st.floats(-MOVED * 0.99, MOVED * 0.99), min_size=30, max_size=30))
def test_a_slow_drift_is_written_once_it_adds_up(steps):
    # each step below the threshold, yet what was last written never lags the truth by more
    tracker = FrameTracker(["truth/a"])
    last = tracker.fresh()
    x = 0.0
    tracker.moved([x, *A[1:]], last, 0, 0)
    for step in steps:
        x += step
        tracker.moved([x, *A[1:]], last, 0, 0)
        assert abs(last[0] - x) <= MOVED


def test_each_consumer_keeps_its_own_last_poses():
    tracker = FrameTracker(["truth/a"])
    recording, live = tracker.fresh(), tracker.fresh()
    tracker.moved(A, recording, 0, 0)
    assert tracker.moved(A, live, 0, 0) != ""


def test_the_quaternion_is_written_x_y_z_w():
    tracker = FrameTracker(["truth/a"])
    half_turn_about_x = [0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0]
    rot = _written(tracker.moved(half_turn_about_x, tracker.fresh(), 0, 0))["truth/a"]["rotation"]
    assert [rot[k] for k in "xyzw"] == [1, 0, 0, 0]


def test_poses_must_be_seven_numbers_a_body():
    with pytest.raises(ValueError, match="8 numbers for 1 poses of 7"):
        FrameTracker(["truth/a"]).moved([*A, 0.0], [math.inf] * 7, 0, 0)
