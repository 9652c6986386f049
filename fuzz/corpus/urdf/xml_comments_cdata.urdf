<?xml version="1.0"?>
<!-- comment <robot> -->
<robot name="c"><![CDATA[ <link name="x"/> ]]><link name="left_tibia"/><!-- --></robot>