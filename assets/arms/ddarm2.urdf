<?xml version="1.0"?>
<!-- A CMU DD Arm II-like six-joint direct-drive arm with a Lord wrist force sensor and a
     0.57 kg end effector (Volpe & Khosla). The numbers are those of
     tests/common/ddarm_fixture.hpp; tests/app/test_urdf_loader.cpp checks they agree.
     Geometry: shoulder 0.7 m above the floor, upper arm 0.6 m, forearm 0.5 m to a spherical
     wrist, 0.1 m flange to the sensor, 0.1 m tool. At q = 0 the arm points along +x; the
     sensor z axis (approach) is link 6's x axis. Inertias are those of solid boxes (extents in
     the comments), about the centre of mass. -->
<robot name="ddarm2">
  <material name="pedestal"><color rgba="0.30 0.31 0.34 1"/></material>
  <material name="link1"><color rgba="0.85 0.33 0.10 1"/></material>
  <material name="link2"><color rgba="0.95 0.62 0.14 1"/></material>
  <material name="link3"><color rgba="0.20 0.55 0.80 1"/></material>
  <material name="link4"><color rgba="0.35 0.70 0.35 1"/></material>
  <material name="link5"><color rgba="0.60 0.40 0.75 1"/></material>
  <material name="link6"><color rgba="0.80 0.80 0.82 1"/></material>
  <material name="sensor"><color rgba="0.15 0.15 0.15 1"/></material>
  <material name="tool"><color rgba="0.75 0.72 0.60 1"/></material>
  <material name="tool_tip"><color rgba="0.90 0.15 0.15 1"/></material>
  <link name="base_link">
    <!-- fixed to the world; the pedestal is drawn only -->
    <visual>
      <origin xyz="0 0 0.215" rpy="0 0 0"/>
      <geometry><cylinder radius="0.16" length="0.43"/></geometry>
      <material name="pedestal"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.25" length="0.02"/></geometry>
      <material name="pedestal"/>
    </visual>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0.0 0.0 0.45" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="300.0" velocity="6.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="link1">
    <!-- 25.0 kg, box 0.25 x 0.25 x 0.3 m -->
    <inertial>
      <origin xyz="0.0 0.0 0.1" rpy="0 0 0"/>
      <mass value="25.0"/>
      <inertia ixx="0.3177083333333333" ixy="0" ixz="0" iyy="0.3177083333333333" iyz="0" izz="0.2604166666666667"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.25"/></geometry>
      <material name="link1"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.25" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.09" length="0.2"/></geometry>
      <material name="link1"/>
    </visual>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.0 0.0 0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="300.0" velocity="6.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="link2">
    <!-- 12.0 kg, box 0.6 x 0.12 x 0.12 m -->
    <inertial>
      <origin xyz="0.3 0.0 0.0" rpy="0 0 0"/>
      <mass value="12.0"/>
      <inertia ixx="0.028800000000000003" ixy="0" ixz="0" iyy="0.3744" iyz="0" izz="0.3744"/>
    </inertial>
    <visual>
      <origin xyz="0.3 0 0" rpy="0 0 0"/>
      <geometry><box size="0.6 0.12 0.12"/></geometry>
      <material name="link2"/>
    </visual>
    <visual>
      <origin xyz="0.6 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.07" length="0.16"/></geometry>
      <material name="link2"/>
    </visual>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.6 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="150.0" velocity="6.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="link3">
    <!-- 6.0 kg, box 0.5 x 0.1 x 0.1 m -->
    <inertial>
      <origin xyz="0.25 0.0 0.0" rpy="0 0 0"/>
      <mass value="6.0"/>
      <inertia ixx="0.010000000000000002" ixy="0" ixz="0" iyy="0.13" iyz="0" izz="0.13"/>
    </inertial>
    <visual>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <geometry><box size="0.5 0.1 0.1"/></geometry>
      <material name="link3"/>
    </visual>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.5 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="40.0" velocity="6.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="link4">
    <!-- 2.0 kg, box 0.1 x 0.08 x 0.08 m -->
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.0021333333333333334" ixy="0" ixz="0" iyy="0.0027333333333333337" iyz="0" izz="0.0027333333333333337"/>
    </inertial>
    <visual>
      <origin xyz="-0.02 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.045" length="0.1"/></geometry>
      <material name="link4"/>
    </visual>
  </link>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="40.0" velocity="6.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="link5">
    <!-- 1.5 kg, box 0.08 x 0.08 x 0.08 m -->
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.0016" ixy="0" ixz="0" iyy="0.0016" iyz="0" izz="0.0016"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
      <material name="link5"/>
    </visual>
  </link>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="40.0" velocity="6.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>
  <link name="link6">
    <!-- 1.0 kg, box 0.1 x 0.06 x 0.06 m -->
    <inertial>
      <origin xyz="0.05 0.0 0.0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.0006" ixy="0" ixz="0" iyy="0.0011333333333333334" iyz="0" izz="0.0011333333333333334"/>
    </inertial>
    <visual>
      <origin xyz="0.05 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.035" length="0.1"/></geometry>
      <material name="link6"/>
    </visual>
  </link>
  <!-- The force sensor: its frame is the sensing point; its 0.3 kg body is on the arm side
       (merged into link 6 by the loader). -->
  <joint name="sensor_joint" type="fixed">
    <parent link="link6"/>
    <child link="ft_sensor"/>
    <origin xyz="0.1 0 0" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="ft_sensor">
    <!-- 0.3 kg puck at the sensor origin; in link-6 axes a box 0.08 x 0.08 x 0.03 m -->
    <inertial>
      <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.00032" ixy="0" ixz="0" iyy="0.00018250000000000002" iyz="0" izz="0.00018250000000000002"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.03"/></geometry>
      <material name="sensor"/>
    </visual>
  </link>
  <!-- Everything beyond the sensing elements is the end effector (paper eq. 28-33). -->
  <joint name="tool_joint" type="fixed">
    <parent link="ft_sensor"/>
    <child link="tool"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tool">
    <!-- 0.57 kg, centre of mass 4.1 cm beyond the sensor, box 0.04 x 0.04 x 0.08 m -->
    <inertial>
      <origin xyz="0.0 0.0 0.041" rpy="0 0 0"/>
      <mass value="0.57"/>
      <inertia ixx="0.00037999999999999997" ixy="0" ixz="0" iyy="0.00037999999999999997" iyz="0" izz="0.00015199999999999998"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0425" rpy="0 0 0"/>
      <geometry><cylinder radius="0.012" length="0.085"/></geometry>
      <material name="tool"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.085" rpy="0 0 0"/>
      <geometry><sphere radius="0.015"/></geometry>
      <material name="tool_tip"/>
    </visual>
    <collision>
      <!-- The contact tip: its far point (0.085 + 0.015 = 0.1) is the tool point. -->
      <origin xyz="0 0 0.085" rpy="0 0 0"/>
      <geometry><sphere radius="0.015"/></geometry>
    </collision>
  </link>
  <joint name="tip_joint" type="fixed">
    <parent link="tool"/>
    <child link="tool_tip"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
  </joint>
  <link name="tool_tip">
    <!-- The tool point: massless frame at the far point of the contact sphere. -->
  </link>
</robot>
