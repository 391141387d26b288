"""SpeedOverride: a jerk-limited profile of the speed fraction, and its stopping table."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from flexbt.errors import FlexbtError
from flexbt.sim.speed_override import SpeedOverride, rate_limits


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.floats(0, 1), st.floats(0.0, 0.5)), min_size=1, max_size=6))
def test_s_stays_in_range_within_its_rate(targets):
    ov = SpeedOverride(rate=3.0, jerk=300.0)
    t = 0.0
    for target, wait in targets:
        ov.set_target(target, t)
        t += wait
    times = np.linspace(0, t + 1.0, 3000)
    s = np.array([ov.state(x)[0] if x >= ov._t0 else np.nan for x in times])
    s = s[~np.isnan(s)]
    assert np.all((s >= 0) & (s <= 1))
    rate = np.abs(np.diff(s)) / np.diff(times)[0]
    assert rate.max() <= 3.0 * 1.05


def test_reaches_its_target_and_stops_in_the_table_time():
    ov = SpeedOverride(rate=3.0, jerk=300.0)
    ov.set_target(0.0, 1.0)
    t_stop, covered = ov.stop(1.0)
    assert ov.state(1.0 + t_stop)[0] == pytest.approx(0.0, abs=1e-6)
    assert 0 < covered < t_stop  # less trajectory time than wall time while slowing
    assert ov.stop(0.5)[0] < t_stop


def test_rate_limits_leave_the_joints_within_their_limits():
    v, a, j = np.array([2.0, 1.0]), np.array([10.0, 8.0]), np.array([5000.0, 4000.0])
    rate, _jerk = rate_limits(v, a, j, 0.5, 0.5)
    # at the planned velocity (half the limit) the rate uses the other half of the acceleration
    assert np.all(0.5 * v * rate <= 0.5 * a + 1e-9)
    with pytest.raises(FlexbtError, match="acceleration_scaling < 1"):
        rate_limits(v, a, j, 0.5, 1.0)
