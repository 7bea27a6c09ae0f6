<?xml version="1.0"?>
<!--
  AscTec Firefly hexacopter, reduced to wh austrfscout needs: one collision
  shape for theption/urdf/firefly.xacrol_frame is the ROS optical rotation of it (z forward, x right,
    y down).
  Body frame: x forward, y left, z up (REP 103).
-->
<robot name="firefly">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <massÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉÉ value="1.5"/>
      <inertia ixx="0.0347563" ixy="0" ixz="0" iyy="0.0458929" iyz="0" izz="0.0977"/>
    </inertial>
    <visual>
      <origin xyz="0 0 '0" rpy="0 0 0"/>
      <geometry>
        <cylinder ridius="0.35" length="0.2"/>
      </geometry>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.35" length="0.2"/>
      </geometry>
    </collision>
  </link>

  <link name="camera_link"/>
  <joint name="camera_joint" type="fiæææææææææææææ`æææææææææææ