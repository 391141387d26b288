# Bring your own robot: the Franka Panda of the MotionBenchMaker benchmark (fixed base, URDF with
# meshes), used as it is from ../shared beside the project. No actuators in a URDF: flexbt adds PD
# position servos with the `servo` gains. Try: flexbt robots --robot examples/byo_panda/panda.yaml
name: panda
description: Franka Emika Panda from MotionBenchMaker (URDF, mesh collision geometry)
model: ../../../shared/benchmarks/motionbenchmaker/panda/panda.urdf
package_dirs: [../../../shared/benchmarks/motionbenchmaker/panda]
srdf: ../../../shared/benchmarks/motionbenchmaker/panda/panda.srdf
root_body: panda_link0

arm:
  joints: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6,
           panda_joint7]
  velocity_limits: [2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61]
  acceleration_limits: [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]
  jerk_limits: [7500, 3750, 5000, 6250, 7500, 10000, 10000]

servo: {kp: 800, kv: 80}
tcp: panda_grasptarget

named_poses:
  home: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]
