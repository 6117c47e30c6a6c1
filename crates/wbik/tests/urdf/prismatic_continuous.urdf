<?xml version="1.0"?>
<!-- Prismatic joints (one with an unnormalised oblique axis), a continuous wheel and a
     telescoping arm on a floating base. -->
<robot name="prismatic_continuous">
  <link name="chassis">
    <inertial>
      <origin xyz="0 0 0.1"/>
      <mass value="10"/>
      <inertia ixx="0.2" ixy="0" ixz="0" iyy="0.3" iyz="0" izz="0.4"/>
    </inertial>
  </link>
  <link name="carriage">
    <inertial>
      <origin xyz="0 0 0.02"/>
      <mass value="2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <link name="wheel">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.008" iyz="0" izz="0.004"/>
    </inertial>
  </link>
  <link name="arm">
    <inertial>
      <origin xyz="0 0 0.2" rpy="0.2 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <link name="telescope">
    <inertial>
      <origin xyz="0 0 0.1"/>
      <mass value="0.5"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.0002"/>
    </inertial>
  </link>
  <link name="gripper_point"/>
  <joint name="slide" type="prismatic">
    <origin xyz="0.1 0 0.2" rpy="0 0 0.3"/>
    <parent link="chassis"/>
    <child link="carriage"/>
    <axis xyz="1 1 0"/>
    <limit lower="-0.5" upper="0.5" effort="200" velocity="0.5"/>
  </joint>
  <joint name="wheel_spin" type="continuous">
    <origin xyz="0 0.15 0" rpy="0 0 0"/>
    <parent link="chassis"/>
    <child link="wheel"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="arm_lift" type="revolute">
    <origin xyz="0 0 0.05" rpy="0.2 -0.3 0.1"/>
    <parent link="carriage"/>
    <child link="arm"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1.2" effort="40" velocity="2"/>
  </joint>
  <joint name="extend" type="prismatic">
    <origin xyz="0 0 0.4" rpy="0 0.2 0"/>
    <parent link="arm"/>
    <child link="telescope"/>
    <axis xyz="0 0 -1"/>
    <limit lower="-0.3" upper="0.0" effort="50" velocity="0.3"/>
  </joint>
  <joint name="grip_fixed" type="fixed">
    <origin xyz="0 0 0.25" rpy="0 0 1.57"/>
    <parent link="telescope"/>
    <child link="gripper_point"/>
  </joint>
</robot>
