<?xml version="1.0"?>
<robot name="broken">
  <link name="base_link"/>
  <link name="wheel">
    <collision><geometry><cylinder radius="0.1" length="0.02"/></geometry>
  </link>
</robot>
