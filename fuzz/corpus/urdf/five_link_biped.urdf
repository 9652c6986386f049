<?xml version="1.0"?>
<!-- Five-link planar biped with RABBIT parameters (Chevallereau et al., IEEE Control Systems
     Magazine 2003; Westervelt et al., Feedback Control of Dynamic Bipedal Robot Locomotion, 2007):
     torso 12 kg / 0.63 m / 1.33 kg m^2, COM 0.24 m above the hip; femur 6.8 kg / 0.4 m /
     0.47 kg m^2, COM 0.11 m below the hip; tibia 3.2 kg / 0.4 m / 0.20 kg m^2, COM 0.24 m below
     the knee. Point feet at the tibia ends. Motion in the world x-z plane, joints about +y
     (positive hip angle swings the femur backward, positive knee angle flexes the knee).
     A Harpy-like reversible thruster on the torso pushes along the torso x axis. -->
<robot name="five_link_biped">
  <link name="torso">
    <inertial>
      <origin xyz="0 0 0.24"/>
      <mass value="12.0"/>
      <inertia ixx="1.33" ixy="0" ixz="0" iyy="1.33" iyz="0" izz="1.33"/>
    </inertial>
  </link>
  <link name="left_femur">
    <inertial>
      <origin xyz="0 0 -0.11"/>
      <mass value="6.8"/>
      <inertia ixx="0.47" ixy="0" ixz="0" iyy="0.47" iyz="0" izz="0.47"/>
    </inertial>
  </link>
  <link name="left_tibia">
    <inertial>
      <origin xyz="0 0 -0.24"/>
      <mass value="3.2"/>
      <inertia ixx="0.20" ixy="0" ixz="0" iyy="0.20" iyz="0" izz="0.20"/>
    </inertial>
  </link>
  <link name="right_femur">
    <inertial>
      <origin xyz="0 0 -0.11"/>
      <mass value="6.8"/>
      <inertia ixx="0.47" ixy="0" ixz="0" iyy="0.47" iyz="0" izz="0.47"/>
    </inertial>
  </link>
  <link name="right_tibia">
    <inertial>
      <origin xyz="0 0 -0.24"/>
      <mass value="3.2"/>
      <inertia ixx="0.20" ixy="0" ixz="0" iyy="0.20" iyz="0" izz="0.20"/>
    </inertial>
  </link>
  <joint name="left_hip" type="revolute">
    <parent link="torso"/>
    <child link="left_femur"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="2.6" effort="150" velocity="10"/>
  </joint>
  <joint name="left_knee" type="revolute">
    <parent link="left_femur"/>
    <child link="left_tibia"/>
    <origin xyz="0 0 -0.4"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.2" upper="2.6" effort="150" velocity="10"/>
  </joint>
  <joint name="right_hip" type="revolute">
    <parent link="torso"/>
    <child link="right_femur"/>
    <origin xyz="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="2.6" effort="150" velocity="10"/>
  </joint>
  <joint name="right_knee" type="revolute">
    <parent link="right_femur"/>
    <child link="right_tibia"/>
    <origin xyz="0 0 -0.4"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.2" upper="2.6" effort="150" velocity="10"/>
  </joint>
  <thruster name="torso_thruster" link="torso" max_thrust="120" reversible="true">
    <origin xyz="0 0 0.3"/>
    <axis xyz="1 0 0"/>
  </thruster>
</robot>
