<?xml version="1.0"?>
<!--
  Planar two-link arm of thesis sec. 3.2.1 / 4.6.6 (Fig. 3.1, eq. 4.22):
  l1 = 5 m, l2 = 3 m, joints about z in the x-y plane of the world;
  frame `tip` is the point P at the end of link 2. Masses (1 kg per link,
  uniform rods) are assumed: the thesis uses this arm for kinematics only.
-->
<robot name="planar2r" xmlns:drake="http://drake.mit.edu">
  <material name="link_a"><color rgba="0.85 0.55 0.20 1"/></material>
  <material name="link_b"><color rgba="0.25 0.55 0.80 1"/></material>
  <material name="link_c"><color rgba="0.40 0.70 0.35 1"/></material>
  <material name="joint_dark"><color rgba="0.2 0.2 0.2 1"/></material>
  <link name="link0"/>
  <joint name="link0_weld" type="fixed"><parent link="world"/><child link="link0"/></joint>
  <link name="link1">
    <inertial>
      <origin xyz="2.5 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.0208333" iyy="2.08333" izz="2.08333" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="2.5 0 0" rpy="0 0 0"/>
      <geometry><box size="5 0.134 0.134"/></geometry>
      <material name="link_a"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.134" length="0.224"/></geometry>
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
      <origin xyz="1.5 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.0075" iyy="0.75" izz="0.75" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="1.5 0 0" rpy="0 0 0"/>
      <geometry><box size="3 0.104 0.104"/></geometry>
      <material name="link_b"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.104" length="0.173"/></geometry>
      <material name="joint_dark"/>
    </visual>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="5 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="1000"/>
  </joint>
  <transmission type="SimpleTransmission" name="joint2_transmission">
    <actuator name="joint2"/><joint name="joint2"/><mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <frame name="tip" link="link2" xyz="3 0 0" rpy="0 0 0"/>
</robot>
