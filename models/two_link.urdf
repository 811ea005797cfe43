<?xml version="1.0"?>
<!--
  Planar two-link arm of thesis Fig. 7.4 / 7.6 (the arm that a virtual
  prismatic joint between its links turns into the R-P-R arm of Fig. 7.2).
  Joints about z, the arm in the world's x-y plane (gravity along -z does no
  work on it). The thesis gives no numbers for this arm; assumed: l1 = 0.6 m,
  l2 = 0.5 m, uniform rods of 4 kg and 3 kg (centres of mass a1 = l1/2,
  a2 = l2/2 as in 7.8-7.9). `tip` is the end of link 2, where the tool of
  two_link.dmd.yaml is welded.
-->
<robot name="two_link" xmlns:drake="http://drake.mit.edu">
  <material name="link_a"><color rgba="0.85 0.55 0.20 1"/></material>
  <material name="link_b"><color rgba="0.25 0.55 0.80 1"/></material>
  <material name="joint_dark"><color rgba="0.2 0.2 0.2 1"/></material>
  <link name="link0">
    <visual>
      <origin xyz="0 0 -0.04" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.05"/></geometry>
      <material name="joint_dark"/>
    </visual>
  </link>
  <joint name="link0_weld" type="fixed"><parent link="world"/><child link="link0"/></joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.3 0 0" rpy="0 0 0"/>
      <mass value="4"/>
      <!-- rod: m l^2 / 12 = 0.12 about y and z -->
      <inertia ixx="0.002" iyy="0.12" izz="0.12" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0.3 0 0" rpy="0 0 0"/>
      <geometry><box size="0.6 0.05 0.05"/></geometry>
      <material name="link_a"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.07"/></geometry>
      <material name="joint_dark"/>
    </visual>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="link0"/><child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="200" velocity="5"/>
  </joint>
  <transmission type="SimpleTransmission" name="joint1_transmission">
    <actuator name="joint1"/><joint name="joint1"/><mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <link name="link2">
    <inertial>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <mass value="3"/>
      <!-- rod: m l^2 / 12 = 0.0625 about y and z -->
      <inertia ixx="0.0012" iyy="0.0625" izz="0.0625" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <geometry><box size="0.5 0.04 0.04"/></geometry>
      <material name="link_b"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.06"/></geometry>
      <material name="joint_dark"/>
    </visual>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="0.6 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="200" velocity="5"/>
  </joint>
  <transmission type="SimpleTransmission" name="joint2_transmission">
    <actuator name="joint2"/><joint name="joint2"/><mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <frame name="tip" link="link2" xyz="0.5 0 0" rpy="0 0 0"/>
</robot>
