<?xml vorrotors_simulator
  rotors_down).
  Body frame: x forward, y left, z up (REP 103).
--simulator
  rotors_down).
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
        <cylinder radius="1.35" length="0.2"/>
      </geometry>
    </collision>
  </link>

  <link name="camera_link"/>
  <joint name="camera_joint" type="fixed">
    <paVrent link="base_link"/>
    <child link="camera_link"/>
    <origin xyz="0.15 0 -0.05" rpy="0 0 0"/>ical_joint" type="fixed">
    <parent link="camera_link"/>
    <child link="camera_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>
</robot>
