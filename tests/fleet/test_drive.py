"""FleetDrive: a drive waits for its place and for the way, never through another robot."""

import numpy as np

from flexbt.fleet.coordinator import FleetCoordinator
from flexbt.fleet.drive import FleetDrive
from flexbt.motion.status import MotionStatus
from flexbt.robot.spec import load_robot_spec
from flexbt.scene.spec import load_scene_spec
from flexbt.sim.builder import RobotPlacement
from flexbt.sim.world import World
from flexbt.trees.context import skill_context


def cell(r2_start):
    scene = load_scene_spec("fleet_cell")
    spec = load_robot_spec("flexmm")
    starts = {"r1": scene.parking["park_1"], "r2": r2_start}
    world = World(scene=scene, fleet=[RobotPlacement(n, spec, p) for n, p in starts.items()])
    world.reset(0, arm_pose="stow")  # as navigate drives: the arm folded
    coord = FleetCoordinator(world.robots, scene, lambda: world.time, starts)
    motion = skill_context(world, world.robots["r1"]).motion
    return world, coord, motion


def drive_to(world, coord, motion, place):
    goal = np.array(world.scene.locations[place].base_pose)
    return FleetDrive(coord, world.robots["r1"], motion, goal, place, place, True)


def run(world, coord, drive, seconds):
    for _ in range(int(seconds * 50)):
        if drive.step() != MotionStatus.RUNNING:
            break
        coord.tick()
        world.step(10)
    return drive.status


def test_a_held_place_is_waited_for_with_who_holds_it():
    world, coord, motion = cell((0.7, 2.3, -1.5708))
    coord.resources.request("r2", "station_a")
    drive = drive_to(world, coord, motion, "station_a")
    assert drive.step() == MotionStatus.RUNNING and drive.waiting
    assert drive.feedback == "waiting for station_a: held by r2"
    coord.resources.release("r2", "station_a")
    assert run(world, coord, drive, 30) == MotionStatus.SUCCEEDED
    assert coord.resources.held_by("r1") == ["station_a"]


def test_a_robot_standing_at_the_goal_is_waited_for_not_driven_into():
    world, coord, motion = cell((1.15, 1.2, 0.0))   # r2 stands where r1 would work
    drive = drive_to(world, coord, motion, "station_a")
    assert run(world, coord, drive, 3) == MotionStatus.RUNNING and drive.waiting
    assert drive.feedback == "waiting for the way to station_a: r2 in the way"
    assert np.hypot(*(world.robots["r1"].base_pose()[:2] - (-0.7, 2.3))) < 0.01  # it stayed


def test_a_robot_in_the_way_is_driven_round():
    world, coord, motion = cell((0.2, 1.75, 0.0))   # r2 on the straight line to station_a
    drive = drive_to(world, coord, motion, "station_a")
    assert run(world, coord, drive, 40) == MotionStatus.SUCCEEDED
    r1, r2 = world.robots["r1"].base_pose(), world.robots["r2"].base_pose()
    assert np.hypot(*(r1[:2] - r2[:2])) > 0.8
