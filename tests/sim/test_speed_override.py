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


def _extremes(world, geoms):
    """Each shape's extreme points (a box's corners, a capsule's axis ends) and the radius
    round them, where the shapes are now: their farthest travel bounds every point's."""
    import mujoco

    m, d = world.model, world.data
    out = []
    for g in geoms:
        size, rot = m.geom_size[g], d.geom_xmat[g].reshape(3, 3)
        kind = int(m.geom_type[g])
        if kind == int(mujoco.mjtGeom.mjGEOM_BOX):
            local, radius = np.array(np.meshgrid(*[[-1, 1]] * 3)).reshape(3, -1).T * size, 0.0
        elif kind in (int(mujoco.mjtGeom.mjGEOM_CAPSULE), int(mujoco.mjtGeom.mjGEOM_CYLINDER)):
            local, radius = np.array([[0, 0, -size[1]], [0, 0, size[1]]]), size[0]
        else:
            local, radius = np.zeros((1, 3)), m.geom_rbound[g]
        out.append((local @ rot.T + d.geom_xpos[g], radius, rot.copy()))
    return out


def _stop_measured(world, monitor, s0, twist):
    """Drive the base at ``twist`` (world frame) under override ``s0``, stop it: the model's
    stopping time and distance, and the measured ones (the time until every shape is within 3
    mm of where it comes to rest; the farthest travel of any point of any shape)."""
    robot, ov = world.robot, monitor.override
    geoms = robot.geoms()
    ov.set_target(s0, world.time)
    ov.settle(world.time)
    robot.set_base_velocity(*twist, frame="world")
    world.step(int(1.2 / world.timestep))
    plan = (0.0, monitor._base_plan(monitor._shapes()[0]))
    _, t_model, d_model = monitor._stopping(s0, *plan)
    ov.set_target(0.0, world.time)
    t0, first = world.time, _extremes(world, geoms)
    path, d_meas = [], 0.0
    for _ in range(int(1.8 / world.timestep)):
        world.step(1)
        path.append((world.time - t0, world.data.geom_xpos[geoms].copy()))
        for (p0, radius, r0), (p1, _, r1) in zip(first, _extremes(world, geoms), strict=True):
            turn = np.arccos(np.clip((np.trace(r1 @ r0.T) - 1) / 2, -1, 1))
            travel = np.max(np.linalg.norm(p1 - p0, axis=1)) + radius * 2 * np.sin(turn / 2)
            d_meas = max(d_meas, float(travel))
    rest = path[-1][1]
    t_meas = max([t for t, p in path if np.max(np.linalg.norm(p - rest, axis=1)) > 0.003],
                 default=0.0)
    robot.set_base_velocity(0.0, 0.0, 0.0)
    world.step(int(0.5 / world.timestep))
    return t_model, d_model, t_meas, d_meas


def test_the_bases_measured_stops_are_within_the_model_and_close_to_it():
    from flexbt.safety import install_safety
    from flexbt.sim import World

    world = World(scene="empty")
    monitor = install_safety(world)["flexmm"]
    world.remove_batch_controller(monitor)  # the override is commanded here, not decided
    start, q0 = world.robot.base_pose().copy(), world.robot.arm_q().copy()
    rng = np.random.default_rng(3)
    cases = [(1.0, (0.8, 0.0, 0.0)), (1.0, (0.8, 0.8, 0.0)), (1.0, (0.0, 0.0, 1.2))] + [
        (float(rng.uniform(0.2, 1.0)), tuple(rng.uniform(-1, 1, 3) * (0.8, 0.8, 1.2)))
        for _ in range(3)]
    for s0, twist in cases:
        world.robot.reset_to(start, q0)
        t_model, d_model, t_meas, d_meas = _stop_measured(world, monitor, s0, twist)
        assert t_meas <= t_model and d_meas <= d_model + 0.002, (s0, twist)
        if twist[2] == 0.0:  # driving straight the model is the measured stop, no more
            assert d_model - d_meas < 0.01 and t_model - t_meas < 0.15, (s0, twist)
    # the stop begins as the falling cap meets the base's speed, not once the override is 0
    world.robot.reset_to(start, q0)
    t_model = _stop_measured(world, monitor, 1.0, (0.8, 0.0, 0.0))[0]
    assert t_model < 0.8 / 1.0 + monitor.override.stop(1.0)[0] - 0.03
