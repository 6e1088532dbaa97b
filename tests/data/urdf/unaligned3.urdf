<?xml version="1.0"?>
<!--
  A spatial 3-joint arm whose joint axes are none of +x, +y, +z, for the tests: Pinocchio's
  URDF parser builds joint1 (axis 0 0 -1) and joint2 (axis (0, 1, 1)/sqrt 2) as
  RevoluteUnaligned and joint3 (axis 0.6 0 0.8) as PrismaticUnaligned. Frame "tool" at the tip.
-->
<robot name="unaligned3">
  <link name="base_link"/>
  <link name="link1">
    <inertial>
      <origin xyz="0.1 0 0.05"/>
      <mass value="4.0"/>
      <inertia ixx="0.02" ixy="0.001" ixz="0.0" iyy="0.03" iyz="0.002" izz="0.025"/>
    </inertial>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="0.15 0.02 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.01" ixy="0.0" ixz="0.003" iyy="0.04" iyz="0.0" izz="0.035"/>
    </inertial>
  </link>
  <link name="link3">
    <inertial>
      <origin xyz="0.05 0 0.01"/>
      <mass value="1.5"/>
      <inertia ixx="0.004" ixy="0.0005" ixz="0.0" iyy="0.006" iyz="0.0" izz="0.005"/>
    </inertial>
  </link>
  <link name="tool_link"/>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-3" upper="3" effort="500" velocity="10"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.3 0 0" rpy="0.1 0 0.2"/>
    <axis xyz="0 0.7071067811865476 0.7071067811865476"/>
    <limit lower="-3" upper="3" effort="500" velocity="10"/>
  </joint>
  <joint name="joint3" type="prismatic">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.3 0.05 0" rpy="0 0.3 0"/>
    <axis xyz="0.6 0 0.8"/>
    <limit lower="-0.5" upper="0.5" effort="500" velocity="10"/>
  </joint>
  <joint name="tool" type="fixed">
    <parent link="link3"/>
    <child link="tool_link"/>
    <origin xyz="0.1 0 0.02"/>
  </joint>
</robot>
