<?xml version="1.0"?>
<!-- A planar base joint from a massless root link: removed, with a warning (urdf_import.hpp). -->
<robot name="bad">
  <link name="base"/>
  <link name="shin"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.001"/></inertial></link>
  <joint name="slide" type="planar"><parent link="base"/><child link="shin"/><axis xyz="0 0 1"/><limit effort="0" velocity="1"/></joint>
</robot>
