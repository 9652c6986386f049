<robot name="extras">
  <link name="left_tibia"><inertial><mass value="2"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="b"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="knee" type="continuous"><parent link="left_tibia"/><child link="b"/><axis xyz="0 1 0"/>
    <limit effort="10" velocity="1"/><dynamics damping="0.1"/><calibration rising="0.2"/>
    <safety_controller k_velocity="1" k_position="2" soft_lower_limit="-1" soft_upper_limit="1"/>
    <mimic joint="knee" multiplier="1" offset="0"/></joint>
  <material name="m"><color rgba="1 0 0 1"/></material>
</robot>