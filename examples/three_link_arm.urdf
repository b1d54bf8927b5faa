<?xml version="1.0"?>
<!-- A planar three-link arm in a vertical plane (joints about y), written as a user would: no
     transmissions (actuators are added, with the effort limits below), a gripper finger joint (fixed
     at 0 by the loader) and simple visuals. Masses 3, 2, 1 kg at the link centres. -->
<robot name="three_link_arm">
  <link name="base"><visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual></link>
  <link name="upper_arm">
    <inertial><origin xyz="0 0 0.2"/><mass value="3.0"/><inertia ixx="0.04" iyy="0.04" izz="0.0075" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.2"/><geometry><cylinder radius="0.03" length="0.4"/></geometry></visual>
    <collision><origin xyz="0 0 0.2"/><geometry><cylinder radius="0.03" length="0.4"/></geometry></collision>
  </link>
  <joint name="upper_arm_joint" type="revolute"><parent link="base"/><child link="upper_arm"/><origin xyz="0 0 0.05"/><axis xyz="0 1 0"/><limit lower="-3.14" upper="3.14" effort="120" velocity="3"/></joint>
  <link name="forearm">
    <inertial><origin xyz="0 0 0.15"/><mass value="2.0"/><inertia ixx="0.015" iyy="0.015" izz="0.005" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.15"/><geometry><cylinder radius="0.03" length="0.3"/></geometry></visual>
    <collision><origin xyz="0 0 0.15"/><geometry><cylinder radius="0.03" length="0.3"/></geometry></collision>
  </link>
  <joint name="forearm_joint" type="revolute"><parent link="upper_arm"/><child link="forearm"/><origin xyz="0 0 0.4"/><axis xyz="0 1 0"/><limit lower="-3.14" upper="3.14" effort="60" velocity="3"/></joint>
  <link name="hand">
    <inertial><origin xyz="0 0 0.1"/><mass value="1.0"/><inertia ixx="0.00333333" iyy="0.00333333" izz="0.0025" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.03" length="0.2"/></geometry></visual>
    <collision><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.03" length="0.2"/></geometry></collision>
  </link>
  <joint name="hand_joint" type="revolute"><parent link="forearm"/><child link="hand"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="-3.14" upper="3.14" effort="20" velocity="3"/></joint>
  <link name="finger"><inertial><mass value="0.05"/><inertia ixx="1e-5" iyy="1e-5" izz="1e-5" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="finger_joint" type="prismatic"><parent link="hand"/><child link="finger"/><origin xyz="0 0 0.2"/><axis xyz="1 0 0"/><limit lower="0" upper="0.04" effort="5" velocity="0.1"/></joint>
</robot>
