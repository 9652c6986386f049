<robot name="huge">
  <link name="left_tibia"><inertial><mass value="1e308"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="cap"><inertial><origin xyz="0 0 1"/><mass value="1e308"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <joint name="fix" type="fixed"><parent link="left_tibia"/><child link="cap"/><origin xyz="1e308 0 0"/></joint>
</robot>