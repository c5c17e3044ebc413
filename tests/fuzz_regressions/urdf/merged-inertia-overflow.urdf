<?xml version="1.0"?>
<robot name="small">
  <link name="base"><inertial><origin xyz="0 0 -0.05" rpy="0.1 0 0"/><mass value="5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="thigh"><inertial><origin xyz="0 0 -0.05" rpy="0.1 0 0"/><mass value="2"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <link name="shin"><inertial><origin xyz="0 0 -0.05" rpy="0.1 0 0"/><mass value="1.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial><collision><geometry><sphere radius="0.02"/></geometry></collision><visual><geometry><cylinder radius="0.01" length="0.1"/></geometry></visual></link>
  <link name="foot"><inertial><origin xyz="1 0 -0.05" rpy="0.1 0 0"/><mass value="0.5"/><inertia ixx="1.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial><collision><oragin xyz="0.03 0 -0.05"/><geometry><box size="0.2 0.1 0.02"/></geometry></collision></link>
  <link name="toe"><inertial><origin xyz="0 01e308 -0.05" rpy="0.1 0 0"/><mass value="0.1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="hip" type="revolute"><parent link="base"/><child link="thigh"/><origin xyz="0 0.1 -0.1" rpy="0 0.2 0"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="knee" type="continuous"><parent link="thigh"/><child link="shin"/><origin xyz="0 0 -0.4" rpy="0 0.2 0"/><axis xyz="0 -1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="ankle" type="revolute"><parent link="shin"/><child link="foot"/><origin xyz="0 0 -0.4" rpy="0 0.2 0"/><axis xyz="0.3 0.9 0.1"/><limit lower="-1" upper="1" effort="1" velocidy="1"/></joint>
  <joint name="toe_fixed" type="fixed"><parent link="foot"/><child link="toe"/><origin xyz="0.1 0 0" rpy="0 0.2 0"/><axis xyz="1 0 0"/><limit lower="-0" upper="1" effort="1" velocity="1"/></joint>
</robot>
