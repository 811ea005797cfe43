<?xml version="1.0"?>
<!--
  Nomad XR4000 holonomic mobile base, modelled as the thesis does (sec. 8.3,
  Table A.2 joints 1-3): three velocity-controlled planar joints,
      base_x      prismatic along world x
      base_y      prismatic along world y
      base_theta  revolute about world z
  in that order. (Table A.2's own DH frames make joint 1 move along +y0 and
  joint 2 along -x0, Appendix B.3; this model takes the world axes instead,
  which only relabels the first two columns of J.)

  The chassis frame has its origin on the floor at the centre of the base,
  z up; the top plate is at z = 0.62 m, where the PUMA is mounted coaxially
  with base_theta (Table A.2: a3 = 0, d4 = 0 between frames {3} and {4}).

  Public facts (google/powered-caster-vehicle; Holmberg & Khatib, IJRR 2000):
  four powered casters, steer axes 0.2159 m from the centre at 90 deg spacing,
  caster offset 0.020 m, wheel radius 0.055 m; chassis without casters 30 kg,
  Iz 2.1 kg m^2; per caster 2.72 kg fork + 5.2 kg.
  ASSUMED (not found in any source): the overall mass 120 kg (the published
  parts add up to 61.7 kg; batteries, two computers and the arm's mounting
  plate make up the rest), a cylindrical body of radius 0.31 m and height
  0.54 m on casters, inertia of a uniform solid cylinder of that size with its
  centre of mass at z = 0.33 m, top speeds 1.0 m/s and 2.0 rad/s, and drive
  force limits 600 N, 600 N, 150 N m for the servo model.
-->
<robot name="xr4000" xmlns:drake="http://drake.mit.edu">
  <material name="nomad_red"><color rgba="0.62 0.10 0.10 1"/></material>
  <material name="nomad_black"><color rgba="0.10 0.10 0.10 1"/></material>
  <material name="nomad_grey"><color rgba="0.55 0.55 0.58 1"/></material>

  <!-- Massless carriages between the planar joints. -->
  <link name="base_x_carriage"/>
  <link name="base_y_carriage"/>

  <link name="chassis">
    <inertial>
      <origin xyz="0 0 0.33" rpy="0 0 0"/>
      <mass value="120.0"/>
      <!-- solid cylinder r = 0.31, h = 0.54: Izz = m r^2 / 2,
           Ixx = Iyy = m (3 r^2 + h^2) / 12 -->
      <inertia ixx="5.799" iyy="5.799" izz="5.766" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.35" rpy="0 0 0"/>
      <geometry><cylinder radius="0.31" length="0.54"/></geometry>
      <material name="nomad_red"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.61" rpy="0 0 0"/>
      <geometry><cylinder radius="0.30" length="0.02"/></geometry>
      <material name="nomad_grey"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.095" rpy="0 0 0"/>
      <geometry><cylinder radius="0.315" length="0.03"/></geometry>
      <material name="nomad_black"/>
    </visual>
    <!-- four powered casters: wheels r = 0.055 m under the steer axes -->
    <visual>
      <origin xyz="0.2159 0 0.055" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.055" length="0.04"/></geometry>
      <material name="nomad_black"/>
    </visual>
    <visual>
      <origin xyz="0 0.2159 0.055" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.055" length="0.04"/></geometry>
      <material name="nomad_black"/>
    </visual>
    <visual>
      <origin xyz="-0.2159 0 0.055" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.055" length="0.04"/></geometry>
      <material name="nomad_black"/>
    </visual>
    <visual>
      <origin xyz="0 -0.2159 0.055" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.055" length="0.04"/></geometry>
      <material name="nomad_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.35" rpy="0 0 0"/>
      <geometry><cylinder radius="0.31" length="0.54"/></geometry>
    </collision>
  </link>

  <joint name="base_x" type="prismatic">
    <parent link="world"/>
    <child link="base_x_carriage"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="600" velocity="1.0"/>
  </joint>
  <joint name="base_y" type="prismatic">
    <parent link="base_x_carriage"/>
    <child link="base_y_carriage"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="600" velocity="1.0"/>
  </joint>
  <joint name="base_theta" type="continuous">
    <parent link="base_y_carriage"/>
    <child link="chassis"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="150" velocity="2.0"/>
  </joint>

  <transmission type="SimpleTransmission" name="base_x_transmission">
    <actuator name="base_x"/>
    <joint name="base_x"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <transmission type="SimpleTransmission" name="base_y_transmission">
    <actuator name="base_y"/>
    <joint name="base_y"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <transmission type="SimpleTransmission" name="base_theta_transmission">
    <actuator name="base_theta"/>
    <joint name="base_theta"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
</robot>
