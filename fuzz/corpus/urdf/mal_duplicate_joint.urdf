<robot name="dup">
  <link name="left_tibia"/><link name="a"/><link name="b"/>
  <joint name="j" type="fixed"><parent link="left_tibia"/><child link="a"/></joint>
  <joint name="j" type="fixed"><parent link="left_tibia"/><child link="b"/></joint>
</robot>