<?xml version="1.0"?>
<!-- Differential drive with a passive castor (swivel turned 0.5 rad at zero, wheel 3 cm
     behind the swivel axis) and a ball castor fixed to the base. wmr-urdf test fixture. -->
<robot name="Castor-Bot 2">
  <link name="base_link"/>
  <link name="left_wheel"><collision><geometry><cylinder radius="0.1" length="0.04"/></geometry></collision></link>
  <link name="right_wheel"><collision><geometry><cylinder radius="0.1" length="0.04"/></geometry></collision></link>
  <link name="swivel_link"/>
  <link name="caster_wheel"><collision><geometry><sphere radius="0.03"/></geometry></collision></link>
  <link name="front_ball"><collision><geometry><sphere radius="0.02"/></geometry></collision></link>
  <joint name="left_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="left_wheel"/>
    <origin xyz="0 0.2 0.1" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="right_wheel"/>
    <origin xyz="0 -0.2 0.1" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="caster_swivel" type="continuous">
    <parent link="base_link"/><child link="swivel_link"/>
    <origin xyz="-0.3 0 0.05" rpy="0 0 0.5"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="caster_wheel_joint" type="continuous">
    <parent link="swivel_link"/><child link="caster_wheel"/>
    <origin xyz="-0.03 0 -0.02" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="front_ball_joint" type="fixed">
    <parent link="base_link"/><child link="front_ball"/>
    <origin xyz="0.3 0 0.02"/>
  </joint>
  <ros2_control name="base" type="system">
    <joint name="left_wheel_joint"><command_interface name="velocity"/><state_interface name="velocity"/></joint>
    <joint name="right_wheel_joint"><command_interface name="velocity"/><state_interface name="velocity"/></joint>
  </ros2_control>
</robot>
