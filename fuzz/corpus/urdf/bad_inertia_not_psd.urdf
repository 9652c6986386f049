<?xml version="1.0"?>
<!-- Inertia of link shin has a negative eigenvalue (ixx = iyy = izz = 1, ixy = 2). -->
<robot name="bad">
  <link name="base"/>
  <link name="shin"><inertial><mass value="1"/><inertia ixx="1" ixy="2" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <joint name="knee" type="revolute"><parent link="base"/><child link="shin"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="10" velocity="5"/></joint>
</robot>
