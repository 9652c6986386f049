<?xml version="1.0"?>
<!-- Three-link planar biped of Grizzle, Abba and Plestan (IEEE TAC 2001): point masses, leg
     length r = 1 m, leg mass m = 5 kg at r/2, hip mass M_H = 15 kg, torso mass M_T = 10 kg at
     l = 0.5 m above the hip, point feet. The two actuators act between the torso and each leg
     (equivalent, by a constant change of input coordinates, to the paper's stance-torso and
     stance-swing actuators). A reversible thruster on the torso pushes along the torso x axis. -->
<robot name="three_link_biped">
  <link name="torso">
    <inertial>
      <origin xyz="0 0 0.5"/>
      <mass value="10.0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="hip">
    <inertial>
      <mass value="15.0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="left_leg">
    <inertial>
      <origin xyz="0 0 -0.5"/>
      <mass value="5.0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="right_leg">
    <inertial>
      <origin xyz="0 0 -0.5"/>
      <mass value="5.0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="hip_mass" type="fixed">
    <parent link="torso"/>
    <child link="hip"/>
  </joint>
  <joint name="left_hip" type="revolute">
    <parent link="torso"/>
    <child link="left_leg"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="2.6" effort="150" velocity="10"/>
  </joint>
  <joint name="right_hip" type="revolute">
    <parent link="torso"/>
    <child link="right_leg"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="2.6" effort="150" velocity="10"/>
  </joint>
  <thruster name="torso_thruster" link="torso" max_thrust="120" reversible="true">
    <origin xyz="0 0 0.5"/>
    <axis xyz="1 0 0"/>
  </thruster>
</robot>
