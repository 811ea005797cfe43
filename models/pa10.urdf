<?xml version="1.0"?>
<!--
  Mitsubishi PA-10 (7 DoF), kinematics for the singularity identification of
  thesis sec. 4.4.3 / 4.6.7. Standard DH (uts-magic-lab/Magiks; ARTE agrees
  on d), see ../shared/reference/README.md:
      d = [0.315, 0, 0.45, 0, 0.50, 0, 0.08] m, all a = 0,
      alpha = [-90, 90, -90, 90, -90, 90, 0] deg.
  Body frame of link i = the frame of joint i: the standard DH frame {i-1}
  turned by q_i about its z (the axis of joint i). The standard DH frames
  themselves are the frames dh0 ... dh7 ({i} is fixed to link i at
  TransZ(d_i) TransX(a_i) RotX(alpha_i)); the thesis's "Z4", "Y4", "X4" are
  the axes of dh4. The wrist point (axes 5, 6, 7 meet) is the origin of dh5
  = the origin of link6. `tool` = dh7, the flange.
  Joint limits (deg) +-177, +-94, +-174, +-137, +-255, +-165, +-255 are the
  commonly quoted PA-10 values; sources differ, treat them as uncertain.
  Masses and inertias are placeholders (uniform cylinders, 14.6 kg in all):
  this model is for kinematics.
-->
<robot name="pa10" xmlns:drake="http://drake.mit.edu">
  <material name="pa10_white"><color rgba="0.92 0.92 0.90 1"/></material>
  <material name="pa10_blue"><color rgba="0.20 0.35 0.70 1"/></material>
  <link name="link0">
    <visual><origin xyz="0 0 0.1" rpy="0 0 0"/><geometry><cylinder radius="0.09" length="0.2"/></geometry><material name="pa10_blue"/></visual>
  </link>
  <joint name="link0_weld" type="fixed"><parent link="world"/><child link="link0"/></joint>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 0.2575" rpy="0 0 0"/>
      <mass value="4.0"/>
      <inertia ixx="0.0093083" iyy="0.0093083" izz="0.0098" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.2575" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.115"/></geometry>
      <material name="pa10_white"/>
    </visual>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="0 0 0.0000" rpy="0 0 0"/>
      <mass value="3.5"/>
      <inertia ixx="0.0072042" iyy="0.0072042" izz="0.008575" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0000" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.1"/></geometry>
      <material name="pa10_blue"/>
    </visual>
  </link>
  <link name="link3">
    <inertial>
      <origin xyz="0 0 0.2250" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.04525" iyy="0.04525" izz="0.006125" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.2250" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.45"/></geometry>
      <material name="pa10_white"/>
    </visual>
  </link>
  <link name="link4">
    <inertial>
      <origin xyz="0 0 0.0000" rpy="0 0 0"/>
      <mass value="1.6"/>
      <inertia ixx="0.0032933" iyy="0.0032933" izz="0.00392" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0000" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.1"/></geometry>
      <material name="pa10_blue"/>
    </visual>
  </link>
  <link name="link5">
    <inertial>
      <origin xyz="0 0 0.2500" rpy="0 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.02575" iyy="0.02575" izz="0.0015" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.2500" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.5"/></geometry>
      <material name="pa10_white"/>
    </visual>
  </link>
  <link name="link6">
    <inertial>
      <origin xyz="0 0 0.0000" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.0014583" iyy="0.0014583" izz="0.00125" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0000" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.1"/></geometry>
      <material name="pa10_blue"/>
    </visual>
  </link>
  <link name="link7">
    <inertial>
      <origin xyz="0 0 0.0400" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.00092667" iyy="0.00092667" izz="0.001" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0400" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.08"/></geometry>
      <material name="pa10_white"/>
    </visual>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="link0"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.089232776029963" upper="3.089232776029963" effort="100"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0.315" rpy="-1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.64060949687467" upper="1.64060949687467" effort="100"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 0 0" rpy="1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.036872898470133" upper="3.036872898470133" effort="100"/>
  </joint>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0 0 0.45" rpy="-1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.391101075232231" upper="2.391101075232231" effort="100"/>
  </joint>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 0 0" rpy="1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.450589592585541" upper="4.450589592585541" effort="100"/>
  </joint>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0.5" rpy="-1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.879793265790644" upper="2.879793265790644" effort="100"/>
  </joint>
  <joint name="joint7" type="revolute">
    <parent link="link6"/>
    <child link="link7"/>
    <origin xyz="0 0 0" rpy="1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.450589592585541" upper="4.450589592585541" effort="100"/>
  </joint>
  <frame name="dh0" link="link0" xyz="0 0 0" rpy="0 0 0"/>
  <frame name="dh1" link="link1" xyz="0 0 0.315" rpy="-1.570796326794897 0 0"/>
  <frame name="dh2" link="link2" xyz="0 0 0" rpy="1.570796326794897 0 0"/>
  <frame name="dh3" link="link3" xyz="0 0 0.45" rpy="-1.570796326794897 0 0"/>
  <frame name="dh4" link="link4" xyz="0 0 0" rpy="1.570796326794897 0 0"/>
  <frame name="dh5" link="link5" xyz="0 0 0.5" rpy="-1.570796326794897 0 0"/>
  <frame name="dh6" link="link6" xyz="0 0 0" rpy="1.570796326794897 0 0"/>
  <frame name="dh7" link="link7" xyz="0 0 0.08" rpy="0 0 0"/>
  <frame name="tool" link="link7" xyz="0 0 0.08" rpy="0 0 0"/>
</robot>
