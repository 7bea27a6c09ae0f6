<?xml version="1.0"?>
<!--
  AscTec Firefly hexacopter, reduced to what surfscout needs: one collision
  shape for the whole vehicle and the depth camera mount.

  Sizes (source: Ascending Technologies' Firefly datasheet, 605 x 665 x 165 mm
  frame with rotors; mass and inertia from ethz-asl/rotors_simulator
  rotors_description/urdf/firefly.xacro, arm length 0.215 m, rotor radius
  0.1 m, mass 1.5 kg):
  - collision: a cylinder of radius 0.35 m and length 0.2 m about the body
    origin. The rotor tips lie within 0.3325 m of the centre (half of 665 mm),
    the frame is 0.165 m tall; the cylinder adds 1.75 cm around and 1.75 cm
    above and below. A safety margin is added by the collision checker, not
    here.
  - camera_link: 0.15 m forward and 0.05 m below the body origin, no tilt;
    camera_optical_frame is the ROS optical rotation of it (z forward, x right,
    y down).
  Body frame: x forward, y left, z up (REP 103).
-->
<robot name="firefly">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.0347563" ixy="0" ixz="0" iyy="0.0458929" iyz="0" izz="0.0977"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <cylinder radius="0.35" length="0.2"/>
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
  <joint name="camera_joint" type="fixed">
    <parent link="base_link"/>
    <child link="camera_link"/>
    <origin xyz="0.15 0 -0.05" rpy="0 0 0"/>
  </joint>

  <link name="camera_optical_frame"/>
  <joint name="camera_optical_joint" type="fixed">
    <parent link="camera_link"/>
    <child link="camera_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>
</robot>
