"""SafetyMonitor's decision from one reading: the speed it allows at a separation, and the
override it infers from a measured speed (the base's share is capped, not scaled)."""

import numpy as np
import pytest

from flexbt.safety import install_safety
from flexbt.sim import World


def _driving(mon, lin: float, yaw: float, radius: float):
    """The base told to drive at ``lin`` m/s and turn at ``yaw`` rad/s, already doing so."""
    want = np.array([lin, 0.0, yaw])
    return mon.override.base_stop(want, want, mon._accel, radius, mon.robot.base_lag())


@pytest.fixture(scope="module")
def monitor():
    world = World()
    mon = install_safety(world)["flexmm"]
    mon._plan = (0.6, _driving(mon, 0.0, 0.0, 0.0))  # the arm planned at 0.6 m/s, base standing
    return mon


def test_between_the_stop_and_the_reduced_speed_it_creeps_rather_than_stops(monitor):
    arm1, base = monitor._plan
    s_red = 0.25 / arm1
    lo = monitor._sp(0.0, arm1, base)
    hi = monitor._sp(s_red, arm1, base)
    period_gap = monitor.params.human_speed * monitor.options.scanner.period
    want, zone = monitor._decide((lo + hi) / 2 + period_gap, True, 0.0, arm1, base, s_red)
    assert zone == "reduced" and 0.05 <= want < s_red
    assert monitor._sp(want, arm1, base) <= (lo + hi) / 2 + 1e-9
    assert monitor._decide(lo - 0.01, True, 0.0, arm1, base, s_red) == (0.0, "stop")


def test_room_for_s_p_at_full_speed_is_full_speed_and_scaled_speeds_fit_s_p_itself(monitor):
    # the reduced speed's band once padded every threshold above it: 0.3 m more for full speed
    arm1, base = monitor._plan
    s_red = 0.25 / arm1
    gap = monitor.params.human_speed * monitor.options.scanner.period
    full = monitor._sp(1.0, arm1, base)
    assert monitor._decide(full + gap + 0.01, True, 1.0, arm1, base, s_red) == (1.0, "full")
    room = monitor._sp(0.9, arm1, base)  # above the reduced speed's band
    want, zone = monitor._decide(room + gap, True, 1.0, arm1, base, s_red)
    assert zone == "scaled" and want == pytest.approx(0.9, abs=0.01)
    assert monitor._sp(want, arm1, base) <= room + 1e-9


def test_the_fingers_own_travel_is_not_the_robots_speed(monitor):
    # visitors seed 94: a grip's chatter in a protective stop counted as the robot moving
    import mujoco

    m, d = monitor.world.model, monitor.world.data
    dofs = [m.jnt_dofadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT,
                                           monitor.robot.mj_name(j))]
            for j in monitor.robot.spec.gripper.joints]
    saved = d.qvel.copy()
    d.qvel[:] = 0.0
    d.qvel[dofs] = 0.1  # the jaws at 0.1 m/s, the arm and base still
    mujoco.mj_forward(m, d)
    assert monitor._shapes()[1].max() < 1e-6
    d.qvel[:] = saved
    mujoco.mj_forward(m, d)


def test_the_override_inferred_from_a_speed_moves_the_robot_at_that_speed(monitor):
    standing = monitor._plan
    for arm1, base in [(0.6, (0.0, 0.0, 0.0)), (0.0, (0.8, 0.0, 0.75)), (0.3, (0.5, 0.4, 0.8))]:
        plan = (arm1, _driving(monitor, *base))
        monitor._plan = plan
        for speed in (0.05, 0.25, 0.5):
            s = monitor.override_at(speed)
            if s < 1.0:
                assert monitor._stopping(s, *plan)[0] == pytest.approx(speed, rel=1e-4)
    monitor._plan = standing


def test_a_person_missed_by_the_next_scans_is_kept_nearing_until_the_hold_ends(monitor):
    import math

    import numpy as np

    hold, v_h = monitor.options.intrusion_hold, monitor.params.human_speed
    centres, _ = monitor._shapes()
    person = np.array([[3.0, 0.0]])  # on the floor, 3 m out along x
    nobody = np.zeros((0, 2))
    monitor._last_seen = None
    seen_at = monitor._nearest(person, centres)
    assert monitor._held(seen_at, person, centres, 10.0) == (seen_at, True) and seen_at > 1.0
    sep, seen = monitor._held(math.inf, nobody, centres, 10.2)  # one scan sees nobody
    assert seen and sep == pytest.approx(seen_at - v_h * 0.2)
    closer = centres.copy()
    closer[:, 0] += 0.5  # the robot has moved 0.5 m toward where they were
    moved = monitor._held(math.inf, nobody, closer, 10.2)[0]
    assert moved == pytest.approx(seen_at - 0.5 - v_h * 0.2, abs=0.01)
    assert monitor._held(math.inf, nobody, centres, 10.0 + hold + 0.01) == (float("inf"), False)
    monitor._last_seen = None


def test_held_in_the_reduced_zone_a_faster_new_motion_is_slowed_to_the_reduced_speed(monitor):
    # seed 46: the override was held at the last motion's reduced-speed value while the person
    # walked off (the resume delay), and the next motion, three times as fast, ran above 0.25 m/s
    ov = monitor.override
    saved = (monitor.zone, monitor._room_since, ov.target, monitor.separation, monitor.protective)
    monitor.zone, monitor._room_since = "reduced", 5.0
    ov.set_target(0.74, 5.0)
    monitor.separation, monitor.protective = 3.0, 1.0
    s_red = 0.25 / 0.63
    monitor._apply(1.0, "full", 5.01, s_red)  # room for full speed, but not for long enough yet
    assert monitor.zone == "reduced" and ov.target == pytest.approx(s_red)
    monitor.zone, monitor._room_since = saved[0], saved[1]
    ov.set_target(saved[2], 5.02)
    monitor.separation, monitor.protective = saved[3], saved[4]
