# The factory cell: named locations, where the robot starts, where objects spawn.
# Poses are in the world frame (metres, radians). A location's `surface` is the box on which
# things stand or into which they go (centre x y z of its top face, half extents x y);
# `base_pose` is where the robot stands to work there (x, y, yaw).
name: cell
description: two work stations, a tray, a two-board shelf and a sorting table with two bins
model: cell.xml
objects: objects.yaml
robot_mount: robot_mount
robot_start: [0.0, 0.0, 0.0]

locations:
  home:
    base_pose: [0.0, 0.0, 0.0]
  station_a:
    kind: surface
    surface: {center: [1.25, 0.55, 0.75], half_extents: [0.35, 0.5]}
    base_pose: [0.5, 0.55, 0.0]
  station_b:
    kind: surface
    surface: {center: [1.25, -0.9, 0.75], half_extents: [0.35, 0.5]}
    base_pose: [0.5, -0.9, 0.0]
  tray:
    kind: container
    surface: {center: [1.2, -1.1, 0.76], half_extents: [0.15, 0.19]}
    base_pose: [0.5, -1.1, 0.0]
  shelf_low:
    kind: surface
    surface: {center: [-0.35, 1.72, 0.55], half_extents: [0.43, 0.17]}
    base_pose: [-0.35, 1.0, 1.5708]
  shelf_high:
    kind: surface
    surface: {center: [-0.35, 1.72, 0.95], half_extents: [0.43, 0.17]}
    base_pose: [-0.35, 1.15, 1.5708]   # closer than for the low board: reached from above
  bin_a:
    kind: container
    surface: {center: [-0.6, -1.75, 0.61], half_extents: [0.13, 0.13]}
    base_pose: [-0.6, -1.0, -1.5708]
  tool_stand:
    kind: surface
    surface: {center: [-1.25, 0.0, 0.75], half_extents: [0.2, 0.3]}
    base_pose: [-0.55, 0.0, 3.1416]
  bin_b:
    kind: container
    surface: {center: [-0.1, -1.75, 0.61], half_extents: [0.13, 0.13]}
    base_pose: [-0.1, -1.0, -1.5708]

# Spawn regions: objects are placed at random (seeded) inside these boxes on the surface,
# with random yaw, never overlapping.
# quick-change tools: the robot's own jaws (mounted at the start) and tools that wait in a slot on
# the tool stand, each a body of the scene that the jaws take by its handle
tools:
  location: tool_stand
  mounted: gripper
  slots:   # at: x, y on the stand; handle: its diameter and the height of its top (m)
    suction: {at: [-1.2, -0.15], body: suction_tool, handle: {diameter: 0.04, top: 0.11}}

spawn_regions:
  station_a: {location: station_a, half_extents: [0.12, 0.3], center_offset: [-0.15, 0.0]}
  station_b: {location: station_b, half_extents: [0.12, 0.15], center_offset: [-0.15, 0.22]}
  # a crowded corner of station A: four parts there stand 8-12 cm apart (a mission's `spawn:`)
  station_a_crowded: {location: station_a, half_extents: [0.11, 0.16], center_offset: [-0.15, 0.1]}

spawn:
  red_cup: station_a
  green_box: station_a
  orange_cylinder: station_a
  yellow_box: station_a
  blue_cup: station_b
  red_box: station_b

# Safety laser scanners of the cell (besides each robot's own, on its base): one at each corner of
# the floor, looking in, so that nobody stands unseen behind the shelf or the sorting table.
scanners:
  - {at: [3.7, 3.7], yaw: -2.356, fov: 100}
  - {at: [-3.7, 3.7], yaw: -0.785, fov: 100}
  - {at: [-3.7, -3.7], yaw: 0.785, fov: 100}
  - {at: [3.7, -3.7], yaw: 2.356, fov: 100}

# Which parts are flawed (the truth of the simulated world; the robot finds out by inspecting).
defects:
  yellow_box: marks
