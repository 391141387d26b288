<!-- An empty floor with lights: for bringing up a new robot. -->
<mujoco model="empty">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="implicitfast" cone="elliptic" impratio="10"/>
  <visual>
    <headlight ambient="0.4 0.4 0.4" diffuse="0.5 0.5 0.5"/>
    <global offwidth="1920" offheight="1080"/>
  </visual>
  <asset>
    <texture name="floor_grid" type="2d" builtin="checker" width="256" height="256"
             rgb1="0.62 0.62 0.60" rgb2="0.55 0.55 0.53"/>
    <material name="floor" texture="floor_grid" texrepeat="8 8"/>
  </asset>
  <worldbody>
    <light name="key" pos="1 -1 3" dir="-0.3 0.3 -1" diffuse="0.6 0.6 0.6"/>
    <geom name="floor" type="plane" size="3 3 0.05" material="floor"/>
    <camera name="overview" pos="2.0 -2.0 1.8" xyaxes="0.707 0.707 0 -0.35 0.35 0.87" fovy="55"/>
    <frame name="robot_mount" pos="0 0 0"/>
  </worldbody>
</mujoco>
