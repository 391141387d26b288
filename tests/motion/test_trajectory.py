"""Trajectories: every sample within the velocity, acceleration and jerk limits (property test)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from flexbt.errors import FlexbtError
from flexbt.motion.trajectory import Limits, TrajectoryOptions, max_link_speed, time_parameterize

LIMITS = Limits(np.array([2.175, 2.175, 2.61]), np.array([15.0, 7.5, 20.0]),
                np.array([7500.0, 3750.0, 10000.0]))
DT = 1e-3


def _samples(traj):
    return np.array([np.concatenate(traj.sample(t)) for t in traj.times(DT)])


def _check_limits(traj, limits, tol=1e-6):
    s = _samples(traj)
    n = traj.dof
    assert np.all(np.abs(s[:, n:2 * n]) <= limits.velocity * (1 + tol))
    assert np.all(np.abs(s[:, 2 * n:]) <= limits.acceleration * (1 + tol))
    # jerk: acceleration changes no faster than the limit between samples
    jerk = np.abs(np.diff(s[:, 2 * n:], axis=0)) / DT
    assert np.all(jerk <= limits.jerk * (1 + 1e-3) + 1e-6)


_waypoints = st.lists(st.lists(st.floats(-2.5, 2.5), min_size=3, max_size=3),
                      min_size=2, max_size=5).map(np.array)


@settings(max_examples=25, deadline=None)
@given(_waypoints, st.booleans(), st.floats(0.1, 1.0))
def test_limits_never_exceeded(waypoints, blend, scaling):
    opts = TrajectoryOptions(blend=blend, velocity_scaling=scaling, acceleration_scaling=scaling)
    traj = time_parameterize(waypoints, LIMITS, opts)
    scaled = Limits(LIMITS.velocity * scaling, LIMITS.acceleration * scaling,
                    LIMITS.jerk * scaling)
    _check_limits(traj, scaled)
    np.testing.assert_allclose(traj.sample(0.0)[0], waypoints[0], atol=1e-9)
    np.testing.assert_allclose(traj.sample(traj.duration)[0], waypoints[-1], atol=1e-6)


@settings(max_examples=25, deadline=None)
@given(_waypoints)
def test_positions_stay_within_the_joint_limits(waypoints):
    """Blending may overshoot a waypoint; near a limit the segment becomes a straight stop."""
    lower, upper = waypoints.min(axis=0) - 0.01, waypoints.max(axis=0) + 0.01
    limits = Limits(LIMITS.velocity, LIMITS.acceleration, LIMITS.jerk, lower, upper)
    traj = time_parameterize(waypoints, limits)
    for t in traj.times(0.005):
        q = traj.sample(t)[0]
        assert np.all(q >= lower - 1e-9) and np.all(q <= upper + 1e-9)


@settings(max_examples=25, deadline=None)
@given(_waypoints, st.floats(1.0, 3.0))
def test_sampling_many_times_equals_ruckigs_segments(waypoints, stretch):
    traj = time_parameterize(waypoints, LIMITS).stretched(stretch)
    times = np.append(traj.times(0.002), traj.duration + 0.5)  # past the end: clamped
    many = traj.sample_many(times)
    if not traj.segments:  # nothing to move: it stays at the last waypoint
        np.testing.assert_array_equal(many[0], np.tile(traj.waypoints[-1], (len(times), 1)))
        assert not many[1].any() and not many[2].any()
        return
    starts = np.concatenate([[0.0], np.cumsum([seg.duration for seg in traj.segments])])
    # every 7th sample and the last, read back one by one (all of them made the test 30 s)
    for i in [*range(0, len(times), 7), len(times) - 1]:
        t = times[i]
        u = min(t / stretch, starts[-1])
        k = min(int(np.searchsorted(starts, u, side="right")) - 1, len(traj.segments) - 1)
        q, dq, ddq = (np.array(v) for v in traj.segments[k].at_time(u - starts[k]))
        for k2, want in enumerate((q, dq / stretch, ddq / stretch**2)):
            np.testing.assert_allclose(many[k2][i], want, atol=1e-12)
        np.testing.assert_allclose(traj.sample(t)[0], q, atol=1e-12)


def test_passes_waypoints():
    w = np.array([[0, 0, 0], [0.5, 0.1, 0], [1.0, 0.3, 0.1], [1.0, 1.0, 0.1]])
    traj = time_parameterize(w, LIMITS)
    assert len(traj.segments) == 3
    for k, seg_end in enumerate(np.cumsum([s.duration for s in traj.segments])):
        np.testing.assert_allclose(traj.sample(seg_end)[0], w[k + 1], atol=1e-6)


def test_blending_avoids_stops_where_the_path_is_smooth():
    w = np.array([[0, 0, 0], [0.5, 0.05, 0], [1.0, 0.1, 0], [1.5, 0.15, 0]])
    stop = time_parameterize(w, LIMITS, TrajectoryOptions(blend=False))
    blend = time_parameterize(w, LIMITS)
    assert blend.duration < 0.8 * stop.duration
    t1 = blend.segments[0].duration
    assert np.linalg.norm(blend.sample(t1)[1]) > 0.1  # moving through the waypoint


def test_blended_segment_that_collides_falls_back_to_a_stop():
    w = np.array([[0.0, 0, 0], [1.0, 0, 0], [1.0, 1.0, 0]])

    def valid(q):  # only the straight segments are free
        return abs(q[1]) < 1e-6 or abs(q[0] - 1.0) < 1e-6

    traj = time_parameterize(w, LIMITS, TrajectoryOptions(), is_valid=valid)
    for t in traj.times(0.005):
        assert valid(traj.sample(t)[0])


def test_collaborative_mode_caps_link_speed():
    def tcp_speed(q, dq):  # a point 0.8 m out on joint 0
        return 0.8 * abs(dq[0])

    w = np.array([[0.0, 0, 0], [2.0, 0.5, 0.2]])
    fast = time_parameterize(w, LIMITS)
    assert max_link_speed(fast, tcp_speed) > 0.25
    slow = time_parameterize(w, LIMITS, TrajectoryOptions(collaborative=True),
                             link_speed=tcp_speed)
    assert max_link_speed(slow, tcp_speed, dt=1e-3) <= 0.25 * (1 + 1e-3)
    _check_limits(slow, LIMITS)


def test_bad_scaling_is_an_error():
    with pytest.raises(FlexbtError, match="velocity_scaling must be in"):
        TrajectoryOptions(velocity_scaling=1.5)


# a case a random search found: Ruckig's own extrema said 0.0095 past the waypoint for joint 1
# where the path went 0.0107, over the 0.01 allowed (pantor/ruckig#215)
def test_a_blend_found_past_the_limit_by_a_random_search():
    waypoints = np.array([[0.0, -1.0, 2.0], [0.0, 0.0, 0.5], [0.0, -0.125, -2.0]])
    lower, upper = waypoints.min(axis=0) - 0.01, waypoints.max(axis=0) + 0.01
    traj = time_parameterize(waypoints, Limits(LIMITS.velocity, LIMITS.acceleration,
                                               LIMITS.jerk, lower, upper))
    samples = np.array([traj.sample(t)[0] for t in traj.times(0.005)])
    assert np.all(samples <= upper + 1e-9) and np.all(samples >= lower - 1e-9)
