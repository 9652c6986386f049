<robot name="chain">
  <link name="l0"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l1"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l2"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l3"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l4"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l5"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l6"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l7"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l8"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l9"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l10"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l11"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l12"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l13"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l14"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l15"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l16"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l17"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l18"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l19"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l20"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l21"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l22"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l23"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l24"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l25"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l26"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l27"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l28"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l29"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l30"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l31"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l32"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l33"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l34"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l35"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l36"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l37"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l38"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="l39"><inertial><origin xyz="0 0 0.05"/><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="j0" type="revolute"><parent link="l0"/><child link="l1"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit effort="5" velocity="1" lower="-1" upper="1"/></joint>
  <joint name="j1" type="prismatic"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit effort="5" velocity="1" lower="-1" upper="1"/></joint>
  <joint name="j2" type="continuous"><parent link="l2"/><child link="l3"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/></joint>
  <joint name="j3" type="fixed"><parent link="l3"/><child link="l4"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/></joint>
  <joint name="j4" type="revolute"><parent link="l4"/><child link="l5"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit effort="5" velocity="1" lower="-1" upper="1"/></joint>
  <joint name="j5" type="prismatic"><parent link="l5"/><child link="l6"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit effort="5" velocity="1" lower="-1" upper="1"/></joint>
  <joint name="j6" type="continuous"><parent link="l6"/><child link="l7"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/></joint>
  <joint name="j7" type="fixed"><parent link="l7"/><child link="l8"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/></joint>
  <joint name="j8" type="revolute"><parent link="l8"/><child link="l9"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit effort="5" velocity="1" lower="-1" upper="1"/></joint>
  <joint name="j9" type="prismatic"><parent link="l9"/><child link="l10"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit effort="5" velocity="1" lower="-1" upper="1"/></joint>
  <joint name="j10" type="continuous"><parent link="l10"/><child link="l11"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/></joint>
  <joint name="j11" type="fixed"><parent link="l11"/><child link="l12"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/></joint>
  <joint name="j12" type="revolute"><parent link="l12"/><child link="l13"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit effort="5" velocity="1" lower="-1" upper="1"/></joint>
  <joint name="j13" type="prismatic"><parent link="l13"/><child link="l14"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit effort="5" velocity="1" lower="-1" upper="1"/></joint>
  <joint name="j14" type="continuous"><parent link="l18"/><child link="l15"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/></joint>
  <joint name="j15" type="fixed"><parent link="l15"/><child link="l16"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/></joint>
  <joint name="j16" type="revolute"><parent link="l16"/><child link="l17"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit effort="5" velocity="1" lower="-1" upper="1"/></joint>
  <joint name="j17" type="prismatic"><parent link="l17"/><child link="l18"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit effort="5" velocity="1" lower="-1" upper="1"/></joint>
  <joint name="j18" type="continuous"><parent link="l18"/><child link="l19"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/></joint>
  <joint name="j19" type="fixed"><parent link="l19"/><child link="l20"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/></joint>
  <joint name="j20" type="revolute"><parent link="l20"/><child link="l21"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit effort="5" velocity="1" lower="-1" upper="1"/></joint>
  <joint name="j21" type="prismatic"><parent link="l21"/><child link="l22"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit effort="5" velocity="1" lower="-1" upper="1"/></joint>
  <joint name="j22" type="continuous"><parent link="l22"/><child link="l23"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/></joint>
  <joint name="j23" type="fixed"><parent link="l23"/><child link="l24"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/></joint>
  <joint name="j24" type="revolute"><parent link="l24"/><child link="l25"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit effort="5" velocity="1" lower="-1" upper="1"/></joint>
  <joint name="j25" type="prismatic"><parent link="l25"/><child link="l26"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit effort="5" velocity="1" lower="-1" upper="1"/></joint>
  <joint name="j26" type="continuous"><parent link="l26"/><child link="l27"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/></joint>
  <joint name="j27" type="fixed"><parent link="l27"/><child link="l28"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/></joint>
  <joint name="j28" type="revolute"><parent link="l28"/><child link="l29"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit effort="5" velocity="1" lower="-1" upper="1"/></joint>
  <joint name="j29" type="prismatic"><parent link="l29"/><child link="l30"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit effort="5" velocity="1" lower="-1" upper="1"/></joint>
  <joint name="j30" type="continuous"><parent link="l30"/><child link="l31"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/></joint>
  <joint name="j31" type="fixed"><parent link="l31"/><child link="l32"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/></joint>
  <joint name="j32" type="revolute"><parent link="l32"/><child link="l33"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit effort="5" velocity="1" lower="-1" upper="1"/></joint>
  <joint name="j33" type="prismatic"><parent link="l33"/><child link="l34"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit effort="5" velocity="1" lower="-1" upper="1"/></joint>
  <joint name="j34" type="continuous"><parent link="l34"/><child link="l35"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/></joint>
  <joint name="j35" type="fixed"><parent link="l35"/><child link="l36"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/></joint>
  <joint name="j36" type="revolute"><parent link="l36"/><child link="l37"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit effort="5" velocity="1" lower="-1" upper="1"/></joint>
  <joint name="j37" type="prismatic"><parent link="l37"/><child link="l38"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/><limit effort="5" velocity="1" lower="-1" upper="1"/></joint>
  <joint name="j38" type="continuous"><parent link="l38"/><child link="l39"/><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><axis xyz="0 1 0"/></joint>
  <thruster name="t" link="l20" max_thrust="10"><origin xyz="0 0 0"/><axis xyz="1 0 0"/></thruster>
</robot>