# A fixed Franka Panda on station B's table top (the example-robot-data package's URDF, a test
# extra: pip install -e '.[test]'), picking from the station into the tray beside it. Written by
# `flexbt robots init` from the package's URDF and SRDF, then given by hand: where it is mounted,
# a camera on its hand (the URDF has none) and the pose it looks from.
# Try: flexbt run examples/fixed_panda/pick_to_tray.tree
name: panda_station_b
description: Franka Panda (example-robot-data) mounted on station B, wrist camera
model: package://example-robot-data/robots/panda_description/urdf/panda.urdf
srdf: package://example-robot-data/robots/panda_description/srdf/panda.srdf
root_body: panda_link0

arm:
  joints: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6,
           panda_joint7]
  velocity_limits: [2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]   # from the URDF
  acceleration_limits: [4.35, 4.35, 4.35, 4.35, 5.22, 5.22, 5.22]   # init's guess (2x velocity)
  jerk_limits: [217.5, 217.5, 217.5, 217.5, 261, 261, 261]          # init's guess (100x)

# the URDF's sliding fingers: flexbt adds their force-limited servo (70 N: the Franka Hand's)
gripper:
  joints: [panda_finger_joint1, panda_finger_joint2]
  open_width: 0.08
  max_force: 70

# on the table top at the far edge of station B, turned toward its parts and the tray: 0.4-0.7 m
# from both (nearer, the Panda folds to its elbow's limit over the tray: half of 50 seeds
# failed a straight descent at (1.5, -0.9))
mount: {at: [1.6, -0.75, 0.75], yaw: 2.8, reaches: [station_b, tray]}

# on the hand beside the fingers, looking along the tool axis (a RealSense on a Franka, say)
cameras:
  wrist: {link: panda_hand, pos: [0.06, 0.0, 0.03], xyaxes: [0, -1, 0, -1, 0, 0], fovy: 60,
          width: 640, height: 480}

servo: {kp: [3669, 12226.459221, 1855, 15259.765664, 580.7, 1171, 150.4],
        kv: [48.92, 163, 24.73, 203.5, 7.743, 15.61, 2.005]}   # init's, from each joint's inertia
tcp: panda_hand_tcp

named_poses:
  home: [0.07537, 0.04375, 0.01481, -1.589, 0.08165, 0.1098, 0.1009]   # init's: near the
  # joints' zeros, clear of itself (the URDF's zeros fold the fingers onto link 5)
  default: [0, -0.7854, 0, -2.356, 0, 1.571, 0.7854]
  # the wrist camera 0.5 m over the station's parts, looking down (IK for the TCP at
  # (1.12, -0.70, 1.25), tool down, the farthest from the joint limits of eight yaws)
  look: [0.138, -0.241, 0.087, -1.892, 0.021, 1.652, -0.907]
