# The fleet cell: the factory cell laid out for three robots (see fleet_cell.xml).
# Poses are in the world frame (metres, radians); `base_pose` is where a robot stands to work at a
# location. Every location a robot works at is a shared resource: `capacity` robots at a time
# (default 1). `parking` gives each robot of a fleet its own spot, out of the floor's way: where it
# starts, and where it waits for a resource held by another.
name: fleet_cell
description: two work stations, a tray table with a bin and a tool stand around a floor for three robots
model: fleet_cell.xml
objects: ../cell/objects.yaml
robot_mount: robot_mount
robot_start: [-0.7, 2.3, -1.5708]

parking:
  park_1: [-0.7, 2.3, -1.5708]
  park_2: [0.7, 2.3, -1.5708]
  park_3: [0.0, -2.3, 1.5708]

locations:
  home:
    base_pose: [-0.7, 2.3, -1.5708]
  station_a:
    kind: surface
    surface: {center: [1.9, 1.2, 0.75], half_extents: [0.35, 0.5]}
    base_pose: [1.15, 1.2, 0.0]
  station_b:
    kind: surface
    surface: {center: [1.9, -1.2, 0.75], half_extents: [0.35, 0.5]}
    base_pose: [1.15, -1.2, 0.0]
  tray:
    kind: container
    surface: {center: [-1.85, -1.2, 0.76], half_extents: [0.15, 0.19]}
    base_pose: [-1.15, -1.2, 3.1416]
  bin_a:
    kind: container
    surface: {center: [-1.85, -0.555, 0.76], half_extents: [0.13, 0.13]}
    base_pose: [-1.15, -0.555, 3.1416]
  tool_stand:
    kind: surface
    surface: {center: [-1.9, 1.2, 0.75], half_extents: [0.2, 0.3]}
    base_pose: [-1.2, 1.2, 3.1416]

tools:
  location: tool_stand
  mounted: gripper
  slots:
    suction: {at: [-1.85, 1.05], body: suction_tool, handle: {diameter: 0.04, top: 0.11}}

spawn_regions:
  station_a: {location: station_a, half_extents: [0.12, 0.3], center_offset: [-0.15, 0.0]}
  station_b: {location: station_b, half_extents: [0.12, 0.3], center_offset: [-0.15, 0.0]}

spawn:
  red_cup: station_a
  green_box: station_a
  blue_cup: station_b
  red_box: station_b

# Safety laser scanners of the cell (besides each robot's own, on its base): one at each corner of
# the floor, looking in, so that nobody stands unseen behind a table or another robot.
scanners:
  - {at: [3.7, 3.7], yaw: -2.356, fov: 100}
  - {at: [-3.7, 3.7], yaw: -0.785, fov: 100}
  - {at: [-3.7, -3.7], yaw: 0.785, fov: 100}
  - {at: [3.7, -3.7], yaw: 2.356, fov: 100}
