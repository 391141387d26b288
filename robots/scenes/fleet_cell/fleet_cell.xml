<!--
  The fleet cell: the factory cell laid out for three robots. Two work stations on the east side,
  the tray table (a bin at its north end) and the tool stand on the west, a 2.3 m wide floor between them
  and a parking spot per robot at the north and south ends.
  Fixtures only: the robots are attached at the frame named in fleet_cell.yaml, and the graspable objects
  are added from objects.yaml (each with its AprilTag) when the world is built.
-->
<mujoco model="fleet_cell">
  <compiler angle="radian" autolimits="true"/>
  <!-- Elliptic cones, high impratio and noslip iterations: friction grasps that do not creep. -->
  <option timestep="0.002" integrator="implicitfast" cone="elliptic" impratio="10"
          noslip_iterations="2"/>
  <size memory="20M"/>
  <visual>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.5 0.5 0.5" specular="0.1 0.1 0.1"/>
    <quality shadowsize="1024"/>
    <global offwidth="1920" offheight="1080" azimuth="135" elevation="-30"/>
  </visual>

  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.75 0.8 0.88" rgb2="0.35 0.38 0.45"
             width="256" height="256"/>
    <texture name="floor_grid" type="2d" builtin="checker" width="256" height="256"
             rgb1="0.62 0.62 0.60" rgb2="0.55 0.55 0.53"/>
    <material name="floor" texture="floor_grid" texrepeat="10 10"/>
    <material name="table_top" rgba="0.78 0.68 0.52 1"/>
    <material name="steel" rgba="0.45 0.47 0.5 1"/>
    <material name="tray" rgba="0.15 0.45 0.35 1"/>
    <material name="bin_a" rgba="0.75 0.2 0.2 1"/>
    <material name="bin_b" rgba="0.2 0.3 0.75 1"/>
    <material name="shelf" rgba="0.35 0.36 0.4 1"/>
  </asset>

  <default>
    <default class="fixture">
      <geom type="box" contype="1" conaffinity="1" friction="0.8 0.02 0.001" material="steel"/>
    </default>
    <default class="leg">
      <geom type="box" size="0.025 0.025 0.3625" contype="1" conaffinity="1" material="steel"/>
    </default>
  </default>

  <worldbody>
    <light name="key" pos="2.0 -2.0 3.4" dir="-0.3 0.4 -1" diffuse="0.55 0.55 0.55" castshadow="true"/>
    <light name="fill" pos="-2.0 1.5 3.2" dir="0.3 -0.2 -1" diffuse="0.35 0.35 0.35" castshadow="false"/>
    <geom name="floor" type="plane" size="4 4 0.05" material="floor" contype="1" conaffinity="1"/>
    <camera name="overview" pos="3.9 -4.2 3.6" xyaxes="0.73 0.68 0 -0.42 0.45 0.79" fovy="58"/>
    <camera name="top" pos="0 0 7.0" xyaxes="1 0 0 0 1 0" fovy="60"/>

    <!-- The robots are attached here (see fleet_cell.yaml: parking). -->
    <frame name="robot_mount" pos="0 0 0"/>

    <!-- work stations: table tops at z = 0.75 -->
    <body name="station_a" pos="1.9 1.2 0">
      <geom name="station_a_top" class="fixture" size="0.35 0.5 0.02" pos="0 0 0.73" material="table_top"/>
      <geom class="leg" pos="0.30 0.45 0.3625"/>
      <geom class="leg" pos="0.30 -0.45 0.3625"/>
      <geom class="leg" pos="-0.30 0.45 0.3625"/>
      <geom class="leg" pos="-0.30 -0.45 0.3625"/>
    </body>
    <body name="station_b" pos="1.9 -1.2 0">
      <geom name="station_b_top" class="fixture" size="0.35 0.5 0.02" pos="0 0 0.73" material="table_top"/>
      <geom class="leg" pos="0.30 0.45 0.3625"/>
      <geom class="leg" pos="0.30 -0.45 0.3625"/>
      <geom class="leg" pos="-0.30 0.45 0.3625"/>
      <geom class="leg" pos="-0.30 -0.45 0.3625"/>
    </body>

    <!-- the tray, on its own table -->
    <body name="tray_table" pos="-1.9 -1.2 0">
      <geom name="tray_table_top" class="fixture" size="0.35 0.5 0.02" pos="0 0 0.73" material="table_top"/>
      <geom class="leg" pos="0.30 0.45 0.3625"/>
      <geom class="leg" pos="0.30 -0.45 0.3625"/>
      <geom class="leg" pos="-0.30 0.45 0.3625"/>
      <geom class="leg" pos="-0.30 -0.45 0.3625"/>
    </body>
    <body name="tray" pos="-1.85 -1.2 0.75">
      <geom name="tray_floor" class="fixture" size="0.16 0.2 0.005" pos="0 0 0.005" material="tray"/>
      <geom name="tray_wall_px" class="fixture" size="0.005 0.2 0.02" pos="0.155 0 0.03" material="tray"/>
      <geom name="tray_wall_nx" class="fixture" size="0.005 0.2 0.02" pos="-0.155 0 0.03" material="tray"/>
      <geom name="tray_wall_py" class="fixture" size="0.16 0.005 0.02" pos="0 0.195 0.03" material="tray"/>
      <geom name="tray_wall_ny" class="fixture" size="0.16 0.005 0.02" pos="0 -0.195 0.03" material="tray"/>
    </body>

    <!-- a bin on a small table at the tray table's north end (packaging); the way in from the
         west between it and the tool stand stays 1.3 m wide -->
    <body name="bin_table" pos="-1.9 -0.55 0">
      <geom name="bin_table_top" class="fixture" size="0.2 0.15 0.02" pos="0 0 0.73" material="table_top"/>
      <geom class="leg" pos="0.15 0.1 0.3625"/>
      <geom class="leg" pos="0.15 -0.1 0.3625"/>
      <geom class="leg" pos="-0.15 0.1 0.3625"/>
      <geom class="leg" pos="-0.15 -0.1 0.3625"/>
    </body>
    <body name="bin_a" pos="-1.85 -0.555 0.75">
      <geom name="bin_a_floor" class="fixture" size="0.14 0.14 0.005" pos="0 0 0.005" material="bin_a"/>
      <geom name="bin_a_wall_px" class="fixture" size="0.005 0.14 0.04" pos="0.135 0 0.05" material="bin_a"/>
      <geom name="bin_a_wall_nx" class="fixture" size="0.005 0.14 0.04" pos="-0.135 0 0.05" material="bin_a"/>
      <geom name="bin_a_wall_py" class="fixture" size="0.14 0.005 0.04" pos="0 0.135 0.05" material="bin_a"/>
      <geom name="bin_a_wall_ny" class="fixture" size="0.14 0.005 0.04" pos="0 -0.135 0.05" material="bin_a"/>
    </body>

    <!-- the tool stand and its suction tool (a free body, taken by its handle) -->
    <body name="tool_stand" pos="-1.9 1.2 0">
      <geom name="tool_stand_top" class="fixture" size="0.2 0.3 0.02" pos="0 0 0.73" material="table_top"/>
      <geom class="leg" pos="0.15 0.25 0.3625"/>
      <geom class="leg" pos="0.15 -0.25 0.3625"/>
      <geom class="leg" pos="-0.15 0.25 0.3625"/>
      <geom class="leg" pos="-0.15 -0.25 0.3625"/>
      <geom name="dock_suction" type="cylinder" size="0.045 0.002" pos="0.05 -0.15 0.752" rgba="0.2 0.2 0.25 1" contype="0" conaffinity="0"/>
    </body>
    <body name="suction_tool" pos="-1.85 1.05 0.75">
      <freejoint name="suction_tool"/>
      <geom name="suction_tool_cup" type="cylinder" size="0.03 0.008" pos="0 0 0.008" mass="0.05" rgba="0.15 0.15 0.15 1"/>
      <geom name="suction_tool_body" type="cylinder" size="0.035 0.012" pos="0 0 0.028" mass="0.12" rgba="0.35 0.38 0.45 1"/>
      <geom name="suction_tool_handle" type="cylinder" size="0.02 0.035" pos="0 0 0.075" mass="0.08" friction="1.2 0.01 0.001" rgba="0.8 0.8 0.82 1"/>
    </body>

    <!-- a cart, parked out of the way (faults park it in an aisle) -->
    <body name="cart" pos="-3.4 -3.4 0.31">
      <freejoint name="cart"/>
      <geom name="cart_body" type="box" size="0.25 0.25 0.3" mass="400" friction="1.5 0.01 0.001" rgba="0.55 0.45 0.3 1"/>
    </body>
  </worldbody>
</mujoco>
