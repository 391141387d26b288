# An empty floor: no fixtures, no objects.
name: empty
description: an empty floor, for bringing up a new robot
model: empty.xml
robot_mount: robot_mount
robot_start: [0.0, 0.0, 0.0]
locations:
  home:
    base_pose: [0.0, 0.0, 0.0]
