<?xml version="1.0"?>
<!-- Fixed joints in the middle of chains, massive fixed links, rpy origins everywhere,
     an oblique axis and a rotated inertial frame. -->
<robot name="fixed_mid_chain">
  <link name="pelvis">
    <inertial>
      <origin xyz="0.01 -0.02 0.03" rpy="0.1 0.2 0.3"/>
      <mass value="5"/>
      <inertia ixx="0.05" ixy="0.001" ixz="-0.002" iyy="0.06" iyz="0.003" izz="0.04"/>
    </inertial>
  </link>
  <link name="a">
    <inertial>
      <origin xyz="0 0 -0.1"/>
      <mass value="1.5"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.005"/>
    </inertial>
  </link>
  <link name="b_bracket">
    <inertial>
      <origin xyz="0.02 0 -0.05" rpy="0 0.4 0"/>
      <mass value="0.7"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <link name="b">
    <inertial>
      <origin xyz="0 0.01 -0.15"/>
      <mass value="2"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.004"/>
    </inertial>
  </link>
  <link name="c">
    <inertial>
      <origin xyz="0.05 0 -0.1"/>
      <mass value="1"/>
      <inertia ixx="0.005" ixy="0" ixz="0" iyy="0.006" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <link name="d_sensor">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <link name="e_tool"/>
  <link name="g">
    <inertial>
      <origin xyz="0 0.1 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.003" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.003"/>
    </inertial>
  </link>
  <joint name="j1" type="revolute">
    <origin xyz="0.0 -0.08 -0.05" rpy="0.3 -0.2 0.5"/>
    <parent link="pelvis"/>
    <child link="a"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="100" velocity="5"/>
  </joint>
  <joint name="f1" type="fixed">
    <origin xyz="0.01 0.02 -0.2" rpy="-0.4 0.1 0.2"/>
    <parent link="a"/>
    <child link="b_bracket"/>
  </joint>
  <joint name="f1b" type="fixed">
    <origin xyz="0 0 -0.05" rpy="0 0 1.0"/>
    <parent link="b_bracket"/>
    <child link="b"/>
  </joint>
  <joint name="j2" type="revolute">
    <origin xyz="0.02 0 -0.3" rpy="0.1 0.1 -0.3"/>
    <parent link="b"/>
    <child link="c"/>
    <axis xyz="0.3 0.9 -0.2"/>
    <limit lower="-1.5" upper="1.5" effort="100" velocity="5"/>
  </joint>
  <joint name="f2" type="fixed">
    <origin xyz="0.1 0 -0.2" rpy="0 0.5 0"/>
    <parent link="c"/>
    <child link="d_sensor"/>
  </joint>
  <joint name="f3" type="fixed">
    <origin xyz="0 0.03 -0.04" rpy="1.2 0 -0.7"/>
    <parent link="d_sensor"/>
    <child link="e_tool"/>
  </joint>
  <joint name="j3" type="revolute">
    <origin xyz="0 0.05 -0.1" rpy="0 0 0.8"/>
    <parent link="b"/>
    <child link="g"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="50" velocity="3"/>
  </joint>
</robot>
