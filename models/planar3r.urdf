<?xml version="1.0"?>
<!--
  Planar R-R-R arm of thesis sec. 2.4.4 (Fig. 2.5). The thesis gives no
  lengths: we choose l1 = 1.0, l2 = 0.8, l3 = 0.5 m and uniform 1 kg rods.
  Joints about z in the world's x-y plane; frame `tip` ends link 3.
-->
<robot name="planar3r" xmlns:drake="http://drake.mit.edu">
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
  <joint name="joint2" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="1 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="1000"/>
  </joint>
  <transmission type="SimpleTransmission" name="joint2_transmission">
    <actuator name="joint2"/><joint name="joint2"/><mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <link name="link3">
    <inertial>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.000208333" iyy="0.0208333" izz="0.0208333" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <geometry><box size="0.5 0.0424 0.0424"/></geometry>
      <material name="link_c"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.0424" length="0.0707"/></geometry>
      <material name="joint_dark"/>
    </visual>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/><child link="link3"/>
    <origin xyz="0.8 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="1000"/>
  </joint>
  <transmission type="SimpleTransmission" name="joint3_transmission">
    <actuator name="joint3"/><joint name="joint3"/><mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <frame name="tip" link="link3" xyz="0.5 0 0" rpy="0 0 0"/>
</robot>
