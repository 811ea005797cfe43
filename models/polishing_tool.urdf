<?xml version="1.0"?>
<!--
  Polishing tool: a six-axis force/torque sensor (in the manner of the JR3 the
  thesis used, sec. 8.3) carrying a spindle and a compliant polishing pad.

  Frames
    ft_sensor  the body frame: the sensor's sensing frame, on the arm's flange
               face. It is welded to puma::link6 (see the *.dmd.yaml files) at
               z6 = 0.05625 m with axes parallel to {6}.
    tool       the operational point: the centre of the pad's face, z along
               the tool axis pointing out of the pad (into the surface it
               presses), 0.155 m beyond the sensing frame.

  Assumed values (no source gives them): sensor disc 0.09 m x 0.035 m, spindle
  0.06 m x 0.09 m, pad an ellipsoid of semi-axes 0.045, 0.045, 0.015 m; total
  mass 0.9 kg. The pad is compliant-hydroelastic (foam-like modulus 5e5 Pa);
  under point contact its stiffness is 5000 N/m (a foam pad that gives 2 mm
  at 10 N; assumed). Everything else is visual only.
-->
<robot name="polishing_tool" xmlns:drake="http://drake.mit.edu">
  <material name="sensor_black"><color rgba="0.12 0.12 0.14 1"/></material>
  <material name="spindle_metal"><color rgba="0.70 0.72 0.75 1"/></material>
  <material name="pad_blue"><color rgba="0.20 0.45 0.85 1"/></material>

  <link name="ft_sensor">
    <inertial>
      <!-- 0.3 kg sensor at z = 0.0175 and 0.6 kg spindle + pad at z = 0.11 -->
      <origin xyz="0 0 0.0792" rpy="0 0 0"/>
      <mass value="0.9"/>
      <inertia ixx="2.4e-3" iyy="2.4e-3" izz="4.5e-4" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0175" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.035"/></geometry>
      <material name="sensor_black"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.09"/></geometry>
      <material name="spindle_metal"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.14" rpy="0 0 0"/>
      <geometry><drake:ellipsoid a="0.045" b="0.045" c="0.015"/></geometry>
      <material name="pad_blue"/>
    </visual>
    <collision name="pad">
      <origin xyz="0 0 0.14" rpy="0 0 0"/>
      <geometry><drake:ellipsoid a="0.045" b="0.045" c="0.015"/></geometry>
      <drake:proximity_properties>
        <drake:compliant_hydroelastic/>
        <drake:hydroelastic_modulus value="5.0e5"/>
        <drake:point_contact_stiffness value="5000.0"/>
        <drake:mesh_resolution_hint value="0.015"/>
        <drake:hunt_crossley_dissipation value="5.0"/>
        <drake:relaxation_time value="0.1"/>
        <drake:mu_dynamic value="0.3"/>
        <drake:mu_static value="0.3"/>
      </drake:proximity_properties>
    </collision>
  </link>

  <frame name="tool" link="ft_sensor" xyz="0 0 0.155" rpy="0 0 0"/>
</robot>
