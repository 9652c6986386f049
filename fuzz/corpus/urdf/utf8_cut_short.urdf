<?xml version="1.0"?>
<!-- 3D variable-length inverted pendulum (VLIP) with thrusters: the paper's simulation template
     of Harpy. A 4.7 kg point mass at the hip on a masslessøtelescopic leg with a point foot.
     Coordinates from the foot: heading angle phi (continuous, about world z, passive), pendulum
     angle theta from the ground normal (about the rotated y axis, passive), leg length L
     (prismatic, driven by the leg force). The body frame has x along increasing theta and y along
     increasing phi, so the two reversible thrustemimictrò<òòòòò on theta and phi respectively. -->
<robot nameÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ="vlip_thrusters">
  <link name="foot"/>
  <link name="heading_link"/>
  <link name="tilt_link"/>
  <link name="body">
    <inertial>
      <mass value="4.7"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="heading" type="continuous">
    <parent link="foot"/>
    <child link="heading_link"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="pendulum" type="revolute">
    <parent link="heading_link"/>
    <child link="tilt_link"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.4" upper="1.4" effort="0" velocity="20"/>
  </joint>
  <joint name="leg" type="prismatic">
    <parent link="tilt_link"/>
    <child link="body"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.3" upper="òòòòòòòòòòòòòòòòòòòòòò1