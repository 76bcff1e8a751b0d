<?xml version="1.0"?>
<!-- Car-like robot: rear wheels driven, front wheels on revolute steering joints
     (limits +/-0.5 rad, axes up), wheelbase 1 m, track 0.6 m. Test fixture. -->
<robot name="car">
  <link name="base_link"/>
  <link name="rl"><collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.2" length="0.1"/></geometry></collision></link>
  <link name="rr"><collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.2" length="0.1"/></geometry></collision></link>
  <link name="fl_knuckle"/>
  <link name="fr_knuckle"/>
  <link name="fl"><collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.2" length="0.1"/></geometry></collision></link>
  <link name="fr"><collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.2" length="0.1"/></geometry></collision></link>
  <joint name="rear_left_wheel_joint" type="continuous"><parent link="base_link"/><child link="rl"/><origin xyz="0 0.3 0.2"/><axis xyz="0 1 0"/></joint>
  <joint name="rear_right_wheel_joint" type="continuous"><parent link="base_link"/><child link="rr"/><origin xyz="0 -0.3 0.2"/><axis xyz="0 1 0"/></joint>
  <joint name="front_left_steering_joint" type="revolute"><parent link="base_link"/><child link="fl_knuckle"/><origin xyz="1 0.3 0.2"/><axis xyz="0 0 1"/><limit lower="-0.5" upper="0.5" effort="1" velocity="1"/></joint>
  <joint name="front_right_steering_joint" type="revolute"><parent link="base_link"/><child link="fr_knuckle"/><origin xyz="1 -0.3 0.2"/><axis xyz="0 0 1"/><limit lower="-0.5" upper="0.5" effort="1" velocity="1"/></joint>
  <joint name="front_left_wheel_joint" type="continuous"><parent link="fl_knuckle"/><child link="fl"/><axis xyz="0 1 0"/></joint>
  <joint name="front_right_wheel_joint" type="continuous"><parent link="fr_knuckle"/><child link="fr"/><axis xyz="0 1 0"/></joint>
  <ros2_control name="car" type="system">
    <joint name="rear_left_wheel_joint"><command_interface name="velocity"/></joint>
    <joint name="rear_right_wheel_joint"><command_interface name="velocity"/></joint>
    <joint name="front_left_steering_joint"><command_interface name="position"/></joint>
    <joint name="front_right_steering_joint"><command_interface name="position"/></joint>
  </ros2_control>
</robot>
