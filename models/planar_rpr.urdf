<?xml version="1.0"?>
<!--
  Planar R-P-R arm of thesis sec. 7.3.2 / 7.3.3 (Fig. 7.2, 7.4, eq. 7.8-7.12):
  joint1 revolute at the origin, joint2 prismatic `dv` along link 1 (x of
  link1, at distance l1), joint3 revolute at the end of the slider, then
  link 2. The slider carriage is massless (the thesis's virtual link has no
  mass). Chosen values (the thesis gives none): l1 = 1.0 m, l2 = 0.8 m, rods
  of 1 kg with their centres at a1 = 0.5 m and a2 = 0.4 m; frame `tip` ends
  link 2.
-->
<robot name="planar_rpr" xmlns:drake="http://drake.mit.edu">
  <material name="link_a"><color rgba="0.85 0.55 0.20 1"/></material>
  <material name="link_b"><color rgba="0.25 0.55 0.80 1"/></material>
  <material name="link_c"><color rgba="0.40 0.70 0.35 1"/></material>
  <material name="joint_dark"><color rgba="0.2 0.2 0.2 1"/></material>
  <link name="link0"/>
  <joint name="link0_weld" type="fixed"><parent link="world"/><child link="link0"/></joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.000833333" iyy="0.0833333" izz="0.0833333" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <geometry><box size="1 0.06 0.06"/></geometry>
      <material name="link_a"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry>
      <material name="joint_dark"/>
    </visual>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="link0"/><child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="1000"/>
  </joint>
  <transmission type="SimpleTransmission" name="joint1_transmission">
    <actuator name="joint1"/><joint name="joint1"/><mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <link name="slider"/>
  <joint name="joint2" type="prismatic">
    <parent link="link1"/><child link="slider"/>
    <origin xyz="1 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="1000"/>
  </joint>
  <transmission type="SimpleTransmission" name="joint2_transmission">
    <actuator name="joint2"/><joint name="joint2"/><mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <link name="link2">
    <inertial>
      <origin xyz="0.4 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.000533333" iyy="0.0533333" izz="0.0533333" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0.4 0 0" rpy="0 0 0"/>
      <geometry><box size="0.8 0.0537 0.0537"/></geometry>
      <material name="link_b"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0537" length="0.0894"/></geometry>
      <material name="joint_dark"/>
    </visual>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="slider"/><child link="link2"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="1000"/>
  </joint>
  <transmission type="SimpleTransmission" name="joint3_transmission">
    <actuator name="joint3"/><joint name="joint3"/><mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <frame name="tip" link="link2" xyz="0.8 0 0" rpy="0 0 0"/>
</robot>
