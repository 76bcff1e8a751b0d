<?xml version="1.0"?>
<!-- Differential drive whose wheels hang two and three links below the base, under a
     chassis turned 90 degrees, a prismatic suspension, a tilted pivot; left axle +Y,
     right axle -Y. Written for wmr-urdf's tests; geometry derived in tests/import.rs. -->
<robot name="Deep-Chain Bot">
  <link name="base_footprint"/>
  <link name="base_link"/>
  <link name="chassis"/>
  <link name="left_suspension"/>
  <link name="left_wheel">
    <collision>
      <origin xyz="0 0.01 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.08" length="0.03"/></geometry>
    </collision>
  </link>
  <link name="right_arm"/>
  <link name="right_hub"/>
  <link name="right_wheel">
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.08" length="0.03"/></geometry>
    </collision>
  </link>
  <joint name="base_joint" type="fixed">
    <parent link="base_footprint"/><child link="base_link"/>
    <origin xyz="0 0 0.1"/>
  </joint>
  <joint name="chassis_mount" type="fixed">
    <parent link="base_link"/><child link="chassis"/>
    <origin xyz="0.05 0 0" rpy="0 0 1.5707963267948966"/>
  </joint>
  <joint name="left_suspension_joint" type="prismatic">
    <parent link="chassis"/><child link="left_suspension"/>
    <origin xyz="0.2 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.01" upper="0.01" effort="100" velocity="1"/>
  </joint>
  <joint name="left_wheel_joint" type="continuous">
    <parent link="left_suspension"/><child link="left_wheel"/>
    <origin xyz="0 0 -0.02" rpy="0 0 -1.5707963267948966"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="right_arm_joint" type="fixed">
    <parent link="chassis"/><child link="right_arm"/>
    <origin xyz="-0.2 0 0"/>
  </joint>
  <joint name="right_pivot" type="revolute">
    <parent link="right_arm"/><child link="right_hub"/>
    <origin xyz="0 0 -0.01" rpy="0 0.02 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.1" effort="0" velocity="0"/>
  </joint>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="right_hub"/><child link="right_wheel"/>
    <origin xyz="0 0 -0.01" rpy="0 0 -1.5707963267948966"/>
    <axis xyz="0 -1 0"/>
  </joint>
</robot>
