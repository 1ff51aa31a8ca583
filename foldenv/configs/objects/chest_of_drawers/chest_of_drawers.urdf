<?xml version="1.0"?>
<robot name="chest_of_drawers">
  <link name="carcass">
    <inertial><origin xyz="-0.01911 0.00000 0.51677" rpy="0 0 0"/><mass value="27.40533"/><inertia ixx="3.86971" ixy="0" ixz="0.0566831" iyy="3.10829" iyz="0" izz="1.9172"/></inertial>
    <visual name="top"><origin xyz="0.00000 0.00000 0.99100" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.45000 0.60000 0.01800"/></geometry><material name="m_top"><color rgba="0.93 0.93 0.9 1"/></material></visual>
    <collision name="top"><origin xyz="0.00000 0.00000 0.99100" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.45000 0.60000 0.01800"/></geometry></collision>
    <visual name="left_side"><origin xyz="0.00000 0.29100 0.49100" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.45000 0.01800 0.98200"/></geometry><material name="m_left_side"><color rgba="0.93 0.93 0.9 1"/></material></visual>
    <collision name="left_side"><origin xyz="0.00000 0.29100 0.49100" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.45000 0.01800 0.98200"/></geometry></collision>
    <visual name="right_side"><origin xyz="0.00000 -0.29100 0.49100" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.45000 0.01800 0.98200"/></geometry><material name="m_right_side"><color rgba="0.93 0.93 0.9 1"/></material></visual>
    <collision name="right_side"><origin xyz="0.00000 -0.29100 0.49100" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.45000 0.01800 0.98200"/></geometry></collision>
    <visual name="bottom"><origin xyz="0.00400 0.00000 0.25900" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.44200 0.56400 0.01800"/></geometry><material name="m_bottom"><color rgba="0.93 0.93 0.9 1"/></material></visual>
    <collision name="bottom"><origin xyz="0.00400 0.00000 0.25900" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.44200 0.56400 0.01800"/></geometry></collision>
    <visual name="back"><origin xyz="-0.22100 0.00000 0.61600" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.00800 0.56400 0.73200"/></geometry><material name="m_back"><color rgba="0.93 0.93 0.9 1"/></material></visual>
    <collision name="back"><origin xyz="-0.22100 0.00000 0.61600" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.00800 0.56400 0.73200"/></geometry></collision>
    <visual name="plinth"><origin xyz="0.19500 0.00000 0.12500" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.01800 0.56400 0.25000"/></geometry><material name="m_plinth"><color rgba="0.93 0.93 0.9 1"/></material></visual>
    <collision name="plinth"><origin xyz="0.19500 0.00000 0.12500" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.01800 0.56400 0.25000"/></geometry></collision>
    <visual name="plinth_back"><origin xyz="-0.19500 0.00000 0.12500" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.01800 0.56400 0.25000"/></geometry><material name="m_plinth_back"><color rgba="0.93 0.93 0.9 1"/></material></visual>
    <collision name="plinth_back"><origin xyz="-0.19500 0.00000 0.12500" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.01800 0.56400 0.25000"/></geometry></collision>
    <visual name="rail_1"><origin xyz="-0.01100 0.00000 0.74700" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.42000 0.56400 0.01800"/></geometry><material name="m_rail_1"><color rgba="0.93 0.93 0.9 1"/></material></visual>
    <collision name="rail_1"><origin xyz="-0.01100 0.00000 0.74700" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.42000 0.56400 0.01800"/></geometry></collision>
    <visual name="rail_2"><origin xyz="-0.01100 0.00000 0.50300" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.42000 0.56400 0.01800"/></geometry><material name="m_rail_2"><color rgba="0.93 0.93 0.9 1"/></material></visual>
    <collision name="rail_2"><origin xyz="-0.01100 0.00000 0.50300" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.42000 0.56400 0.01800"/></geometry></collision>
  </link>
  <link name="top_drawer">
    <inertial><origin xyz="-0.14041 0.00000 -0.01441" rpy="0 0 0"/><mass value="4.93147"/><inertia ixx="0.1599" ixy="0" ixz="-0.0229555" iyy="0.154647" iyz="0" izz="0.268764"/></inertial>
    <visual name="front"><origin xyz="-0.00900 0.00000 0.00000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.01800 0.55600 0.21800"/></geometry><material name="m_front"><color rgba="0.93 0.93 0.9 1"/></material></visual>
    <collision name="front"><origin xyz="-0.00900 0.00000 0.00000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.01800 0.55600 0.21800"/></geometry></collision>
    <visual name="left"><origin xyz="-0.21800 0.25200 -0.02000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.40000 0.01200 0.15800"/></geometry><material name="m_left"><color rgba="0.93 0.93 0.9 1"/></material></visual>
    <collision name="left"><origin xyz="-0.21800 0.25200 -0.02000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.40000 0.01200 0.15800"/></geometry></collision>
    <visual name="right"><origin xyz="-0.21800 -0.25200 -0.02000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.40000 0.01200 0.15800"/></geometry><material name="m_right"><color rgba="0.93 0.93 0.9 1"/></material></visual>
    <collision name="right"><origin xyz="-0.21800 -0.25200 -0.02000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.40000 0.01200 0.15800"/></geometry></collision>
    <visual name="back"><origin xyz="-0.41200 0.00000 -0.02000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.01200 0.49200 0.15800"/></geometry><material name="m_back"><color rgba="0.93 0.93 0.9 1"/></material></visual>
    <collision name="back"><origin xyz="-0.41200 0.00000 -0.02000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.01200 0.49200 0.15800"/></geometry></collision>
    <visual name="floor"><origin xyz="-0.21800 0.00000 -0.09500" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.40000 0.51600 0.00800"/></geometry><material name="m_floor"><color rgba="0.93 0.93 0.9 1"/></material></visual>
    <collision name="floor"><origin xyz="-0.21800 0.00000 -0.09500" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.40000 0.51600 0.00800"/></geometry></collision>
    <visual name="pull"><origin xyz="0.02250 0.00000 0.07400" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.04500 0.16000 0.01500"/></geometry><material name="m_pull"><color rgba="0.6 0.6 0.62 1"/></material></visual>
    <collision name="pull"><origin xyz="0.02250 0.00000 0.07400" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.04500 0.16000 0.01500"/></geometry></collision>
  </link>
  <link name="middle_drawer">
    <inertial><origin xyz="-0.14041 0.00000 -0.01441" rpy="0 0 0"/><mass value="4.93147"/><inertia ixx="0.1599" ixy="0" ixz="-0.0229555" iyy="0.154647" iyz="0" izz="0.268764"/></inertial>
    <visual name="front"><origin xyz="-0.00900 0.00000 0.00000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.01800 0.55600 0.21800"/></geometry><material name="m_front"><color rgba="0.93 0.93 0.9 1"/></material></visual>
    <collision name="front"><origin xyz="-0.00900 0.00000 0.00000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.01800 0.55600 0.21800"/></geometry></collision>
    <visual name="left"><origin xyz="-0.21800 0.25200 -0.02000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.40000 0.01200 0.15800"/></geometry><material name="m_left"><color rgba="0.93 0.93 0.9 1"/></material></visual>
    <collision name="left"><origin xyz="-0.21800 0.25200 -0.02000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.40000 0.01200 0.15800"/></geometry></collision>
    <visual name="right"><origin xyz="-0.21800 -0.25200 -0.02000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.40000 0.01200 0.15800"/></geometry><material name="m_right"><color rgba="0.93 0.93 0.9 1"/></material></visual>
    <collision name="right"><origin xyz="-0.21800 -0.25200 -0.02000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.40000 0.01200 0.15800"/></geometry></collision>
    <visual name="back"><origin xyz="-0.41200 0.00000 -0.02000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.01200 0.49200 0.15800"/></geometry><material name="m_back"><color rgba="0.93 0.93 0.9 1"/></material></visual>
    <collision name="back"><origin xyz="-0.41200 0.00000 -0.02000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.01200 0.49200 0.15800"/></geometry></collision>
    <visual name="floor"><origin xyz="-0.21800 0.00000 -0.09500" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.40000 0.51600 0.00800"/></geometry><material name="m_floor"><color rgba="0.93 0.93 0.9 1"/></material></visual>
    <collision name="floor"><origin xyz="-0.21800 0.00000 -0.09500" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.40000 0.51600 0.00800"/></geometry></collision>
    <visual name="pull"><origin xyz="0.02250 0.00000 0.07400" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.04500 0.16000 0.01500"/></geometry><material name="m_pull"><color rgba="0.6 0.6 0.62 1"/></material></visual>
    <collision name="pull"><origin xyz="0.02250 0.00000 0.07400" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.04500 0.16000 0.01500"/></geometry></collision>
  </link>
  <link name="bottom_drawer">
    <inertial><origin xyz="-0.14041 0.00000 -0.01441" rpy="0 0 0"/><mass value="4.93147"/><inertia ixx="0.1599" ixy="0" ixz="-0.0229555" iyy="0.154647" iyz="0" izz="0.268764"/></inertial>
    <visual name="front"><origin xyz="-0.00900 0.00000 0.00000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.01800 0.55600 0.21800"/></geometry><material name="m_front"><color rgba="0.93 0.93 0.9 1"/></material></visual>
    <collision name="front"><origin xyz="-0.00900 0.00000 0.00000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.01800 0.55600 0.21800"/></geometry></collision>
    <visual name="left"><origin xyz="-0.21800 0.25200 -0.02000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.40000 0.01200 0.15800"/></geometry><material name="m_left"><color rgba="0.93 0.93 0.9 1"/></material></visual>
    <collision name="left"><origin xyz="-0.21800 0.25200 -0.02000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.40000 0.01200 0.15800"/></geometry></collision>
    <visual name="right"><origin xyz="-0.21800 -0.25200 -0.02000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.40000 0.01200 0.15800"/></geometry><material name="m_right"><color rgba="0.93 0.93 0.9 1"/></material></visual>
    <collision name="right"><origin xyz="-0.21800 -0.25200 -0.02000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.40000 0.01200 0.15800"/></geometry></collision>
    <visual name="back"><origin xyz="-0.41200 0.00000 -0.02000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.01200 0.49200 0.15800"/></geometry><material name="m_back"><color rgba="0.93 0.93 0.9 1"/></material></visual>
    <collision name="back"><origin xyz="-0.41200 0.00000 -0.02000" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.01200 0.49200 0.15800"/></geometry></collision>
    <visual name="floor"><origin xyz="-0.21800 0.00000 -0.09500" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.40000 0.51600 0.00800"/></geometry><material name="m_floor"><color rgba="0.93 0.93 0.9 1"/></material></visual>
    <collision name="floor"><origin xyz="-0.21800 0.00000 -0.09500" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.40000 0.51600 0.00800"/></geometry></collision>
    <visual name="pull"><origin xyz="0.02250 0.00000 0.07400" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.04500 0.16000 0.01500"/></geometry><material name="m_pull"><color rgba="0.6 0.6 0.62 1"/></material></visual>
    <collision name="pull"><origin xyz="0.02250 0.00000 0.07400" rpy="0.00000 0.00000 0.00000"/><geometry><box size="0.04500 0.16000 0.01500"/></geometry></collision>
  </link>
  <joint name="top_drawer_slide" type="prismatic">
    <parent link="carcass"/><child link="top_drawer"/>
    <origin xyz="0.22500 0.00000 0.86900" rpy="0.00000 0.00000 0.00000"/><axis xyz="1 0 0"/>
    <limit lower="0.00000" upper="0.32000" effort="50" velocity="0.5"/>
  </joint>
  <joint name="middle_drawer_slide" type="prismatic">
    <parent link="carcass"/><child link="middle_drawer"/>
    <origin xyz="0.22500 0.00000 0.62500" rpy="0.00000 0.00000 0.00000"/><axis xyz="1 0 0"/>
    <limit lower="0.00000" upper="0.32000" effort="50" velocity="0.5"/>
  </joint>
  <joint name="bottom_drawer_slide" type="prismatic">
    <parent link="carcass"/><child link="bottom_drawer"/>
    <origin xyz="0.22500 0.00000 0.38100" rpy="0.00000 0.00000 0.00000"/><axis xyz="1 0 0"/>
    <limit lower="0.00000" upper="0.32000" effort="50" velocity="0.5"/>
  </joint>
</robot>
