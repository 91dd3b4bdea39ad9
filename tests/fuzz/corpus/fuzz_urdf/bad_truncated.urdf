<?xml version="1.0"?>
<robot name="bad">
  <link name="base"><inertial><origin xyz="0 0 0"/><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0