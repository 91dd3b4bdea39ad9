<robot name="r">
  <link name="world"/>
  <joint name="mount" type="fixed"><parent link="world"/><child link="cup"/><origin xyz="0 0 1"/></joint>
  <link name="cup">
    <inertial><mass value="0.2"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
    <visual><geometry><mesh filename="meshes/cup.obj" scale="1 1 1"/></geometry>
      <material name="c"><color rgba="0.2 0.4 0.8 1"/></material></visual>
    <collision><geometry><mesh filename="meshes/wrist_3.obj"/></geometry></collision>
  </link>
</robot>
