"""People in the world: moved by the simulation, touching robots only, round the fixtures."""

import mujoco
import numpy as np
import pytest

from flexbt.errors import ConfigError
from flexbt.scene.people import PersonSpec, Waypoint
from flexbt.sim import World


def _world(path, **kw):
    return World(people=(PersonSpec("ann", tuple(Waypoint(p) for p in path), **kw),))


def test_the_simulation_walks_them_along_their_path():
    world = _world([(-3.0, -0.6), (-1.0, -0.6)], speed=1.0)
    world.step_for(1.0)
    body = world.model.body("person/ann").id
    assert world.data.xpos[body][0] == pytest.approx(-2.0, abs=0.01)


def test_they_collide_with_robots_and_nothing_else():
    world = _world([(-3.0, -0.6)])
    m = world.model
    person = [g for g in range(m.ngeom) if m.geom(g).name.startswith("person/")]
    robot = world.robot.geoms()
    others = [g for g in range(m.ngeom) if g not in person and g not in robot and
              (m.geom_contype[g] or m.geom_conaffinity[g])]

    def touch(a, b):
        return bool(m.geom_contype[a] & m.geom_conaffinity[b] or
                    m.geom_contype[b] & m.geom_conaffinity[a])

    assert all(touch(person[0], g) for g in robot)
    assert not any(touch(person[0], g) for g in others)


def test_a_person_waits_rather_than_walk_into_a_robot():
    world = _world([(0.0, 1.2), (0.0, 0.0), (0.0, 1.2)], speed=0.5)
    m, d = world.model, world.data
    robot = set(world.robot.geoms())
    for _ in range(40):
        world.step_for(0.1)
        touching = [c for c in d.contact[:d.ncon] if
                    (m.geom(int(c.geom1)).name.startswith("person/") and int(c.geom2) in robot) or
                    (m.geom(int(c.geom2)).name.startswith("person/") and int(c.geom1) in robot)]
        assert not touching
    assert world.people.delay[0] > 1.0  # it waited, then was still waiting (robot in the way)
    assert np.allclose(world.robot.base_pose(), 0.0, atol=1e-3)


def test_a_path_through_a_table_is_refused():
    with pytest.raises(ConfigError, match=r"person 'ann'.*runs through 'station_a_top'.*waypoint"):
        _world([(0.5, 0.55), (2.0, 0.55)])


def test_a_path_through_the_parked_cart_is_refused():
    # the cart is a free body (it can be pushed), not a fixture; standing inside it, a person
    # was hidden from every scanner
    with pytest.raises(ConfigError, match=r"person 'ann'.*runs through 'cart_body'"):
        _world([(-3.5, -2.6), (-1.8, -2.6)])


def test_no_people_no_mocap():
    assert World().model.nmocap == 0 and mujoco.mjtObj  # the plain cell is as it was


def test_one_who_came_in_and_finds_the_way_out_blocked_leaves_by_another():
    # their last waypoint is where the robot stands: they wait, then give it up and go
    world = _world([(0.8, 3.8), (0.0, 0.0)], speed=1.0, walks_in=True)
    for _ in range(100):
        world.step_for(0.4)
    body = world.model.body("person/ann").id
    assert world.data.xpos[body][0] == pytest.approx(100.0)  # gone out of the cell
    assert np.allclose(world.robot.base_pose(), 0.0, atol=1e-3)


def test_one_who_gives_up_a_place_does_not_walk_into_the_same_robot_again():
    """Their next two waypoints lie beyond the robot (safety bench seed 10: a visitor stood
    16 cm from the stopped robot for 30 s, giving up one waypoint after another on the same
    line through it): they give up both at once and leave by another way."""
    world = _world([(0.3, 1.1), (0.3, -0.6), (0.3, -0.7)], speed=1.0,
                   walks_in=True)
    body = world.model.body("person/ann").id
    while world.data.xpos[body][0] != pytest.approx(100.0) and world.time < 40.0:
        world.step_for(0.2)
    # one wait (10 s, then they give up), not one per waypoint on the same line
    assert world.time < 16.0, f"still in the cell at {world.time:.1f} s"
    assert np.allclose(world.robot.base_pose(), 0.0, atol=1e-3)
