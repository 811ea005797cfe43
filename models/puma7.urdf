<?xml version="1.0"?>
<!--
  The 7-DoF PUMA-like arm of thesis Fig. 4.3 (right) / Appendix B.2: a PUMA
  with one more revolute joint, parallel to the shoulder and the elbow,
  inserted in the upper arm (joints 2, 3, 4 parallel), then the PUMA's
  forearm and spherical wrist (joints 5, 6, 7). The thesis gives its
  structure through the Jacobian of eq. B.7-B.11 (terms a2, a3, a4, d2 + d4,
  d5) but no numbers; we choose, in Craig's modified DH:
      i  alpha(i-1)  a(i-1)            d(i)
      1     0        0                 0
      2   -90        0                 d2 =  0.2435
      3     0        a2 = 0.4318       0
      4     0        a3 = 0.20         d4 = -0.0934
      5   +90        a4 = -0.0203      d5 =  0.4331
      6   -90        0                 0
      7   +90        0                 0
  i.e. the PUMA 560's numbers with a 0.20 m link added between the shoulder
  and the elbow. Body frame of link i = frame {i}; the wrist point is the
  origin of link5 = link6 = link7. Limits: the PUMA's, with +-180 deg for the
  added joint. Masses are placeholders: this model is for kinematics.
-->
<robot name="puma7" xmlns:drake="http://drake.mit.edu">
  <material name="p7_cream"><color rgba="0.90 0.87 0.78 1"/></material>
  <material name="p7_dark"><color rgba="0.25 0.25 0.28 1"/></material>
  <link name="link0">
    <visual><origin xyz="0 0 -0.392" rpy="0 0 0"/><geometry><cylinder radius="0.10" length="0.52"/></geometry><material name="p7_cream"/></visual>
  </link>
  <joint name="link0_weld" type="fixed"><parent link="world"/><child link="link0"/></joint>
  <link name="link1">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.1"/></geometry><material name="p7_dark"/></visual>
  </link>
  <link name="link2">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.1"/></geometry><material name="p7_cream"/></visual>
  </link>
  <link name="link3">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.1"/></geometry><material name="p7_dark"/></visual>
  </link>
  <link name="link4">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.1"/></geometry><material name="p7_cream"/></visual>
  </link>
  <link name="link5">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.1"/></geometry><material name="p7_dark"/></visual>
  </link>
  <link name="link6">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.1"/></geometry><material name="p7_cream"/></visual>
  </link>
  <link name="link7">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.1"/></geometry><material name="p7_dark"/></visual>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="link0"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.792526803190927" upper="2.792526803190927" effort="100"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0.2435 0" rpy="-1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.926990816987241" upper="0.7853981633974483" effort="100"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.4318 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="100"/>
  </joint>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.2 0 -0.0934" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.7853981633974483" upper="3.926990816987241" effort="100"/>
  </joint>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="-0.0203 -0.4331 0" rpy="1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.919862177193763" upper="2.96705972839036" effort="100"/>
  </joint>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0" rpy="-1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.74532925199433" upper="1.74532925199433" effort="100"/>
  </joint>
  <joint name="joint7" type="revolute">
    <parent link="link6"/>
    <child link="link7"/>
    <origin xyz="0 0 0" rpy="1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.642575810304916" upper="4.642575810304916" effort="100"/>
  </joint>
  <frame name="tool" link="link7" xyz="0 0 0.05625" rpy="0 0 0"/>
</robot>
