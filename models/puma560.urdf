<?xml version="1.0"?>
<!--
  PUMA 560, as used in the thesis "Singularity analysis and handling towards
  mobile manipulation" (see ../shared/thesis.md).

  Kinematics: Craig's modified Denavit-Hartenberg convention, thesis Table A.1.
  The body frame of link i IS the modified-DH frame {i}:
      X_{i-1,i} = RotX(alpha_{i-1}) * TransX(a_{i-1}) * RotZ(q_i) * TransZ(d_i)
  so joint i's origin is xyz = (a_{i-1}, -d_i sin(alpha_{i-1}), d_i cos(alpha_{i-1})),
  rpy = (alpha_{i-1}, 0, 0), axis +z.

      i  alpha(i-1)  a(i-1) [m]  d(i) [m]
      1      0         0          0
      2    -90         0          0.2435
      3      0         0.4318    -0.0934
      4    +90        -0.0203     0.4331
      5    -90         0          0
      6    +90         0          0
  The wrist point (axes 4, 5, 6 intersect) is the origin of link4 = link5 =
  link6. Frame {0} (link0) coincides with {1} at q1 = 0: it is at the height
  of the shoulder, and the pedestal reaches 0.672 m below it (assumed
  pedestal height, geometry only).

  Dynamics: Armstrong, Khatib & Burdick 1986 ("AKB"), as stored in Corke's
  toolbox models/mdl_puma560akb.m and Stanford SCL specs/Puma/Puma-AKB86.xml
  (../shared/reference/README.md). Centres of mass in frame {i}, inertias
  about the centre of mass with axes parallel to {i}, no products of inertia.
  Two AKB inertias are not physically valid rigid-body inertias; Drake would
  silently replace them, so this file carries the valid set instead:
    - link1: AKB gives only Izz = 0.35 and mass 0 (lumped into the base).
      We use Ixx = Iyy = 0.175 and an assumed mass of 10 kg centred on axis 1;
      neither changes a fixed-base arm's dynamics (link 1 only turns about
      z1). The 10 kg only matters on the mobile base.
    - link3: AKB (0.066, 0.0125, 0.086) breaks Ixx + Iyy >= Izz. Izz = 0.086
      (SCL, GTDynamics; Corke's file says 0.066) is kept and Ixx is raised to
      0.0735, the least value that satisfies the inequality.
  Motor inertia: rotor_inertia = Jm and gear_ratio = |G| (AKB), so that Drake
  adds G^2 Jm = 1.1408, 4.7542, 0.8624, 0.2024, 0.1811, 0.2058 kg m^2 to the
  diagonal of the mass matrix.
  Torque limits (SCL): 97.6, 186.4, 89.4, 24.2, 20.1, 21.3 N m (effort).
  Joint limits: the published limits (Wang & Chen 1991, standard DH)
  [+-160], [-45, 225], [-225, 45], [-110, 170], [+-100], [+-266] deg, shifted
  by q_mdh = q_std - [0, 180, 180, 0, 0, 180] deg; joint 3's range is then
  taken 360 deg up so that it holds the thesis's poses (q3 = 135, 92.68,
  2.92 deg): j2 [-225, 45], j3 [-45, 225], j6 [-446, 86] deg.
  Friction is not part of the AKB model and is not modelled.

  Geometry: primitives only, sized after the PUMA 560's silhouette (column,
  trunk, shoulder housing, upper arm, offset forearm, wrist, flange). The
  whole arm is one collision filter group (no self-contact).
-->
<robot name="puma560" xmlns:drake="http://drake.mit.edu">
  <material name="puma_cream"><color rgba="0.90 0.87 0.78 1"/></material>
  <material name="puma_dark"><color rgba="0.25 0.25 0.28 1"/></material>
  <material name="puma_grey"><color rgba="0.60 0.60 0.62 1"/></material>

  <!-- Link 0: pedestal (fixed). Frame {0} at shoulder height. -->
  <link name="link0">
    <inertial>
      <origin xyz="0 0 -0.40" rpy="0 0 0"/>
      <mass value="30.0"/>
      <inertia ixx="1.0" iyy="1.0" izz="0.3" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.662" rpy="0 0 0"/>
      <geometry><cylinder radius="0.20" length="0.02"/></geometry>
      <material name="puma_dark"/>
    </visual>
    <visual>
      <origin xyz="0 0 -0.392" rpy="0 0 0"/>
      <geometry><cylinder radius="0.10" length="0.52"/></geometry>
      <material name="puma_cream"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.392" rpy="0 0 0"/>
      <geometry><cylinder radius="0.10" length="0.52"/></geometry>
    </collision>
  </link>

  <!-- Link 1: trunk turning about z1, with the shoulder housing along z2. -->
  <link name="link1">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="10.0"/>
      <inertia ixx="0.175" iyy="0.175" izz="0.35" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.11" length="0.16"/></geometry>
      <material name="puma_cream"/>
    </visual>
    <visual>
      <origin xyz="0 0.09 0" rpy="-1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.09" length="0.18"/></geometry>
      <material name="puma_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.11" length="0.16"/></geometry>
    </collision>
  </link>

  <!-- Link 2: upper arm along x2 (a2 = 0.4318 m); z2 is the shoulder axis. -->
  <link name="link2">
    <inertial>
      <origin xyz="0.068 0.006 -0.016" rpy="0 0 0"/>
      <mass value="17.4"/>
      <inertia ixx="0.13" iyy="0.524" izz="0.539" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.10" length="0.11"/></geometry>
      <material name="puma_cream"/>
    </visual>
    <visual>
      <origin xyz="0.2159 0 0" rpy="0 0 0"/>
      <geometry><box size="0.4318 0.13 0.08"/></geometry>
      <material name="puma_cream"/>
    </visual>
    <visual>
      <origin xyz="0.4318 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.08"/></geometry>
      <material name="puma_cream"/>
    </visual>
    <collision>
      <origin xyz="0.2159 0 0" rpy="0 0 0"/>
      <geometry><box size="0.50 0.13 0.08"/></geometry>
    </collision>
  </link>

  <!-- Link 3: forearm along -y3 to the wrist point (a3 = -0.0203, d4 = 0.4331). -->
  <link name="link3">
    <inertial>
      <origin xyz="0 -0.070 0.014" rpy="0 0 0"/>
      <mass value="4.8"/>
      <inertia ixx="0.0735" iyy="0.0125" izz="0.086" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.065" length="0.09"/></geometry>
      <material name="puma_dark"/>
    </visual>
    <visual>
      <origin xyz="-0.0203 -0.185 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.045" length="0.37"/></geometry>
      <material name="puma_cream"/>
    </visual>
    <collision>
      <origin xyz="-0.0203 -0.185 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.045" length="0.37"/></geometry>
    </collision>
  </link>

  <!-- Link 4: wrist roll about the forearm axis z4. -->
  <link name="link4">
    <inertial>
      <origin xyz="0 0 -0.019" rpy="0 0 0"/>
      <mass value="0.82"/>
      <inertia ixx="1.8e-3" iyy="1.8e-3" izz="1.3e-3" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.038" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.05"/></geometry>
      <material name="puma_grey"/>
    </visual>
  </link>

  <!-- Link 5: wrist bend about z5. -->
  <link name="link5">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.34"/>
      <inertia ixx="0.3e-3" iyy="0.3e-3" izz="0.4e-3" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.034" length="0.075"/></geometry>
      <material name="puma_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
    </collision>
  </link>

  <!-- Link 6: flange turning about z6; its face is 0.05625 m from the wrist
       point (assumed flange distance). -->
  <link name="link6">
    <inertial>
      <origin xyz="0 0 0.032" rpy="0 0 0"/>
      <mass value="0.09"/>
      <inertia ixx="0.15e-3" iyy="0.15e-3" izz="0.04e-3" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.044" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.0245"/></geometry>
      <material name="puma_grey"/>
    </visual>
  </link>

  <joint name="joint1" type="revolute">
    <parent link="link0"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.792526803190927" upper="2.792526803190927" effort="97.6" velocity="5.0"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0.2435 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.9269908169872414" upper="0.7853981633974483" effort="186.4" velocity="5.0"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.4318 0 -0.0934" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.7853981633974483" upper="3.9269908169872414" effort="89.4" velocity="5.0"/>
  </joint>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="-0.0203 -0.4331 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.9198621771937625" upper="2.9670597283903604" effort="24.2" velocity="5.0"/>
  </joint>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7453292519943295" upper="1.7453292519943295" effort="20.1" velocity="5.0"/>
  </joint>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-7.784168472805574" upper="1.5009831567151233" effort="21.3" velocity="5.0"/>
  </joint>

  <!-- Motors: rotor inertia Jm [kg m^2] and |gear ratio| (AKB). -->
  <transmission type="SimpleTransmission" name="joint1_transmission">
    <actuator name="joint1">
      <drake:rotor_inertia value="291e-6"/>
      <drake:gear_ratio value="62.6111"/>
    </actuator>
    <joint name="joint1"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <transmission type="SimpleTransmission" name="joint2_transmission">
    <actuator name="joint2">
      <drake:rotor_inertia value="409e-6"/>
      <drake:gear_ratio value="107.815"/>
    </actuator>
    <joint name="joint2"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <transmission type="SimpleTransmission" name="joint3_transmission">
    <actuator name="joint3">
      <drake:rotor_inertia value="299e-6"/>
      <drake:gear_ratio value="53.7063"/>
    </actuator>
    <joint name="joint3"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <transmission type="SimpleTransmission" name="joint4_transmission">
    <actuator name="joint4">
      <drake:rotor_inertia value="35e-6"/>
      <drake:gear_ratio value="76.0364"/>
    </actuator>
    <joint name="joint4"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <transmission type="SimpleTransmission" name="joint5_transmission">
    <actuator name="joint5">
      <drake:rotor_inertia value="35e-6"/>
      <drake:gear_ratio value="71.923"/>
    </actuator>
    <joint name="joint5"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <transmission type="SimpleTransmission" name="joint6_transmission">
    <actuator name="joint6">
      <drake:rotor_inertia value="35e-6"/>
      <drake:gear_ratio value="76.686"/>
    </actuator>
    <joint name="joint6"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>

  <drake:collision_filter_group name="puma_arm">
    <drake:member link="link0"/>
    <drake:member link="link1"/>
    <drake:member link="link2"/>
    <drake:member link="link3"/>
    <drake:member link="link4"/>
    <drake:member link="link5"/>
    <drake:member link="link6"/>
    <drake:ignored_collision_filter_group name="puma_arm"/>
  </drake:collision_filter_group>
</robot>
