<?xml version="1.0"?>
<!-- Malformed XML: the <link> on line 5 is never closed. -->
<robot name="bad">
  <link name="base"/>
  <link name="shin">
    <inertial><mass value="1"/></inertial>
</robot>
