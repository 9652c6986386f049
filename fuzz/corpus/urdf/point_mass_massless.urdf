<?xml version="1.0"?>
<!-- Valid: shin is a point mass (zero inertia), base and marker are massless (no inertial / zero inertial). -->
<robot name="bad">
  <link name="base"/>
  <link name="shin"><inertial><origin xyz="0 0 -0.3"/><mass value="2.5"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <link name="marker"><inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
  <joint name="knee" type="revolute"><parent link="base"/><child link="shin"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="10" velocity="5"/></joint>
  <joint name="marker_mount" type="fixed"><parent link="base"/><child link="marker"/><origin xyz="0 0 0.2"/></joint>
</robot>
