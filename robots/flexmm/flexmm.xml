<!--
  flexmm: a holonomic mobile base, a Franka-class 7-DoF arm (Panda kinematics, joint ranges and
  torque limits), a force-limited parallel-jaw gripper with friction pads, a pan/tilt RGB-D head
  camera and a wrist camera. Collision geometry is primitives only.

  This file holds the robot alone, as one body tree, so that Pinocchio's MJCF parser (which reads
  only the first top-level body) sees all of it. Scenes attach it; they do not include it.
  Geoms with contype=conaffinity=0 are visual only; every other geom is collision geometry.
-->
<mujoco model="flexmm">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="flexmm">
      <joint damping="1" armature="0.1" actuatorgravcomp="true"/>
      <geom contype="1" conaffinity="1" condim="3" friction="0.8 0.02 0.001" rgba="0.92 0.92 0.9 1"/>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="1" mass="0" density="0"/>
      </default>
      <default class="arm_big">
        <joint damping="10" armature="0.1"/>
        <position kp="4500" kv="450" forcerange="-87 87"/>
      </default>
      <default class="arm_small">
        <joint damping="3" armature="0.05"/>
        <position kp="2000" kv="200" forcerange="-12 12"/>
      </default>
      <default class="finger">
        <joint type="slide" range="0 0.04" damping="40" armature="0.01"/>
        <geom type="box" rgba="0.25 0.25 0.27 1"/>
      </default>
      <default class="pad">
        <!-- High friction, stiff contact: a grasp holds by friction alone. The time constant is
             3 time steps: at 2 (0.004 s, the least MuJoCo recommends) a saturated grip could fall
             into a 33 Hz chatter that let a held cup creep out (visitors seed 138); softer, boxes
             turned in the grip (at 4: crowded_station seed 37, at 5: restock_shelf seed 35). -->
        <geom type="box" friction="1.5 0.05 0.002" solref="0.006 1" solimp="0.95 0.99 0.001"
              condim="6" priority="1" rgba="0.1 0.1 0.1 1"/>
      </default>
      <default class="head">
        <joint damping="2" armature="0.01"/>
        <position kp="60" kv="6" forcerange="-10 10"/>
      </default>
    </default>
  </default>

  <worldbody>
    <!-- Planar base: x, y, yaw as three joints in a chain, each a single Pinocchio joint. -->
    <body name="base_x" childclass="flexmm">
      <inertial pos="0 0 0" mass="0.1" diaginertia="0.001 0.001 0.001"/>
      <joint name="base_x" type="slide" axis="1 0 0" damping="0" armature="0"/>
      <body name="base_y">
        <inertial pos="0 0 0" mass="0.1" diaginertia="0.001 0.001 0.001"/>
        <joint name="base_y" type="slide" axis="0 1 0" damping="0" armature="0"/>
        <body name="base">
          <joint name="base_yaw" type="hinge" axis="0 0 1" damping="0" armature="0"/>
          <geom name="chassis" type="box" size="0.30 0.25 0.13" pos="0 0 0.19" mass="60"
                rgba="0.20 0.36 0.62 1"/>
          <geom name="bumper_front" class="visual" type="box" size="0.01 0.24 0.03" pos="0.305 0 0.12"
                rgba="0.95 0.7 0.1 1"/>
          <geom name="wheel_fl" class="visual" type="cylinder" size="0.05 0.02" pos="0.2 0.23 0.05"
                euler="1.5708 0 0" rgba="0.1 0.1 0.1 1"/>
          <geom name="wheel_fr" class="visual" type="cylinder" size="0.05 0.02" pos="0.2 -0.23 0.05"
                euler="1.5708 0 0" rgba="0.1 0.1 0.1 1"/>
          <geom name="wheel_rl" class="visual" type="cylinder" size="0.05 0.02" pos="-0.2 0.23 0.05"
                euler="1.5708 0 0" rgba="0.1 0.1 0.1 1"/>
          <geom name="wheel_rr" class="visual" type="cylinder" size="0.05 0.02" pos="-0.2 -0.23 0.05"
                euler="1.5708 0 0" rgba="0.1 0.1 0.1 1"/>
          <geom name="mast" type="capsule" fromto="-0.22 0 0.32 -0.22 0 1.30" size="0.04" mass="3"
                rgba="0.3 0.3 0.32 1"/>
          <site name="base_center" pos="0 0 0" size="0.01"/>

          <!-- Pan/tilt head with the RGB-D camera; the camera looks along the head's +x. -->
          <body name="head_pan_link" gravcomp="1" pos="-0.22 0 1.36">
            <joint name="head_pan" class="head" type="hinge" axis="0 0 1" range="-1.6 1.6"/>
            <geom name="head_neck" class="visual" type="cylinder" size="0.03 0.03" rgba="0.3 0.3 0.32 1"
                  mass="0.3"/>
            <inertial pos="0 0 0" mass="0.3" diaginertia="0.001 0.001 0.001"/>
            <body name="head_tilt_link" gravcomp="1" pos="0 0 0.06">
              <joint name="head_tilt" class="head" type="hinge" axis="0 1 0" range="-0.5 1.3"/>
              <geom name="head_box" type="box" size="0.04 0.09 0.03" mass="0.5" rgba="0.15 0.15 0.17 1"/>
              <geom name="head_lens" class="visual" type="cylinder" size="0.012 0.003" pos="0.041 0.03 0"
                    euler="0 1.5708 0" rgba="0.05 0.05 0.3 1"/>
              <camera name="head_camera" pos="0.045 0 0" xyaxes="0 -1 0 0 0 1" fovy="55"/>
            </body>
          </body>

          <!-- Arm: Franka Panda kinematics (modified DH), mounted at the front of the base. -->
          <body name="link0" pos="0.14 0 0.32">
            <geom name="link0_c" type="capsule" fromto="0 0 0.02 0 0 0.16" size="0.075" mass="0.63"/>
            <body name="link1" gravcomp="1" pos="0 0 0.333">
              <joint name="joint1" class="arm_big" type="hinge" axis="0 0 1" range="-2.8973 2.8973"/>
              <geom name="link1_c" type="capsule" fromto="0 0 -0.17 0 0 -0.02" size="0.065" mass="4.97"/>
              <body name="link2" gravcomp="1" quat="1 -1 0 0">
                <joint name="joint2" class="arm_big" type="hinge" axis="0 0 1" range="-1.7628 1.7628"/>
                <geom name="link2_c" type="capsule" fromto="0 0 -0.04 0 -0.14 0" size="0.065" mass="0.65"/>
                <body name="link3" gravcomp="1" pos="0 -0.316 0" quat="1 1 0 0">
                  <joint name="joint3" class="arm_big" type="hinge" axis="0 0 1" range="-2.8973 2.8973"/>
                  <geom name="link3_c" type="capsule" fromto="0 0 -0.16 0 0 -0.03" size="0.06" mass="3.23"/>
                  <geom name="link3_elbow_c" type="capsule" fromto="0.03 0 0 0.0825 0 0.03" size="0.055"
                        mass="0.1"/>
                  <body name="link4" gravcomp="1" pos="0.0825 0 0" quat="1 1 0 0">
                    <joint name="joint4" class="arm_big" type="hinge" axis="0 0 1" range="-3.0718 -0.0698"/>
                    <geom name="link4_c" type="capsule" fromto="-0.02 0.04 0 -0.0825 0.12 0" size="0.055"
                          mass="3.59"/>
                    <body name="link5" gravcomp="1" pos="-0.0825 0.384 0" quat="1 -1 0 0">
                      <joint name="joint5" class="arm_small" type="hinge" axis="0 0 1" range="-2.8973 2.8973"/>
                      <geom name="link5_c" type="capsule" fromto="0 0 -0.24 0 0 -0.08" size="0.05" mass="1.23"/>
                      <geom name="link5_wrist_c" type="capsule" fromto="0 0.08 -0.08 0 0.04 -0.01" size="0.045"
                            mass="0.1"/>
                      <body name="link6" gravcomp="1" quat="1 1 0 0">
                        <joint name="joint6" class="arm_small" type="hinge" axis="0 0 1" range="-0.0175 3.7525"/>
                        <geom name="link6_c" type="capsule" fromto="0 0 -0.03 0.088 0 0" size="0.045" mass="1.67"/>
                        <body name="link7" gravcomp="1" pos="0.088 0 0" quat="1 1 0 0">
                          <joint name="joint7" class="arm_small" type="hinge" axis="0 0 1" range="-2.8973 2.8973"/>
                          <geom name="link7_c" type="cylinder" size="0.045 0.03" pos="0 0 0.06" mass="0.74"/>
                          <!-- Hand: fingers open along the hand's y axis; the tool axis is +z. -->
                          <body name="hand" gravcomp="1" pos="0 0 0.107" quat="0.9238795 0 0 -0.3826834">
                            <geom name="hand_c" type="box" size="0.025 0.095 0.03" pos="0 0 0.03" mass="0.73"
                                  rgba="0.92 0.92 0.9 1"/>
                            <site name="tcp" pos="0 0 0.1034" size="0.005" rgba="1 0 0 1"/>
                            <site name="wrist_ft" pos="0 0 0" size="0.005" group="4"/>
                            <camera name="wrist_camera" pos="0.055 0 0.03" xyaxes="0 -1 0 -1 0 0" fovy="60"/>
                            <geom name="wrist_cam_box" class="visual" type="box" size="0.012 0.025 0.012"
                                  pos="0.04 0 0.03" rgba="0.15 0.15 0.17 1"/>
                            <body name="finger_left" gravcomp="1" pos="0 0 0.0584">
                              <joint name="finger_left" class="finger" axis="0 1 0"/>
                              <geom name="finger_left_c" class="finger" size="0.011 0.007 0.027" pos="0 0.013 0.027"
                                    mass="0.015"/>
                              <geom name="pad_left" class="pad" size="0.01 0.003 0.016" pos="0 0.003 0.042"
                                    mass="0.005"/>
                            </body>
                            <body name="finger_right" gravcomp="1" pos="0 0 0.0584">
                              <joint name="finger_right" class="finger" axis="0 -1 0"/>
                              <geom name="finger_right_c" class="finger" size="0.011 0.007 0.027"
                                    pos="0 -0.013 0.027" mass="0.015"/>
                              <geom name="pad_right" class="pad" size="0.01 0.003 0.016" pos="0 -0.003 0.042"
                                    mass="0.005"/>
                            </body>
                          </body>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <exclude body1="base" body2="link0"/>
    <exclude body1="base" body2="link1"/>
    <exclude body1="hand" body2="finger_left"/>
    <exclude body1="hand" body2="finger_right"/>
    <exclude body1="link7" body2="hand"/>
  </contact>

  <tendon>
    <!-- Mean finger opening: the gripper actuator pulls both fingers through it. -->
    <fixed name="gripper_split">
      <joint joint="finger_left" coef="0.5"/>
      <joint joint="finger_right" coef="0.5"/>
    </fixed>
  </tendon>

  <equality>
    <!-- Couple the fingers (mimic joint); a joint equality, not a weld. -->
    <joint joint1="finger_left" joint2="finger_right" polycoef="0 1 0 0 0" solref="0.005 1"/>
  </equality>

  <actuator>
    <!-- Arm: PD servos. Commands add a velocity feed-forward (ctrl = q + kv/kp * dq), so no
         ctrlrange here: the command layer clamps positions to the joint ranges. -->
    <!-- Base: velocity servos on the planar joints (a cmd_vel interface). -->
    <velocity name="base_x" joint="base_x" kv="3000" forcerange="-1500 1500" ctrlrange="-1.5 1.5"/>
    <velocity name="base_y" joint="base_y" kv="3000" forcerange="-1500 1500" ctrlrange="-1.5 1.5"/>
    <velocity name="base_yaw" joint="base_yaw" kv="800" forcerange="-400 400" ctrlrange="-2 2"/>
    <position name="head_pan" class="head" joint="head_pan" ctrlrange="-1.6 1.6"/>
    <position name="head_tilt" class="head" joint="head_tilt" ctrlrange="-0.5 1.3"/>
    <position name="joint1" class="arm_big" joint="joint1"/>
    <position name="joint2" class="arm_big" joint="joint2"/>
    <position name="joint3" class="arm_big" joint="joint3"/>
    <position name="joint4" class="arm_big" joint="joint4"/>
    <position name="joint5" class="arm_small" joint="joint5"/>
    <position name="joint6" class="arm_small" joint="joint6"/>
    <position name="joint7" class="arm_small" joint="joint7"/>
    <!-- Gripper: position servo on the mean opening, force-limited (70 N per finger at most). -->
    <position name="gripper" tendon="gripper_split" kp="4000" kv="20" ctrlrange="0 0.04"
              forcerange="-140 140"/>
  </actuator>
  <sensor>
    <!-- Wrist force/torque sensor between link7 and the hand (in the site's frame). -->
    <force name="wrist_force" site="wrist_ft"/>
    <torque name="wrist_torque" site="wrist_ft"/>
  </sensor>
</mujoco>
