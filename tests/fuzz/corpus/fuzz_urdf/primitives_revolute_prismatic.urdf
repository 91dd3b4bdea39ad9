<?xml version="1.0"?>
<robot name="r">
  <material name="red"><color rgba="1 0 0 1"/></material>
  <link name="world"/>
  <joint name="slide" type="prismatic">
    <parent link="world"/><child link="cart"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-2" upper="2" velocity="1" effort="100"/>
  </joint>
  <link name="cart">
    <inertial><origin xyz="0 0 0"/><mass value="1"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
    <collision><geometry><box size="0.2 0.2 0.1"/></geometry></collision>
    <visual><geometry><cylinder radius="0.05" length="0.2"/></geometry><material name="red"/></visual>
  </link>
  <joint name="hinge" type="revolute">
    <parent link="cart"/><child link="arm"/>
    <origin xyz="0 0 0.05" rpy="0 1.5707963 0"/><axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" velocity="2" effort="50"/>
  </joint>
  <link name="arm">
    <inertial><origin xyz="0 0 0.1" rpy="0.1 0 0"/><mass value="0.5"/>
      <inertia ixx="0.01" ixy="0.001" ixz="0" iyy="0.01" iyz="0" izz="0.005"/></inertial>
    <collision><origin xyz="0 0 0.1"/><geometry><sphere radius="0.03"/></geometry></collision>
  </link>
</robot>
