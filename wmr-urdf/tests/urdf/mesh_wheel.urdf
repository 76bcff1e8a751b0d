<?xml version="1.0"?>
<!-- A wheel whose only collision is a mesh: its radius must be given. Test fixture. -->
<robot name="meshy">
  <link name="base_link"/>
  <link name="left"><collision><geometry><mesh filename="package://x/wheel.stl"/></geometry></collision></link>
  <link name="right"><collision><geometry><cylinder radius="0.1" length="0.02"/></geometry><origin rpy="1.5707963267948966 0 0"/></collision></link>
  <joint name="left_joint" type="continuous"><parent link="base_link"/><child link="left"/><origin xyz="0 0.2 0.1"/><axis xyz="0 1 0"/></joint>
  <joint name="right_joint" type="continuous"><parent link="base_link"/><child link="right"/><origin xyz="0 -0.2 0.1"/><axis xyz="0 1 0"/></joint>
</robot>
