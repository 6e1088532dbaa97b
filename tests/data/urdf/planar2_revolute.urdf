<?xml version="1.0"?>
<!--
  A planar 2-link arm (joint axes +z, gravity in the plane) for the tests of continuous joints:
  planar2_continuous.urdf and planar2_revolute.urdf are the same robot, both joints of type
  "revolute" here (the revolute twin has limits of +-1e6 rad, so it never meets them).
  Pinocchio builds a continuous joint as RevoluteUnbounded (q = (cos, sin), nq = 2, nv = 1).
-->
<robot name="planar2_revolute">
  <link name="base_link"/>
  <link name="link1">
    <inertial>
      <origin xyz="0.25 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.04" iyz="0" izz="0.04"/>
    </inertial>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="0.2 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/>
    </inertial>
  </link>
  <link name="tool_link"/>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0.5"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e6" upper="1e6" effort="1000" velocity="100"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.5 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1e6" upper="1e6" effort="1000" velocity="100"/>
  </joint>
  <joint name="tool" type="fixed">
    <parent link="link2"/>
    <child link="tool_link"/>
    <origin xyz="0.4 0 0"/>
  </joint>
</robot>
