<?xml version="1.0"?>
<!--
  2-DOF planar PUMA 560 of Baptista & Sa da Costa, Section 5 / Figure 3.
  Links 2 and 3 of the Unimation PUMA 560: m1 = 15.91 kg, m2 = 11.36 kg, l1 = l2 = 0.432 m (paper).
  Mass distribution (reconstruction; see the docs page "The paper's experiment"): uniform slender rods,
  centre of mass at l/2 on the link axis, Izz = m l^2/12 about the centre of mass.
  Both joints rotate about world +z; the arm moves in the vertical x-y plane (gravity along -y is
  set by the experiment, not by this file). Frame "tool" is at the tip of link 2.
  The paper's arm is frictionless (its eq. 1 has no friction term): no joint declares a
  <dynamics> element, so the URDF's damping and friction are 0 and robot.urdf_dynamics: apply
  adds nothing to the plant.
-->
<robot name="puma560_planar">
  <material name="base_grey"><color rgba="0.35 0.35 0.38 1"/></material>
  <material name="joint_grey"><color rgba="0.2 0.2 0.22 1"/></material>
  <material name="link1_orange"><color rgba="0.95 0.55 0.1 1"/></material>
  <material name="link2_blue"><color rgba="0.15 0.45 0.85 1"/></material>
  <material name="tool_red"><color rgba="0.85 0.1 0.1 1"/></material>

  <link name="base_link">
    <visual>
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <geometry><box size="0.16 0.16 0.06"/></geometry>
      <material name="base_grey"/>
    </visual>
  </link>
  <link name="link1">
    <inertial>
      <!-- uniform slender rod: centre of mass at l/2 on the link's x axis, I = m l^2 / 12 -->
      <origin xyz="0.216 0 0" rpy="0 0 0"/>
      <mass value="15.91"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.24743232" iyz="0" izz="0.24743232"/>
    </inertial>
    <visual>
      <origin xyz="0.216 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.03" length="0.432"/></geometry>
      <material name="link1_orange"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.1"/></geometry>
      <material name="joint_grey"/>
    </visual>
  </link>
  <link name="link2">
    <inertial>
      <!-- uniform slender rod: centre of mass at l/2 on the link's x axis, I = m l^2 / 12 -->
      <origin xyz="0.216 0 0" rpy="0 0 0"/>
      <mass value="11.36"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.17667072" iyz="0" izz="0.17667072"/>
    </inertial>
    <visual>
      <origin xyz="0.216 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.03" length="0.432"/></geometry>
      <material name="link2_blue"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.1"/></geometry>
      <material name="joint_grey"/>
    </visual>
  </link>
  <link name="tool">
    <visual>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="tool_red"/>
    </visual>
  </link>

  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159265" upper="3.14159265" effort="400" velocity="5"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.432 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159265" upper="3.14159265" effort="200" velocity="5"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="link2"/>
    <child link="tool"/>
    <origin xyz="0.432 0 0" rpy="0 0 0"/>
  </joint>
</robot>
