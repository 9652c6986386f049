<?xml version="1.0"?>
<!-- A user's own robot for the loader tests: a two-link planar leg (like a 2-link arm) rooted at
     its base, with a point-mass payload on a rotated fixed joint, a massless foot-tip marker on a
     fixed joint and a thruster on the payload. The stance link (shank or foot_tip) is not the
     URDF root, so the loader has to re-root the tree. -->
<robot name="arm_leg">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0.1"/>
      <mass value="2.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <link name="thigh">
    <inertial>
      <origin xyz="0 0 -0.2" rpy="0.1 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.002"/>
    </inertial>
  </link>
  <link name="shank">
    <inertial>
      <origin xyz="0 0 -0.25"/>
      <mass value="1.0"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <link name="payload">
    <inertial>
      <origin xyz="0.05 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="foot_tip"/>
  <joint name="hip" type="revolute">
    <parent link="base"/>
    <child link="thigh"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="10"/>
  </joint>
  <joint name="knee" type="revolute">
    <parent link="thigh"/>
    <child link="shank"/>
    <origin xyz="0 0 -0.4"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.5" effort="50" velocity="10"/>
  </joint>
  <joint name="payload_mount" type="fixed">
    <parent link="base"/>
    <child link="payload"/>
    <origin xyz="0.1 0 0.05" rpy="0 0.3 0"/>
  </joint>
  <joint name="tip" type="fixed">
    <parent link="shank"/>
    <child link="foot_tip"/>
    <origin xyz="0 0 -0.5"/>
  </joint>
  <thruster name="payload_thruster" link="payload" max_thrust="20">
    <axis xyz="1 0 0"/>
  </thruster>
</robot>
