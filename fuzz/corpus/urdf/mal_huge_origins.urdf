<robot name="far">
  <link name="left_tibia"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="b"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <link name="c"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <joint name="j1" type="fixed"><parent link="left_tibia"/><child link="b"/><origin xyz="1.7e308 0 0"/></joint>
  <joint name="j2" type="revolute"><parent link="b"/><child link="c"/><origin xyz="1.7e308 0 0" rpy="1e300 0 0"/><axis xyz="1e300 1e300 0"/><limit effort="1" velocity="1"/></joint>
</robot>