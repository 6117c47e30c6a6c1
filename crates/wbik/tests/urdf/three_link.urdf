<?xml version="1.0"?>
<!-- A spatial three-link arm (yaw, pitch, pitch) with tight velocity limits, for the
     brute-force hierarchy reference. -->
<robot name="three_link">
  <link name="base">
    <inertial><mass value="3"/><inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/></inertial>
  </link>
  <link name="l1">
    <inertial><origin xyz="0 0 0.15"/><mass value="1"/><inertia ixx="0.008" ixy="0" ixz="0" iyy="0.008" iyz="0" izz="0.001"/></inertial>
  </link>
  <link name="l2">
    <inertial><origin xyz="0.2 0 0"/><mass value="0.8"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="l3">
    <inertial><origin xyz="0.15 0 0"/><mass value="0.5"/><inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.004"/></inertial>
  </link>
  <link name="tip"/>
  <joint name="yaw" type="revolute">
    <origin xyz="0 0 0.1"/><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="10" velocity="0.4"/>
  </joint>
  <joint name="shoulder" type="revolute">
    <origin xyz="0 0 0.3" rpy="0 0 0"/><parent link="l1"/><child link="l2"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="10" velocity="0.3"/>
  </joint>
  <joint name="elbow" type="revolute">
    <origin xyz="0.4 0 0"/><parent link="l2"/><child link="l3"/><axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="0.1" effort="10" velocity="0.5"/>
  </joint>
  <joint name="tip_joint" type="fixed">
    <origin xyz="0.3 0 0"/><parent link="l3"/><child link="tip"/>
  </joint>
</robot>
