"""FleetCoordinator: waits, deadlock cycles found and broken, the others as obstacles."""

import numpy as np

from flexbt.fleet.coordinator import FleetCoordinator
from flexbt.robot.spec import load_robot_spec
from flexbt.scene.spec import load_scene_spec
from flexbt.sim.builder import RobotPlacement
from flexbt.sim.world import World


def fleet(n=3):
    scene = load_scene_spec("fleet_cell")
    spec = load_robot_spec("flexmm")
    spots = list(scene.parking.values())[:n]
    world = World(scene=scene, fleet=[RobotPlacement(f"r{i + 1}", spec, p)
                                      for i, p in enumerate(spots)])
    parking = {f"r{i + 1}": p for i, p in enumerate(spots)}
    return world, FleetCoordinator(world.robots, scene, lambda: world.time, parking)


def test_every_work_place_is_a_resource_and_parking_is_not():
    _, coord = fleet()
    assert set(coord.resources.capacities) == {"station_a", "station_b", "tray", "tool_stand",
                                               "bin_a"}


def test_a_cycle_of_waiting_robots_is_a_deadlock_and_one_is_asked_aside():
    _, coord = fleet()
    coord.wait("r1", "traffic", "station_b", ["r2"])
    assert coord.cycle() is None     # r2 does not wait: no deadlock
    coord.wait("r2", "traffic", "station_a", ["r1"])
    assert set(coord.cycle()) == {"r1", "r2"}
    coord.tick()
    assert len(coord.deadlocks) == 1
    assert list(coord.yield_to) == ["r2"] and coord.yield_to["r2"] == ("r1",)


def test_a_robot_waiting_on_a_stopped_robot_is_no_cycle():
    _, coord = fleet()
    coord.stop("r2")
    coord.wait("r1", "traffic", "station_b", ["r2"])
    assert coord.cycle() is None and coord.state_of("r2") == "stopped"


def test_the_others_are_obstacles_for_the_arm_where_they_stand():
    world, coord = fleet(2)
    obstacles = coord.obstacles_for("r1")
    assert obstacles[0].name == "robot/r2" and len(obstacles) > 10  # and its arm's links
    assert np.allclose(obstacles[0].position[:2], world.robots["r2"].base_pose()[:2])


def test_waits_are_recorded_with_their_traffic_time():
    world, coord = fleet(2)
    coord.driving.add("r2")
    coord.wait("r1", "traffic", "tray", ["r2"])
    world.step(500)
    coord.wait("r1", "traffic", "tray", ["r2"])
    coord.end_wait("r1")
    record = coord.records[-1]
    assert record.seconds > 0.9 and record.traffic_s > 0.9
