<!--
  A parallel-jaw gripper with friction pads and a wrist camera (flexmm's hand, on its own), for
  an arm whose description has no jaws: a robot config's `hand:` attaches this body to a link of
  the arm, in MuJoCo and in Pinocchio. The fingers open along the hand's y axis; the tool axis is
  +z. Collision geometry is primitives; contype=conaffinity=0 geoms are visual only.
-->
<mujoco model="jaws">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="jaws">
      <geom contype="1" conaffinity="1" condim="3" friction="0.8 0.02 0.001" rgba="0.92 0.92 0.9 1"/>
      <default class="finger">
        <joint type="slide" range="0 0.04" damping="40" armature="0.01"/>
        <geom type="box" rgba="0.25 0.25 0.27 1"/>
      </default>
      <default class="pad">
        <!-- High friction, stiff contact: a grasp holds by friction alone. -->
        <geom type="box" friction="1.5 0.05 0.002" solref="0.004 1" solimp="0.95 0.99 0.001"
              condim="6" priority="1" rgba="0.1 0.1 0.1 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <!-- the flange the hand is bolted to: Pinocchio's MJCF reader drops the sites of a top body
         without a joint, so the hand with its TCP site hangs below it -->
    <body name="flange">
      <body name="hand" childclass="jaws" gravcomp="1">
        <geom name="hand_c" type="box" size="0.025 0.095 0.03" pos="0 0 0.03" mass="0.73"/>
        <site name="tcp" pos="0 0 0.1034" size="0.005" rgba="1 0 0 1"/>
        <camera name="wrist_camera" pos="0.055 0 0.03" xyaxes="0 -1 0 -1 0 0" fovy="60"/>
        <geom name="wrist_cam_box" type="box" size="0.012 0.025 0.012" pos="0.04 0 0.03"
              contype="0" conaffinity="0" group="1" mass="0" rgba="0.15 0.15 0.17 1"/>
        <body name="left_finger" gravcomp="1" pos="0 0 0.0584">
          <joint name="finger_left" class="finger" axis="0 1 0"/>
          <geom name="finger_left_c" class="finger" size="0.011 0.007 0.027" pos="0 0.013 0.027"
                mass="0.015"/>
          <geom name="pad_left" class="pad" size="0.01 0.003 0.016" pos="0 0.003 0.042" mass="0.005"/>
        </body>
        <body name="right_finger" gravcomp="1" pos="0 0 0.0584">
          <joint name="finger_right" class="finger" axis="0 -1 0"/>
          <geom name="finger_right_c" class="finger" size="0.011 0.007 0.027" pos="0 -0.013 0.027"
                mass="0.015"/>
          <geom name="pad_right" class="pad" size="0.01 0.003 0.016" pos="0 -0.003 0.042"
                mass="0.005"/>
        </body>
      </body>
    </body>
  </worldbody>

  <contact>
    <exclude body1="hand" body2="left_finger"/>
    <exclude body1="hand" body2="right_finger"/>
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
    <!-- Position servo on the mean opening, force-limited (set_gripper sets the limit). -->
    <position name="gripper" tendon="gripper_split" kp="4000" kv="20" ctrlrange="0 0.04"
              forcerange="-140 140"/>
  </actuator>
</mujoco>
