<?xml version="1.0"?>
<!--
  A 1-DOF slider for the closed-form stability test (tests/test_stability_slider.py): one
  prismatic joint along world +x carrying a point-like body of mass 1.0 kg, the tool frame at
  the joint's origin, so the tool's x [m] is the joint coordinate q. The joint has no
  <dynamics> (no damping, no friction) and limits of +-1e3 m (never met).
-->
<robot name="slider1">
  <link name="base_link"/>
  <link name="carriage">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <link name="tool_link"/>
  <joint name="slide" type="prismatic">
    <parent link="base_link"/>
    <child link="carriage"/>
    <origin xyz="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1000" upper="1000" effort="100000" velocity="1000"/>
  </joint>
  <joint name="tool" type="fixed">
    <parent link="carriage"/>
    <child link="tool_link"/>
    <origin xyz="0 0 0"/>
  </joint>
</robot>
