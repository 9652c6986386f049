<?xml version="1.0"?>
<!-- Non-numeric mass on link shin. -->
<robot name="bad">
  <link name="base"/>
  <link name="shin"><inertial><mass value="heavy"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.001"/></inertial></link>
  <joint name="knee" type="revolute"><parent link="base"/><child link="shin"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="10" velocity="5"/></joint>
</robot>
