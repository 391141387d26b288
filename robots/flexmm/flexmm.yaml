# flexmm: the built-in mobile manipulator. Joint position limits come from the model file;
# velocity / acceleration / jerk limits are Franka Emika Panda datasheet figures.
name: flexmm
description: holonomic base, Franka-class 7-DoF arm, force-limited parallel gripper, pan/tilt RGB-D head
model: flexmm.xml
root_body: base_x

base:
  joints: [base_x, base_y, base_yaw]
  actuators: [base_x, base_y, base_yaw]
  velocity_limits: [0.8, 0.8, 1.2]        # m/s, m/s, rad/s
  acceleration_limits: [1.0, 1.0, 1.5]
  footprint: [0.62, 0.52]                 # length (x), width (y) in metres

arm:
  joints: [joint1, joint2, joint3, joint4, joint5, joint6, joint7]
  actuators: [joint1, joint2, joint3, joint4, joint5, joint6, joint7]
  velocity_limits: [2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]
  acceleration_limits: [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]
  jerk_limits: [7500, 3750, 5000, 6250, 7500, 10000, 10000]

gripper:
  joints: [finger_left, finger_right]
  actuator: gripper
  open_width: 0.08        # jaw gap fully open (m)
  max_force: 140          # actuator force limit (N), 70 N per finger
  pads: [pad_left, pad_right]
  links: [hand, finger_left, finger_right]   # the hand: what a held thing may touch

head:
  joints: [head_pan, head_tilt]
  actuators: [head_pan, head_tilt]

tcp: tcp
force_torque: {force: wrist_force, torque: wrist_torque}   # the wrist's sensor, in the model

cameras:
  head:
    name: head_camera
    width: 640
    height: 480
    depth: true
  wrist:
    name: wrist_camera
    width: 640
    height: 480
    depth: true

named_poses:
  home: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
  stow: [0.0, -1.0, 0.0, -2.0, 0.0, 3.6, 0.785]    # upright, inside the footprint: for driving
  ready: [0.0, -0.3, 0.0, -2.0, 0.0, 1.7, 0.785]
  look: [2.5, 0.0, 0.0, -2.9, 0.0, 2.9, 0.785]     # arm folded aside, clear of the head camera view
  carry: [0.0, -0.75, 0.0, -1.58, 0.0, 0.83, 0.785]  # tool down, high over the base: driving with a load

head_poses:
  forward: [0.0, 0.55]
  down: [0.0, 0.9]
motion: motion.yaml
