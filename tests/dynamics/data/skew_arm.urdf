<?xml version="1.0"?>
<!-- A test chain with everything the paper agent lacks: joint frames rotated by rpy, a prismatic axis
     off the world axes, revolute axes in general directions, inertial frames offset and rotated, and
     inertia tensors with products of inertia. Used to check the Bullet model built from a
     KinematicChain against Ferry's own mass matrix and gravity vector. -->
<robot name="skew_arm">
  <link name="world"/>
  <joint name="x" type="prismatic">
    <parent link="world"/>
    <child link="sled"/>
    <axis xyz="1 0 0"/>
    <limit lower="-100" upper="100" effort="1000" velocity="10"/>
  </joint>
  <link name="sled">
    <inertial>
      <origin xyz="0.01 0.02 0.1" rpy="0.1 0.2 0.3"/>
      <mass value="3"/>
      <inertia ixx="0.05" ixy="0.01" ixz="0.002" iyy="0.04" iyz="-0.003" izz="0.06"/>
    </inertial>
  </link>
  <joint name="y" type="prismatic">
    <parent link="sled"/>
    <child link="body"/>
    <origin xyz="0 0 0.05" rpy="0 0 0.4"/>
    <axis xyz="0 1 0"/>
    <limit lower="-100" upper="100" effort="1000" velocity="10"/>
  </joint>
  <link name="body">
    <inertial>
      <origin xyz="0.03 -0.02 0.2" rpy="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.12" ixy="-0.02" ixz="0.01" iyy="0.1" iyz="0.015" izz="0.09"/>
    </inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="body"/>
    <child link="upper"/>
    <origin xyz="0.1 0 0.3" rpy="0.3 -0.2 0.5"/>
    <axis xyz="0.6 0.8 0"/>
    <limit lower="-100" upper="100" effort="1000" velocity="10"/>
  </joint>
  <link name="upper">
    <inertial>
      <origin xyz="0.12 0.01 -0.02" rpy="0.5 0.1 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.004" ixy="0.0005" ixz="-0.0003" iyy="0.012" iyz="0.0004" izz="0.011"/>
    </inertial>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="upper"/>
    <child link="fore"/>
    <origin xyz="0.25 0.02 0" rpy="-0.4 0.3 0.1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-100" upper="100" effort="1000" velocity="10"/>
  </joint>
  <link name="fore">
    <inertial>
      <origin xyz="0.1 0 0.01" rpy="0 0.2 -0.3"/>
      <mass value="0.8"/>
      <inertia ixx="0.002" ixy="-0.0002" ixz="0.0001" iyy="0.006" iyz="0" izz="0.0055"/>
    </inertial>
    <collision>
      <origin xyz="0.1 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
    </collision>
  </link>
  <joint name="wrist" type="fixed">
    <parent link="fore"/>
    <child link="hand"/>
    <origin xyz="0.2 0 0" rpy="0.7 0 0"/>
  </joint>
  <link name="hand">
    <inertial>
      <origin xyz="0.02 0.01 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0002"/>
    </inertial>
  </link>
  <ferry_end_effector link="hand"/>
</robot>
