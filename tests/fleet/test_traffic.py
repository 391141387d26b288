"""TrafficGrid: claims never overlap, so robots holding them cannot meet."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from flexbt.fleet.traffic import TrafficGrid

R = 0.4  # a footprint's radius (m)


def grid(*names):
    return TrafficGrid({n: R for n in names})


def test_a_standing_robot_holds_its_footprint():
    g = grid("r1", "r2")
    assert g.hold("r1", np.array([0.0, 0.0, 0.0])) == []
    assert g.hold("r2", np.array([0.5, 0.0, 0.0])) == ["r1"]  # would overlap: refused
    assert g.hold("r2", np.array([1.0, 0.0, 0.0])) == []


def test_a_path_across_another_robot_is_refused_whole():
    g = grid("r1", "r2")
    g.hold("r1", np.array([0.0, 0.0, 0.0]))
    g.hold("r2", np.array([2.0, 0.0, 0.0]))
    before = g.claims["r2"].copy()
    path = np.array([[2.0, 0.0, 0.0], [-2.0, 0.0, 0.0]])
    assert g.claim_path("r2", path[0], path) == ["r1"]
    assert (g.claims["r2"] == before).all()  # nothing of it was claimed
    assert g.blockers("r2", path) == ["r1"]


def test_driving_gives_back_the_floor_behind():
    g = grid("r1")
    path = np.array([[0.0, 0.0, 0.0], [3.0, 0.0, 0.0]])
    g.claim_path("r1", path[0], path)
    full = g.claims["r1"].sum()
    g.progress("r1", np.array([2.0, 0.0, 0.0]))
    assert g.claims["r1"].sum() < 0.6 * full


def test_free_check_sees_the_other_robots_claims_only():
    g = grid("r1", "r2")
    g.hold("r1", np.array([0.0, 0.0, 0.0]))
    g.hold("r2", np.array([3.0, 0.0, 0.0]))
    free = g.free_check("r2")
    assert not free(0.5, 0.0) and free(1.5, 0.0)
    assert g.free_check("r1")(0.0, 0.0)  # its own claim is no obstacle


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.floats(-3, 3), st.floats(-3, 3), st.floats(-3, 3),
                          st.floats(-3, 3)), min_size=1, max_size=8))
def test_claims_never_overlap(segments):
    g = grid("r1", "r2", "r3")
    for name, x in zip(("r1", "r2", "r3"), (-3.5, 0.0, 3.5), strict=True):
        g.hold(name, np.array([x, -3.5, 0.0]))
    for k, (x0, y0, x1, y1) in enumerate(segments):
        name = ("r1", "r2", "r3")[k % 3]
        path = np.array([[x0, y0, 0.0], [x1, y1, 0.0]])
        g.claim_path(name, path[0], path)
        masks = list(g.claims.values())
        for i in range(3):
            for j in range(i + 1, 3):
                assert not (masks[i] & masks[j]).any()
