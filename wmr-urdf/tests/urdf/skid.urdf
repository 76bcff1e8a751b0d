<?xml version="1.0"?>
<!-- Four-wheel skid steer; the wheels hang on chassis_link, which is turned 180 degrees
     about Z (so the joints' +X is the robot's -X and their axes -Y are its +Y). -->
<robot name="skid-4">
  <link name="base_link"/>
  <link name="chassis_link"/>
  <link name="fl"><collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.12" length="0.08"/></geometry></collision></link>
  <link name="fr"><collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.12" length="0.08"/></geometry></collision></link>
  <link name="rl"><collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.12" length="0.08"/></geometry></collision></link>
  <link name="rr"><collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.12" length="0.08"/></geometry></collision></link>
  <joint name="chassis_joint" type="fixed"><parent link="base_link"/><child link="chassis_link"/><origin xyz="0 0 0.12" rpy="0 0 3.141592653589793"/></joint>
  <joint name="front_left_wheel_joint" type="continuous"><parent link="chassis_link"/><child link="fl"/><origin xyz="-0.25 -0.3 0"/><axis xyz="0 -1 0"/></joint>
  <joint name="front_right_wheel_joint" type="continuous"><parent link="chassis_link"/><child link="fr"/><origin xyz="-0.25 0.3 0"/><axis xyz="0 -1 0"/></joint>
  <joint name="rear_left_wheel_joint" type="continuous"><parent link="chassis_link"/><child link="rl"/><origin xyz="0.25 -0.3 0"/><axis xyz="0 -1 0"/></joint>
  <joint name="rear_right_wheel_joint" type="continuous"><parent link="chassis_link"/><child link="rr"/><origin xyz="0.25 0.3 0"/><axis xyz="0 -1 0"/></joint>
</robot>
