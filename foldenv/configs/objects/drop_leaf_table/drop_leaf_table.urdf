<?xml version="1.0"?>
<robot name="drop_leaf_table">
  <link name="table">
    <inertial><origin xyz="0.00161 0.00000 0.60609" rpy="0 0 0"/><mass value="13.16056"/><inertia ixx="0.925841" ixy="0" ixz="0.00724247" iyy="1.41961" iyz="0" izz="1.25046"/></inertial>
    <visual name="top"><origin xyz="0.00000 0.00000 0.73900" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.80000 0.50000 0.02200"/></geometry><material name="m_top"><color rgba="0.7 0.52 0.33 1"/></material></visual>
    <collision name="top"><origin xyz="0.00000 0.00000 0.73900" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.80000 0.50000 0.02200"/></geometry></collision>
    <visual name="leg_0"><origin xyz="0.31000 0.20000 0.36400" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.04500 0.04500 0.72800"/></geometry><material name="m_leg_0"><color rgba="0.7 0.52 0.33 1"/></material></visual>
    <collision name="leg_0"><origin xyz="0.31000 0.20000 0.36400" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.04500 0.04500 0.72800"/></geometry></collision>
    <visual name="leg_1"><origin xyz="0.31000 -0.20000 0.36400" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.04500 0.04500 0.72800"/></geometry><material name="m_leg_1"><color rgba="0.7 0.52 0.33 1"/></material></visual>
    <collision name="leg_1"><origin xyz="0.31000 -0.20000 0.36400" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.04500 0.04500 0.72800"/></geometry></collision>
    <visual name="leg_2"><origin xyz="-0.31000 0.20000 0.36400" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.04500 0.04500 0.72800"/></geometry><material name="m_leg_2"><color rgba="0.7 0.52 0.33 1"/></material></visual>
    <collision name="leg_2"><origin xyz="-0.31000 0.20000 0.36400" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.04500 0.04500 0.72800"/></geometry></collision>
    <visual name="leg_3"><origin xyz="-0.31000 -0.20000 0.36400" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.04500 0.04500 0.72800"/></geometry><material name="m_leg_3"><color rgba="0.7 0.52 0.33 1"/></material></visual>
    <collision name="leg_3"><origin xyz="-0.31000 -0.20000 0.36400" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.04500 0.04500 0.72800"/></geometry></collision>
    <visual name="apron_left"><origin xyz="0.00000 0.21250 0.68300" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.62000 0.02000 0.09000"/></geometry><material name="m_apron_left"><color rgba="0.7 0.52 0.33 1"/></material></visual>
    <collision name="apron_left"><origin xyz="0.00000 0.21250 0.68300" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.62000 0.02000 0.09000"/></geometry></collision>
    <visual name="apron_right"><origin xyz="0.00000 -0.21250 0.68300" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.62000 0.02000 0.09000"/></geometry><material name="m_apron_right"><color rgba="0.7 0.52 0.33 1"/></material></visual>
    <collision name="apron_right"><origin xyz="0.00000 -0.21250 0.68300" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.62000 0.02000 0.09000"/></geometry></collision>
    <visual name="apron_back"><origin xyz="-0.31000 0.00000 0.68300" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.02000 0.40000 0.09000"/></geometry><material name="m_apron_back"><color rgba="0.7 0.52 0.33 1"/></material></visual>
    <collision name="apron_back"><origin xyz="-0.31000 0.00000 0.68300" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.02000 0.40000 0.09000"/></geometry></collision>
    <visual name="drawer_runner"><origin xyz="0.22000 0.00000 0.63300" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.36000 0.32000 0.01000"/></geometry><material name="m_drawer_runner"><color rgba="0.7 0.52 0.33 1"/></material></visual>
    <collision name="drawer_runner"><origin xyz="0.22000 0.00000 0.63300" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.36000 0.32000 0.01000"/></geometry></collision>
  </link>
  <link name="leaf">
    <inertial><origin xyz="0.00000 -0.15200 0.00000" rpy="0 0 0"/><mass value="3.69600"/><inertia ixx="0.0278691" ixy="0" ixz="0" iyy="0.197269" iyz="0" izz="0.22484"/></inertial>
    <visual name="leaf"><origin xyz="0.00000 -0.15200 0.00000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.80000 0.30000 0.02200"/></geometry><material name="m_leaf"><color rgba="0.7 0.52 0.33 1"/></material></visual>
    <collision name="leaf"><origin xyz="0.00000 -0.15200 0.00000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.80000 0.30000 0.02200"/></geometry></collision>
  </link>
  <link name="drawer">
    <inertial><origin xyz="-0.08025 0.00000 -0.01205" rpy="0 0 0"/><mass value="1.60089"/><inertia ixx="0.0105767" ixy="0" ixz="-0.000689865" iyy="0.0259089" iyz="0" izz="0.0356377"/></inertial>
    <visual name="front"><origin xyz="-0.00900 0.00000 0.00000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.01800 0.30000 0.07000"/></geometry><material name="m_front"><color rgba="0.7 0.52 0.33 1"/></material></visual>
    <collision name="front"><origin xyz="-0.00900 0.00000 0.00000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.01800 0.30000 0.07000"/></geometry></collision>
    <visual name="floor"><origin xyz="-0.17800 0.00000 -0.03200" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.32000 0.28000 0.00600"/></geometry><material name="m_floor"><color rgba="0.93 0.93 0.9 1"/></material></visual>
    <collision name="floor"><origin xyz="-0.17800 0.00000 -0.03200" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.32000 0.28000 0.00600"/></geometry></collision>
    <visual name="left"><origin xyz="-0.17800 0.13500 -0.00500" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.32000 0.01000 0.06000"/></geometry><material name="m_left"><color rgba="0.93 0.93 0.9 1"/></material></visual>
    <collision name="left"><origin xyz="-0.17800 0.13500 -0.00500" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.32000 0.01000 0.06000"/></geometry></collision>
    <visual name="right"><origin xyz="-0.17800 -0.13500 -0.00500" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.32000 0.01000 0.06000"/></geometry><material name="m_right"><color rgba="0.93 0.93 0.9 1"/></material></visual>
    <collision name="right"><origin xyz="-0.17800 -0.13500 -0.00500" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.32000 0.01000 0.06000"/></geometry></collision>
    <visual name="back"><origin xyz="-0.33300 0.00000 -0.00500" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.01000 0.26000 0.06000"/></geometry><material name="m_back"><color rgba="0.93 0.93 0.9 1"/></material></visual>
    <collision name="back"><origin xyz="-0.33300 0.00000 -0.00500" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.01000 0.26000 0.06000"/></geometry></collision>
    <visual name="pull"><origin xyz="0.02250 0.00000 -0.01000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.04500 0.12000 0.01500"/></geometry><material name="m_pull"><color rgba="0.6 0.6 0.62 1"/></material></visual>
    <collision name="pull"><origin xyz="0.02250 0.00000 -0.01000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.04500 0.12000 0.01500"/></geometry></collision>
  </link>
  <joint name="leaf_hinge" type="revolute">
    <parent link="table"/><child link="leaf"/>
    <origin xyz="0.00000 -0.25000 0.73900" rpy="0.00000 0.00000 0.00000"/><axis xyz="1 0 0"/>
    <limit lower="0.00000" upper="1.57080" effort="20" velocity="1"/>
  </joint>
  <joint name="drawer_slide" type="prismatic">
    <parent link="table"/><child link="drawer"/>
    <origin xyz="0.40000 0.00000 0.68800" rpy="0.00000 0.00000 0.00000"/><axis xyz="1 0 0"/>
    <limit lower="0.00000" upper="0.25000" effort="30" velocity="0.5"/>
  </joint>
</robot>
