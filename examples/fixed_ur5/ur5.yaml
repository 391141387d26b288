# A fixed UR5 on station B's table top (the example-robot-data package's URDF, a test extra:
# pip install -e '.[test]'), picking from the station into the tray beside it. Written by `flexbt
# robots init` from the package's URDF and SRDF, then given by hand: the parallel-jaw hand of
# jaws.xml bolted to its flange (the package's UR5 has none that moves), where it is mounted and
# the pose it looks from. Try: flexbt run examples/fixed_ur5/pick_to_tray.tree
name: ur5_station_b
description: Universal Robots UR5 (example-robot-data) mounted on station B, with jaws and a wrist camera
model: package://example-robot-data/robots/ur_description/urdf/ur5_joint_limited_robot.urdf
srdf: package://example-robot-data/robots/ur_description/srdf/ur5.srdf
root_body: base_link

arm:
  joints: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint,
           wrist_3_joint]
  velocity_limits: [3.15, 3.15, 3.15, 3.2, 3.2, 3.2]   # from the URDF
  acceleration_limits: [6.3, 6.3, 6.3, 6.4, 6.4, 6.4]  # init's guess (2x velocity)
  jerk_limits: [315, 315, 315, 320, 320, 320]          # init's guess (100x)

# flexmm's hand on the tool flange (its tool axis is the flange's +z); its names carry hand/
hand: {model: jaws.xml, at: tool0}
gripper:
  joints: [hand/finger_left, hand/finger_right]
  actuator: hand/gripper
  open_width: 0.08
  max_force: 70
  pads: [hand/pad_left, hand/pad_right]
cameras:
  wrist: {name: hand/wrist_camera, width: 640, height: 480}

mount: {at: [1.6, -0.75, 0.75], yaw: 2.8, reaches: [station_b, tray]}

servo: {kp: [10603.728304, 28175.457112, 18527.646636, 5426, 5323, 385.6],
        kv: [141.4, 375.7, 247, 72.35, 70.97, 5.141]}   # init's, from each joint's inertia
tcp: hand/tcp

named_poses:
  # upright: init's home (near the joints' zeros, the arm level) swept the station's parts
  home: [0.0, -1.571, 0.0, -1.571, 0.0, 0.0]
  # the wrist camera 0.5 m over the station's parts, looking down, elbow up: of the IK answers
  # for twelve yaws, one whose own links hide none of the spawn region (elbow down, the wrist
  # hid the cup in 13 of 50 seeds)
  look: [-0.015, -1.460, 1.000, -1.111, -1.571, 1.214]
