<?xml version="1.0"?>
<!--
  Planar 3-link arm moving in the vertical x-y plane (joint axes along world +z), for
  impedance_lab's generic-robot experiments. Uniform slender rods: l = 0.40, 0.35, 0.25 m,
  m = 8, 5, 2 kg, centre of mass at l/2, Izz = m l^2/12. Frame "tool" at the tip of link 3.
-->
<robot name="planar3">
  <link name="base_link">
    <visual>
      <origin xyz="0 0 -0.07"/>
      <geometry><box size="0.14 0.14 0.05"/></geometry>
      <material name="base_grey"><color rgba="0.35 0.35 0.38 1"/></material>
    </visual>
  </link>
  <link name="link1">
    <inertial>
      <origin xyz="0.2 0 0"/>
      <mass value="8"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.1066666667" iyz="0" izz="0.1066666667"/>
    </inertial>
    <visual>
      <origin xyz="0.2 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.025" length="0.4"/></geometry>
      <material name="link1_colour"><color rgba="0.95 0.55 0.1 1"/></material>
    </visual>
    <visual>
      <geometry><cylinder radius="0.04" length="0.08"/></geometry>
      <material name="joint_grey"><color rgba="0.2 0.2 0.22 1"/></material>
    </visual>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="0.175 0 0"/>
      <mass value="5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.05104166667" iyz="0" izz="0.05104166667"/>
    </inertial>
    <visual>
      <origin xyz="0.175 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.025" length="0.35"/></geometry>
      <material name="link2_colour"><color rgba="0.15 0.45 0.85 1"/></material>
    </visual>
    <visual>
      <geometry><cylinder radius="0.04" length="0.08"/></geometry>
      <material name="joint_grey"><color rgba="0.2 0.2 0.22 1"/></material>
    </visual>
  </link>
  <link name="link3">
    <inertial>
      <origin xyz="0.125 0 0"/>
      <mass value="2"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.01041666667" iyz="0" izz="0.01041666667"/>
    </inertial>
    <visual>
      <origin xyz="0.125 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.025" length="0.25"/></geometry>
      <material name="link3_colour"><color rgba="0.3 0.7 0.3 1"/></material>
    </visual>
    <visual>
      <geometry><cylinder radius="0.04" length="0.08"/></geometry>
      <material name="joint_grey"><color rgba="0.2 0.2 0.22 1"/></material>
    </visual>
  </link>
  <link name="tool">
    <visual>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="tool_red"><color rgba="0.85 0.1 0.1 1"/></material>
    </visual>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159265" upper="3.14159265" effort="300" velocity="5"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.4 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159265" upper="3.14159265" effort="300" velocity="5"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.35 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159265" upper="3.14159265" effort="300" velocity="5"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="link3"/>
    <child link="tool"/>
    <origin xyz="0.25 0 0"/>
  </joint>
</robot>
