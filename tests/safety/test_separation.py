"""The protective separation distance and ISO 13855's intrusion distance."""

import pytest
from hypothesis import given
from hypothesis import strategies as st

from flexbt.errors import FlexbtError
from flexbt.safety.separation import SeparationParams, intrusion_distance


def test_intrusion_distance_follows_iso_13855():
    assert intrusion_distance(0.0) == pytest.approx(1.2)
    assert intrusion_distance(0.2) == pytest.approx(1.12)
    assert intrusion_distance(1.0) == pytest.approx(0.85)  # never below 850 mm


def test_the_terms_add_up():
    p = SeparationParams(reaction_time=0.1, intrusion=1.12, sensor_uncertainty=0.09)
    terms = p.terms(robot_speed=0.5, stop_time=0.3, stop_distance=0.08)
    assert terms["S_h"] == pytest.approx(1.6 * 0.4)
    assert terms["S_r"] == pytest.approx(0.05)
    assert p.distance(0.5, 0.3, 0.08) == pytest.approx(sum(terms.values()))


@given(st.floats(0, 3), st.floats(0, 3), st.floats(0, 1), st.floats(0, 1))
def test_faster_robots_need_more_room(v1, dv, t, d):
    p = SeparationParams(reaction_time=0.1, intrusion=1.0, sensor_uncertainty=0.05)
    assert p.distance(v1 + dv, t, d) >= p.distance(v1, t, d)


def test_negative_terms_are_refused():
    with pytest.raises(FlexbtError, match="reaction_time must be >= 0"):
        SeparationParams(reaction_time=-0.1, intrusion=1.0, sensor_uncertainty=0.0)
