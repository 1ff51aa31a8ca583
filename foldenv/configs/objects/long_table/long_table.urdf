<?xml version="1.0"?>
<robot name="long_table">
  <link name="table">
    <inertial><origin xyz="0.00000 0.00000 0.64737" rpy="0 0 0"/><mass value="26.38006"/><inertia ixx="1.63545" ixy="0" ixz="0" iyy="10.8296" iyz="0" izz="11.2921"/></inertial>
    <visual name="top"><origin xyz="0.00000 0.00000 0.70900" rpy="0.00000 0.00000 0.00000"/><geometry><box size="2.00000 0.60000 0.02200"/></geometry><material name="m_top"><color rgba="0.7 0.52 0.33 1"/></material></visual>
    <collision name="top"><origin xyz="0.00000 0.00000 0.70900" rpy="0.00000 0.00000 0.00000"/><geometry><box size="2.00000 0.60000 0.02200"/></geometry></collision>
    <visual name="leg_0"><origin xyz="0.88000 0.25000 0.34900" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.04500 0.04500 0.69800"/></geometry><material name="m_leg_0"><color rgba="0.7 0.52 0.33 1"/></material></visual>
    <collision name="leg_0"><origin xyz="0.88000 0.25000 0.34900" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.04500 0.04500 0.69800"/></geometry></collision>
    <visual name="leg_1"><origin xyz="0.88000 -0.25000 0.34900" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.04500 0.04500 0.69800"/></geometry><material name="m_leg_1"><color rgba="0.7 0.52 0.33 1"/></material></visual>
    <collision name="leg_1"><origin xyz="0.88000 -0.25000 0.34900" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.04500 0.04500 0.69800"/></geometry></collision>
    <visual name="leg_2"><origin xyz="-0.88000 0.25000 0.34900" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.04500 0.04500 0.69800"/></geometry><material name="m_leg_2"><color rgba="0.7 0.52 0.33 1"/></material></visual>
    <collision name="leg_2"><origin xyz="-0.88000 0.25000 0.34900" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.04500 0.04500 0.69800"/></geometry></collision>
    <visual name="leg_3"><origin xyz="-0.88000 -0.25000 0.34900" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.04500 0.04500 0.69800"/></geometry><material name="m_leg_3"><color rgba="0.7 0.52 0.33 1"/></material></visual>
    <collision name="leg_3"><origin xyz="-0.88000 -0.25000 0.34900" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.04500 0.04500 0.69800"/></geometry></collision>
    <visual name="rail_0"><origin xyz="0.00000 0.25000 0.65800" rpy="0.00000 0.00000 0.00000"/><geometry><box size="1.76000 0.02000 0.08000"/></geometry><material name="m_rail_0"><color rgba="0.7 0.52 0.33 1"/></material></visual>
    <collision name="rail_0"><origin xyz="0.00000 0.25000 0.65800" rpy="0.00000 0.00000 0.00000"/><geometry><box size="1.76000 0.02000 0.08000"/></geometry></collision>
    <visual name="rail_1"><origin xyz="0.00000 -0.25000 0.65800" rpy="0.00000 0.00000 0.00000"/><geometry><box size="1.76000 0.02000 0.08000"/></geometry><material name="m_rail_1"><color rgba="0.7 0.52 0.33 1"/></material></visual>
    <collision name="rail_1"><origin xyz="0.00000 -0.25000 0.65800" rpy="0.00000 0.00000 0.00000"/><geometry><box size="1.76000 0.02000 0.08000"/></geometry></collision>
  </link>
  <link name="right_leaf">
    <inertial><origin xyz="0.15200 0.00000 0.00000" rpy="0 0 0"/><mass value="2.77200"/><inertia ixx="0.0832718" ixy="0" ixz="0" iyy="0.0209018" iyz="0" izz="0.10395"/></inertial>
    <visual name="leaf"><origin xyz="0.15200 0.00000 0.00000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.30000 0.60000 0.02200"/></geometry><material name="m_leaf"><color rgba="0.7 0.52 0.33 1"/></material></visual>
    <collision name="leaf"><origin xyz="0.15200 0.00000 0.00000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.30000 0.60000 0.02200"/></geometry></collision>
  </link>
  <link name="left_leaf">
    <inertial><origin xyz="-0.15200 0.00000 0.00000" rpy="0 0 0"/><mass value="2.77200"/><inertia ixx="0.0832718" ixy="0" ixz="0" iyy="0.0209018" iyz="0" izz="0.10395"/></inertial>
    <visual name="leaf"><origin xyz="-0.15200 0.00000 0.00000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.30000 0.60000 0.02200"/></geometry><material name="m_leaf"><color rgba="0.7 0.52 0.33 1"/></material></visual>
    <collision name="leaf"><origin xyz="-0.15200 0.00000 0.00000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.30000 0.60000 0.02200"/></geometry></collision>
  </link>
  <joint name="right_leaf_hinge" type="revolute">
    <parent link="table"/><child link="right_leaf"/>
    <origin xyz="1.00000 0.00000 0.70900" rpy="0.00000 0.00000 0.00000"/><axis xyz="0 1 0"/>
    <limit lower="0.00000" upper="1.57080" effort="20" velocity="1"/>
  </joint>
  <joint name="left_leaf_hinge" type="revolute">
    <parent link="table"/><child link="left_leaf"/>
    <origin xyz="-1.00000 0.00000 0.70900" rpy="0.00000 0.00000 0.00000"/><axis xyz="0 -1 0"/>
    <limit lower="0.00000" upper="1.57080" effort="20" velocity="1"/>
  </joint>
</robot>
