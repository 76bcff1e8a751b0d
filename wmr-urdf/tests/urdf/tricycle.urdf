<?xml version="1.0"?>
<!-- Tricycle: passive rear wheels, a front wheel steered by a revolute joint with limits
     whose frame is turned upside down (its axis points down) and driven. Test fixture. -->
<robot name="tricycle">
  <link name="base_link"/>
  <link name="rear_left"><collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.15" length="0.05"/></geometry></collision></link>
  <link name="rear_right"><collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.15" length="0.05"/></geometry></collision></link>
  <link name="steer_link"/>
  <link name="front_wheel"><collision><geometry><cylinder radius="0.15" length="0.05"/></geometry></collision></link>
  <joint name="rear_left_joint" type="continuous">
    <parent link="base_link"/><child link="rear_left"/>
    <origin xyz="0 0.4 0.15"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="rear_right_joint" type="continuous">
    <parent link="base_link"/><child link="rear_right"/>
    <origin xyz="0 -0.4 0.15"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="steer_joint" type="revolute">
    <parent link="base_link"/><child link="steer_link"/>
    <origin xyz="1.2 0 0.15" rpy="3.141592653589793 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-0.6" upper="0.9" effort="10" velocity="1"/>
  </joint>
  <joint name="front_wheel_joint" type="continuous">
    <parent link="steer_link"/><child link="front_wheel"/>
    <origin rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <ros2_control name="trike" type="system">
    <joint name="steer_joint"><command_interface name="position"/><state_interface name="position"/></joint>
    <joint name="front_wheel_joint"><command_interface name="velocity"/><state_interface name="velocity"/></joint>
  </ros2_control>
</robot>
