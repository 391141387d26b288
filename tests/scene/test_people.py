"""PersonSpec: where a person is along their path, and how a path is read."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from flexbt import yamlio
from flexbt.errors import ConfigError
from flexbt.scene.people import (
    HUMAN_SPEED,
    OUTSIDE,
    REACH_TIME,
    PersonSpec,
    Waypoint,
    read_people,
)


def _person(**kw):
    path = (Waypoint((-2.0, 0.0)), Waypoint((1.0, 0.0), dwell=3.0, reach=(1.5, 0.0, 0.9)),
            Waypoint((-2.0, 1.0)))
    return PersonSpec("ann", path, **kw)


def test_walks_at_their_speed_and_waits_for_their_start():
    p = _person(speed=1.5, start=2.0)
    xy, *_ = p.poses(np.array([0.0, 2.0, 3.0, 4.0]))
    np.testing.assert_allclose(xy[:, 0], [-2.0, -2.0, -0.5, 1.0], atol=1e-5)


def test_stands_reaches_and_lowers_the_arm_before_walking_on():
    p = _person(speed=1.5)  # arrives at t=2, stands until t=5
    _, yaw, reach, point = p.poses(np.array([2.0 + REACH_TIME / 2, 3.5, 5.0 - 1e-3, 5.5]))
    assert 0.4 < reach[0] < 0.6 and reach[1] == 1.0 and reach[2] < 0.01 and reach[3] == 0.0
    np.testing.assert_allclose(point[1], [1.5, 0.0, 0.9])
    assert np.isnan(point[3]).all()
    assert yaw[1] == pytest.approx(0.0)  # facing the reach point


@settings(max_examples=50, deadline=None)
@given(st.lists(st.tuples(st.floats(-3, 3), st.floats(-3, 3)), min_size=2, max_size=6),
       st.floats(0.3, HUMAN_SPEED))
def test_never_faster_than_their_speed(points, speed):
    p = PersonSpec("p", tuple(Waypoint(xy) for xy in points), speed=speed)
    t = np.linspace(0, p.duration + 1, 2000)
    xy, *_ = p.poses(t)
    v = np.linalg.norm(np.diff(xy, axis=0), axis=1) / np.diff(t)
    assert v.max() <= speed * (1 + 1e-3)


def test_faster_than_iso_13855_walking_is_refused():
    with pytest.raises(ConfigError, match="speed must be in"):
        _person(speed=2.0)


def test_reading_names_the_line_and_the_fix():
    text = ("people:\n  - name: ann\n    path:\n      - [0, 0]\n"
            "      - {at: [1, 0], dwell: 0.5, reach: [1, 1, 1]}\n")
    with pytest.raises(ConfigError, match=r"m.tree:5:.*dwell of at least 1.2 s"):
        read_people(yamlio.loads(text, "m.tree")["people"], "people", "m.tree")
    with pytest.raises(ConfigError, match="path"):
        read_people([{"name": "x", "path": []}], "people", "m.tree")
    with pytest.raises(ConfigError, match="used twice"):
        read_people([{"name": "x", "path": [[0, 0]]}, {"name": "x", "path": [[0, 0]]}],
                    "people", "m.tree")


def test_one_who_walks_in_is_outside_before_their_start_and_after_their_path():
    p = _person(speed=1.5, start=2.0, walks_in=True)
    xy, *_ = p.poses(np.array([1.0, 2.5, p.duration - 0.1, p.duration + 0.1]))
    np.testing.assert_allclose(xy[[0, 3]], [OUTSIDE, OUTSIDE])
    assert np.hypot(*xy[1]) < 3 and np.hypot(*xy[2]) < 3


def test_walks_in_is_read_from_a_mission():
    (p,) = read_people([{"name": "v", "path": [[0, 3], [0, 2]], "walks_in": True}], "people",
                       "m.tree")
    assert p.walks_in
    with pytest.raises(ConfigError, match="walks_in"):
        read_people([{"name": "v", "path": [[0, 3]], "walks_in": "often"}], "people", "m.tree")
