<?xml version="1.0"?>
<!-- A one-joint pendulum: the arm on which forcelab.Model's calls cost least, so that
     app/python/bench/model_overhead.py measures the Python binding's own overhead on it
     (tests/bench/bench_python.cpp times the same calls in C++). -->
<robot name="one_joint">
  <link name="base_link"/>
  <joint name="j1" type="revolute">
    <parent link="base_link"/>
    <child link="l1"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="50" velocity="5"/>
  </joint>
  <link name="l1">
    <inertial>
      <origin xyz="0.25 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/>
    </inertial>
  </link>
  <joint name="sensor_mount" type="fixed">
    <parent link="l1"/>
    <child link="ft_sensor"/>
    <origin xyz="0.5 0 0" rpy="0 1.5707963 0"/>
  </joint>
  <link name="ft_sensor"/>
  <joint name="tool_mount" type="fixed">
    <parent link="ft_sensor"/>
    <child link="tool_tip"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
  </joint>
  <link name="tool_tip"/>
</robot>
