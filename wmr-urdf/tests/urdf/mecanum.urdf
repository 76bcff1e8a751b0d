<?xml version="1.0"?>
<!-- Four mecanum wheels (URDF cannot say so but by name), the front pair on a rocker
     (a passive revolute joint about X). Test fixture. -->
<robot name="holo">
  <link name="base_link"/>
  <link name="front_rocker"/>
  <link name="fl_mecanum_link"><collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.05" length="0.04"/></geometry></collision></link>
  <link name="fr_mecanum_link"><collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.05" length="0.04"/></geometry></collision></link>
  <link name="rl_mecanum_link"><collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.05" length="0.04"/></geometry></collision></link>
  <link name="rr_mecanum_link"><collision><origin rpy="1.5707963267948966 0 0"/><geometry><cylinder radius="0.05" length="0.04"/></geometry></collision></link>
  <joint name="front_rocker_joint" type="revolute"><parent link="base_link"/><child link="front_rocker"/><origin xyz="0.3 0 0.05"/><axis xyz="1 0 0"/><limit lower="-0.05" upper="0.05" effort="0" velocity="0"/></joint>
  <joint name="fl_wheel" type="continuous"><parent link="front_rocker"/><child link="fl_mecanum_link"/><origin xyz="0 0.25 0"/><axis xyz="0 1 0"/></joint>
  <joint name="fr_wheel" type="continuous"><parent link="front_rocker"/><child link="fr_mecanum_link"/><origin xyz="0 -0.25 0"/><axis xyz="0 1 0"/></joint>
  <joint name="rl_wheel" type="continuous"><parent link="base_link"/><child link="rl_mecanum_link"/><origin xyz="-0.3 0.25 0.05"/><axis xyz="0 1 0"/></joint>
  <joint name="rr_wheel" type="continuous"><parent link="base_link"/><child link="rr_mecanum_link"/><origin xyz="-0.3 -0.25 0.05"/><axis xyz="0 1 0"/></joint>
</robot>
